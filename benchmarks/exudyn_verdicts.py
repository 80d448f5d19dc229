"""Which of the genomes that walk every training trial in MuJoCo walk in Exudyn, and where do the rest fall?

Run: python benchmarks/exudyn_verdicts.py RUN [RUN ...] --out DIR [--step-sample N]

Each RUN is a run folder (or a search of one) screened in MuJoCo and confirmed in Exudyn (its
``confirm.json``). Every confirmed genome that walked all of its generation's training trials in
MuJoCo is taken once (the first run that confirmed it), and its Exudyn confirmation read: whether it
walks the training profiles as given, else the profile of its first fall and the distance there
(the confirmation stops at a genome's first fall). The counts answer two questions a fitness must
face: does a faster MuJoCo walker walk in Exudyn less often (walk rate per 0.1 m of MuJoCo fitness),
and on which profile do MuJoCo's walkers fall in Exudyn.

``--step-sample N`` also runs, for up to N genomes that fall on ``down-up`` in Exudyn and N that walk
it (drawn with a fixed seed), that profile in Exudyn at half the run's step size: if the verdicts of
one engine change with its own step size, the genomes are on a knife edge at that profile, and no
closer match of the fast engine to Exudyn would make their verdicts agree.

Writes ``exudyn_verdicts.csv`` (one row per genome), ``exudyn_verdicts.json`` (the counts),
``exudyn_verdicts.png`` and, with ``--step-sample``, ``half_step.jsonl`` (one line per trial, so a
rerun on the same DIR runs only what is missing). Not a test: it reads run folders.
"""
from __future__ import annotations

import argparse
import concurrent.futures as cf
import csv
import dataclasses
import json
import random
import statistics
from collections import Counter
from pathlib import Path

from tailwalker.evolve.evaluate import score
from tailwalker.evolve.evolution import config_of_run
from tailwalker.model.status import OK
from tailwalker.trial.processes import worker_pool

#: the profile whose step down the fallers fall at most often (studies/configs/down-up.toml)
HALF_STEP_PROFILE = "down-up"
#: the draw of ``--step-sample``'s genomes
SAMPLE_SEED = 2
FIELDS = ("run", "source", "generation", "mujoco_fitness_m", "exudyn_walks", "first_fall", "fall_distance_m")


def verdicts(runs: list[Path]) -> list[dict]:
    """One row per genome that walked its generation's training trials in MuJoCo, once each."""
    seen, rows = set(), []
    for run in runs:
        record = json.loads((run / "confirm.json").read_text())
        names = [s["name"] for s in record["scenarios"]]
        for r in record["rows"]:
            key = tuple(r["genes"])
            if r.get("status") != OK or "exudyn_statuses" not in r or key in seen:
                continue
            seen.add(key)
            statuses = r["exudyn_statuses"]
            fall = next((i for i, s in enumerate(statuses) if s != OK), None)
            rows.append({"run": str(run), "source": r["source"], "generation": r["generation"],
                         "mujoco_fitness_m": round(r["fitness_m"], 4), "exudyn_walks": r["exudyn_status"] == OK,
                         "first_fall": "" if fall is None else names[fall],
                         "fall_distance_m": "" if fall is None else round(r["exudyn_distances_m"][fall], 4),
                         "genes": r["genes"], "profiles": names, "distances": r["exudyn_distances_m"]})
    return rows


def counts(rows: list[dict]) -> dict:
    """Walk rate per 0.1 m of MuJoCo fitness, the median distance of Exudyn's walkers on each profile,
    first-fall profiles, and where on ``down-up`` they fall."""
    bins: dict[str, list[int]] = {}
    for r in rows:
        b = bins.setdefault(f"{int(r['mujoco_fitness_m'] * 10) / 10:.1f}", [0, 0])
        b[0] += r["exudyn_walks"]
        b[1] += 1
    falls = Counter(r["first_fall"] for r in rows if not r["exudyn_walks"])
    at = Counter(f"{int(r['fall_distance_m'] * 2) / 2:.1f}" for r in rows if r["first_fall"] == HALF_STEP_PROFILE)
    walked: dict[str, list[float]] = {}
    for r in rows:
        for name, d in zip(r["profiles"], r["distances"] if r["exudyn_walks"] else ()):
            walked.setdefault(name, []).append(d)
    return {"genomes": len(rows), "walk_in_exudyn": sum(r["exudyn_walks"] for r in rows),
            "exudyn_walkers_median_m": {k: round(statistics.median(v), 3) for k, v in walked.items()},
            "by_mujoco_fitness": {k: {"walk": v[0], "of": v[1]} for k, v in sorted(bins.items())},
            "first_fall": dict(falls.most_common()),
            "down_up_fall_distance_m": dict(sorted(at.items()))}


