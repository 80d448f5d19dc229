"""Gaits with more than one cycle: which cycles small perturbations of one open-loop walk reach.

The gait is chaotic and, for some settings, multistable: level ground at f 0.6 Hz walks at
0.143 m/s at 1 ms and at 0.133 m/s at 0.5 ms or with the tail started to the other side
(docs/model.md, "Step size"). One run of such a walk is one of its cycles, not the walk's number.
:func:`cycles` runs a walk three ways that differ by a small perturbation each:

- ``default``: from the default start, at the solver's step;
- ``mirrored``: the tail's first swing to the other side (``tail_direction=-1``), the mirrored start;
- ``half-step``: from the default start at half the solver's step;

and returns each run's steady speed and step length (with the step size the run used, read back
from its summary) and their spread (max - min over the runs that walked). :data:`KEY_WALKS` are the
calibration's walks (studies/calibration.py ``WALKS``) and the level f 0.6 walk of the tests;
``tailwalker study cycles`` runs them on the default robot in Exudyn's minimal variant (or
``--engine mujoco``) and writes their runs, spreads and cycles as CSV, JSON, a markdown table and a
figure (docs/model.md, "Gaits with more than one cycle").
"""
from __future__ import annotations

import argparse
import json
import math
import time
from concurrent.futures import Executor
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable

from tailwalker.model.command import GaitCommand
from tailwalker.model.parameters import ENGINES, ModelParameters
from tailwalker.model.status import OK

from .calibration import DURATION, WALKS
from .jobs import Job, run_jobs
from .tables import write_rows

#: the statistics a run reports, beside its settings
STATS = ("status", "simulated_time_s", "steady_speed_mps", "step_length_m", "lateral_drift_m", "distance_m")
#: the two numbers whose spread tells one cycle from several
SPREAD = ("steady_speed_mps", "step_length_m")
#: speeds that differ by more than this fraction, and by more than :data:`SAME_CYCLE_MPS`, are told
#: apart as different cycles (the gait's own chaos moves a run's speed by about 1 %, docs/model.md
#: "Step size"; a slow walk's few mm/s are within its noise too)
SAME_CYCLE = 0.02
SAME_CYCLE_MPS = 0.003


@dataclass(frozen=True)
class Perturbation:
    """One of the three runs of a walk: which side the tail swings to first, and the step's factor."""

    name: str
    tail_direction: float = 1.0
    step_factor: float = 1.0

    def params(self, params: ModelParameters) -> ModelParameters:
        """``params`` with this run's step size."""
        if self.step_factor == 1.0:
            return params
        return params.replace(solver={"step_size": params.solver.step_size * self.step_factor})


PERTURBATIONS: tuple[Perturbation, ...] = (Perturbation("default"), Perturbation("mirrored", tail_direction=-1.0),
                                           Perturbation("half-step", step_factor=0.5))


@dataclass(frozen=True)
class KeyWalk:
    """A walk the docs quote one number for: its name, slope and constant command."""

    name: str
    slope_deg: float
    command: GaitCommand


def _from_calibration(name: str, label: str) -> KeyWalk:
    w = next(w for w in WALKS if w.name == name)
    return KeyWalk(label, w.slope_deg, GaitCommand(w.frequency, w.stiffness, w.theta0, w.damping))


#: the calibration's cost walks and the tests' level f 0.6 walk (K 9.5, b 0.5 in each)
KEY_WALKS: tuple[KeyWalk, ...] = (
    _from_calibration("flat", "level, f 0.7, theta0 0.06"),
    _from_calibration("up8", "8 deg, f 0.5, theta0 0.10"),
    _from_calibration("up8-low", "8 deg, f 0.5, theta0 0.06 (Table 2's split)"),
    KeyWalk("level, f 0.6, theta0 0.06", 0.0, GaitCommand(0.6, 9.5, 0.06, 0.5)),
)


