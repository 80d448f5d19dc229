"""step-timing: does the controller walk through a step of the slope wherever in its stride it comes?

The robot starts at rest on level ground and the ground tilts to --slope degrees at a time between
--from and --to seconds (every --every s), one trial per time; the rest is ``slope-range``'s trial
(the same scenario, with the step's time in place of --settle). A slope-range row meets its step at
one time, 5 s; this scan shows how much that one time decides: the biped's stride is a cycle, and a
step that arrives at the wrong phase of it can throw the robot where the same step a few tenths of a
second earlier or later does not. Writes step-timing.csv (per step time: walks, how it ended, eq.
15's distance, forward progress, lateral drift, the speed on the slope, when the trial ended),
step-timing.png and results.jsonl (raw, resumable).
"""
from __future__ import annotations

import argparse
import csv
from pathlib import Path
from typing import Any

import numpy as np

from tailwalker.model.plotting import plt, save

from . import controller_source
from .jobs import Job, run_jobs
from .slopes import inclusive_range, slope_trial, walked

FIELDS = ["step_s", "walks", "status", "fitness_m", "forward_m", "lateral_m", "speed_on_slope_mps", "time_s"]


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The controller, the slope stepped to and the times it is stepped to at."""
    controller_source.add_arguments(p)
    p.add_argument("--slope", type=float, default=11.5, help="the slope the ground steps to from level [deg]")
    p.add_argument("--from", dest="lo", type=float, default=5.0, help="earliest step time [s]")
    p.add_argument("--to", dest="hi", type=float, default=7.0, help="latest step time [s]")
    p.add_argument("--every", type=float, default=0.1, help="time between two step times tested [s]")
    p.add_argument("--duration", type=float, default=25.0, help="trial duration [s]")


def step_times(lo: float, hi: float, every: float, duration: float) -> list[float]:
    """The step times scanned; a scan that is empty or reaches past the trial is an error naming it."""
    if not (np.isfinite([lo, hi, every]).all() and every > 0 and 0 < lo <= hi < duration):
        raise ValueError(f"step times from {lo} to {hi} s every {every} s in a {duration} s trial: expected "
                         f"0 < --from <= --to < --duration and --every > 0")
    return inclusive_range(lo, hi, every)


def study(source: controller_source.ControllerSource, out: Path, slope_deg: float, times: list[float],
          duration: float, workers: int) -> list[dict[str, Any]]:
    """One trial per step time (resumable); writes the table and the figure."""
    genes = list(source.genes)
    jobs = [Job(f"{t:g}", slope_trial, {"genes": genes, "settings": source.settings, "study": "slope-range",
                                        "slope_deg": slope_deg, "duration": duration, "settle": t}) for t in times]
    rows = [{"step_s": t, **r, "walks": walked(r)} for t, r in zip(times, run_jobs(jobs, out, workers, "step-timing"))]
    with open(out / "step-timing.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=FIELDS, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    _figure(rows, slope_deg, out / "step-timing.png", f"{source.origin}, {source.config.model.solver.engine}")
    return rows


def verdict(rows: list[dict[str, Any]]) -> str:
    """How many of the step times the robot walks through, in words."""
    return f"walks {sum(bool(r['walks']) for r in rows)} of {len(rows)} step times"


def _figure(rows: list[dict[str, Any]], slope_deg: float, path: Path, origin: str) -> None:
    """Eq. 15's distance per step time (green walks, red does not) and when each trial ended;
    ``origin`` names the controller and the engine."""
    t = np.array([r["step_s"] for r in rows], dtype=float)
    width = 0.7 * (float(np.diff(t).min()) if t.size > 1 else 0.1)
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 5.5), sharex=True, layout="constrained")
    a1.bar(t, [r.get("fitness_m") or 0.0 for r in rows], width=width,
           color=["tab:green" if r["walks"] else "tab:red" for r in rows])
    a1.set_ylabel("eq. 15 distance [m]")
    a2.plot(t, [r.get("time_s") for r in rows], "k.-", lw=0.6)
    a2.set_ylabel("trial ended at [s]")
    a2.set_xlabel(f"time of the step from level ground to {slope_deg:g} deg [s]")
    a1.set_title(f"a step of the slope met at different times: green walks, red does not; {verdict(rows)}\n"
                 f"({origin})", fontsize=9)
    for a in (a1, a2):
        a.grid(alpha=0.3)
    save(fig, path)


def main(args: argparse.Namespace) -> int:
    """Run ``study step-timing``; returns the exit status."""
    source = controller_source.from_args(args)
    times = step_times(args.lo, args.hi, args.every, args.duration)
    rows = study(source, args.out, args.slope, times, args.duration, args.workers)
    print(f"step-timing: {verdict(rows)} ({args.slope:g} deg); wrote {args.out}")
    return 0
