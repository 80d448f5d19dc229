"""Screen fast, confirm in the reference: a run evolved in MuJoCo scores its best genomes in Exudyn.

A genome that walks in one engine may fall in the other near the gait's limits, so a fitness found
in the fast engine is a screening result until Exudyn, the reference, has scored the same genome on
the same scenarios with the same settings. Two modes (``evolution.confirm``,
:data:`~.parameters.CONFIRM_MODES`):

- ``"end"``: :func:`confirm` scores the run's best genome and the best few of its last generation
  once the run ends; best.json stays the fast engine's best.
- ``"each-generation"``: after every generation, :func:`generation_candidates` (the genomes that
  walked every scenario in the fast engine, and the generation's best) are scored in Exudyn, each
  until its first fall, and kept in the checkpoint; at the end best.json is :func:`select`'s choice, the genome Exudyn scores
  highest among those that walk every scenario in it. The search itself is the fast engine's alone,
  so a seed's generations are the same in both modes; only which genome the run reports differs.

Either way ``confirm.csv`` and ``confirm.json`` (each genome's genes exactly, so any row replays to
the bit) hold both engines' numbers side by side.
"""
from __future__ import annotations

import csv
import dataclasses
import json
from pathlib import Path
from typing import Callable, Sequence

import numpy as np

from tailwalker.model.status import OK
from tailwalker.trial.trial import TrialSettings

from .config import EvolutionConfig
from .evaluate import Evaluator, Score, Scoring

#: how many of the last generation's best genomes are confirmed beside the run's best
CONFIRM_COUNT = 5
CONFIRM_JSON, CONFIRM_CSV = "confirm.json", "confirm.csv"
#: the engine every confirmation scores in
REFERENCE = "exudyn"
#: the status of a scenario a genome was not run on, after it fell on an earlier one
NOT_RUN = "not-run"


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


def generation_candidates(generation: int, population: np.ndarray, fitness: np.ndarray, status: Sequence[str],
                          scored: Sequence[int], seen: set[tuple[float, ...]], best_count: int = 1) -> list[dict]:
    """A generation's genomes to score in the reference: the newly ``scored`` ones that walked every
    scenario in the fast engine (status ok), in population order, then the rest of the generation's
    ``best_count`` best by the fast engine's fitness, best first, each only once in the run
    (``seen``: the genes already confirmed; updated). The best is sourced "generation G best", the
    next ones "generation G rank R" (a walker among them keeps its place among the walkers), the
    other walkers "generation G #i" (their population index)."""
    ranked = [int(i) for i in np.argsort(-np.asarray(fitness), kind="stable")[:best_count]]
    rank = {i: r for r, i in enumerate(ranked, start=1)}
    rows = []
    for i in [*(int(i) for i in scored if status[i] == OK), *ranked]:
        genes = [float(g) for g in population[i]]
        if tuple(genes) in seen:
            continue
        seen.add(tuple(genes))
        source = (f"generation {generation} best" if rank.get(i) == 1 else
                  f"generation {generation} rank {rank[i]}" if i in rank else f"generation {generation} #{i}")
        rows.append({"source": source, "generation": generation, "genes": genes, "fitness_m": float(fitness[i]),
                     "status": str(status[i])})
    return rows


def reference_settings(cfg: EvolutionConfig) -> TrialSettings:
    """The run's trial settings in Exudyn, the reference: the same robot, controller and loop."""
    return dataclasses.replace(cfg.settings, model=cfg.model.replace(solver={"engine": REFERENCE}))


def score_in_reference(cfg: EvolutionConfig, rows: list[dict], evaluator: Evaluator,
                       until_a_fall: bool = False) -> list[dict]:
    """``rows`` with each genome's score in Exudyn on the run's scenarios and settings added
    (``exudyn_fitness_m``, ``exudyn_status``, ``exudyn_message``, ``exudyn_scenarios_run``) and the
    engine it was screened in.

    With ``until_a_fall`` the scenarios run one at a time, each only for the genomes that walked every
    one before it: a genome that falls is not run on the rest, which count 0 in its aggregate (a
    lower bound, enough to tell it from the walkers :func:`select` chooses among), so a faller costs
    a few seconds of Exudyn instead of a walk through every scenario."""
    if not rows:
        return []
    reference = reference_settings(cfg)
    scoring = cfg.scoring()
    if not until_a_fall:
        scores = evaluator.evaluate([r["genes"] for r in rows], scoring, reference)
        runs = [len(scoring.scenarios)] * len(rows)
    else:
        per: list[list[Score]] = [[] for _ in rows]
        alive = list(range(len(rows)))
        for scenario in scoring.scenarios:
            if not alive:
                break
            got = evaluator.evaluate([rows[i]["genes"] for i in alive], Scoring((scenario,)), reference)
            for i, s in zip(alive, got):
                per[i].append(dataclasses.replace(s, message=f"{scenario.name}: {s.message}" if s.message else ""))
            alive = [i for i, s in zip(alive, got) if s.status == OK]
        scores = [_aggregate(scoring, ss) for ss in per]
        runs = [len(ss) for ss in per]
    # until a fall, each profile's distance and status, which reference_estimate reads
    each = ([{"exudyn_distances_m": [s.fitness for s in ss], "exudyn_statuses": [s.status for s in ss]}
             for ss in per] if until_a_fall else [{}] * len(rows))
    return [{**r, "engine": cfg.model.solver.engine, "exudyn_fitness_m": s.fitness, "exudyn_status": s.status,
             "exudyn_message": s.message, "exudyn_scenarios_run": n, **e} for r, s, n, e in zip(rows, scores, runs, each)]


