"""``tailwalker study sensitivity``: which open quantity moves which number (Morris screening, or
Sobol indices with ``--method sobol``, studies/sobol.py).

A global screening with Morris elementary effects (SALib, ``pip install -e ".[sensitivity]"``) of
every open quantity of the calibration (studies/calibration.py: ``OPEN_QUANTITIES``, the searched and
the held ones, and the ankle's zero ``ANKLE_ZERO``), each over its bounds, around the default robot
(q and theta0 from the foot, minimal variant). Each of ``--trajectories`` Morris trajectories starts
at a random point of a grid of ``--levels`` levels per quantity and moves one quantity at a time by
levels / (2 (levels - 1)) of its range (2/3 for 4 levels); an elementary effect is the change of an
output per such move, divided by the move, so it is in the output's unit per the quantity's whole
range. mu* (the mean of the effects' absolute values) ranks how much a quantity moves an output,
sigma (their spread) says how much that depends on the rest (nonlinearity or interactions).

The outputs (``--outputs``):

- ``walks``: the calibration's three walks (its ``walk()``, ``WALKS`` and statistics; ``--duration``
  s each, the statistics after the first 5 s): level speed and step (f 0.7 Hz, theta0 0.06), speed
  and step on 8 degrees (f 0.5 Hz, theta0 0.10), Table 2's split walk (8 degrees, theta0 0.06: its
  speed), the level walk's lateral drift (per cent of its distance; 100 when it went less than 5 cm,
  as the calibration's cost reads it) and the size of its heading change (deg), and how many of the
  three walks fall. A walk that falls counts as 0 m/s and 0 m steps; its drift and heading are what
  it did before it fell.
- ``claims``: a controller's claims (``--genome``, by default the hand-made slope reader of
  docs/results.md) with its own trial settings: eq. 15's distance on the paper trial, the steepest
  slope it walks after 5 s of level ground (15 s trials on 6, 8, 10 and 12 degrees, counted upward
  from 6 without a gap; 4 when it walks none of them), the forward progress in scenarios A and B and
  how many of the two it walks through.

The walks run at the calibration search's 2 ms step in Exudyn and at the model's own 1 ms in MuJoCo
(whose loop closures are tuned for it). Every simulation is one job of studies/jobs.py (locally on
``--workers`` processes or on ``--dask ADDRESS``): rerun on its folder, the study redoes nothing that
finished. ``--seed`` seeds the sample and the bootstrap of the confidence intervals.

Writes sensitivity.csv (one row per output and quantity: mu*, its 95 % bootstrap confidence
half-width, mu and sigma, ranked per output), samples.csv (every point of the sample: the
quantities' values and the outputs), sensitivity_plane.png (mu* against sigma, one panel per
output), sensitivity_ranking.png (the quantities ranked by mu*, one panel per output),
sensitivity.md (mu* of every quantity and output as a markdown table, docs/model.md's),
sensitivity.json (the settings and the wall time of each call that simulated) and results.jsonl
(raw, resumable). The sample grows by trajectories: a larger --trajectories with the same seed on
the same folder keeps the first ones and runs only the new.

``--method sobol --samples N`` samples the same box by Saltelli's scheme instead (N (D + 2) robots
for the D quantities) and writes S1 and ST with their 95 % half-widths in place of mu* and sigma
(sensitivity.csv, sensitivity.md, sensitivity_ranking.png; no plane figure); a larger N with the
same seed keeps the first N's points.
"""
from __future__ import annotations

import argparse
import dataclasses
import hashlib
import json
import math
import time
from concurrent.futures import Executor
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from tailwalker.model.arguments import add_engine_option
from tailwalker.model.parameters import ENGINES
from tailwalker.model.plotting import save
from tailwalker.model.status import OK

from .calibration import ANKLE_ZERO, DURATION, OPEN_QUANTITIES, SEARCH_STEP, WALKS, OpenQuantity, candidate, walk
from .jobs import Job, load_results, run_jobs
from .sensitivity_outputs import (GROUP_COLOURS, Output, grid, group_legend, outputs_of, problem, quantity_table,
                                  short)
from .tables import write_rows

