"""slope-range-timing: does the slope-range claim hold wherever in the stride its step comes?

``slope-range`` steps the ground from level to each slope at one time, 5 s, and so meets every slope
at one phase of the stride; the paper's claim (walked up to 12 and down to -2 degrees) holds when
every slope from 0 out to those two walks at that phase. This study runs slope-range's trial for
each slope from --lowest to --highest degrees (default: the claim's -2 to 12) at each step time from
--from to --to seconds (default: 4.3 to 5.7 s every 0.1 s, one tail cycle at 0.7 Hz around the
claim's 5 s), and says at how many of those times the claim would hold. A robot that holds it at
5 s and at few other times holds it by its phase. Each (slope, time) trial is the very trial
``slope-range --settle TIME`` runs for that slope. Writes slope-range-timing.csv (one row per slope
and step time: walks, how it ended, eq. 15's distance, forward progress, the speed on the slope,
when the trial ended), slope-range-timing-times.csv (per step time: the steepest slopes walked up
and down from 0 without a gap, the slopes fallen on, whether the claim holds),
slope-range-timing.png (a map of the trials, slopes against step times) and results.jsonl (raw,
resumable).
"""
from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from tailwalker.evolve.paper_numbers import SLOPE_DOWN, SLOPE_UP
from tailwalker.model.plotting import plt, save
from tailwalker.trial.walking import contiguous_limits

from . import controller_source
from .jobs import Job, run_jobs
from .slopes import inclusive_range, slope_trial, walked
from .step_timing import step_times
from .tables import write_rows

FIELDS = ["step_s", "slope_deg", "walks", "status", "fitness_m", "forward_m", "speed_on_slope_mps", "time_s"]


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The controller, the slopes and the step times."""
    controller_source.add_arguments(p)
    p.add_argument("--lowest", type=float, default=SLOPE_DOWN.value,
                   help=f"lowest slope [deg] (default {SLOPE_DOWN.value:g}, the claim's)")
    p.add_argument("--highest", type=float, default=SLOPE_UP.value,
                   help=f"highest slope [deg] (default {SLOPE_UP.value:g}, the claim's)")
    p.add_argument("--step", type=float, default=1.0, help="slope step [deg]")
    p.add_argument("--from", dest="lo", type=float, default=4.3, help="earliest step time [s]")
    p.add_argument("--to", dest="hi", type=float, default=5.7, help="latest step time [s]")
    p.add_argument("--every", type=float, default=0.1, help="time between two step times tested [s]")
    p.add_argument("--duration", type=float, default=25.0, help="trial duration [s]")


def grid(lowest: float, highest: float, step: float, lo: float, hi: float, every: float,
         duration: float) -> tuple[list[float], list[float]]:
    """The slopes and step times scanned; slopes that leave out level ground, or step times that
    :func:`~.step_timing.step_times` refuses, are errors naming the value."""
    if not (step > 0 and lowest <= 0 <= highest):
        raise ValueError(f"slopes from {lowest:g} to {highest:g} deg every {step:g}: expected --lowest <= 0 <= "
                         f"--highest and --step > 0 (the claim counts slopes outward from level ground)")
    slopes = sorted(set(inclusive_range(lowest, highest, step)) | {0.0})
    return slopes, step_times(lo, hi, every, duration)


def time_summary(rows: list[dict[str, Any]], lowest: float, highest: float) -> list[dict[str, Any]]:
    """Per step time, from the (slope, time) rows: the steepest slopes walked up and down from 0
    without a gap, the slopes fallen on, and whether the claim holds: every slope from 0 out to
    ``highest`` and to ``lowest`` walks."""
    out = []
    for t in sorted({r["step_s"] for r in rows}):
        mine = {r["slope_deg"]: bool(r["walks"]) for r in rows if r["step_s"] == t}
        up, down = contiguous_limits(mine)
        holds = up is not None and down is not None and up >= highest and down <= lowest
        out.append({"step_s": t, "steepest_up_deg": up, "steepest_down_deg": down,
                    "falls_on_deg": " ".join(f"{s:g}" for s, ok in sorted(mine.items()) if not ok), "holds": holds})
    return out


def verdict(times: list[dict[str, Any]], lowest: float, highest: float) -> str:
    """At how many step times the claim holds, in words."""
    return (f"every slope from {lowest:g} to {highest:g} deg walks at {sum(t['holds'] for t in times)} of "
            f"{len(times)} step times")


def study(source: controller_source.ControllerSource, out: Path, slopes: list[float], times: list[float],
          duration: float, workers: int) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """One slope-range trial per slope and step time (resumable); writes the tables and the figure."""
    genes = list(source.genes)
    pairs = [(t, s) for t in times for s in slopes]
    jobs = [Job(f"{t:g}s {s:g}deg", slope_trial, {"genes": genes, "settings": source.settings, "study": "slope-range",
                                                  "slope_deg": s, "duration": duration, "settle": t})
            for t, s in pairs]
    rows = [{"step_s": t, "slope_deg": s, **r, "walks": walked(r)}
            for (t, s), r in zip(pairs, run_jobs(jobs, out, workers, "slope-range-timing"))]
    summary = time_summary(rows, min(slopes), max(slopes))
    write_rows([{k: r.get(k) for k in FIELDS} for r in rows], out / "slope-range-timing.csv")
    write_rows(summary, out / "slope-range-timing-times.csv")
    _figure(rows, summary, slopes, times, out / "slope-range-timing.png",
            f"{source.origin}, {source.config.model.solver.engine}")
    return rows, summary


def _figure(rows: list[dict[str, Any]], summary: list[dict[str, Any]], slopes: list[float], times: list[float],
            path: Path, origin: str) -> None:
    """Slopes against step times, green where the trial walks, red where it does not; each step time
    marked below by whether the claim holds there."""
    cell = {(r["step_s"], r["slope_deg"]): bool(r["walks"]) for r in rows}
    fig, ax = plt.subplots(figsize=(8, 5), layout="constrained")
    for i, t in enumerate(times):
        for j, s in enumerate(slopes):
            ax.add_patch(plt.Rectangle((i - 0.45, j - 0.45), 0.9, 0.9,
                                       color="tab:green" if cell[(t, s)] else "tab:red"))
    holds = {r["step_s"]: r["holds"] for r in summary}
    ax.set_xticks(range(len(times)), [f"{t:g}\n{'holds' if holds[t] else 'no'}" for t in times], fontsize=7)
    ax.set_yticks(range(len(slopes)), [f"{s:g}" for s in slopes], fontsize=7)
    ax.set_xlim(-0.6, len(times) - 0.4)
    ax.set_ylim(-0.6, len(slopes) - 0.4)
    ax.set_xlabel("time of the step from level ground [s]; below: does the slope-range claim hold there")
    ax.set_ylabel("slope stepped to [deg]")
    ax.set_title(f"slope-range's trial at each step time: green walks, red does not\n"
                 f"{verdict(summary, min(slopes), max(slopes))} ({origin})", fontsize=9)
    save(fig, path)


def main(args: argparse.Namespace) -> int:
    """Run ``study slope-range-timing``; returns the exit status."""
    slopes, times = grid(args.lowest, args.highest, args.step, args.lo, args.hi, args.every, args.duration)
    source = controller_source.from_args(args)
    _, summary = study(source, args.out, slopes, times, args.duration, args.workers)
    print(f"slope-range-timing: {verdict(summary, min(slopes), max(slopes))}; wrote {args.out}")
    return 0
