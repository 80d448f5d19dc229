"""``tailwalker study geometry``: sweep the quantities Table 1 leaves open, to choose the model's.

For each geometry (tail pivot height, tail tip mass, roll stop angle, foot width) the robot walks
with constant parameters inside Table 2 (f 0.6 Hz, K 9.5, b 0.5, theta0 0.06) on flat ground, and
climbs the paper's 0-8 degree staircase with theta0 0.06, 0.06, 0.07, 0.12, 0.12. A geometry is good
when it walks fast with long, clean steps *and* survives the staircase. Writes ``geometry.csv``,
``geometry.png`` and ``results.jsonl`` (raw, resumable).
"""
from __future__ import annotations

import argparse
import itertools
import math
from pathlib import Path
from typing import Any


from tailwalker.model.arguments import add_engine_option
from tailwalker.model.parameters import ModelParameters
from tailwalker.model.plotting import plt, save
from tailwalker.model.run import run
from tailwalker.model.command import FLAT_GAIT, GaitCommand
from tailwalker.model.slope import SlopeProfile
from tailwalker.model.status import OK

from .jobs import Job, run_jobs
from .tables import write_rows

STAIR_THETA0 = (0.06, 0.06, 0.07, 0.12, 0.12)
KEYS = ("steady_speed_mps", "step_length_m", "min_foot_clearance_m", "max_stance_slip_m", "distance_m")


def walk(robot: dict[str, Any], scenario: str, duration: float, variant: str = "minimal",
         engine: str = "exudyn") -> dict[str, Any]:
    """One open-loop run of a geometry: ``flat`` or ``stairs``; returns the gait statistics."""
    params = ModelParameters().replace(robot=robot, solver={"variant": variant, "engine": engine})
    if scenario == "flat":
        plan, slope = FLAT_GAIT, SlopeProfile.constant(0.0)
    else:
        plan = lambda t: GaitCommand(0.6, 9.5, STAIR_THETA0[min(int(t // 5.0), 4)], 0.5)  # noqa: E731
        slope = SlopeProfile.staircase([0, 2, 4, 6, 8], 5.0)
    r = run(params, plan, slope, duration)
    return {"status": r.status, "time_s": r.summary["simulated_time_s"],
            **{k: r.summary[k] for k in KEYS}}


def grid(quick: bool) -> list[dict[str, Any]]:
    """The geometries swept (every combination of the open quantities' values); ``quick`` gives two, for
    tests."""
    if quick:
        axes = {"tail_pivot_height": [0.03, 0.09], "tail_tip_mass_fraction": [0.0], "roll_stop_angle": [0.35],
                "foot_width": [0.1]}
    else:
        axes = {"tail_pivot_height": [0.0, 0.03, 0.06, 0.09], "tail_tip_mass_fraction": [0.0, 0.3],
                "roll_stop_angle": [0.25, 0.35, 0.45], "foot_width": [0.06, 0.1]}
    return [dict(zip(axes, values)) for values in itertools.product(*axes.values())]


def key(robot: dict[str, Any], scenario: str, engine: str = "exudyn") -> str:
    """The results key of one geometry on one walk, so a rerun finds the walks already done (a walk in
    another engine than Exudyn names it)."""
    return scenario + ":" + ",".join(f"{k}={v:g}" for k, v in robot.items()) + ("" if engine == "exudyn" else f":{engine}")


def study(out: Path, workers: int, quick: bool = False, flat_duration: float = 15.0,
          engine: str = "exudyn") -> list[dict[str, Any]]:
    """Walk every geometry on flat ground and on the paper's staircase; write ``geometry.csv`` and its
    figure."""
    geometries = grid(quick)
    jobs = [Job(key(g, s, engine), walk, {"robot": g, "scenario": s, "duration": d, "engine": engine})
            for g in geometries for s, d in (("flat", flat_duration), ("stairs", 25.0))]
    results = {r["key"]: r for r in run_jobs(jobs, out, workers, label="geometry")}
    rows = []
    for g in geometries:
        flat, stairs = results[key(g, "flat", engine)], results[key(g, "stairs", engine)]
        rows.append({**g, **{f"flat_{k}": flat.get(k) for k in ("status", *KEYS)},
                     "stairs_status": stairs.get("status"), "stairs_distance_m": stairs.get("distance_m"),
                     "stairs_time_s": stairs.get("time_s")})
    write_rows(rows, out / "geometry.csv")
    _figure(rows, out / "geometry.png")
    return rows


def _figure(rows: list[dict[str, Any]], path: Path) -> None:
    fig, ax = plt.subplots(figsize=(8, 5.5))
    for r in rows:
        speed, step = r["flat_steady_speed_mps"], r["flat_step_length_m"]
        if speed is None or step is None or not all(map(math.isfinite, (speed, step))):
            continue
        survived = r["stairs_status"] == OK
        ax.scatter(step, speed, marker="o" if survived else "x", s=40,
                   c="tab:green" if survived else "tab:red")
        ax.annotate(f"h{r['tail_pivot_height'] * 1000:.0f} m{r['tail_tip_mass_fraction']:.1f} "
                    f"r{r['roll_stop_angle']:.2f} w{r['foot_width'] * 1000:.0f}", (step, speed), fontsize=6)
    ax.axhline(0.10, color="k", ls="--", lw=0.8, label="target speed 0.10 m/s")
    ax.axvspan(0.10, 0.14, color="gray", alpha=0.15, label="target step 0.10-0.14 m")
    ax.set_xlabel("step length on flat ground [m]")
    ax.set_ylabel("steady speed on flat ground [m/s]")
    ax.set_title("geometry sweep: o survives the 0-8 deg staircase, x falls\n"
                 "(h: tail pivot above hips [mm], m: tip mass share, r: roll stop [rad], w: foot width [mm])",
                 fontsize=9)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    save(fig, path)


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The sweep's options: the quick grid and the flat walk's length."""
    p.add_argument("--quick", action="store_true", help="a 2-point grid (seconds, for tests)")
    p.add_argument("--flat-duration", type=float, default=15.0, help="duration of the flat-ground walk [s]")
    add_engine_option(p, "exudyn")


def main(args: argparse.Namespace) -> int:
    """Run the geometry sweep as the options say; returns the exit status."""
    rows = study(args.out, args.workers, args.quick, args.flat_duration, args.engine or "exudyn")
    print(f"geometry: {len(rows)} geometries; wrote {args.out / 'geometry.csv'} and geometry.png")
    return 0