#: every quantity the screening moves, in the order of the sample's columns
QUANTITIES: tuple[OpenQuantity, ...] = OPEN_QUANTITIES + (ANKLE_ZERO,)
#: the hand-made slope reader of docs/results.md (the claims' default controller)
READER = Path(__file__).resolve().parent.parent / "docs/figures/results/calibrated-foot/slope-reader/genome.json"
SLOPE_SCAN = (6.0, 8.0, 10.0, 12.0)  #: deg, the slopes walked after level ground
SETTLE = 5.0  #: s of level ground before the scan's slope
SCAN_DURATION = 15.0  #: s per slope trial
OUTPUT_SETS = ("walks", "claims", "both")
METHODS = ("morris", "sobol")  #: Morris screening here, Sobol indices in studies/sobol.py


def sample(quantities: Sequence[OpenQuantity], trajectories: int, levels: int, seed: int) -> np.ndarray:
    """The Morris sample in unit coordinates: ``trajectories`` x (quantities + 1) points, drawn from ``seed``."""
    from SALib.sample import morris

    return morris.sample(problem(quantities), trajectories, num_levels=levels, seed=seed)


def values(quantities: Sequence[OpenQuantity], u: Sequence[float]) -> dict[str, float]:
    """The physical values (``group.name`` -> value) of one point in unit coordinates."""
    return {q.key: q.value(float(x)) for q, x in zip(quantities, u)}


def defaults() -> dict[str, float]:
    """The default robot's value of every quantity of :data:`QUANTITIES`."""
    from tailwalker.model.parameters import ModelParameters

    p = ModelParameters()
    return {q.key: float(getattr(getattr(p, q.group), q.name)) for q in QUANTITIES}


def _key(*parts: Any) -> str:
    return hashlib.sha256(json.dumps(parts, sort_keys=True, default=str).encode()).hexdigest()[:20]


# --- the walks ---------------------------------------------------------------------------------

def walk_overrides(point: Mapping[str, float], engine: str) -> dict[str, dict[str, Any]]:
    """The robot of one point as the walks run it: the default robot (q from the foot) with the
    point's values, in ``engine`` (Exudyn at the search's 2 ms step, MuJoCo at its own 1 ms)."""
    groups = candidate({**defaults(), **point}, reading="foot")
    groups["solver"] = {**groups.get("solver", {}), "engine": engine,
                        **({"step_size": SEARCH_STEP} if engine == "exudyn" else {})}
    return groups


def walk_jobs(point: Mapping[str, float], engine: str, duration: float) -> list[Job]:
    """The calibration's walks of one point, one job each (the function is looked up here, so a test
    may stand in for it)."""
    overrides = walk_overrides(point, engine)
    specs = [dataclasses.asdict(dataclasses.replace(w, duration=duration)) for w in WALKS]
    return [Job(_key("walk", overrides, s), walk, {"overrides": overrides, "walk_spec": s}) for s in specs]


def _num(x: Any) -> float | None:
    return float(x) if isinstance(x, (int, float)) and math.isfinite(x) else None


def _gait(s: Mapping[str, Any], key: str) -> float:
    """A walk's speed or step: 0 when it fell, failed or has no steady value."""
    v = _num(s.get(key))
    return v if s.get("status") == OK and v is not None else 0.0


def walk_outputs(stats: Mapping[str, Mapping[str, Any]]) -> dict[str, float]:
    """The walks' outputs of one point from its walks' statistics (by walk name)."""
    flat, up8, low = stats["flat"], stats["up8"], stats["up8-low"]
    d, lateral, h = _num(flat.get("distance_m")), _num(flat.get("lateral_drift_m")), _num(flat.get("heading_change_rad"))
    drift = 100.0 * abs(lateral or 0.0) / d if d and d > 0.05 else 100.0  # as the calibration's cost reads it
    return {"flat_speed": _gait(flat, "steady_speed_mps"), "flat_step": _gait(flat, "step_length_m"),
            "up8_speed": _gait(up8, "steady_speed_mps"), "up8_step": _gait(up8, "step_length_m"),
            "split_speed": _gait(low, "steady_speed_mps"), "drift": drift,
            "heading": abs(math.degrees(h)) if h is not None else 0.0,
            "falls": float(sum(stats[w.name].get("status") != OK for w in WALKS))}


# --- the claims --------------------------------------------------------------------------------

