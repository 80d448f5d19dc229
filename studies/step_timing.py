"""step-timing: does the controller walk through a step of the slope wherever in its stride it comes?

The robot starts at rest on level ground and the ground tilts to --slope degrees at a time between
--from and --to seconds (every --every s), one trial per time; the rest is ``slope-range``'s trial
(the same scenario, with the step's time in place of --settle). With --profile the scenario is that
profile (a built-in name or a .toml/.csv file), its --change'th slope change moved to each time and
the rest of it as it is: a step down after a climb, say, the shuffled staircase's third change. A
slope-range row meets its step at one time, 5 s; this scan shows how much that one time decides: the
biped's stride is a cycle, and a step that arrives at the wrong phase of it can throw the robot where
the same step a few tenths of a second earlier or later does not. A time walks as a slope-range row
does: the trial ends ok, the torso ends ahead, and it goes forward after the step. Writes
step-timing.csv (per step time: walks, how it ended, eq. 15's distance, forward progress, lateral
drift, the speed after the step, when the trial ended), step-timing.png and results.jsonl (raw,
resumable).
"""
from __future__ import annotations

import argparse
import csv
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from tailwalker.model.plotting import plt, save
from tailwalker.model.scenarios import Scenario, get_scenario
from tailwalker.trial.trial import TrialSettings

from . import controller_source
from .jobs import Job, run_jobs
from .slopes import inclusive_range, slope_trial, trial_row, walked