def reference_estimate(cfg: EvolutionConfig, row: dict, evaluator: Evaluator) -> float:
    """A confirmed genome's fitness as Exudyn would give it on the run's (unmoved) profiles: Exudyn's
    distance on each profile it ran (:func:`score_in_reference` with ``until_a_fall`` stops at the
    first fall) and, on the profiles after that fall, the fast engine's, aggregated as the run's
    fitness is. It is what a fall in Exudyn costs the genome, no more: the profiles it was not run on
    are scored, not counted 0."""
    scoring = cfg.scoring()
    ran = [Score(d, st) for d, st in zip(row["exudyn_distances_m"], row["exudyn_statuses"])]
    rest = scoring.scenarios[len(ran):]
    fast = [evaluator.evaluate([row["genes"]], Scoring((s,)), cfg.settings)[0] for s in rest]
    return scoring.fitness([*ran, *fast])


def _aggregate(scoring: Scoring, scores: list[Score]) -> Score:
    """One genome's scenario scores, the scenarios it was not run on counted 0; the status of its
    first that did not end ok, else ok."""
    missing = len(scoring.scenarios) - len(scores)
    fitness = scoring.fitness([*scores, *[Score(0.0, NOT_RUN)] * missing])
    bad = next((s for s in scores if s.status != OK), None)
    return Score(fitness, OK if bad is None else bad.status, "" if bad is None else bad.message)


def walkers(rows: Sequence[dict]) -> list[dict]:
    """The confirmed rows that walk every scenario in Exudyn, in their order."""
    return [r for r in rows if r["exudyn_status"] == OK]


def select(rows: Sequence[dict]) -> dict:
    """The confirmed genome a run reports: the highest Exudyn fitness among the rows that walk every
    scenario in Exudyn, else (none does) the highest Exudyn fitness; ties go to the earlier row."""
    if not rows:
        raise ValueError("no genome was scored in the reference: nothing to select from")
    pool = walkers(rows) or list(rows)
    return max(pool, key=lambda r: r["exudyn_fitness_m"])  # max keeps the first of equal ones


def write_confirmed(run: Path, cfg: EvolutionConfig, rows: list[dict], selected: dict | None = None) -> None:
    """``confirm.json`` and ``confirm.csv``: every confirmed row, the selected one marked."""
    screened = cfg.model.solver.engine
    marked = [{**r, "selected": r is selected} if selected is not None else r for r in rows]
    (Path(run) / CONFIRM_JSON).write_text(json.dumps(
        {"screened_in": screened, "confirmed_in": REFERENCE, "mode": cfg.ga.confirm,
         "scenarios": [s.describe() for s in cfg.scenarios()], "rows": marked}, indent=1) + "\n")
    with open(Path(run) / CONFIRM_CSV, "w", newline="") as fh:
        w = csv.writer(fh)
        validated = any("validation_walked" in r for r in marked)
        w.writerow(["source", f"{screened}_fitness_m", f"{screened}_status", "exudyn_fitness_m", "exudyn_status",
                    *(["validation_walked"] if validated else []), *(["selected"] if selected is not None else [])])
        for r in marked:
            w.writerow([r["source"], f"{r['fitness_m']:.6f}", r["status"], f"{r['exudyn_fitness_m']:.6f}",
                        r["exudyn_status"],
                        *([f"{r['validation_walked']}/{r['validation_of']}" if "validation_walked" in r else ""]
                          if validated else []),
                        *([str(r["selected"]).lower()] if selected is not None else [])])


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
    progress(f"confirm: the best genome and the last generation's best {len(rows) - 1} in Exudyn "
             f"({len(rows) * len(cfg.scenarios())} trials)")
    out = score_in_reference(cfg, rows, evaluator)
    write_confirmed(run, cfg, out)
    best = out[0]
    progress(f"confirm: best {best['fitness_m']:.3f} m in {screened} ({best['status']}), "
             f"{best['exudyn_fitness_m']:.3f} m in Exudyn ({best['exudyn_status']}); wrote {run / CONFIRM_CSV}")
    return out