def claim_trials(scale: float = 1.0) -> list[dict[str, Any]]:
    """The claims' trials: the paper trial, the slope scan after level ground, scenarios A and B
    (``scale`` shortens every trial, for tests only)."""
    trials = [{"kind": "scenario", "spec": "paper"}]
    trials += [{"kind": "slope", "slope_deg": s, "duration": SCAN_DURATION * scale, "settle": SETTLE * scale}
               for s in SLOPE_SCAN]
    trials += [{"kind": "scenario", "spec": spec} for spec in ("scenario-a", "scenario-b")]
    if scale != 1.0:
        for t in trials:
            if t["kind"] == "scenario":
                t["duration"] = _scenario_duration(t["spec"]) * scale
    return trials


def _scenario_duration(spec: str) -> float:
    from tailwalker.model.scenarios import get_scenario

    return get_scenario(spec).duration


def claim_trial(genes: list[float], settings: Any, trial: dict[str, Any]) -> dict[str, Any]:
    """One trial of the claims: how it ended, eq. 15's distance and the forward progress (and, on
    the slope scan, whether the slope was walked)."""
    if trial["kind"] == "slope":
        from .slopes import slope_trial, walked

        r = slope_trial(genes, settings, "slope-range", trial["slope_deg"], trial["duration"], trial["settle"])
        return {**r, "walks": walked(r)}
    from tailwalker.model.scenarios import get_scenario
    from tailwalker.trial.trial import run_trial
    from tailwalker.trial.walking import Progress

    from .scenarios import walked_through

    scenario = get_scenario(trial["spec"])
    if trial.get("duration"):
        scenario = scenario.with_duration(trial["duration"])
    r = run_trial(genes, scenario, settings)
    row = {"status": r.status, "fitness_m": r.fitness, "forward_m": Progress.of(r.series).forward,
           "time_s": float(r.series["t"][-1])}
    return {**row, "walks": walked_through(row)}


def claim_controller(genome: Path) -> tuple[tuple[float, ...], Any]:
    """The claims' controller: a genome file's genes and the trial settings it records (else the
    paper's)."""
    from tailwalker.evolve.config import load_config
    from tailwalker.evolve.replay import read_genome_file

    genes, cfg, _ = read_genome_file(Path(genome))
    return genes, (cfg or load_config(None)).settings


def claim_settings(base: Any, point: Mapping[str, float], engine: str) -> Any:
    """The controller's trial settings with the robot of one point, in ``engine``."""
    groups: dict[str, dict[str, Any]] = {}
    for key, value in {**defaults(), **point}.items():
        group, name = key.split(".")
        groups.setdefault(group, {})[name] = float(value)
    groups["solver"] = {"engine": engine}
    return dataclasses.replace(base, model=base.model.replace(**groups))


def claim_jobs(genes: Sequence[float], base: Any, point: Mapping[str, float], engine: str, scale: float) -> list[Job]:
    """The claims' trials of one point, one job each."""
    settings = claim_settings(base, point, engine)
    return [Job(_key("claim", list(genes), dataclasses.asdict(settings.model), repr(settings.controller_settings),
                     settings.communication_step, t), claim_trial,
                {"genes": list(genes), "settings": settings, "trial": t}) for t in claim_trials(scale)]


def claim_outputs(rows: Sequence[Mapping[str, Any]], scale: float = 1.0) -> dict[str, float]:
    """The claims' outputs of one point from its trials' rows, in :func:`claim_trials` order."""
    trials = claim_trials(scale)
    by = list(zip(trials, rows))
    paper = next(r for t, r in by if t.get("spec") == "paper")
    steepest = SLOPE_SCAN[0] - (SLOPE_SCAN[1] - SLOPE_SCAN[0])
    for t, r in by:
        if t["kind"] == "slope":
            if not r.get("walks"):
                break
            steepest = t["slope_deg"]
    a, b = (next(r for t, r in by if t.get("spec") == s) for s in ("scenario-a", "scenario-b"))
    return {"paper_distance": _num(paper.get("fitness_m")) or 0.0, "steepest_slope": steepest,
            "scenario_a": _num(a.get("forward_m")) or 0.0, "scenario_b": _num(b.get("forward_m")) or 0.0,
            "scenarios_walked": float(bool(a.get("walks")) + bool(b.get("walks")))}


# --- the analysis --------------------------------------------------------------------------------

def analyse(quantities: Sequence[OpenQuantity], x: np.ndarray, y: np.ndarray, levels: int, seed: int) -> dict[str, np.ndarray]:
    """SALib's Morris analysis of one output: mu, mu*, its confidence half-width and sigma per quantity."""
    from SALib.analyze import morris

    r = morris.analyze(problem(quantities), x, np.asarray(y, dtype=float), num_resamples=1000, conf_level=0.95,
                       num_levels=levels, seed=seed)
    return {k: np.asarray(r[k], dtype=float) for k in ("mu", "mu_star", "mu_star_conf", "sigma")}