FIELDS = ["step_s", "walks", "status", "fitness_m", "forward_m", "lateral_m", "speed_on_slope_mps", "time_s"]


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The controller, the slope stepped to and the times it is stepped to at."""
    controller_source.add_arguments(p)
    p.add_argument("--slope", type=float, help="the slope the ground steps to from level [deg] (default 11.5)")
    p.add_argument("--profile", help="instead of a step from level ground: a scenario (built-in name or "
                                     ".toml/.csv profile) whose --change'th slope change is moved")
    p.add_argument("--change", type=int, default=1, help="with --profile: the slope change moved, counted from 1 "
                                                         "(the first change after the start)")
    p.add_argument("--from", dest="lo", type=float, default=5.0, help="earliest step time [s]")
    p.add_argument("--to", dest="hi", type=float, default=7.0, help="latest step time [s]")
    p.add_argument("--every", type=float, default=0.1, help="time between two step times tested [s]")
    p.add_argument("--duration", type=float, help="trial duration [s] (default 25, or the profile's own)")


@dataclass(frozen=True)
class MovedChange:
    """The step a scan moves: the ``change``'th slope change of ``scenario`` (counted from 1), or,
    with no scenario, the step from level ground to ``slope_deg`` (slope-range's trial)."""

    slope_deg: float = 11.5
    scenario: Scenario | None = None
    spec: str | None = None  #: the scenario as given, which the trials load again
    change: int = 1

    def bounds(self) -> tuple[float, float]:
        """The open interval [s] the change may move in without passing its neighbours."""
        if self.scenario is None:
            return 0.0, math.inf
        times = (0.0, *self.scenario.changes(), math.inf)
        return times[self.change - 1], times[self.change + 1]

    def describe(self) -> str:
        """The step in words, for the figure's axis and the command line."""
        if self.scenario is None:
            return f"the step from level ground to {self.slope_deg:g} deg"
        i = self.scenario.slope.times.index(self.scenario.changes()[self.change - 1])
        a, b = (math.degrees(v) for v in self.scenario.slope.values[i - 1:i + 1])
        return f"{self.scenario.name}'s slope change {self.change} ({a:g} to {b:g} deg)"


def moved_change(slope_deg: float | None, spec: str | None, change: int) -> MovedChange:
    """The step the options name; --slope with --profile, or a change the profile does not have, is
    an error naming it."""
    if spec is None:
        return MovedChange(11.5 if slope_deg is None else slope_deg)
    if slope_deg is not None:
        raise ValueError(f"--slope {slope_deg:g} with --profile {spec}: expected one of them (--profile moves one "
                         f"of its own slope changes)")
    scenario = get_scenario(spec)
    count = len(scenario.changes())
    if not 1 <= change <= count:
        raise ValueError(f"--change {change}: expected 1 to {count}, the slope changes of {scenario.name} "
                         f"(at {', '.join(f'{t:g}' for t in scenario.changes())} s)" if count else
                         f"--profile {spec}: {scenario.name} has no slope change to move")
    return MovedChange(scenario=scenario, spec=spec, change=change)


def profile_trial(genes: list[float], settings: TrialSettings, spec: str, change: int, at: float,
                  duration: float) -> dict[str, Any]:
    """One trial of the profile with its change at ``at`` s; the speed is measured after that change,
    as slope-range measures it after its step."""
    return trial_row(genes, get_scenario(spec).with_change_at(change, at).with_duration(duration), settings, at)


def step_times(lo: float, hi: float, every: float, duration: float,
               step: MovedChange = MovedChange()) -> list[float]:
    """The step times scanned; a scan that is empty, reaches past the trial or moves a profile's
    change past its neighbours is an error naming it."""
    if not (np.isfinite([lo, hi, every]).all() and every > 0 and 0 < lo <= hi < duration):
        raise ValueError(f"step times from {lo:g} to {hi:g} s every {every:g} s in a {duration:g} s trial: expected "
                         f"0 < --from <= --to < --duration and --every > 0")
    before, after = step.bounds()
    if not before < lo <= hi < after:
        raise ValueError(f"--from {lo:g} --to {hi:g}: {step.describe()} moves only between the changes next to "
                         f"it, at {before:g} and {after:g} s")
    return inclusive_range(lo, hi, every)


def study(source: controller_source.ControllerSource, out: Path, step: MovedChange, times: list[float],
          duration: float, workers: int) -> list[dict[str, Any]]:
    """One trial per step time (resumable); writes the table and the figure."""
    genes = list(source.genes)
    common = {"genes": genes, "settings": source.settings, "duration": duration}
    if step.spec is None:
        jobs = [Job(f"{t:g}", slope_trial, {**common, "study": "slope-range", "slope_deg": step.slope_deg, "settle": t})
                for t in times]
    else:
        jobs = [Job(f"{t:g}", profile_trial, {**common, "spec": step.spec, "change": step.change, "at": t})
                for t in times]
    rows = [{"step_s": t, **r, "walks": walked(r)} for t, r in zip(times, run_jobs(jobs, out, workers, "step-timing"))]
    with open(out / "step-timing.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=FIELDS, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    _figure(rows, step.describe(), out / "step-timing.png", f"{source.origin}, {source.config.model.solver.engine}")
    return rows


def verdict(rows: list[dict[str, Any]]) -> str:
    """How many of the step times the robot walks through, in words."""
    return f"walks {sum(bool(r['walks']) for r in rows)} of {len(rows)} step times"


def _figure(rows: list[dict[str, Any]], step: str, path: Path, origin: str) -> None:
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
    a2.set_xlabel(f"time of {step} [s]")
    a1.set_title(f"a step of the slope met at different times: green walks, red does not; {verdict(rows)}\n"
                 f"({origin})", fontsize=9)
    for a in (a1, a2):
        a.grid(alpha=0.3)
    save(fig, path)


def main(args: argparse.Namespace) -> int:
    """Run ``study step-timing``; returns the exit status."""
    step = moved_change(args.slope, args.profile, args.change)
    duration = args.duration if args.duration is not None else (step.scenario.duration if step.scenario else 25.0)
    times = step_times(args.lo, args.hi, args.every, duration, step)
    source = controller_source.from_args(args)
    rows = study(source, args.out, step, times, duration, args.workers)
    print(f"step-timing: {verdict(rows)} ({step.describe()}); wrote {args.out}")
    return 0
