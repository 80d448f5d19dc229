"""Do the genomes that walk in Exudyn walk on other grounds in MuJoCo more often than those that fall?

Run: python benchmarks/ground_margin.py RUN [RUN ...] --out DIR

Each RUN is a finished run screened in MuJoCo and confirmed in Exudyn (its ``confirm.json``). From
the confirmed genomes of generation 30 on (each once, in the order the runs are given), it takes
every one that walks its run's training profiles (as given) in Exudyn and as many of those that fall
there, the ones with the highest Exudyn fitness (the fallers that came closest). Each runs its run's
training profiles as given in MuJoCo, until its first fall, on the nominal robot and on six grounds
that change one assumed contact parameter at a time (:data:`GROUNDS`: stiffness and damping halved
and doubled, friction 0.6 and 1.0). If Exudyn's verdict is like one more ground's, its walkers walk
the other grounds more often than its fallers, and a search scored on a spread of grounds
(``[trial] model_jitter``) should find more genomes that walk in Exudyn.

Writes ``ground_margin.jsonl`` (one line per genome and ground: its distances and statuses, so a
rerun on the same DIR runs only what is missing), ``ground_margin.csv`` (one row per genome, which
grounds it walks), ``ground_margin.json`` (the counts) and ``ground_margin.png``. Not a test: it
reads run folders; each genome costs up to 42 MuJoCo trials.
"""
from __future__ import annotations

import argparse
import concurrent.futures as cf
import csv
import dataclasses
import json
from pathlib import Path

from tailwalker.evolve.evaluate import score
from tailwalker.evolve.evolution import config_of_run
from tailwalker.model.status import OK
from tailwalker.trial.processes import worker_pool

#: the grounds: a change of [model.contact] each (the nominal robot: none)
GROUNDS: dict[str, dict] = {"nominal": {}, "k0.5": {"stiffness": 1.5e4}, "k2": {"stiffness": 6e4},
                            "d0.5": {"damping": 50.0}, "d2": {"damping": 200.0}, "mu0.6": {"friction": 0.6},
                            "mu1.0": {"friction": 1.0}}
#: confirmed genomes before this generation are left out: the searches' early genomes are far from walking
FIRST_GENERATION = 30


def until_a_fall(genes, scenarios, settings) -> list[tuple[float, str]]:
    """Each profile's (distance, status), one after another until the first that does not end ok."""
    out = []
    for s in scenarios:
        sc = score(genes, s, settings)
        out.append((sc.fitness, sc.status))
        if sc.status != OK:
            break
    return out


def chosen(runs: list[Path]) -> list[tuple[Path, dict]]:
    """Every Exudyn walker of the runs' confirmed genomes from :data:`FIRST_GENERATION` on, and as
    many of their Exudyn fallers, the highest by Exudyn fitness."""
    seen, walkers, fallers = set(), [], []
    for run in runs:
        for row in json.loads((run / "confirm.json").read_text())["rows"]:
            key = tuple(row["genes"])
            if key in seen or row["generation"] < FIRST_GENERATION:
                continue
            seen.add(key)
            (walkers if row["exudyn_status"] == OK else fallers).append((run, row))
    fallers.sort(key=lambda x: -x[1]["exudyn_fitness_m"])
    return walkers + fallers[:len(walkers)]


def walks(line: dict, profiles: int) -> bool:
    """Whether a genome walked every profile on a ground."""
    return len(line["results"]) == profiles and all(s == OK for _, s in line["results"])