def ranking(quantities: Sequence[OpenQuantity], x: np.ndarray, table: Mapping[str, Sequence[float]],
            outputs: Sequence[Output], levels: int, seed: int) -> list[dict[str, Any]]:
    """sensitivity.csv's rows: per output, every quantity ranked by mu* (largest first)."""
    rows = []
    for o in outputs:
        r = analyse(quantities, x, table[o.name], levels, seed)
        order = np.argsort(-r["mu_star"], kind="stable")
        for rank, i in enumerate(order, 1):
            q = quantities[i]
            rows.append({"output": o.name, "unit": o.unit, "rank": rank, "quantity": q.key, "low": q.low, "high": q.high,
                         "mu_star": float(r["mu_star"][i]), "mu_star_conf": float(r["mu_star_conf"][i]),
                         "mu": float(r["mu"][i]), "sigma": float(r["sigma"][i])})
    return rows


def _number(x: float) -> str:
    """A mu* as the tables print it: three decimals below 1, two below 10, one below 100, else none."""
    a = abs(x)
    return f"{x:.3f}" if a < 1 else f"{x:.2f}" if a < 10 else f"{x:.1f}" if a < 100 else f"{x:.0f}"


def markdown(rows: Sequence[Mapping[str, Any]], quantities: Sequence[OpenQuantity], outputs: Sequence[Output]) -> str:
    """sensitivity.md's tables: one row per quantity (with its bounds), one column per output, mu* in
    the output's unit, each output's three largest in bold; then per output its three largest with
    the 95 % confidence half-width and mu (its sign: which way the quantity moves the output)."""
    lines = quantity_table(rows, quantities, outputs, lambda o: f"{o.name} [{o.unit}]",
                           lambda r: _number(float(r["mu_star"])))
    named = {q.key: short(q) for q in quantities}
    lines += ["", "| output | first: mu* +- 95 % (mu) | second | third | sigma / mu* of the first |",
              "| --- | --- | --- | --- | --- |"]
    for o in outputs:
        top = sorted((r for r in rows if r["output"] == o.name), key=lambda r: int(r["rank"]))[:3]
        cells = [f"{named[r['quantity']]} {_number(float(r['mu_star']))} +- {_number(float(r['mu_star_conf']))} "
                 f"({'+' if float(r['mu']) >= 0 else ''}{_number(float(r['mu']))})" for r in top]
        ratio = float(top[0]["sigma"]) / float(top[0]["mu_star"]) if float(top[0]["mu_star"]) > 0 else math.nan
        lines.append(f"| {o.name} [{o.unit}] | " + " | ".join(cells) + f" | {ratio:.2f} |")
    return "\n".join(lines) + "\n"


# --- the figures ---------------------------------------------------------------------------------

def _title(fig, what: str, info: Mapping[str, Any]) -> None:
    fall = "; in the walks one that falls counts as 0 m/s and 0 m" if info["outputs"] != "claims" else ""
    fall += f"; the claims of {info['genome']}" if info.get("genome") else ""
    fig.suptitle(f"{what}\nMorris screening in {info['engine']}: {info['trajectories']} trajectories x "
                 f"{info['points_per_trajectory']} points, {info['levels']} levels, seed {info['seed']}\n"
                 f"mu*: the mean |change of the output| per the quantity's whole range{fall}", fontsize=10)


