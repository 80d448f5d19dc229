"""``slope-range`` and ``initial-conditions``: one controller on a range of constant slopes
(paper section 6); each study's description is :data:`SLOPE_RANGE_DOC` and :data:`INITIAL_CONDITIONS_DOC`."""
from __future__ import annotations

import argparse
import csv
import math
from pathlib import Path
from typing import Any

import numpy as np

from tailwalker.model.scenarios import Scenario, constant, level_then
from tailwalker.trial.trial import TrialSettings, run_trial
from tailwalker.trial.walking import MIN_SPEED, Progress, contiguous_limits, speed_after, start_speed_from, walks_on
from tailwalker.model.plotting import plt, save
from tailwalker.model.status import ERROR, FELL, OK, SOLVER_FAILED

from . import controller_source
from .jobs import Job, run_jobs

_COMMON = """
A slope counts as walked when the trial ends ok, the torso ends ahead of where it started, and it
made forward progress on the test slope of at least 0.01 m/s on average. Writes <study>.csv (per
slope: walks, how it ended, eq. 15's distance, the signed forward progress and lateral drift, the
speed on the slope), <study>.png and results.jsonl (raw, resumable).
"""
SLOPE_RANGE_DOC = """slope-range: can the controller keep walking when the ground tilts to a constant slope?

The robot starts at rest on level ground, walks --settle seconds, then the ground tilts to the test
slope for the rest of the trial. The paper's best controller walked up slopes up to 12 degrees and
down to -2, not beyond (section 6).
""" + _COMMON
INITIAL_CONDITIONS_DOC = """initial-conditions: can the controller start walking at rest on a constant slope?

The robot starts at rest on the test slope; its speed is measured after the first 5 s (or half the
trial). The paper's best controller started on slopes up to 10 degrees, not 12, and on -2 (section 6).
""" + _COMMON

#: what each study asks, for figure titles
TITLES = {"slope-range": "walking onto a constant slope after {settle:g} s on level ground",
          "initial-conditions": "starting at rest on a constant slope"}



def scenario_for(study: str, slope_deg: float, duration: float, settle: float) -> Scenario:
    """The trial's scenario: flat for ``settle`` s then the slope (slope-range), or the slope from the
    start (initial-conditions)."""
    gamma = math.radians(slope_deg)
    if study == "slope-range":
        return level_then(f"flat-then-{slope_deg:g}", gamma, settle, duration)
    return constant(f"start-on-{slope_deg:g}", gamma, duration)


def trial_row(genes: list[float], scenario: Scenario, settings: TrialSettings, speed_from: float) -> dict[str, Any]:
    """One trial of ``scenario`` as a slope study's row: how it ended, eq. 15's distance, the signed
    forward progress and lateral drift, the forward speed from ``speed_from`` s on (the part on the
    test slope), when it ended and the step length."""
    r = run_trial(genes, scenario, settings)
    moved = Progress.of(r.series)
    return {"status": r.status, "fitness_m": r.fitness, "forward_m": moved.forward, "lateral_m": moved.lateral,
            "duration_s": scenario.duration, "time_s": float(r.series["t"][-1]),
            "speed_on_slope_mps": speed_after(r.series, speed_from), "step_length_m": r.summary["step_length_m"]}


def slope_trial(genes: list[float], settings: TrialSettings, study: str, slope_deg: float, duration: float,
                settle: float) -> dict[str, Any]:
    """One trial; the forward speed is measured over the part of the trial on the test slope."""
    return trial_row(genes, scenario_for(study, slope_deg, duration, settle), settings,
                     settle if study == "slope-range" else start_speed_from(duration))


