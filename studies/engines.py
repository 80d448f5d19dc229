"""engines: the same robot in Exudyn (the reference) and MuJoCo (the fast engine), side by side.

Open loop: constant f, K 9.5, b 0.5 and theta0 on constant slopes, from rest, each started with
the tail to either side (a mirrored start: the small perturbation that shows when a gait has more
than one cycle). A case agrees when both engines give the same verdict (walks: ends ok at 0.01 m/s
or more) and, where both walk, some cycle of one engine is within 5 % of some cycle of the other
in steady speed and in step length. Cases marked as boundary cases sit at a gait's limit (a slope
the robot barely walks, or where one engine falls), where the verdict may differ; they are measured
and shown, not held to the tolerance. The standing lean at the start is compared too.

Closed loop (``--runs RUN ...``): each run's best genome on its own scoring scenarios in both
engines, eq. 15's distance and how the trial ended.

Writes engines.csv (one row per case, engine and start), engines_summary.csv (one row per case:
the verdicts and the closest relative differences), closed_loop.csv, engines.png and results.jsonl
(raw, resumable).
"""
from __future__ import annotations

import argparse
import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from tailwalker.trial.walking import walks
from tailwalker.model.command import FLAT_GAIT, GaitCommand
from tailwalker.model.parameters import ENGINES, EVOLUTION_VARIANT, ModelParameters
from tailwalker.model.plotting import plt, save
from tailwalker.model.run import run
from tailwalker.model.slope import SlopeProfile

from .jobs import Job, run_jobs
from .tables import write_rows

#: relative difference in steady speed and step length within which the engines agree
TOLERANCE = 0.05
#: the starts every case is run from: the tail swinging to +z first, and mirrored
DIRECTIONS = (1, -1)


@dataclass(frozen=True)
class WalkCase:
    """One open-loop walk: constant slope [deg], f [Hz], theta0 [rad], K 9.5 and b 0.5; ``boundary``
    marks a case at the gait's limit (why, in words), which is measured but not held to
    :data:`TOLERANCE`."""

    slope_deg: float
    f: float
    theta0: float
    boundary: str = ""
    K: float = FLAT_GAIT.K
    b: float = FLAT_GAIT.b

    @property
    def key(self) -> str:
        spring = "" if (self.K, self.b) == (FLAT_GAIT.K, FLAT_GAIT.b) else f":K{self.K:g}:b{self.b:g}"
        return f"s{self.slope_deg:g}:f{self.f:g}:t{self.theta0:g}{spring}"

    @property
    def label(self) -> str:
        spring = "" if (self.K, self.b) == (FLAT_GAIT.K, FLAT_GAIT.b) else f", K {self.K:g}, b {self.b:g}"
        return f"{self.slope_deg:g} deg, f {self.f:g}, theta0 {self.theta0:g}{spring}"


#: level ground at 0.5-0.7 Hz, 2-12 degrees with Table 2's postures, and -2 degrees
CASES: tuple[WalkCase, ...] = (
    WalkCase(0, 0.5, 0.06), WalkCase(0, 0.6, 0.06), WalkCase(0, 0.7, 0.06),
    WalkCase(0, 0.7, 0.09), WalkCase(0, 0.7, 0.11, "beyond the level-ground limit of theta0 at 0.7 Hz: both engines fall"),
    WalkCase(0, 0.7, 0.10, "Table 2's corner (K 10, b 0.4), where the GA in MuJoCo settles", K=10.0, b=0.4),
    WalkCase(2, 0.6, 0.06), WalkCase(4, 0.6, 0.06), WalkCase(6, 0.6, 0.07),
    WalkCase(8, 0.5, 0.10), WalkCase(8, 0.5, 0.06, "Table 2's split: theta0 0.06 barely walks 8 deg (0.03 m/s)"),
    WalkCase(10, 0.6, 0.12), WalkCase(12, 0.6, 0.12, "beyond Table 2: both engines fall"),
    WalkCase(-2, 0.6, 0.06, "downhill limit: one engine falls where the other walks"),
)