def figure(table: list[dict], path: Path) -> None:
    """Per ground, the share of Exudyn's walkers and of its fallers that walk it in MuJoCo."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 3.6), layout="constrained")
    for k, (exudyn, colour, label) in enumerate(((True, "tab:green", "walk in Exudyn"),
                                                 (False, "tab:red", "fall in Exudyn (the closest)"))):
        group = [r for r in table if r["exudyn_walks"] == exudyn]
        shares = [sum(r[g] for r in group) / len(group) for g in GROUNDS]
        ax.bar([i + 0.4 * k for i in range(len(GROUNDS))], shares, width=0.38, color=colour,
               label=f"{len(group)} genomes that {label}")
    ax.set_xticks([i + 0.2 for i in range(len(GROUNDS))], list(GROUNDS))
    ax.set_ylabel("share walking them all in MuJoCo")
    ax.set_title("walking every training profile as given, on the nominal ground and six others", fontsize=10)
    ax.set_xlabel("MuJoCo's ground: contact stiffness k, damping d (times), friction mu")
    ax.set_ylim(0, 1)
    ax.legend(frameon=False)
    fig.savefig(path, dpi=100)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("runs", nargs="+", type=Path)
    p.add_argument("--out", type=Path, required=True)
    p.add_argument("--workers", type=int, default=2)
    a = p.parse_args()
    a.out.mkdir(parents=True, exist_ok=True)
    record = a.out / "ground_margin.jsonl"
    lines = [json.loads(x) for x in record.read_text().splitlines()] if record.is_file() else []
    done = {(tuple(x["genes"]), x["variant"]) for x in lines}
    configs = {run: config_of_run(run) for run in a.runs}
    genomes = chosen(a.runs)
    pool, futures = worker_pool(a.workers), {}
    for run, row in genomes:
        cfg = configs[run]
        for ground, change in GROUNDS.items():
            if (tuple(row["genes"]), ground) in done:
                continue
            settings = dataclasses.replace(cfg.settings, model=cfg.settings.model.replace(contact=change))
            futures[pool.submit(until_a_fall, row["genes"], cfg.scoring().scenarios, settings)] = (run, row, ground)
    print(f"{len(genomes)} genomes, {len(futures)} of their {len(genomes) * len(GROUNDS)} grounds to run", flush=True)
    with open(record, "a") as fh:
        for n, fut in enumerate(cf.as_completed(futures), 1):
            run, row, ground = futures[fut]
            line = {"run": str(run), "source": row["source"], "genes": row["genes"],
                    "exudyn_status": row["exudyn_status"], "exudyn_fitness_m": row["exudyn_fitness_m"],
                    "variant": ground, "results": fut.result()}
            lines.append(line)
            fh.write(json.dumps(line) + "\n")
            fh.flush()
            if n % 20 == 0:
                print(f"{n} of {len(futures)}", flush=True)
    pool.shutdown()
    by = {(tuple(x["genes"]), x["variant"]): x for x in lines}
    table = []
    for run, row in genomes:
        profiles = len(configs[run].scenarios())
        table.append({"run": str(run), "source": row["source"], "exudyn_walks": row["exudyn_status"] == OK,
                      "exudyn_fitness_m": f"{row['exudyn_fitness_m']:.4f}",
                      **{g: walks(by[(tuple(row["genes"]), g)], profiles) for g in GROUNDS}})
    with open(a.out / "ground_margin.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(table[0]))
        w.writeheader()
        w.writerows(table)
    counts = {}
    for exudyn, name in ((True, "exudyn_walkers"), (False, "exudyn_fallers")):
        group = [r for r in table if r["exudyn_walks"] == exudyn]
        counts[name] = {"genomes": len(group), **{g: sum(r[g] for r in group) for g in GROUNDS},
                        "other_grounds": sum(r[g] for r in group for g in GROUNDS if g != "nominal"),
                        "other_grounds_of": len(group) * (len(GROUNDS) - 1)}
    (a.out / "ground_margin.json").write_text(json.dumps({"grounds": GROUNDS, **counts}, indent=1) + "\n")
    for name, c in counts.items():
        print(f"{c['genomes']} {name.replace('_', ' ')}: {c['nominal']} walk in MuJoCo as given, "
              f"{c['other_grounds']} of {c['other_grounds_of']} on the other grounds")
    figure(table, a.out / "ground_margin.png")


if __name__ == "__main__":
    main()
