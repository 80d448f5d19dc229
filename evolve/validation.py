"""Validate a run's confirmed walkers, and report the one that walks the most validation profiles.

A run confirmed each generation (evolve/confirm.py) ends with the genomes that walk every training
profile in Exudyn; one confirmed at its end, with its best genome and its last generation's best
few, those of them that do. Without a validation set it reports the one Exudyn scores highest; with one
(``[evolution] validation``, evolve/validation_set.py) each of those walkers also runs the
validation profiles in Exudyn, and the run reports the walker that walks the most of them (ties,
``[evolution] validation_tie``: the higher Exudyn score on the training profiles, or the longer
forward progress summed over the validation profiles; then the earlier row). Training, validation and
the claims' profiles are three sets apart: the search fits the first, the choice among its walkers
the second, and the claims measure on the third.

A profile counts as walked as the slope studies count it (:func:`~tailwalker.trial.walking.walks_on`):
the trial ends ok, the torso makes at least 0.01 m/s forward on the test slope (after the step, or
after the first 5 s of a start) and ends ahead of where it began. Each result is written to
``validation.json`` as it comes, so a run stopped while validating resumes with the trials it lacks;
``validation.csv`` holds one row per walker and trial, ``validation.png`` the grid of them. With
several solver steps (``step_sizes_s``) every profile runs at each: a walker's verdicts that differ
between steps mark a knife edge, and each trial counts.
"""
from __future__ import annotations

import csv
import dataclasses
import json
import math
import traceback
from pathlib import Path
from typing import Any, Callable, Sequence

from tailwalker.model.scenarios import Scenario, constant, get_scenario, level_then
from tailwalker.model.status import ERROR, OK
from tailwalker.trial.trial import TrialSettings, run_trial
from tailwalker.trial.walking import Progress, speed_after, start_speed_from, walks_on

from .config import EvolutionConfig
from .confirm import reference_settings, walkers
from .evaluate import Evaluator, SerialEvaluator
from .parameters import VALIDATION_TIES
from .validation_set import ValidationSet, milliseconds

VALIDATION_JSON, VALIDATION_CSV, VALIDATION_PNG = "validation.json", "validation.csv", "validation.png"
#: what each ``validation_tie`` (:data:`~.parameters.VALIDATION_TIES`) ranks the tied walkers by (a row's key)
TIE_KEYS = dict(zip(VALIDATION_TIES, ("exudyn_fitness_m", "validation_forward_m"), strict=True))
#: how best.json names the rule that chose it, per ``validation_tie``
RULES = {tie: f"validation_walked, then {key}" for tie, key in TIE_KEYS.items()}


def scenario(profile: tuple[str, str, Any, float | None], duration: float) -> Scenario:
    """A validation profile (:meth:`~.validation_set.ValidationSet.profiles`) as a scenario (a
    further profile keeps its own duration)."""
    name, kind, slope, at = profile
    if kind == "scenario":
        return get_scenario(slope)
    if kind == "moved":  # named as the profile, so that each time is a profile of its own in validation.json
        moved = get_scenario(slope["scenario"]).with_change_at(slope["change"], at)
        return Scenario(name, moved.slope, moved.duration)
    return level_then(name, slope, at, duration) if kind == "step" else constant(name, slope, duration)


def validation_trial(genes: Sequence[float], profile: tuple[str, str, float, float | None], duration: float,
                     settings: TrialSettings) -> dict[str, Any]:
    """One genome on one validation profile: how it ended, its speed on the test slope, its forward
    progress and whether that walks; a trial that raises is recorded as ``error``, never raised."""
    name, kind, slope, at = profile
    trial_scenario = scenario(profile, duration)
    try:
        r = run_trial(list(genes), trial_scenario, settings)
    except Exception as exc:  # a diverging solver is a result, not a crash
        return _error(traceback.format_exception_only(type(exc), exc)[-1].strip())
    speed = speed_after(r.series, at if kind in ("step", "moved") else start_speed_from(trial_scenario.duration))
    forward = Progress.of(r.series).forward
    return {"status": r.status, "message": r.message, "time_s": float(r.series["t"][-1]), "speed_mps": speed,
            "forward_m": forward, "walks": walks_on(r.status, speed, forward)}


