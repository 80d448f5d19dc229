"""``parameter-ranges``: which constant f, K, b, theta0 walk up which constant slope (paper Table 2).

The robot starts at rest on each slope (0-8 degrees) with constant parameters from a grid and walks
for ``--duration`` seconds. A setting "walks" when it ends ``ok`` with at least 0.01 m/s forward.
Writes ``parameter_ranges.csv`` (every run), ``walking_ranges.csv`` (per slope: the range of each
parameter among the settings that walk, beside Table 2), one heat map per slope of speed over
theta0 and f (``heatmap.png``, best over K and b), and ``results.jsonl``.
"""
from __future__ import annotations

import argparse
import csv
import itertools
import math
from pathlib import Path
from typing import Any

import numpy as np

from tailwalker.trial import walking
from tailwalker.evolve.paper_numbers import TABLE_2
from tailwalker.model.parameters import EVOLUTION_VARIANT, VARIANTS, ModelParameters
from tailwalker.model.plotting import plt, save
from tailwalker.model.run import run
from tailwalker.model.arguments import add_engine_option
from tailwalker.model.command import FLAT_GAIT, GaitCommand
from tailwalker.model.slope import SlopeProfile

from .jobs import Job, run_jobs



def constant_run(f: float, K: float, b: float, theta0: float, slope_deg: float, duration: float,
                 variant: str, engine: str = "exudyn") -> dict[str, Any]:
    """One open-loop run with constant f, K, b and theta0 on a constant slope: how it ended and its gait
    numbers."""
    params = ModelParameters().replace(solver={"variant": variant, "engine": engine})
    r = run(params, GaitCommand(f, K, theta0, b), SlopeProfile.constant(math.radians(slope_deg)), duration)
    s = r.summary
    return {"status": r.status, "distance_m": s["distance_m"], "steady_speed_mps": s["steady_speed_mps"],
            "step_length_m": s["step_length_m"]}


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The grid's options: the values of f, K, b and theta0, the slopes, the runs' length and the variant."""
    p.add_argument("--f", default="0.5,0.6,0.7", help="tail frequencies [Hz]")
    p.add_argument("--K", default=f"{FLAT_GAIT.K:g}", help="ankle stiffnesses [N m/rad]")
    p.add_argument("--b", default=f"{FLAT_GAIT.b:g}", help="ankle dampings [N m s/rad]")
    p.add_argument("--theta0", default="0.05,0.07,0.09,0.12", help="ankle rest angles [rad]")
    p.add_argument("--slopes", default="0,2,4,6,8", help="slopes [deg]")
    p.add_argument("--duration", type=float, default=15.0, help="run duration [s]")
    p.add_argument("--variant", default=EVOLUTION_VARIANT, choices=VARIANTS, help="joint formulation")
    add_engine_option(p, "exudyn")


def _floats(name: str, text: str) -> list[float]:
    try:
        values = [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise ValueError(f"--{name} {text!r}: expected comma-separated numbers") from None
    if not values or not all(math.isfinite(v) for v in values):
        raise ValueError(f"--{name} {text!r}: expected finite comma-separated numbers")
    return values


def walks(row: dict[str, Any]) -> bool:
    """Whether a grid point walked: ended ``ok`` with at least the minimum forward speed."""
    return walking.walks(row.get("status"), row.get("steady_speed_mps"))


def study(out: Path, grid: dict[str, list[float]], slopes: list[float], duration: float, variant: str,
          workers: int, engine: str = "exudyn") -> list[dict[str, Any]]:
    """Run every combination of the grid on every slope (resumable) and write the table and figure of Table
    2."""
    for K in grid["K"]:
        GaitCommand(grid["f"][0], K, grid["theta0"][0], grid["b"][0]).checked()
    combos = [dict(zip(("f", "K", "b", "theta0"), c)) for c in itertools.product(grid["f"], grid["K"], grid["b"],
                                                                                 grid["theta0"])]
    jobs = [Job(f"s{s:g}:f{c['f']:g}:K{c['K']:g}:b{c['b']:g}:t{c['theta0']:g}", constant_run,
                {**c, "slope_deg": s, "duration": duration, "variant": variant, "engine": engine})
            for s in slopes for c in combos]
    results = run_jobs(jobs, out, workers, "parameter-ranges")
    rows = [{"slope_deg": j.kwargs["slope_deg"], **{k: j.kwargs[k] for k in ("f", "K", "b", "theta0")}, **r,
             "walks": walks(r)} for j, r in zip(jobs, results)]
    fields = ["slope_deg", "f", "K", "b", "theta0", "walks", "status", "steady_speed_mps", "step_length_m", "distance_m"]
    with open(out / "parameter_ranges.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=fields, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    _ranges_table(rows, slopes, out / "walking_ranges.csv")
    _heatmaps(rows, slopes, grid, out / "heatmap.png")
    return rows


def _ranges_table(rows, slopes, path: Path) -> None:
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["slope_deg", "walking_settings", "f_range", "K_range", "b_range", "theta0_range",
                    "table2_theta0", "best_speed_mps", "best_setting"])
        for s in slopes:
            ok = [r for r in rows if r["slope_deg"] == s and r["walks"]]
            span = lambda k: f"{min(r[k] for r in ok):g}-{max(r[k] for r in ok):g}" if ok else "none"  # noqa: E731
            best = max(ok, key=lambda r: r["steady_speed_mps"]) if ok else None
            t2 = TABLE_2["theta0_0_6"] if s < 6 else TABLE_2["theta0_6_8"]
            w.writerow([s, len(ok), span("f"), span("K"), span("b"), span("theta0"), f"{t2[0]:g}-{t2[1]:g}",
                        f"{best['steady_speed_mps']:.4f}" if best else "",
                        f"f={best['f']:g} K={best['K']:g} b={best['b']:g} theta0={best['theta0']:g}" if best else ""])


def _heatmaps(rows, slopes, grid, path: Path) -> None:
    fs, ts = grid["f"], grid["theta0"]
    # One colour scale for every panel, wide enough for the fastest setting that walks.
    top = max([0.15] + [r["steady_speed_mps"] for r in rows if r["walks"]])
    fig, axes = plt.subplots(1, len(slopes), figsize=(max(3.2 * len(slopes), 5.0), 3.4), squeeze=False, layout="constrained")
    for ax, s in zip(axes[0], slopes):
        m = np.full((len(ts), len(fs)), np.nan)
        for r in rows:
            if r["slope_deg"] == s and r["walks"]:
                i, j = ts.index(r["theta0"]), fs.index(r["f"])
                m[i, j] = np.nanmax([m[i, j], r["steady_speed_mps"]])
        im = ax.imshow(m, origin="lower", vmin=0, vmax=top, cmap="viridis", aspect="auto")
        ax.set_xticks(range(len(fs)), [f"{f:g}" for f in fs])
        ax.set_yticks(range(len(ts)), [f"{t:g}" for t in ts])
        ax.set_xlabel("f [Hz]")
        ax.set_title(f"{s:g} deg", fontsize=9)
    axes[0][0].set_ylabel("theta0 [rad]")
    fig.colorbar(im, ax=axes[0].tolist(), label="steady speed [m/s] (blank: falls or stalls)")
    fig.suptitle("constant parameters that walk up each slope (paper Table 2)", fontsize=10)
    save(fig, path)


def main(args: argparse.Namespace) -> int:
    """Run the parameter-ranges grid as the options say; returns the exit status."""
    grid = {k: _floats(k, getattr(args, k)) for k in ("f", "K", "b", "theta0")}
    slopes = _floats("slopes", args.slopes)
    rows = study(args.out, grid, slopes, args.duration, args.variant, args.workers, args.engine or "exudyn")
    print(f"parameter-ranges: {sum(r['walks'] for r in rows)}/{len(rows)} settings walk; wrote {args.out}")
    return 0