def plane_figure(rows: list[dict[str, Any]], outputs: Sequence[Output], quantities: Sequence[OpenQuantity],
                 info: Mapping[str, Any], path: Path) -> None:
    """mu* against sigma, one panel per output; the three largest mu* named."""
    by_key = {q.key: q for q in quantities}
    fig, axes = grid(len(outputs), 4 if len(outputs) > 9 else 3, 4.3, 3.5)
    for ax, o in zip(axes, outputs):
        mine = [r for r in rows if r["output"] == o.name]
        mu = np.array([r["mu_star"] for r in mine])
        sg = np.array([r["sigma"] for r in mine])
        conf = np.array([r["mu_star_conf"] for r in mine])
        top = max(float((mu + conf).max()), float(sg.max()), 1e-12) * 1.08
        ax.plot([0, top], [0, top], ls="--", color="0.6", lw=0.8)
        ax.text(top * 0.97, top * 0.97, "sigma = mu*", ha="right", va="top", fontsize=7, color="0.45")
        for r in mine:
            q = by_key[r["quantity"]]
            ax.errorbar(r["mu_star"], r["sigma"], xerr=r["mu_star_conf"], fmt="o", ms=5, lw=0.7,
                        color=GROUP_COLOURS[q.group], ecolor=GROUP_COLOURS[q.group], alpha=0.85)
        named = [r for r in mine[:3] if r["mu_star"] > 0]
        placed: list[tuple[float, float]] = []
        for r in named:  # the three largest mu*: their rank beside the point, their names in the corner
            near = sum(abs(r["mu_star"] - a) < 0.03 * top and abs(r["sigma"] - b) < 0.03 * top for a, b in placed)
            ax.annotate(str(r["rank"]), (r["mu_star"], r["sigma"]), textcoords="offset points",
                        xytext=(3 + 8 * near, 3), fontsize=8, fontweight="bold")  # side by side where points meet
            placed.append((r["mu_star"], r["sigma"]))
        if named:
            ax.text(0.98, 0.03, "\n".join(f"{r['rank']} {short(by_key[r['quantity']])}" for r in named),
                    transform=ax.transAxes, ha="right", va="bottom", fontsize=7.5,
                    bbox={"facecolor": "white", "edgecolor": "0.8", "alpha": 0.9})
        ax.set_xlim(0, top)
        ax.set_ylim(0, top)
        ax.set_xlabel(f"mu* [{o.unit}]", fontsize=8)
        ax.set_ylabel(f"sigma [{o.unit}]", fontsize=8)
        ax.set_title(o.label, fontsize=9)
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3)
    _title(fig, "which open quantity moves which number: mu* (how much) against sigma (how much it depends "
                "on the rest; above the dashed line: mostly nonlinear or interacting)", info)
    group_legend(fig)
    save(fig, path)


def ranking_figure(rows: list[dict[str, Any]], outputs: Sequence[Output], quantities: Sequence[OpenQuantity],
                   info: Mapping[str, Any], path: Path) -> None:
    """The quantities ranked by mu* with its 95 % confidence interval, one panel per output."""
    by_key = {q.key: q for q in quantities}
    fig, axes = grid(len(outputs), 4 if len(outputs) > 9 else 3, 4.3, 0.2 * len(quantities) + 1.3)
    for ax, o in zip(axes, outputs):
        mine = [r for r in rows if r["output"] == o.name]
        y = np.arange(len(mine))
        ax.barh(y, [r["mu_star"] for r in mine], xerr=[r["mu_star_conf"] for r in mine],
                color=[GROUP_COLOURS[by_key[r["quantity"]].group] for r in mine], error_kw={"lw": 0.8, "capsize": 2})
        ax.set_yticks(y, [short(by_key[r["quantity"]]) for r in mine], fontsize=7.5)
        ax.invert_yaxis()
        ax.set_xlim(left=0)
        ax.set_xlabel(f"mu* [{o.unit}] (whisker: 95 % confidence)", fontsize=8)
        ax.set_title(o.label, fontsize=9)
        ax.tick_params(axis="x", labelsize=7)
        ax.grid(alpha=0.3, axis="x")
    _title(fig, "which open quantity moves which number, ranked by mu*", info)
    group_legend(fig)
    save(fig, path)


# --- the study -----------------------------------------------------------------------------------

def _earlier_runs(path: Path, info: Mapping[str, Any]) -> list[dict[str, Any]]:
    """The runs an earlier sensitivity.json of the same screening records (the same settings, but
    for the sample's size: a larger sample reuses a smaller one's)."""
    try:
        old = json.loads(path.read_text())
    except (OSError, ValueError):
        return []
    old.setdefault("method", "morris")  # folders written before Sobol was an option
    grows = ("runs", "trajectories", "samples", "points", "simulations")
    same = all(old.get(k) == v for k, v in info.items() if k not in grows)
    return list(old.get("runs", [])) if same else []


def _design(method: str, quantities: Sequence[OpenQuantity], trajectories: int, levels: int, samples: int,
            seed: int) -> tuple[np.ndarray, int, dict[str, Any]]:
    """The sample of ``method`` in unit coordinates, its points per group (a Morris trajectory, a
    Sobol base point) and what sensitivity.json records of its size."""
    if method == "sobol":
        from . import sobol

        per = sobol.points_per_sample(quantities)
        return sobol.sample(quantities, samples, seed), per, {"samples": samples, "points_per_sample": per}
    per = len(quantities) + 1
    return (sample(quantities, trajectories, levels, seed), per,
            {"trajectories": trajectories, "points_per_trajectory": per, "levels": levels})