def _error(message: str) -> dict[str, Any]:
    """A validation trial that could not run to its end: an error, which walks nothing."""
    return {"status": ERROR, "message": message, "time_s": math.nan, "speed_mps": math.nan, "forward_m": math.nan,
            "walks": False}


def _fails(results: dict[str, dict], names: Sequence[str]) -> list[str]:
    """The names of the trials a walker's results (by trial name) did not walk, in the trials' order."""
    return [n for n in names if not results[n]["walks"]]


def _key(genes: Sequence[float]) -> str:
    return json.dumps([float(g) for g in genes])


def _trials(vs: ValidationSet, settings: TrialSettings) -> list[tuple[str, tuple, TrialSettings, dict[str, Any]]]:
    """Each validation trial (:meth:`~.validation_set.ValidationSet.trials`) as its name, its profile,
    its settings (``settings`` at the trial's solver step) and its description as validation.json
    records it: the profile's, with the trial's name and step where the step is not the run's own."""
    own = settings.model.solver.step_size
    at = {h: settings if h == own else dataclasses.replace(settings, model=settings.model.replace(
        solver={"step_size": h})) for h in vs.steps(own)}
    out = []
    for name, p, h in vs.trials(own):
        described = scenario(p, vs.duration_s).describe()
        out.append((name, p, at[h], described if h == own else {**described, "name": name, "step_size_s": h}))
    return out


def validate(run: Path, cfg: EvolutionConfig, rows: Sequence[dict],
             progress: Callable[[str], None] = print, evaluator: Evaluator | None = None) -> list[dict]:
    """``rows`` (the confirmed genomes) with each Exudyn walker's validation added
    (``validation_walked``, ``validation_of``, ``validation_fails``: the names of the trials it did
    not walk, ``validation_forward_m``: its forward progress summed over them, a trial that raised
    counting 0); the trials (every profile at every solver step of the set) run in Exudyn, the
    reference, on ``evaluator``'s workers (in this process if none), each written to
    ``validation.json`` as it ends (the trials a file holds for a profile and step that are still the
    same are kept, those that changed or went are not). Each trial is a pure function of its genome,
    profile and step, so the file and the rows do not depend on the workers."""
    run, vs = Path(run), cfg.ga.validation_set()
    settings = reference_settings(cfg)
    trials = _trials(vs, settings)
    names, described = [t[0] for t in trials], [t[3] for t in trials]
    path = run / VALIDATION_JSON
    done: dict[str, dict[str, dict]] = {}
    if path.is_file():  # keep the trials that are still the same
        held = json.loads(path.read_text())
        same = {d["name"] for d in held.get("profiles", []) if d in described}
        done = {k: {n: t for n, t in v.items() if n in same} for k, v in held.get("results", {}).items()}
    found: dict[str, dict] = {}  # one row per genome, its first
    for r in walkers(rows):
        found.setdefault(_key(r["genes"]), r)
    for k in found:
        done.setdefault(k, {})
    todo = [(k, t) for k in found for t in trials if t[0] not in done[k]]
    at = f" at {milliseconds(vs.steps(settings.model.solver.step_size))} ms" if vs.step_sizes_s else ""
    progress(f"validation: {len(found)} walker(s) on {len(vs.profiles())} profiles{at} in Exudyn "
             f"({len(todo)} trials to run)")

    def write() -> None:  # each walker's trials in the trials' order, whichever ended first
        ordered = {k: {n: v[n] for n in names if n in v} for k, v in done.items()}
        path.write_text(json.dumps({"profiles": described, "results": ordered}, indent=1) + "\n")

    def said(k: str) -> None:
        fails = _fails(done[k], names)
        progress(f"validation: {found[k]['source']} walks {len(names) - len(fails)} of {len(names)}"
                 + (f" (not: {', '.join(fails)})" if fails else ""))

    def ended(i: int, result: dict[str, Any]) -> None:
        k, t = todo[i]
        done[k][t[0]] = result
        write()
        if all(n in done[k] for n in names):
            said(k)

    for k in found:
        if all(n in done[k] for n in names):  # validated before
            said(k)
    (evaluator or SerialEvaluator()).map(validation_trial, [(found[k]["genes"], t[1], vs.duration_s, t[2])
                                                            for k, t in todo], ended,
                                         lambda i: _error("the worker running this trial died repeatedly"))
    out = []
    for r in rows:
        if r["exudyn_status"] != OK:
            out.append(dict(r))
            continue
        results = done[_key(r["genes"])]
        fails = _fails(results, names)
        forward = sum(f for f in (results[n]["forward_m"] for n in names) if math.isfinite(f))
        out.append({**r, "validation_walked": len(names) - len(fails), "validation_of": len(names),
                    "validation_fails": fails, "validation_forward_m": forward})
    return out


