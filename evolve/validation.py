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
``validation.csv`` holds one row per walker and profile, ``validation.png`` the grid of them.
"""
from __future__ import annotations

import csv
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
from .validation_set import ValidationSet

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


def _fails(results: dict[str, dict], profiles: Sequence[tuple]) -> list[str]:
    """The names of the profiles a walker's trials (``results``, by profile name) did not walk, in the profiles' order."""
    return [p[0] for p in profiles if not results[p[0]]["walks"]]


def _key(genes: Sequence[float]) -> str:
    return json.dumps([float(g) for g in genes])


def _described(vs: ValidationSet) -> list[dict[str, Any]]:
    return [scenario(p, vs.duration_s).describe() for p in vs.profiles()]


def validate(run: Path, cfg: EvolutionConfig, rows: Sequence[dict],
             progress: Callable[[str], None] = print, evaluator: Evaluator | None = None) -> list[dict]:
    """``rows`` (the confirmed genomes) with each Exudyn walker's validation added
    (``validation_walked``, ``validation_of``, ``validation_fails``: the names of the profiles it did
    not walk, ``validation_forward_m``: its forward progress summed over them, a trial that raised
    counting 0); the trials run in Exudyn, the reference, on ``evaluator``'s workers (in this process
    if none), each written to ``validation.json`` as it ends (the trials a file holds for a profile
    that is still the same are kept, those of profiles that changed or went are not). Each trial is a
    pure function of its genome and profile, so the file and the rows do not depend on the workers."""
    run, vs = Path(run), cfg.ga.validation_set()
    profiles, described = vs.profiles(), _described(vs)
    path = run / VALIDATION_JSON
    done: dict[str, dict[str, dict]] = {}
    if path.is_file():  # keep the trials of the profiles that are still the same
        held = json.loads(path.read_text())
        same = {d["name"] for d in held.get("profiles", []) if d in described}
        done = {k: {n: t for n, t in v.items() if n in same} for k, v in held.get("results", {}).items()}
    settings = reference_settings(cfg)
    found: dict[str, dict] = {}  # one row per genome, its first
    for r in walkers(rows):
        found.setdefault(_key(r["genes"]), r)
    for k in found:
        done.setdefault(k, {})
    todo = [(k, p) for k in found for p in profiles if p[0] not in done[k]]
    progress(f"validation: {len(found)} walker(s) on {len(profiles)} profiles in Exudyn ({len(todo)} trials to run)")

    def write() -> None:  # each walker's trials in the profiles' order, whichever ended first
        ordered = {k: {p[0]: v[p[0]] for p in profiles if p[0] in v} for k, v in done.items()}
        path.write_text(json.dumps({"profiles": described, "results": ordered}, indent=1) + "\n")

    def said(k: str) -> None:
        fails = _fails(done[k], profiles)
        progress(f"validation: {found[k]['source']} walks {len(profiles) - len(fails)} of {len(profiles)}"
                 + (f" (not: {', '.join(fails)})" if fails else ""))

    def ended(i: int, result: dict[str, Any]) -> None:
        k, p = todo[i]
        done[k][p[0]] = result
        write()
        if all(q[0] in done[k] for q in profiles):
            said(k)

    for k in found:
        if all(q[0] in done[k] for q in profiles):  # validated before
            said(k)
    (evaluator or SerialEvaluator()).map(validation_trial, [(found[k]["genes"], p, vs.duration_s, settings)
                                                            for k, p in todo], ended,
                                         lambda i: _error("the worker running this trial died repeatedly"))
    out = []
    for r in rows:
        if r["exudyn_status"] != OK:
            out.append(dict(r))
            continue
        results = done[_key(r["genes"])]
        fails = _fails(results, profiles)
        forward = sum(f for f in (results[p[0]]["forward_m"] for p in profiles) if math.isfinite(f))
        out.append({**r, "validation_walked": len(profiles) - len(fails), "validation_of": len(profiles),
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
    """``validation.csv`` (one row per walker and profile) and ``validation.png`` (the grid)."""
    run, vs = Path(run), cfg.ga.validation_set()
    results = json.loads((run / VALIDATION_JSON).read_text())["results"]
    validated = [r for r in rows if "validation_walked" in r]
    with open(run / VALIDATION_CSV, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["source", "selected", "exudyn_fitness_m", "profile", "kind", "slope_deg", "step_time_s",
                    "walks", "status", "time_s", "speed_mps", "forward_m"])
        for r in validated:
            for name, kind, slope, at in vs.profiles():
                t = results[_key(r["genes"])][name]
                w.writerow([r["source"], str(r is selected).lower(), f"{r['exudyn_fitness_m']:.6f}", name, kind,
                            "" if kind in ("scenario", "moved") else f"{math.degrees(slope):g}",
                            "" if at is None else f"{at:g}",
                            str(t["walks"]).lower(),
                            t["status"], f"{t['time_s']:.3f}", f"{t['speed_mps']:.4f}", f"{t['forward_m']:.4f}"])
    from .figures import validation_figure

    searches = f" ({cfg.ga.restarts} searches)" if cfg.ga.restarts > 1 else ""
    validation_figure(run / VALIDATION_PNG, validated, vs, selected, f"seed {cfg.ga.seed}{searches}")