def _write_analysis(out: Path, method: str, quantities: Sequence[OpenQuantity], x: np.ndarray,
                    table: Mapping[str, Sequence[float]], outputs: Sequence[Output], levels: int,
                    info: Mapping[str, Any]) -> list[dict[str, Any]]:
    """Analyse every output by ``method`` and write sensitivity.csv, sensitivity.md and the figures
    (Sobol: the ranking only; Morris: the ranking and the mu*-sigma plane); returns the csv's rows."""
    seed = int(info["seed"])
    if method == "sobol":
        from . import sobol

        rows = sobol.ranking(quantities, table, outputs, seed)
        (out / "sensitivity.md").write_text(sobol.markdown(rows, quantities, outputs))
        sobol.ranking_figure(rows, outputs, quantities, info, out / "sensitivity_ranking.png")
    else:
        rows = ranking(quantities, x, table, outputs, levels, seed)
        (out / "sensitivity.md").write_text(markdown(rows, quantities, outputs))
        plane_figure(rows, outputs, quantities, info, out / "sensitivity_plane.png")
        ranking_figure(rows, outputs, quantities, info, out / "sensitivity_ranking.png")
    write_rows(rows, out / "sensitivity.csv")
    return rows


def study(out: Path, trajectories: int = 10, levels: int = 4, seed: int = 1, engine: str = "exudyn",
          which: str = "both", duration: float = DURATION, workers: int = 1, executor: Executor | None = None,
          genome: Path = READER, quantities: Sequence[OpenQuantity] = QUANTITIES, claim_scale: float = 1.0,
          say: Callable[[str], None] | None = None, method: str = "morris", samples: int = 16) -> list[dict[str, Any]]:
    """Sample (Morris: ``trajectories`` on ``levels``; Sobol: ``samples`` base points), simulate
    (resumable), analyse and write every output; returns sensitivity.csv's rows. ``quantities`` and
    ``claim_scale`` (shorter claim trials) are for tests."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    started = time.perf_counter()
    outputs = outputs_of(which)
    x, per_group, size = _design(method, quantities, trajectories, levels, samples, seed)
    points = [values(quantities, u) for u in x]
    per_point: list[tuple[list[Job], list[Job]]] = []
    genes, base = claim_controller(genome) if which in ("claims", "both") else (None, None)
    for p in points:
        wj = walk_jobs(p, engine, duration) if which in ("walks", "both") else []
        cj = claim_jobs(genes, base, p, engine, claim_scale) if genes is not None else []
        per_point.append((wj, cj))
    unique = list({j.key: j for wj, cj in per_point for j in wj + cj}.values())  # a point two groups share runs once
    done = set(load_results(out))
    results = {r["key"]: r for r in run_jobs(unique, out, workers, label="sensitivity", progress=say, executor=executor)}
    table: dict[str, list[float]] = {o.name: [] for o in outputs}
    samples_rows = []
    group = "base_point" if method == "sobol" else "trajectory"
    for i, (p, (wj, cj)) in enumerate(zip(points, per_point)):
        got: dict[str, float] = {}
        if wj:
            got.update(walk_outputs({w.name: results[j.key] for w, j in zip(WALKS, wj)}))
        if cj:
            got.update(claim_outputs([results[j.key] for j in cj], claim_scale))
        for o in outputs:
            table[o.name].append(got[o.name])
        samples_rows.append({"point": i, group: i // per_group, **p, **{o.name: got[o.name] for o in outputs}})
    info = {"method": method, **size, "seed": seed,
            "engine": engine, "outputs": which, "walk_duration_s": duration if which != "claims" else None,
            "genome": f"{Path(genome).resolve().parent.name}/{Path(genome).name}" if genes is not None else None, "quantities": [q.key for q in quantities],
            "points": len(points), "simulations": len(unique)}
    # each call on the folder that simulated: how many simulations it ran and how long it took
    earlier = _earlier_runs(out / "sensitivity.json", info)
    ran = len([j for j in unique if j.key not in done])
    info["runs"] = earlier + ([{**{k: size[k] for k in ("trajectories", "samples") if k in size},
                                "simulations_run": ran, "wall_time_s": round(time.perf_counter() - started, 1)}]
                              if ran or not earlier else [])
    write_rows(samples_rows, out / "samples.csv")
    rows = _write_analysis(out, method, quantities, x, table, outputs, levels, info)
    (out / "sensitivity.json").write_text(json.dumps(info, indent=2) + "\n")
    return rows


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The screening's options: its method and size, seed, engine, outputs and where the simulations run."""
    p.add_argument("--method", choices=METHODS, default="morris",
                   help="morris: elementary effects (mu*, sigma); sobol: variance shares (S1, ST), at many times "
                        "the robots")
    p.add_argument("--trajectories", type=int, default=10,
                   help=f"Morris trajectories r (each {len(QUANTITIES) + 1} points: its start and one move per quantity)")
    p.add_argument("--levels", type=int, default=4, help="Morris grid levels per quantity (even, at least 2)")
    p.add_argument("--samples", type=int, default=16,
                   help=f"Sobol base points N, a power of 2 ({len(QUANTITIES) + 2} robots each: A, B and one cross "
                        "point per quantity)")
    p.add_argument("--seed", type=int, default=1, help="seed of the sample and of the confidence bootstrap")
    add_engine_option(p, "exudyn; mujoco is about 8 times faster")
    p.add_argument("--outputs", choices=OUTPUT_SETS, default="both",
                   help="the calibration's walks, the controller's claims, or both")
    p.add_argument("--duration", type=float, default=DURATION,
                   help="seconds per calibration walk (more than 5: the statistics skip the first 5 s)")
    p.add_argument("--genome", type=Path, default=READER,
                   help="the controller of the claims, with the trial settings it records "
                        "(default: the hand-made slope reader, docs/results.md)")
    p.add_argument("--dask", metavar="ADDRESS", help="run the simulations on the Dask scheduler at ADDRESS "
                   "(its workers need tailwalker installed) instead of --workers local processes")