def select_validated(rows: Sequence[dict], tie: str = "exudyn-fitness") -> dict:
    """The validated walker that walks the most validation profiles; ties go to the higher Exudyn
    score on the training profiles (``tie = "exudyn-fitness"``) or to the longer forward progress
    summed over the validation profiles (``"forward"``), then to the earlier row. Rows without a
    validation (no walker among them) are an error: :func:`~.confirm.select` chooses then."""
    if tie not in TIE_KEYS:
        raise ValueError(f"validation_tie = {tie!r}: expected one of {', '.join(TIE_KEYS)}")
    validated = [r for r in rows if "validation_walked" in r]
    if not validated:
        raise ValueError("no confirmed genome walks every training profile in Exudyn: none was validated")
    key = TIE_KEYS[tie]
    lacking = [r["source"] for r in validated if key not in r]
    if lacking:
        raise ValueError(f"validation_tie = {tie!r} ranks tied walkers by {key}, which the rows of "
                         f"{', '.join(lacking[:3])} lack (validated before it was recorded): resume the run "
                         f"to validate them again (its trials are kept)")
    return max(validated, key=lambda r: (r["validation_walked"], r[key]))


def write_validation(run: Path, cfg: EvolutionConfig, rows: Sequence[dict], selected: dict | None) -> None:
    """``validation.csv`` (one row per walker and trial: a profile at a solver step) and
    ``validation.png`` (the grid)."""
    run, vs = Path(run), cfg.ga.validation_set()
    results = json.loads((run / VALIDATION_JSON).read_text())["results"]
    validated = [r for r in rows if "validation_walked" in r]
    own = reference_settings(cfg).model.solver.step_size
    with open(run / VALIDATION_CSV, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["source", "selected", "exudyn_fitness_m", "profile", "kind", "slope_deg", "step_time_s",
                    "walks", "status", "time_s", "speed_mps", "forward_m", "step_size_s"])
        for r in validated:
            for trial, (name, kind, slope, at), h in vs.trials(own):
                t = results[_key(r["genes"])][trial]
                w.writerow([r["source"], str(r is selected).lower(), f"{r['exudyn_fitness_m']:.6f}", name, kind,
                            "" if kind in ("scenario", "moved") else f"{math.degrees(slope):g}",
                            "" if at is None else f"{at:g}",
                            str(t["walks"]).lower(),
                            t["status"], f"{t['time_s']:.3f}", f"{t['speed_mps']:.4f}", f"{t['forward_m']:.4f}",
                            f"{h:g}"])
    from .figures import validation_figure

    searches = f" ({cfg.ga.restarts} searches)" if cfg.ga.restarts > 1 else ""
    validation_figure(run / VALIDATION_PNG, validated, vs, selected, f"seed {cfg.ga.seed}{searches}", own)