def one_run(params: ModelParameters, command: GaitCommand, slope_deg: float, duration: float,
            perturbation: Perturbation) -> dict[str, Any]:
    """One of the three runs (a top-level function, so a process pool can run it): its settings,
    the step size and tail side the run recorded, and :data:`STATS`."""
    from tailwalker.model.run import run
    from tailwalker.model.slope import SlopeProfile

    p = perturbation.params(params)
    started = time.perf_counter()
    result = run(p, command.checked(), SlopeProfile.constant(math.radians(slope_deg)), duration,
                 tail_direction=perturbation.tail_direction)
    s = result.summary
    out: dict[str, Any] = {"run": perturbation.name, "tail_direction": perturbation.tail_direction,
                           "step_size": s["parameters"]["solver"]["step_size"], "engine": s["engine"],
                           "variant": s["variant"], "wall_s": time.perf_counter() - started}
    out.update({k: s.get(k) for k in STATS})
    return out


def _finite(x: Any) -> bool:
    return isinstance(x, (int, float)) and math.isfinite(x)


def spread(runs: Iterable[dict[str, Any]], key: str) -> float:
    """max - min of ``key`` over the runs that ended ok with a finite value (NaN for none)."""
    values = [r[key] for r in runs if r.get("status") == OK and _finite(r.get(key))]
    return max(values) - min(values) if values else math.nan


def distinct(values: Iterable[float], same: float = SAME_CYCLE, same_mps: float = SAME_CYCLE_MPS) -> list[float]:
    """The cycles among ``values``: sorted, each value within ``same`` (relative) or ``same_mps``
    of the previous one counted as the same cycle, each cycle given by its mean."""
    groups: list[list[float]] = []
    for v in sorted(v for v in values if _finite(v)):
        if groups and abs(v - groups[-1][-1]) <= max(same * abs(groups[-1][-1]), same_mps):
            groups[-1].append(v)
        else:
            groups.append([v])
    return [sum(g) / len(g) for g in groups]


def cycles(params: ModelParameters, command: GaitCommand, slope_deg: float, duration: float = DURATION,
           executor: Executor | None = None) -> dict[str, Any]:
    """Run one open-loop walk (constant ``command`` on a constant slope) from the default start, the
    mirrored start and at half the step; return the runs (in :data:`PERTURBATIONS` order), the
    spread of each of :data:`SPREAD` and the distinct speeds they reached (``cycles``)."""
    args = [(params, command, slope_deg, duration, p) for p in PERTURBATIONS]
    runs = list(executor.map(one_run, *zip(*args))) if executor is not None else [one_run(*a) for a in args]
    return summarize(runs)


def summarize(runs: list[dict[str, Any]]) -> dict[str, Any]:
    """The three runs of a walk, their spreads and the distinct speeds among those that walked."""
    walked = [r for r in runs if r.get("status") == OK]
    return {"runs": runs, "spread": {k: spread(runs, k) for k in SPREAD},
            "cycles": distinct(r["steady_speed_mps"] for r in walked), "all_walk": len(walked) == len(runs)}


def default_robot() -> ModelParameters:
    """The default robot in Exudyn's minimal variant, as the calibration checks it."""
    return ModelParameters().replace(solver={"variant": "minimal"})


def _cell(r: dict[str, Any]) -> str:
    if r["status"] != OK:
        return f"{r['status']} at {r['simulated_time_s']:.1f} s"
    return f"{r['steady_speed_mps']:.3f} / {r['step_length_m']:.3f}"


def table(found: list[tuple[KeyWalk, dict[str, Any]]], step_ms: float) -> str:
    """The markdown table of :func:`cycles` over the key walks."""
    heads = {"default": f"default start, {step_ms:g} ms", "mirrored": f"mirrored start, {step_ms:g} ms",
             "half-step": f"default start, {step_ms / 2:g} ms"}
    lines = ["| walk (20 s from rest) | " + " | ".join(heads[p.name] for p in PERTURBATIONS)
             + " | spread: speed / step | cycles reached [m/s] |",
             "| --- |" + " --- |" * (len(PERTURBATIONS) + 2)]
    for walk, res in found:
        sp = res["spread"]
        spread_text = (f"{sp['steady_speed_mps']:.3f} / {sp['step_length_m']:.3f}"
                       if _finite(sp["steady_speed_mps"]) else "n/a")
        cyc = ", ".join(f"{v:.3f}" for v in res["cycles"]) or "none"
        if not res["all_walk"]:
            cyc += " (and a fall)"
        lines.append(f"| {walk.name} | " + " | ".join(_cell(r) for r in res["runs"]) + f" | {spread_text} | {cyc} |")
    return "\n".join(lines)