def check(args: argparse.Namespace) -> None:
    """Every option, before any simulation: a bad one is a one-line ValueError naming it."""
    if args.trajectories < 2:
        raise ValueError(f"--trajectories {args.trajectories}: expected at least 2")
    if args.method == "sobol" and not (args.samples >= 2 and args.samples & (args.samples - 1) == 0):
        raise ValueError(f"--samples {args.samples}: expected a power of 2, at least 2")
    if args.levels < 2 or args.levels % 2:
        raise ValueError(f"--levels {args.levels}: expected an even number, at least 2")
    if not (math.isfinite(args.duration) and args.duration > 5.0):
        raise ValueError(f"--duration {args.duration}: expected more than 5 s (the statistics skip the first 5 s)")
    if args.workers < 1:
        raise ValueError(f"--workers {args.workers}: expected at least 1")
    if (args.engine or "exudyn") not in ENGINES:
        raise ValueError(f"--engine {args.engine}: expected one of {', '.join(ENGINES)}")
    if args.outputs in ("claims", "both") and not Path(args.genome).is_file():
        raise ValueError(f"--genome {args.genome}: no such file")
    try:
        import SALib  # noqa: F401
    except ImportError:
        raise ValueError("the sensitivity study needs SALib: pip install 'tailwalker[sensitivity]'") from None


def main(args: argparse.Namespace) -> int:
    """Check the options, run the screening (locally or on Dask) and name the top quantity per output."""
    check(args)
    from .calibrate import _dask_client

    client = _dask_client(args.dask) if args.dask else None
    try:
        rows = study(args.out, args.trajectories, args.levels, args.seed, args.engine or "exudyn", args.outputs,
                     args.duration, args.workers, client.get_executor() if client else None, args.genome,
                     method=args.method, samples=args.samples)
    finally:
        if client is not None:
            client.close()
    for r in rows:
        if r["rank"] == 1:
            how = (f"ST {r['ST']:.2f}, S1 {r['S1']:.2f}" if args.method == "sobol"
                   else f"mu* {r['mu_star']:.3g} {r['unit']}")
            print(f"sensitivity: {r['output']}: {r['quantity']} first, {how}")
    plane = "" if args.method == "sobol" else " sensitivity_plane.png,"
    print(f"sensitivity: wrote {args.out / 'sensitivity.csv'}, samples.csv,{plane} "
          "sensitivity_ranking.png, sensitivity.md, sensitivity.json")
    return 0
