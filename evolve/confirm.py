"""Screen fast, confirm in the reference: a run evolved in MuJoCo replays its best genomes in Exudyn.

A genome that walks in one engine may fall in the other near the gait's limits, so a fitness found
in the fast engine is a screening result until Exudyn, the reference, has scored the same genome on
the same scenarios with the same settings. :func:`confirm` scores the run's best genome and the
best few of its last generation in Exudyn and writes both numbers side by side (``confirm.csv``,
and ``confirm.json`` with each genome's genes exactly, so any row replays to the bit).
"""
from __future__ import annotations

import csv
import dataclasses
import json
from pathlib import Path
from typing import Callable, Sequence

import numpy as np

from .config import EvolutionConfig
from .evaluate import Evaluator

#: how many of the last generation's best genomes are confirmed beside the run's best
CONFIRM_COUNT = 5
CONFIRM_JSON, CONFIRM_CSV = "confirm.json", "confirm.csv"


def candidates(best: Sequence[float], best_fitness: float, best_status: str, population: np.ndarray,
               fitness: np.ndarray, status: Sequence[str], count: int = CONFIRM_COUNT) -> list[dict]:
    """The run's best genome, then the last generation's ``count`` best that are not the same genes."""
    rows = [{"source": "best", "genes": [float(g) for g in best], "fitness_m": float(best_fitness),
             "status": str(best_status)}]
    seen = {tuple(rows[0]["genes"])}
    for i in np.argsort(-np.asarray(fitness), kind="stable"):
        genes = [float(g) for g in population[i]]
        if tuple(genes) in seen:
            continue
        seen.add(tuple(genes))
        rows.append({"source": f"last generation #{len(rows)}", "genes": genes, "fitness_m": float(fitness[i]),
                     "status": str(status[i])})
        if len(rows) > count:
            break
    return rows


def confirm(run: Path, cfg: EvolutionConfig, rows: list[dict], evaluator: Evaluator,
            progress: Callable[[str], None] = print) -> list[dict]:
    """Score each candidate (:func:`candidates`) in Exudyn on the run's scenarios and settings; write
    ``confirm.json`` and ``confirm.csv``; return the rows with ``exudyn_fitness_m`` and
    ``exudyn_status``. Done once: a run folder that holds the same candidates' results is read back."""
    run = Path(run)
    path = run / CONFIRM_JSON
    if path.is_file():
        done = json.loads(path.read_text())
        if [r["genes"] for r in done["rows"]] == [r["genes"] for r in rows]:
            return done["rows"]
    screened = cfg.model.solver.engine
    reference = dataclasses.replace(cfg.settings, model=cfg.model.replace(solver={"engine": "exudyn"}))
    progress(f"confirm: the best genome and the last generation's best {len(rows) - 1} in Exudyn "
             f"({len(rows) * len(cfg.scenarios())} trials)")
    scores = evaluator.evaluate([r["genes"] for r in rows], cfg.scoring(), reference)
    out = [{**r, "engine": screened, "exudyn_fitness_m": s.fitness, "exudyn_status": s.status,
            "exudyn_message": s.message} for r, s in zip(rows, scores)]
    path.write_text(json.dumps({"screened_in": screened, "confirmed_in": "exudyn",
                                "scenarios": [s.describe() for s in cfg.scenarios()], "rows": out}, indent=1) + "\n")
    with open(run / CONFIRM_CSV, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["source", f"{screened}_fitness_m", f"{screened}_status", "exudyn_fitness_m", "exudyn_status"])
        for r in out:
            w.writerow([r["source"], f"{r['fitness_m']:.6f}", r["status"], f"{r['exudyn_fitness_m']:.6f}",
                        r["exudyn_status"]])
    best = out[0]
    progress(f"confirm: best {best['fitness_m']:.3f} m in {screened} ({best['status']}), "
             f"{best['exudyn_fitness_m']:.3f} m in Exudyn ({best['exudyn_status']}); wrote {run / CONFIRM_CSV}")
    return out