def study(out: Path, duration: float = DURATION, engine: str = "exudyn",
          workers: int = 1) -> list[tuple[KeyWalk, dict[str, Any]]]:
    """Every key walk's three runs (resumable on ``out``, one job per run), and per walk
    :func:`summarize`'s spreads and cycles; writes cycles.csv (one row per run), cycles.json (per
    walk: the runs, spreads and cycles), cycles.md (:func:`table`) and cycles.png (:func:`figure`)."""
    out = Path(out)
    params = default_robot().replace(solver={"engine": engine})
    jobs = [Job(f"{engine}:{w.name}:{p.name}:{duration:g}", one_run,
                {"params": params, "command": w.command, "slope_deg": w.slope_deg, "duration": duration,
                 "perturbation": p}) for w in KEY_WALKS for p in PERTURBATIONS]
    results = run_jobs(jobs, out, workers, "cycles")
    n = len(PERTURBATIONS)
    found = [(w, summarize([{k: v for k, v in r.items() if k != "key"} for r in results[i * n:(i + 1) * n]]))
             for i, w in enumerate(KEY_WALKS)]
    write_rows([{"walk": w.name, "slope_deg": w.slope_deg, **w.command._asdict(), **r}
                for w, res in found for r in res["runs"]], out / "cycles.csv")
    (out / "cycles.json").write_text(json.dumps(
        {"engine": engine, "variant": params.solver.variant, "duration_s": duration,
         "walks": [{"walk": w.name, "slope_deg": w.slope_deg, "command": w.command._asdict(), **res}
                   for w, res in found]}, indent=1, default=float) + "\n")
    (out / "cycles.md").write_text(table(found, params.solver.step_size * 1e3) + "\n")
    figure(found, out / "cycles.png", f"{engine}, {params.solver.variant} variant, {duration:g} s from rest")
    return found


def figure(found: list[tuple[KeyWalk, dict[str, Any]]], path: Path, what: str) -> None:
    """Steady speed and step length of each walk's three runs (one marker per run; open: it fell)."""
    from tailwalker.model.plotting import plt, save

    fig, axes = plt.subplots(1, 2, figsize=(11, 0.5 * len(found) + 1.8), sharey=True, layout="constrained")
    markers = dict(zip((p.name for p in PERTURBATIONS), ("o", "s", "^")))
    for ax, key, name in ((axes[0], "steady_speed_mps", "steady speed [m/s]"),
                          (axes[1], "step_length_m", "step length [m]")):
        for y, (_, res) in enumerate(found):
            for k, r in enumerate(res["runs"]):
                value = r.get(key)
                ax.plot(value if _finite(value) else math.nan, y + 0.15 * (k - 1), markers[r["run"]], color=f"C{k}",
                        mfc=f"C{k}" if r.get("status") == OK else "none")
        ax.set_xlabel(name)
        ax.grid(alpha=0.3)
    axes[0].set_yticks(range(len(found)), [w.name for w, _ in found])
    axes[0].invert_yaxis()
    for k, p in enumerate(PERTURBATIONS):
        axes[1].plot([], [], markers[p.name], color=f"C{k}", label=p.name)
    axes[1].plot([], [], "o", color="grey", mfc="none", label="fell")
    axes[1].legend(loc="lower left", fontsize=8)
    fig.suptitle(f"which cycles a walk reaches: the default start, the mirrored start and half the step ({what})",
                 fontsize=10)
    save(fig, path)


def add_arguments(p: argparse.ArgumentParser) -> None:
    """``tailwalker study cycles``' options beyond ``--out`` and ``--workers``."""
    p.add_argument("--duration", type=float, default=DURATION, help="seconds per walk (default %(default)g)")
    p.add_argument("--engine", choices=ENGINES, default="exudyn", help="physics engine (default %(default)s)")


def main(args: argparse.Namespace) -> int:
    """``tailwalker study cycles``: the key walks' cycles on the default robot."""
    started = time.perf_counter()
    found = study(args.out, args.duration, args.engine, max(1, args.workers))
    several = [w.name for w, res in found if len(res["cycles"]) > 1 or not res["all_walk"]]
    print(f"cycles: {len(several)} of {len(found)} walks reach more than one cycle or fall in a run"
          f"{': ' + ', '.join(several) if several else ''}; {time.perf_counter() - started:.0f} s; wrote {args.out}")
    return 0