def walk(engine: str, slope_deg: float, f: float, K: float, theta0: float, b: float, direction: int,
         duration: float) -> dict[str, Any]:
    """One open-loop run from rest in ``engine``: how it ended and its gait numbers."""
    params = ModelParameters().replace(solver={"engine": engine, "variant": EVOLUTION_VARIANT})
    r = run(params, GaitCommand(f, K, theta0, b), SlopeProfile.constant(math.radians(slope_deg)), duration,
            tail_direction=direction)
    s = r.summary
    keep = ("steady_speed_mps", "step_length_m", "distance_m", "lateral_drift_m", "heading_change_rad",
            "tail_energy_J", "realtime_factor")
    return {"status": r.status, **{k: s[k] for k in keep}, "lean_rad": float(r.series["ankle_left_q"][0]),
            "walks": walks(r.status, s["steady_speed_mps"])}


def closest(a: list[float], b: list[float]) -> float:
    """The smallest relative difference |x - y| / y between a value of ``a`` and one of ``b``."""
    pairs = [abs(x - y) / abs(y) for x in a for y in b if math.isfinite(x) and math.isfinite(y) and y != 0]
    return min(pairs) if pairs else math.nan


def compare(case: WalkCase, rows: dict[str, list[dict[str, Any]]]) -> dict[str, Any]:
    """The verdict of one case from its runs in each engine (``rows[engine]``, one per start)."""
    ex, mj = rows["exudyn"], rows["mujoco"]
    walked = {e: [r["walks"] for r in rows[e]] for e in ENGINES}
    same = all(walked["exudyn"]) == all(walked["mujoco"]) and any(walked["exudyn"]) == any(walked["mujoco"])
    speed = closest([r["steady_speed_mps"] for r in mj if r["walks"]], [r["steady_speed_mps"] for r in ex if r["walks"]])
    step = closest([r["step_length_m"] for r in mj if r["walks"]], [r["step_length_m"] for r in ex if r["walks"]])
    both = any(walked["exudyn"]) and any(walked["mujoco"])
    agrees = same and (not both or (speed <= TOLERANCE and step <= TOLERANCE))
    return {"case": case.label, "boundary": case.boundary, "same_verdict": same,
            "exudyn_walks": f"{sum(walked['exudyn'])}/{len(ex)}", "mujoco_walks": f"{sum(walked['mujoco'])}/{len(mj)}",
            "speed_difference": speed, "step_difference": step,
            "lean_difference_rad": abs(ex[0]["lean_rad"] - mj[0]["lean_rad"]),
            "agrees": agrees, "held_to_tolerance": not case.boundary}


def open_loop(out: Path, cases: tuple[WalkCase, ...] = CASES, duration: float = 20.0,
              workers: int = 1) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """Every case in both engines from both starts (resumable); the rows and the per-case verdicts."""
    jobs = [Job(f"{e}:{c.key}:d{d:+d}:{duration:g}", walk,
                {"engine": e, "slope_deg": c.slope_deg, "f": c.f, "K": c.K, "theta0": c.theta0, "b": c.b,
                 "direction": d, "duration": duration})
            for c in cases for e in ENGINES for d in DIRECTIONS]
    results = run_jobs(jobs, out, workers, "engines")
    rows = [{"case": WalkCase(j.kwargs["slope_deg"], j.kwargs["f"], j.kwargs["theta0"], K=j.kwargs["K"], b=j.kwargs["b"]).label,
             "engine": j.kwargs["engine"], "direction": j.kwargs["direction"], **r}
            for j, r in zip(jobs, results)]
    summary = []
    for c in cases:
        mine = [r for r in rows if r["case"] == c.label]
        summary.append(compare(c, {e: [r for r in mine if r["engine"] == e] for e in ENGINES}))
    return rows, summary


