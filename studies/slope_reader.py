"""``slope-reader``: a hand-made network of the paper's architecture whose theta0 follows the slope.

Not evolved: the input neuron, both hidden neurons and output 3 are fitted (least squares, from
several seeded starts) so that the network's steady theta0 follows the schedule
``theta0 = --level + --per-degree * slope`` (clipped to the config's theta0 range) over --from to
--to degrees; the hidden neurons are fast (--tau, default the bottom of the paper's range) and do not
feed each other, so theta0 answers a slope change within a few tenths of a second. f, K and b are
constants, set by their output biases alone. Every value lies inside the paper's gene ranges, so the
result is a genome like any evolved one: it shows what the genome space holds, and runs through
every post-evaluation with ``--genome``.

Writes ``genome.json`` (the genes, the network's physical values under ``design``, the config it is
read with), ``schedule.csv`` (per slope: the schedule and the steady theta0 of the network, run
through the reference controller) and ``schedule.png``. The defaults are the schedule the
default robot's parameter ranges measured (docs/results.md).
"""
from __future__ import annotations

import argparse
import json
import math
from pathlib import Path
from typing import Any, Sequence

import numpy as np
from scipy.optimize import least_squares
from scipy.special import expit, logit

from tailwalker.controller.genome import GENE_INDEX, GENES, KIND_RANGES
from tailwalker.controller.interface import ControllerSettings
from tailwalker.controller.reference import ReferenceController
from tailwalker.evolve.config import EvolutionConfig
from tailwalker.evolve.loading import load_run_config
from tailwalker.model.plotting import finish, plt

from .tables import write_rows

#: the network values the fit sets (every other weight is 0)
FITTED = ("g", "theta_I", "w_I_h1", "w_I_h2", "theta_h1", "theta_h2", "w_h1_o3", "w_h2_o3", "theta_o3")
#: output biases are kept inside +-BIAS_LIMIT (the gene range's +-4): a constant output reaches its
#: range to within sigma(-4) = 1.8 %
BIAS_LIMIT = 4.0
#: seconds the reference controller runs on each slope before its theta0 is read (50 time constants
#: at the default tau)
SETTLE_S = 5.0


def steady_theta0(p: Sequence[float], x: np.ndarray, low: float, high: float) -> np.ndarray:
    """The network's steady theta0 for the slope input ``x`` (in the controller's unit) with the
    fitted values ``p`` (:data:`FITTED` order): with no hidden-to-hidden weights, y_i = I_i."""
    g, th_i, w1, w2, th1, th2, wo1, wo2, th_o = p
    s_in = expit(g * x + th_i)
    o3 = wo1 * expit(w1 * s_in + th1) + wo2 * expit(w2 * s_in + th2)
    return low + (high - low) * expit(o3 + th_o)


def _bounds() -> tuple[list[float], list[float]]:
    """The paper's gene ranges of the fitted values."""
    kinds = [GENES[GENE_INDEX[name]].kind for name in FITTED]
    return [KIND_RANGES[k][0] for k in kinds], [KIND_RANGES[k][1] for k in kinds]


def fit(slopes: np.ndarray, target: np.ndarray, low: float, high: float, seed: int = 0,
        starts: int = 40) -> np.ndarray:
    """The fitted values (:data:`FITTED` order) with the least squared error of the best of
    ``starts`` seeded least-squares runs."""
    lo, hi = _bounds()
    rng = np.random.default_rng(seed)
    best = None
    for _ in range(starts):
        r = least_squares(lambda p: steady_theta0(p, slopes, low, high) - target, rng.uniform(lo, hi),
                          bounds=(lo, hi))
        if best is None or r.cost < best.cost:
            best = r
    return best.x


def constant_bias(name: str, value: float, span: tuple[float, float]) -> float:
    """The output bias that holds output ``name`` at ``value`` with no weight into it; a clear error
    when the value lies outside what the bias can reach in ``span``."""
    low, high = span
    u = (value - low) / (high - low)
    reach = float(expit(-BIAS_LIMIT))
    if not reach <= u <= 1.0 - reach:
        raise ValueError(f"{name} = {value:g}: expected a value the output reaches within its range "
                         f"[{low:g}, {high:g}], i.e. {low + reach * (high - low):.4g} to "
                         f"{high - reach * (high - low):.4g}")
    return float(logit(u))


