"""``optimizers``: optimizers compared fairly, by the best fitness found against the trials spent.

Reads evolution run folders (nothing is simulated), groups them by ``[evolution] algorithm`` and
writes ``optimizers.png`` (the best fitness found so far against trials: per optimizer the median
over its runs, the range from the lowest to the highest run shaded, each run thin), ``optimizers.csv``
(per run: optimizer, seed, trials, the best fitness within the trial budget, the trials and the wall
time it took to first reach the target, the run's wall time) and ``optimizers.json`` (the curves).
A run's wall time is its own (``elapsed_s`` in generations.csv: evaluating, checkpointing and
writing, summed over its resumes), measured on the machine it ran on.
"""
from __future__ import annotations

import argparse
import csv
import json
from pathlib import Path
from typing import Any

import numpy as np

from tailwalker.evolve import paper_numbers
from tailwalker.evolve.parameters import ALGORITHMS, GAParameters
from tailwalker.model.plotting import plt, save

from .seeds import run_row

NAMES = {"ga": "the paper's GA", "cmaes": "CMA-ES"}
#: trials of the paper's GA run: 20 genomes, then 69 generations of 15 new ones
PAPER_TRIALS = GAParameters().trials_after(-1)


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The study's options: the runs, the trial budget, the target fitness."""
    p.add_argument("--runs", type=Path, nargs="+", required=True, help="evolution run folders (any optimizers)")
    p.add_argument("--budget", type=int, default=PAPER_TRIALS,
                   help=f"trials each optimizer is judged at (default: the paper's GA run, {PAPER_TRIALS})")
    p.add_argument("--target", type=float, default=paper_numbers.PLATEAU.value,
                   help="fitness whose first reaching is timed [m] (default: the paper's plateau, Fig. 10)")


def curve(row: dict[str, Any]) -> tuple[np.ndarray, np.ndarray]:
    """(trials spent, best fitness found so far) after each generation of a run."""
    return (np.cumsum(row["trials_per_generation"]),
            np.maximum.accumulate(np.asarray(row["best_per_generation"], dtype=float)))


def best_at(trials: np.ndarray, best: np.ndarray, budget: int) -> float:
    """The best fitness found within ``budget`` trials (nan if its first generation needs more)."""
    within = trials <= budget
    return float(best[within][-1]) if within.any() else float("nan")


def summary(row: dict[str, Any], budget: int, target: float) -> dict[str, Any]:
    """One run's line: its best within the budget, and when it first reached the target."""
    trials, best = curve(row)
    hit = np.flatnonzero(best >= target)
    first = int(hit[0]) if len(hit) else None
    elapsed = row["elapsed_per_generation"]
    return {"run": row["run"], "algorithm": row["algorithm"], "seed": row["seed"], "trials": int(trials[-1]),
            "best_within_budget_m": best_at(trials, best, budget), "best_m": float(best[-1]),
            "target_m": target, "trials_to_target": None if first is None else int(trials[first]),
            "generation_to_target": None if first is None else int(first),
            "wall_s_to_target": None if first is None else elapsed[first],
            "wall_s": elapsed[-1], "finished": row["finished"]}


def on_grid(rows: list[dict[str, Any]], grid: np.ndarray) -> np.ndarray:
    """Each run's best-so-far on a common trial grid (nan before its first generation ended)."""
    out = np.full((len(rows), len(grid)), np.nan)
    for k, r in enumerate(rows):
        trials, best = curve(r)
        idx = np.searchsorted(trials, grid, side="right") - 1
        ok = (idx >= 0) & (grid <= trials[-1])
        out[k, ok] = best[idx[ok]]
    return out


def figure(rows: list[dict[str, Any]], budget: int, target: float, path: Path) -> None:
    """The best fitness found against trials: per optimizer the median and range over its runs."""
    fig, ax = plt.subplots(figsize=(8, 4.5), layout="constrained")
    grid = np.arange(1, max(budget, max(int(curve(r)[0][-1]) for r in rows)) + 1)
    present = {r["algorithm"] for r in rows}
    for k, algorithm in enumerate([a for a in ALGORITHMS if a in present] + sorted(present - set(ALGORITHMS))):
        group = [r for r in rows if r["algorithm"] == algorithm]
        values = on_grid(group, grid)
        color = f"C{k}"
        for r in group:
            trials, best = curve(r)
            ax.step(trials, best, where="post", color=color, lw=0.6, alpha=0.5)
        full = np.all(np.isfinite(values), axis=0)  # where every run has a value
        ax.fill_between(grid[full], np.min(values[:, full], axis=0), np.max(values[:, full], axis=0),
                        color=color, alpha=0.18, step="post")
        ax.step(grid[full], np.median(values[:, full], axis=0), where="post", color=color, lw=2,
                label=f"{NAMES.get(algorithm, algorithm)}: " + (
                    f"median and range of {len(group)} runs (seeds {', '.join(str(r['seed']) for r in group)})"
                    if len(group) > 1 else f"one run (seed {group[0]['seed']})"))
    plateau = " (the paper's plateau, Fig. 10)" if target == paper_numbers.PLATEAU.value else ""
    ax.axhline(target, color="k", ls="--", lw=0.8, label=f"target {target:g} m{plateau}")
    paper_run = " (the paper's GA run)" if budget == PAPER_TRIALS else ""
    ax.axvline(budget, color="0.4", ls=":", lw=0.8, label=f"{budget} trials{paper_run}")
    labels = {r["fitness_label"] for r in rows}
    ax.set_xlabel("trials (genomes scored)")
    ax.set_ylabel("best " + (labels.pop() if len(labels) == 1 else "fitness (the runs' trials differ) [m]"))
    ax.set_title("best fitness found against trials spent", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    save(fig, path)


def study(runs: list[Path], out: Path, budget: int = PAPER_TRIALS, target: float = paper_numbers.PLATEAU.value) -> list[dict[str, Any]]:
    """Read every run, then write the table, the curves and the figure."""
    if budget < 1:
        raise ValueError(f"--budget {budget}: expected a positive number of trials")
    rows = [run_row(run) for run in runs]  # every run is read before anything is written
    lines = [summary(r, budget, target) for r in rows]
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "optimizers.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(lines[0]))
        w.writeheader()
        w.writerows(lines)
    curves = [(r, *curve(r)) for r in rows]
    (out / "optimizers.json").write_text(json.dumps(
        {"budget": budget, "target_m": target, "runs": lines,
         "curves": [{"run": r["run"], "trials": trials.tolist(), "best_m": best.tolist(),
                     "elapsed_s": r["elapsed_per_generation"]} for r, trials, best in curves]}, indent=1) + "\n")
    figure(rows, budget, target, out / "optimizers.png")
    return lines


def main(args: argparse.Namespace) -> int:
    """``tailwalker study optimizers``: write the files, print a line per run."""
    for s in study(args.runs, args.out, args.budget, args.target):
        reach = ("not reached" if s["trials_to_target"] is None else
                 f"reached after {s['trials_to_target']} trials"
                 + ("" if s["wall_s_to_target"] is None else f", {s['wall_s_to_target']:.0f} s of its run"))
        print(f"{s['run']} ({NAMES.get(s['algorithm'], s['algorithm'])}, seed {s['seed']}): best "
              f"{s['best_within_budget_m']:.3f} m within {args.budget} trials; {s['target_m']:g} m {reach}")
    return 0