def figure(rows: list[dict[str, Any]], summary: list[dict[str, Any]], path: Path) -> None:
    """Steady speed and step length of every case in both engines (one marker per start; open: fell)."""
    labels = [s["case"] for s in summary]
    fig, axes = plt.subplots(1, 2, figsize=(11, 0.42 * len(labels) + 1.6), sharey=True, layout="constrained")
    colours = {"exudyn": "tab:blue", "mujoco": "tab:orange"}
    for ax, key, name in ((axes[0], "steady_speed_mps", "steady speed [m/s]"), (axes[1], "step_length_m", "step length [m]")):
        for r in rows:
            y = labels.index(r["case"]) + (0.12 if r["engine"] == "mujoco" else -0.12)
            ok = bool(r["walks"])
            ax.plot(r[key] if math.isfinite(r[key] or math.nan) else np.nan, y, "o", color=colours[r["engine"]],
                    mfc=colours[r["engine"]] if ok else "none")
        ax.set_xlabel(name)
        ax.grid(alpha=0.3)
    axes[0].set_yticks(range(len(labels)), [f"{s['case']}{' *' if s['boundary'] else ''}" for s in summary])
    axes[0].invert_yaxis()
    for e, c in colours.items():
        axes[1].plot([], [], "o", color=c, label=e)
    axes[1].plot([], [], "o", color="grey", mfc="none", label="fell or stalled")
    axes[1].legend(loc="lower left", fontsize=8)
    fig.suptitle("the same robot in two engines: 20 s from rest, K 9.5, b 0.5 unless given, both tail starts "
                 "(* a gait limit: shown, not held to 5 %)", fontsize=10)
    save(fig, path)


def closed_loop(runs: list[Path], out: Path, workers: int = 1) -> list[dict[str, Any]]:
    """Each run's best genome on its scoring scenarios in both engines (resumable)."""
    from .controller_source import of_run

    jobs = []
    for run_dir in runs:
        source = of_run(run_dir)
        for e in ENGINES:
            settings = dataclasses.replace(source.settings, model=source.settings.model.replace(solver={"engine": e}))
            jobs.append(Job(f"closed:{source.origin}:{e}", _closed_trial,
                            {"genes": list(source.genes), "scenarios": source.config.scenarios(), "settings": settings}))
    results = run_jobs(jobs, out, workers, "engines")
    return [{"run": j.key.split(":")[1], "engine": j.key.split(":")[2], **{k: v for k, v in r.items() if k != "key"}}
            for j, r in zip(jobs, results)]


def _closed_trial(genes: list[float], scenarios, settings) -> dict[str, Any]:
    from tailwalker.evolve.evaluate import score

    s = score(genes, scenarios, settings)
    return {"fitness_m": s.fitness, "status": s.status, "message": s.message}


def study(out: Path, runs: list[Path], workers: int = 1, duration: float = 20.0,
          cases: tuple[WalkCase, ...] = CASES) -> list[dict[str, Any]]:
    """The open-loop table and figure, and the closed-loop table of ``runs``; returns the verdicts."""
    out = Path(out)
    rows, summary = open_loop(out, cases, duration, workers)
    write_rows(rows, out / "engines.csv")
    write_rows(summary, out / "engines_summary.csv")
    figure(rows, summary, out / "engines.png")
    if runs:
        write_rows(closed_loop(runs, out, workers), out / "closed_loop.csv")
    return summary


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--runs", type=Path, nargs="*", default=[], help="evolution runs whose best genomes run in both engines")
    p.add_argument("--duration", type=float, default=20.0, help="length of each open-loop walk [s]")


def main(args: argparse.Namespace) -> int:
    summary = study(args.out, args.runs, args.workers, args.duration)
    held = [s for s in summary if s["held_to_tolerance"]]
    print(f"engines: {sum(s['agrees'] for s in held)}/{len(held)} cases away from the gait's limits agree within "
          f"{TOLERANCE:.0%}; wrote {args.out}")
    return 0