def half_step(rows: list[dict], n: int, out: Path, workers: int) -> dict:
    """``down-up`` at half the step size in Exudyn for up to ``n`` of its fallers and ``n`` of the
    genomes that walk it; the counts of each group that walk it so."""
    record = out / "half_step.jsonl"
    lines = [json.loads(x) for x in record.read_text().splitlines()] if record.is_file() else []
    done = {tuple(x["genes"]) for x in lines}

    def walked(r: dict) -> bool:
        """Walks down-up in Exudyn: walks every profile, or falls first on one after down-up."""
        names = r["profiles"]
        if HALF_STEP_PROFILE not in names:
            return False
        return r["exudyn_walks"] or (bool(r["first_fall"]) and names.index(r["first_fall"]) > names.index(HALF_STEP_PROFILE))

    groups = {"fell": [r for r in rows if r["first_fall"] == HALF_STEP_PROFILE], "walked": [r for r in rows if walked(r)]}
    rng = random.Random(SAMPLE_SEED)
    pool, futures, configs = worker_pool(workers), {}, {}
    for name, group in groups.items():
        rng.shuffle(group)
        for r in group[:n]:
            if tuple(r["genes"]) in done:
                continue
            cfg = configs.setdefault(r["run"], config_of_run(Path(r["run"])))
            solver = cfg.model.solver
            settings = dataclasses.replace(cfg.settings, model=cfg.model.replace(
                solver={"engine": "exudyn", "step_size": solver.step_size / 2}))
            scenario = next(s for s in cfg.scenarios() if s.name == HALF_STEP_PROFILE)
            futures[pool.submit(score, r["genes"], scenario, settings)] = (name, r)
    print(f"half step: {len(futures)} Exudyn trials to run", flush=True)
    with open(record, "a") as fh:
        for k, fut in enumerate(cf.as_completed(futures), 1):
            name, r = futures[fut]
            result = fut.result()
            line = {"group": name, "run": r["run"], "source": r["source"], "genes": r["genes"],
                    "distance_m": result.fitness, "status": result.status}
            lines.append(line)
            fh.write(json.dumps(line) + "\n")
            fh.flush()
            print(f"half step: {k} of {len(futures)}", flush=True)
    pool.shutdown()
    return {name: {"walk_at_half_step": sum(x["status"] == OK for x in lines if x["group"] == name),
                   "of": sum(x["group"] == name for x in lines)} for name in groups}


def figure(c: dict, path: Path) -> None:
    """Exudyn's walk rate per MuJoCo fitness bin, and the profiles MuJoCo's walkers fall on in Exudyn."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.8), layout="constrained")
    bins = c["by_mujoco_fitness"]
    a.bar(list(bins), [v["walk"] / v["of"] for v in bins.values()], color="tab:green")
    for i, v in enumerate(bins.values()):
        a.text(i, v["walk"] / v["of"], f"{v['walk']}/{v['of']}", ha="center", va="bottom", fontsize=8)
    a.set_xlabel("MuJoCo fitness, from [m]")
    a.set_ylabel("share that walks in Exudyn")
    a.set_title(f"{c['genomes']} genomes walking every training trial in MuJoCo", fontsize=10)
    falls = c["first_fall"]
    b.barh(list(falls)[::-1], list(falls.values())[::-1], color="tab:red")
    b.set_xlabel("genomes")
    b.set_title("the profile of their first fall in Exudyn", fontsize=10)
    fig.savefig(path, dpi=100)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("runs", nargs="+", type=Path)
    p.add_argument("--out", type=Path, required=True)
    p.add_argument("--step-sample", type=int, default=0, metavar="N")
    p.add_argument("--workers", type=int, default=2)
    a = p.parse_args()
    missing = [str(r) for r in a.runs if not (r / "confirm.json").is_file()]
    if missing:
        p.error(f"no confirm.json in {', '.join(missing)}: expected runs confirmed in Exudyn")
    a.out.mkdir(parents=True, exist_ok=True)
    rows = verdicts(a.runs)
    c = counts(rows)
    if a.step_sample:
        c["half_step_down_up"] = half_step(rows, a.step_sample, a.out, a.workers)
    with open(a.out / "exudyn_verdicts.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=FIELDS, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    (a.out / "exudyn_verdicts.json").write_text(json.dumps(c, indent=1) + "\n")
    figure(c, a.out / "exudyn_verdicts.png")
    print(json.dumps(c, indent=1))


if __name__ == "__main__":
    main()
