"""``seeds``: several evolution runs side by side, e.g. the same config with different seeds.

Reads each run folder's ``generations.csv``, checkpoint and ``best.json`` (nothing is simulated)
and writes ``seeds.csv`` (per run: seed, best fitness, the first generation that reached it,
generations, trials, whether the run finished), ``seeds.json`` and ``seeds.png`` (best and mean
fitness per generation of every run, the paper's Fig. 10 for all runs at once; the paper's plateau
is dashed when every run is on the paper's trial). Generations are numbered from 0, the random
initial population.
"""
from __future__ import annotations

import argparse
import csv
import json
from pathlib import Path
from typing import Any


from tailwalker.evolve.evolution import fitness_label, paper_plateau
from tailwalker.evolve.loading import load_run_config
from tailwalker.model.plotting import plt, save


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The seeds study's option: the evolution runs to compare."""
    p.add_argument("--runs", type=Path, nargs="+", required=True, help="evolution run folders")


def run_row(run: Path) -> dict[str, Any]:
    """One run's summary; a missing or malformed file is a clear error naming it."""
    table = run / "generations.csv"
    if not table.is_file():
        raise FileNotFoundError(f"{table}: not an evolution run (no generations.csv)")
    with open(table, newline="") as fh:
        gens = list(csv.DictReader(fh))
    if not gens:
        raise ValueError(f"{table}: no generation finished yet")
    cfg = load_run_config(run)
    best = [float(g["best_m"]) for g in gens]
    top = max(best)
    finished = (run / "best.json").is_file()
    return {"run": run.name, "seed": cfg.ga.seed, "best_m": top,
            "reached_in_generation": int(gens[best.index(top)]["generation"]),
            "fitness_label": fitness_label(cfg), "paper_plateau_m": paper_plateau(cfg),
            "generations": len(gens), "of_generations": cfg.ga.generations,
            "trials": sum(int(g["evaluated_trials"]) for g in gens), "finished": finished,
            "best_per_generation": best, "mean_per_generation": [float(g["mean_m"]) for g in gens],
            "algorithm": cfg.ga.algorithm, "trials_per_generation": [int(g["evaluated_trials"]) for g in gens],
            # the run's wall time after each generation [s]; None where its record has none
            "elapsed_per_generation": [float(g["elapsed_s"]) if g.get("elapsed_s") else None for g in gens]}


def figure(rows: list[dict[str, Any]], path: Path) -> None:
    """Best and mean fitness per generation of every run in one plot (``seeds.png``)."""
    fig, ax = plt.subplots(figsize=(8, 4.5), layout="constrained")
    for k, r in enumerate(rows):
        color = f"C{k}"
        g = range(len(r["best_per_generation"]))  # generation 0 first
        ax.plot(g, r["best_per_generation"], "o-", ms=3, color=color, label=f"{r['run']} (seed {r['seed']}): best {r['best_m']:.3f} m")
        ax.plot(g, r["mean_per_generation"], ":", color=color, lw=0.9)
    plateaus = {r["paper_plateau_m"] for r in rows}
    if len(plateaus) == 1 and None not in plateaus:
        plateau = plateaus.pop()
        ax.axhline(plateau, color="k", ls="--", lw=0.8, label=f"paper's plateau ({plateau:g} m, Fig. 10)")
    labels = {r["fitness_label"] for r in rows}
    ax.xaxis.get_major_locator().set_params(integer=True)
    ax.set_xlabel("generation (0: the random initial population)")
    ax.set_ylabel(labels.pop() if len(labels) == 1 else "fitness: eq. 15 distance (the runs' trials differ) [m]")
    ax.set_title("best (solid) and mean (dotted) fitness per generation, per seed (paper Fig. 10)", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    save(fig, path)


def study(runs: list[Path], out: Path) -> list[dict[str, Any]]:
    """Read every run, then write ``seeds.csv``, ``seeds.json`` and ``seeds.png``; nothing is simulated."""
    rows = [run_row(run) for run in runs]  # every run is read before anything is written
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "seeds.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=["run", "seed", "best_m", "reached_in_generation", "generations",
                                           "of_generations", "trials", "finished"], extrasaction="ignore")
        w.writeheader()
        w.writerows({**r, "best_m": f"{r['best_m']:.6f}"} for r in rows)
    (out / "seeds.json").write_text(json.dumps(rows, indent=1) + "\n")
    figure(rows, out / "seeds.png")
    return rows


def main(args: argparse.Namespace) -> int:
    """Compare the runs as the options say and print each one's best; returns the exit status."""
    for r in study(args.runs, args.out):
        print(f"{r['run']} (seed {r['seed']}): best {r['best_m']:.3f} m, first in generation "
              f"{r['reached_in_generation']} of 0-{r['generations'] - 1}{'' if r['finished'] else ' (unfinished)'}")
    return 0