def design(cfg: EvolutionConfig, level: float, per_degree: float, f: float, K: float, b: float,
           tau: float, slope_range_deg: tuple[float, float], seed: int = 0, starts: int = 40) -> dict[str, Any]:
    """The slope reader for ``cfg``'s ranges and slope unit: its genes, the physical values and the
    schedule it was fitted to (``starts`` seeded least-squares runs, the best kept)."""
    cs = cfg.settings.controller_settings
    low, high = cfg.ranges.theta0
    degrees = np.arange(slope_range_deg[0], slope_range_deg[1] + 0.25, 0.5)
    target = np.clip(level + per_degree * degrees, low, high)
    x = np.radians(degrees) * cs.slope_scale
    p = fit(x, target, low, high, seed, starts)
    values = {gene.name: 0.0 for gene in GENES}
    values.update({name: float(v) for name, v in zip(FITTED, p)})
    values["tau_1"] = values["tau_2"] = tau
    values["theta_o1"] = constant_bias("f", f, cfg.ranges.f)
    values["theta_o2"] = constant_bias("K", K, cfg.ranges.K)
    values["theta_o4"] = constant_bias("b", b, cfg.ranges.b)
    genes = []
    for gene in GENES:
        v = gene.encode(values[gene.name], cfg.tau_map)
        if not -1e-9 <= v <= 1.0 + 1e-9:
            raise ValueError(f"{gene.name} = {values[gene.name]:g}: expected a value in the paper's range "
                             f"[{gene.low:g}, {gene.high:g}]")
        genes.append(min(1.0, max(0.0, v)))
    return {"genes": genes, "values": values, "degrees": degrees, "target": target}


def settled_theta0(genes: Sequence[float], cs: ControllerSettings, slope_deg: float) -> float:
    """theta0 of the reference controller after :data:`SETTLE_S` on a constant slope, from rest."""
    c = ReferenceController(cs)
    c.reset(genes)
    out = None
    for _ in range(int(round(SETTLE_S / 0.01))):
        out = c.step(math.radians(slope_deg), 0.01)
    return float(out.theta0)


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The slope reader's schedule, constants and config."""
    p.add_argument("--config", type=Path, help="evolution config (TOML) whose ranges and slope unit the network "
                                               "is made for (default: the paper's)")
    p.add_argument("--level", type=float, default=0.05, help="theta0 on level ground [rad]")
    p.add_argument("--per-degree", type=float, default=0.0125, help="theta0 per degree of slope [rad/deg]")
    p.add_argument("--from", dest="lo", type=float, default=-6.0, help="lowest slope of the fit [deg]")
    p.add_argument("--to", dest="hi", type=float, default=14.0, help="highest slope of the fit [deg]")
    p.add_argument("--f", type=float, default=0.69, help="constant tail frequency [Hz]")
    p.add_argument("--K", type=float, default=9.5, help="constant ankle stiffness [N m/rad]")
    p.add_argument("--b", type=float, default=0.5, help="constant ankle damping [N m s/rad]")
    p.add_argument("--tau", type=float, default=KIND_RANGES["time_constant"][0],
                   help="time constant of both hidden neurons [s]")
    p.add_argument("--seed", type=int, default=0, help="seed of the fit's starting points")


def main(args: argparse.Namespace) -> int:
    """Fit the reader, check it through the reference controller, write its genome, table and figure."""
    for flag, value in (("--level", args.level), ("--per-degree", args.per_degree), ("--from", args.lo),
                        ("--to", args.hi), ("--f", args.f), ("--K", args.K), ("--b", args.b), ("--tau", args.tau)):
        if not math.isfinite(value):
            raise SystemExit(f"{flag} {value}: expected a finite number")
    if not args.lo < args.hi:
        raise SystemExit(f"--from {args.lo:g} --to {args.hi:g}: expected the lowest slope below the highest")
    cfg = load_run_config(args.config)
    made = design(cfg, args.level, args.per_degree, args.f, args.K, args.b, args.tau, (args.lo, args.hi), args.seed)
    cs = cfg.settings.controller_settings
    rows = [{"slope_deg": float(d), "schedule_theta0": float(t),
             "reader_theta0": settled_theta0(made["genes"], cs, float(d))}
            for d, t in zip(made["degrees"], made["target"])]
    worst = max(abs(r["reader_theta0"] - r["schedule_theta0"]) for r in rows)
    args.out.mkdir(parents=True, exist_ok=True)
    note = (f"A hand-made slope reader (not evolved; tailwalker study slope-reader): steady theta0 fitted to "
            f"{args.level:g} + {args.per_degree:g} rad per degree of slope over {args.lo:g} to {args.hi:g} deg "
            f"(largest miss {worst:.4f} rad), hidden tau {args.tau:g} s, f {args.f:g} Hz, K {args.K:g}, b {args.b:g}.")
    (args.out / "genome.json").write_text(json.dumps(
        {"genes": made["genes"], "note": note, "design": made["values"], "config": cfg.to_dict()}, indent=1) + "\n")
    write_rows(rows, args.out / "schedule.csv")
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    ax.plot([r["slope_deg"] for r in rows], [r["schedule_theta0"] for r in rows], "k--", label="schedule")
    ax.plot([r["slope_deg"] for r in rows], [r["reader_theta0"] for r in rows], "o-", ms=3,
            label=f"network, after {SETTLE_S:g} s on the slope")
    ax.set_xlabel("slope [deg]")
    ax.set_ylabel("theta0 [rad]")
    ax.grid(alpha=0.3)
    ax.legend()
    finish(fig, args.out / "schedule.png", f"hand-made slope reader: largest miss {worst:.4f} rad")
    print(f"slope-reader: theta0 {rows[0]['reader_theta0']:.3f} rad at {args.lo:g} deg to "
          f"{rows[-1]['reader_theta0']:.3f} at {args.hi:g}; largest miss from the schedule {worst:.4f} rad; "
          f"wrote {args.out}")
    return 0
