"""``slope-range`` and ``initial-conditions``: one controller on a range of constant slopes.

- ``slope-range``: the robot starts at rest on flat ground, walks ``settle`` seconds (5 s), then the
  ground tilts to the test slope for the rest of the trial: can it keep walking on it? (Paper
  section 6: the best controller walked up slopes up to 12 degrees and down to -2, not beyond.)
- ``initial-conditions``: the robot starts at rest *on* the test slope: can it start walking?
  (Paper: it starts on slopes up to 10 degrees, not 12, and on -2.)

A slope counts as walked when the trial ends ``ok`` and the robot made forward progress on the test
slope of at least ``min_speed`` (0.01 m/s) on average. Writes ``<study>.csv``, ``<study>.png``,
``results.jsonl`` (raw, resumable).
"""
from __future__ import annotations

import argparse
import csv
import math
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from tailwalker.evolve.scenarios import Scenario  # noqa: E402
from tailwalker.evolve.trial import TrialSettings, run_trial  # noqa: E402
from tailwalker.model.slope import SlopeProfile  # noqa: E402

from . import controller_source  # noqa: E402
from .jobs import Job, run_jobs  # noqa: E402
from .walking import MIN_SPEED, contiguous_limits, walks  # noqa: E402



def scenario_for(study: str, slope_deg: float, duration: float, settle: float) -> Scenario:
    gamma = math.radians(slope_deg)
    if study == "slope-range":
        return Scenario(f"flat-then-{slope_deg:g}", SlopeProfile((0.0, settle), (0.0, gamma)), duration)
    return Scenario(f"start-on-{slope_deg:g}", SlopeProfile.constant(gamma), duration)


def slope_trial(genes: list[float], settings: TrialSettings, study: str, slope_deg: float, duration: float,
                settle: float) -> dict[str, Any]:
    """One trial; the forward speed is measured over the part of the trial on the test slope."""
    scenario = scenario_for(study, slope_deg, duration, settle)
    r = run_trial(genes, scenario, settings)
    t, x = r.series["t"], r.series["torso_x"]
    start = settle if study == "slope-range" else min(5.0, duration / 2)
    i = int(np.searchsorted(t, start))
    on_slope = float((x[-1] - x[i]) / (t[-1] - t[i])) if i < t.size - 1 else float("nan")
    return {"status": r.status, "fitness_m": r.fitness, "time_s": float(t[-1]), "speed_on_slope_mps": on_slope,
            "step_length_m": r.summary["step_length_m"]}


def walked(row: dict[str, Any]) -> bool:
    """The trial walked on its test slope (speed measured on that slope only)."""
    return walks(row.get("status"), row.get("speed_on_slope_mps"))


def add_arguments(p: argparse.ArgumentParser) -> None:
    controller_source.add_arguments(p)
    p.add_argument("--from", dest="lo", type=float, default=-6.0, help="lowest slope [deg]")
    p.add_argument("--to", dest="hi", type=float, default=14.0, help="highest slope [deg]")
    p.add_argument("--step", type=float, default=1.0, help="slope step [deg]")
    p.add_argument("--duration", type=float, default=25.0, help="trial duration [s]")
    p.add_argument("--settle", type=float, default=5.0, help="slope-range: seconds on flat ground first")


def study(study_name: str, source: controller_source.ControllerSource, out: Path, slopes: list[float],
          duration: float, settle: float, workers: int) -> list[dict[str, Any]]:
    if settle >= duration and study_name == "slope-range":
        raise ValueError(f"--settle {settle} s must be shorter than --duration {duration} s")
    genes = list(source.genes)
    jobs = [Job(f"{s:g}", slope_trial, {"genes": genes, "settings": source.settings, "study": study_name,
                                        "slope_deg": s, "duration": duration, "settle": settle}) for s in slopes]
    rows = [{"slope_deg": s, **r, "walks": walked(r)} for s, r in zip(slopes, run_jobs(jobs, out, workers, study_name))]
    with open(out / f"{study_name}.csv", "w", newline="") as fh:
        fields = ["slope_deg", "walks", "status", "fitness_m", "speed_on_slope_mps", "step_length_m", "time_s"]
        w = csv.DictWriter(fh, fieldnames=fields, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    _figure(study_name, rows, out / f"{study_name}.png", source.origin)
    return rows


def walk_limits(rows: list[dict[str, Any]]) -> tuple[float | None, float | None]:
    """Steepest uphill and downhill slope [deg] walked, counting outward from 0 without a gap."""
    return contiguous_limits({r["slope_deg"]: walked(r) for r in rows})


def _figure(study_name: str, rows: list[dict[str, Any]], path: Path, origin: str) -> None:
    s = [r["slope_deg"] for r in rows]
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    a1.bar(s, [r.get("fitness_m") or 0 for r in rows], color=["tab:green" if walked(r) else "tab:red" for r in rows])
    a1.set_ylabel("distance [m]")
    a2.plot(s, [r.get("speed_on_slope_mps") for r in rows], "o-")
    for r in rows:
        if r.get("status") != "ok":
            a2.annotate(r.get("status", "?"), (r["slope_deg"], r.get("speed_on_slope_mps") or 0), fontsize=6,
                        rotation=60)
    a2.axhline(MIN_SPEED, color="k", ls="--", lw=0.8, label=f"walking threshold {MIN_SPEED} m/s")
    a2.set_ylabel("speed on the test slope [m/s]")
    a2.set_xlabel("slope [deg]")
    a2.legend(fontsize=8)
    up, down = walk_limits(rows)
    a1.set_title(f"{study_name}: green walks, red does not; walks from {down} to {up} deg\n({origin})", fontsize=9)
    for a in (a1, a2):
        a.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _main(study_name: str, args: argparse.Namespace) -> int:
    source = controller_source.from_args(args)
    if not args.step > 0 or args.hi < args.lo:
        raise ValueError(f"slopes from {args.lo} to {args.hi} in steps of {args.step}: expected --from <= --to, --step > 0")
    slopes = [round(v, 6) for v in np.arange(args.lo, args.hi + 1e-9, args.step)]
    rows = study(study_name, source, args.out, slopes, args.duration, args.settle, args.workers)
    up, down = walk_limits(rows)
    print(f"{study_name}: walks from {down} to {up} degrees; wrote {args.out}")
    return 0


def main_slope_range(args: argparse.Namespace) -> int:
    return _main("slope-range", args)


def main_initial_conditions(args: argparse.Namespace) -> int:
    return _main("initial-conditions", args)
