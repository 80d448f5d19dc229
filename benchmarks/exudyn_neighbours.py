"""How wide is a walker's ridge in Exudyn: do the genomes near a walker walk where it walks?

Run: python benchmarks/exudyn_neighbours.py RUN [RUN ...] --out DIR [--sigmas 0.01,0.03] [--count 8] [--seed 7]

Each RUN is a finished run: its ``best.json``, whose config (with restarts, that of the search
that found it) names the training profiles and settings. Around the genome it reports, ``--count``
neighbours per step size sigma are drawn, each gene moved by sigma times a standard normal draw and
clipped to its span [0, 1] (sigma in units of a gene's span, as CMA-ES's ``sigma0``), and each runs
the run's training profiles as given in Exudyn until its first fall, as the run's own confirmation
does (evolve/confirm.py); the reported genome runs them too. If the walkers sat on a ridge wider
than their searches' last steps (0.05-0.2), their neighbours would walk; where they do not,
refining a walker in either engine (every-claim-refine) gives it no margin. The draws are a
function of ``--seed`` and each run's place in the list alone.

Writes ``neighbours.csv`` (one row per genome: run, sigma, index, Exudyn fitness and status, the
profiles run, the last the one it fell on), ``neighbours.json`` (the same with every genome's
genes, so each row replays) and ``neighbours.png``. Not a test: it reads run folders; each genome costs up to one
Exudyn trial per training profile.
"""
from __future__ import annotations

import argparse
import csv
import json
from pathlib import Path

import numpy as np

from tailwalker.evolve.confirm import score_in_reference
from tailwalker.evolve.evaluate import make_evaluator
from tailwalker.evolve.records import config_of_record
from tailwalker.model.status import OK

FIELDS = ("run", "sigma", "index", "exudyn_fitness_m", "exudyn_status", "profiles_run", "exudyn_message")


def neighbours(genes: list[float], sigmas: list[float], count: int, seed: int, place: int) -> list[dict]:
    """The reported genome (sigma 0), then ``count`` neighbours per sigma, drawn from ``seed`` and the
    run's ``place``."""
    rng = np.random.default_rng([seed, place])
    g0 = np.asarray(genes, dtype=float)
    rows = [{"sigma": 0.0, "index": 0, "genes": [float(g) for g in g0]}]
    for sigma in sigmas:
        for k in range(count):
            moved = np.clip(g0 + sigma * rng.standard_normal(g0.size), 0.0, 1.0)
            rows.append({"sigma": sigma, "index": k + 1, "genes": [float(g) for g in moved]})
    return rows


def figure(table: list[dict], sigmas: list[float], path: Path) -> None:
    """Per run and sigma, the share of neighbours that walk every training profile in Exudyn."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    runs = list(dict.fromkeys(r["run"] for r in table))
    fig, ax = plt.subplots(figsize=(8, 3.6), layout="constrained")
    width = 0.8 / len(sigmas)
    for k, sigma in enumerate(sigmas):
        shares = []
        for run in runs:
            group = [r for r in table if r["run"] == run and r["sigma"] == sigma]
            shares.append(sum(r["exudyn_status"] == OK for r in group) / len(group))
        ax.bar([i + k * width for i in range(len(runs))], shares, width=width * 0.95, label=f"sigma {sigma:g}")
    ax.set_xticks([i + 0.4 - width / 2 for i in range(len(runs))], [Path(r).name for r in runs], fontsize=8)
    ax.set_ylabel("share of neighbours that walk")
    ax.set_ylim(0, 1)
    ax.set_title("neighbours of each run's reported genome on its training profiles in Exudyn", fontsize=10)
    ax.legend(frameon=False)
    fig.savefig(path, dpi=100)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("runs", nargs="+", type=Path)
    p.add_argument("--out", type=Path, required=True)
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--sigmas", default="0.01,0.03", help="step sizes, in units of a gene's span, comma-separated")
    p.add_argument("--count", type=int, default=8, help="neighbours per step size")
    p.add_argument("--seed", type=int, default=7)
    a = p.parse_args()
    sigmas = [float(x) for x in a.sigmas.split(",")]
    if not all(np.isfinite(s) and s > 0 for s in sigmas) or a.count < 1:
        p.error(f"--sigmas {a.sigmas} --count {a.count}: expected positive step sizes and at least one neighbour")
    a.out.mkdir(parents=True, exist_ok=True)
    evaluator, table = make_evaluator(a.workers), []
    for place, run in enumerate(a.runs):
        best = json.loads((run / "best.json").read_text())
        cfg = config_of_record(best["config"])
        rows = score_in_reference(cfg, neighbours(best["genes"], sigmas, a.count, a.seed, place), evaluator,
                                  until_a_fall=True)
        for r in rows:
            table.append({"run": str(run), "sigma": r["sigma"], "index": r["index"], "genes": r["genes"],
                          "exudyn_fitness_m": r["exudyn_fitness_m"], "exudyn_status": r["exudyn_status"],
                          "profiles_run": r["exudyn_scenarios_run"], "exudyn_message": r["exudyn_message"]})
        walked = {s: sum(r["exudyn_status"] == OK for r in rows if r["sigma"] == s) for s in sigmas}
        print(f"{run}: the genome {rows[0]['exudyn_status']}; neighbours that walk: "
              + ", ".join(f"{n} of {a.count} at sigma {s:g}" for s, n in walked.items()), flush=True)
    with open(a.out / "neighbours.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=FIELDS, extrasaction="ignore")
        w.writeheader()
        w.writerows(table)
    (a.out / "neighbours.json").write_text(json.dumps({"sigmas": sigmas, "count": a.count, "seed": a.seed,
                                                       "rows": table}, indent=1) + "\n")
    figure(table, sigmas, a.out / "neighbours.png")


if __name__ == "__main__":
    main()