def walked(row: dict[str, Any]) -> bool:
    """The trial ended ``ok``, went forward on its test slope (speed measured on that slope only)
    and did not end behind its start (:func:`~tailwalker.trial.walking.walks_on`)."""
    return walks_on(row.get("status"), row.get("speed_on_slope_mps"), row.get("forward_m"))


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The slope studies' options: the controller, the slopes, the trial's length and the flat start."""
    controller_source.add_arguments(p)
    p.add_argument("--from", dest="lo", type=float, default=-6.0, help="lowest slope [deg]")
    p.add_argument("--to", dest="hi", type=float, default=14.0, help="highest slope [deg]")
    p.add_argument("--step", type=float, default=1.0, help="slope step [deg]")
    p.add_argument("--duration", type=float, default=25.0, help="trial duration [s]")
    p.add_argument("--settle", type=float, default=5.0, help="slope-range: seconds on flat ground first")


def study(study_name: str, source: controller_source.ControllerSource, out: Path, slopes: list[float],
          duration: float, settle: float, workers: int) -> list[dict[str, Any]]:
    """Run the controller on each slope (resumable) and write the study's table and figure."""
    if settle >= duration and study_name == "slope-range":
        raise ValueError(f"--settle {settle} s must be shorter than --duration {duration} s")
    genes = list(source.genes)
    jobs = [Job(f"{s:g}", slope_trial, {"genes": genes, "settings": source.settings, "study": study_name,
                                        "slope_deg": s, "duration": duration, "settle": settle}) for s in slopes]
    rows = [{"slope_deg": s, **r, "walks": walked(r)} for s, r in zip(slopes, run_jobs(jobs, out, workers, study_name))]
    with open(out / f"{study_name}.csv", "w", newline="") as fh:
        fields = ["slope_deg", "walks", "status", "fitness_m", "forward_m", "lateral_m", "speed_on_slope_mps",
                  "step_length_m", "duration_s", "time_s"]
        w = csv.DictWriter(fh, fieldnames=fields, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    _figure(study_name, rows, out / f"{study_name}.png", source.origin, settle)
    return rows


def inclusive_range(lo: float, hi: float, step: float) -> list[float]:
    """``lo``, ``lo + step``, ... up to ``hi`` included, each rounded to 6 decimals (a scan's points)."""
    return [round(float(v), 6) for v in np.arange(lo, hi + step * 1e-6, step)]


def walk_limits(rows: list[dict[str, Any]]) -> tuple[float | None, float | None]:
    """Steepest uphill and downhill slope [deg] walked, counting outward from 0 without a gap."""
    return contiguous_limits({r["slope_deg"]: walked(r) for r in rows})


def reach(rows: list[dict[str, Any]]) -> str:
    """What a scan walked, for titles and the command line: the range walked outward from 0 without a
    gap when the scan has 0 and walks it, else the slopes walked one by one."""
    slopes = sorted(r["slope_deg"] for r in rows if walked(r))
    if any(r["slope_deg"] == 0 and walked(r) for r in rows):
        up, down = walk_limits(rows)
        beyond = [s for s in slopes if not down <= s <= up]
        gap = f", and beyond a gap {', '.join(f'{s:g}' for s in beyond)} deg" if beyond else ""
        if up == down:  # level ground, but neither slope next to it: not a range "from 0 to 0"
            tested = sorted(r["slope_deg"] for r in rows)
            return ("walks level ground (0 deg) only" if len(tested) == 1 and not gap else
                    f"walks level ground (0 deg) but not the slopes next to it{gap}")
        return f"walks from {down:g} to {up:g} deg{gap}"
    return f"walks {', '.join(f'{s:g}' for s in slopes)} deg" if slopes else "walks none of the slopes tested"


#: how each way a trial ends is drawn in the speed panel (marker, colour)
STATUS_MARKERS = {OK: ("o", "tab:blue"), FELL: ("X", "tab:red"), SOLVER_FAILED: ("s", "tab:purple"), ERROR: ("D", "k")}


def _figure(study_name: str, rows: list[dict[str, Any]], path: Path, origin: str, settle: float) -> None:
    """Forward progress per slope (bars; eq. 15's unsigned distance as dots) and the speed on the
    test slope, one marker per way the trial ended; a trial that never reached its test slope has
    no speed and is drawn on the axis as such. The ticks are the slopes tested."""
    s = np.array([r["slope_deg"] for r in rows], dtype=float)
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True, layout="constrained")
    forward = [r.get("forward_m", r.get("fitness_m")) for r in rows]
    a1.bar(s, [v if v is not None else 0.0 for v in forward],
           color=["tab:green" if walked(r) else "tab:red" for r in rows], width=0.7 * _spacing(s))
    a1.plot(s, [r.get("fitness_m") for r in rows], "k.", label="eq. 15 distance (unsigned)")
    a1.axhline(0, color="k", lw=0.6)
    a1.set_ylabel("forward progress [m]")
    a1.legend(fontsize=8, loc="best")
    speed = np.array([r.get("speed_on_slope_mps") if r.get("speed_on_slope_mps") is not None else np.nan
                      for r in rows], dtype=float)
    a2.plot(s, speed, "-", color="tab:gray", lw=0.8)
    for status, (marker, colour) in STATUS_MARKERS.items():
        m = np.array([r.get("status") == status for r in rows]) & np.isfinite(speed)
        if m.any():
            a2.plot(s[m], speed[m], marker, color=colour, ls="none", label=status)
    missing = ~np.isfinite(speed)
    if missing.any():
        a2.plot(s[missing], np.zeros(missing.sum()), "|", color="tab:red", ms=14, mew=2,
                label="no speed (ended before it was measured)")
    a2.axhline(MIN_SPEED, color="k", ls="--", lw=0.8, label=f"walking threshold {MIN_SPEED} m/s")
    a2.set_ylabel("speed on the test slope\n[m/s]")
    a2.set_xlabel("slope [deg]")
    a2.set_xticks(s)
    a2.legend(fontsize=8, loc="best")
    a1.set_title(f"{TITLES[study_name].format(settle=settle)}: green walks, red does not; {reach(rows)}\n({origin})",
                 fontsize=9)
    for a in (a1, a2):
        a.grid(alpha=0.3)
    save(fig, path)


def _spacing(s: np.ndarray) -> float:
    """The smallest gap between the tested slopes (the bars' width unit)."""
    gaps = np.diff(np.unique(s))
    return float(gaps.min()) if gaps.size else 1.0


def _main(study_name: str, args: argparse.Namespace) -> int:
    source = controller_source.from_args(args)
    if not args.step > 0 or args.hi < args.lo:
        raise ValueError(f"slopes from {args.lo} to {args.hi} in steps of {args.step}: expected --from <= --to, --step > 0")
    slopes = inclusive_range(args.lo, args.hi, args.step)
    rows = study(study_name, source, args.out, slopes, args.duration, args.settle, args.workers)
    print(f"{study_name}: {reach(rows)}; wrote {args.out}")
    return 0


def main_slope_range(args: argparse.Namespace) -> int:
    """Run ``study slope-range``: each slope reached from flat ground; returns the exit status."""
    return _main("slope-range", args)


def main_initial_conditions(args: argparse.Namespace) -> int:
    """Run ``study initial-conditions``: each slope from the start; returns the exit status."""
    return _main("initial-conditions", args)
