"""``tailwalker study calibration-seeds``: does the calibration identify the open quantities? Its
chosen robots from several searches (other seeds, another engine) side by side, each walked in both
engines.

Each ``--runs`` folder is one ``tailwalker study calibrate`` (its calibrate.json: the chosen values,
the reading of eq. 1, the seed and the cost its search saw); ``LABEL=DIR`` names it (else the folder's
name). The default robot's geometry (the model's defaults of the searched quantities, with the
folders' reading) is added as ``default``. Every robot walks the calibration's three cost walks
(studies/calibration.py ``WALKS``, 20 s from rest) in Exudyn (minimal variant, the model's 1 ms
step: the calibration's own checks) and in MuJoCo (1 ms), one job each, resumable; its cost is the
calibration's cost of those walks.

Writes ``seeds.csv`` (one row per robot and engine: the values, each also as its place between its
bounds, 0 at the low bound and 1 at the high; the cost and its parts; each walk's speed, step and
status; the level walk's drift in per cent of its distance and heading change in degrees; the split,
theta0 0.06's speed over 0.10's on 8 degrees), ``seeds.md`` (the values and the gait numbers as
markdown tables) and ``seeds.png`` (the values between their bounds, and the gait numbers against the
paper's).

With ``--claims``, every robot also carries the hand-made slope reader of docs/results.md (or
``--genome``) through the claims the sensitivity study measures (studies/sensitivity.py
``claim_trials``: the paper trial, the steepest slope walked after level ground, scenarios A and B),
with the default robot's reading of eq. 1 and ankle zero, in each engine; seeds.csv gains those
outputs and seeds.md a table of them.
"""
from __future__ import annotations

import argparse
import dataclasses
import hashlib
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

from tailwalker.model.parameters import ENGINES, ModelParameters
from tailwalker.model.plotting import plt, save
from tailwalker.model.status import OK

from . import sensitivity
from .calibration import SEARCHED, TARGETS, WALKS, candidate, cost, terms, walk
from .jobs import Job, run_jobs
from .tables import write_rows

DEFAULT_LABEL = "default"


@dataclass(frozen=True)
class Robot:
    """One chosen robot: its label, its searched values (``group.name`` -> value), the reading of
    eq. 1 it was identified with, and what its search said of it (seed, candidates, cost; none for
    the default)."""

    label: str
    values: dict[str, float]
    reading: str
    seed: int | None = None
    candidates: int | None = None
    search_cost: float | None = None


def read_robot(text: str) -> Robot:
    """A ``--runs`` entry, ``DIR`` or ``LABEL=DIR``: the chosen robot of that calibration folder."""
    label, sep, folder = text.partition("=")
    path = Path(folder if sep else label)
    summary_path = path / "calibrate.json"
    if not summary_path.is_file():
        raise ValueError(f"--runs {text}: no calibrate.json in {path}")
    s = json.loads(summary_path.read_text())
    return Robot(label if sep else path.name, {k: float(v) for k, v in s["values"].items()},
                 s.get("fixed", {}).get("ankle_reference", "gravity"), s.get("seed"), s.get("candidates"), s.get("cost"))


def default_robot(reading: str) -> Robot:
    """The default robot's geometry: the model's defaults of the searched quantities."""
    p = ModelParameters()
    return Robot(DEFAULT_LABEL, {q.key: float(getattr(getattr(p, q.group), q.name)) for q in SEARCHED}, reading)


def _key(*parts: Any) -> str:
    return hashlib.sha256(json.dumps(parts, sort_keys=True).encode()).hexdigest()[:20]


def jobs(robot: Robot, engine: str) -> list[Job]:
    """The cost's walks of one robot in one engine, at the model's own step, one job each (the
    function is looked up here, so a test may stand in for it)."""
    overrides = candidate(robot.values, robot.reading, engine)
    specs = [dataclasses.asdict(w) for w in WALKS]
    return [Job(_key("calibration-seeds", overrides, s), walk, {"overrides": overrides, "walk_spec": s}) for s in specs]


def _num(x: Any) -> float | None:
    return float(x) if isinstance(x, (int, float)) and math.isfinite(x) else None


def row(robot: Robot, engine: str, stats: dict[str, dict[str, Any]]) -> dict[str, Any]:
    """seeds.csv's row of one robot in one engine, from its walks' statistics (by walk name)."""
    out: dict[str, Any] = {"robot": robot.label, "engine": engine, "seed": robot.seed, "candidates": robot.candidates,
                           "search_cost": robot.search_cost, "cost": cost(stats)}
    for q in SEARCHED:
        v = robot.values.get(q.key)
        out[q.key] = v
        out[f"{q.key} (place)"] = None if v is None else q.unit(v)
    out.update({f"cost_{k}": v for k, v in terms(stats).items()})
    for w in WALKS:
        s = stats[w.name]
        out[f"{w.name}_status"] = s.get("status")
        out[f"{w.name}_simulated_time_s"] = s.get("simulated_time_s")
        out[f"{w.name}_speed_mps"] = _num(s.get("steady_speed_mps")) if s.get("status") == OK else None
        out[f"{w.name}_step_m"] = _num(s.get("step_length_m")) if s.get("status") == OK else None
    flat = stats["flat"]
    d, lateral, h = _num(flat.get("distance_m")), _num(flat.get("lateral_drift_m")), _num(flat.get("heading_change_rad"))
    out["flat_drift_percent"] = 100.0 * abs(lateral) / d if d and lateral is not None and d > 0.05 else None
    out["flat_heading_deg"] = math.degrees(h) if h is not None else None
    v_low, v_high = out["up8-low_speed_mps"], out["up8_speed_mps"]
    out["split"] = v_low / v_high if v_low is not None and v_high else None
    return out


@dataclass(frozen=True)
class Claims:
    """A controller whose claims every robot is measured on: its genes and its trial settings (the
    robot of each row replaces the settings' model, as the sensitivity study's claims do)."""

    genes: tuple[float, ...]
    settings: Any
    scale: float = 1.0  #: shortens every claim trial, for tests only


def claim_jobs(robot: Robot, engine: str, claims: Claims | None) -> list[Job]:
    """The claims' trials of one robot in one engine (none without ``claims``)."""
    if claims is None:
        return []
    return sensitivity.claim_jobs(claims.genes, claims.settings, robot.values, engine, claims.scale)


def study(out: Path, robots: Sequence[Robot], engines: Sequence[str] = ENGINES, workers: int = 1,
          say: Callable[[str], None] | None = None, only: Mapping[str, Sequence[str]] | None = None,
          claims: Claims | None = None) -> list[dict[str, Any]]:
    """Walk every robot in every engine (resumable; ``only[label]``: the engines that robot walks in,
    when not all; with ``claims``, its controller's claim trials too), write seeds.csv, seeds.md and
    seeds.png; returns the csv's rows."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    only = only or {}
    plan = [(r, e, jobs(r, e), claim_jobs(r, e, claims)) for r in robots for e in engines
            if e in only.get(r.label, engines)]
    unique = list({j.key: j for _, _, js, cs in plan for j in js + cs}.values())
    results = {r["key"]: r for r in run_jobs(unique, out, workers, label="calibration-seeds", progress=say)}
    rows = []
    for r, e, js, cs in plan:
        rows.append(row(r, e, {w.name: results[j.key] for w, j in zip(WALKS, js)}))
        if claims is not None:
            rows[-1].update(sensitivity.claim_outputs([results[j.key] for j in cs], claims.scale))
    write_rows(rows, out / "seeds.csv")
    (out / "seeds.md").write_text(markdown(rows, robots, engines))
    figure(rows, robots, engines, out / "seeds.png")
    return rows


def _f(x: Any, digits: int = 3) -> str:
    return "-" if x is None else f"{x:.{digits}f}"


def _gait(r: dict[str, Any]) -> str:
    """A robot's cost walks in one cell each: speed / step, or the time it fell."""
    cells = []
    for w in WALKS:
        if r[f"{w.name}_status"] == OK:
            cells.append(f"{_f(r[f'{w.name}_speed_mps'])} / {_f(r[f'{w.name}_step_m'])}")
        else:
            cells.append(f"{r[f'{w.name}_status']} at {_f(r[f'{w.name}_simulated_time_s'], 1)} s")
    return " | ".join(cells)


def markdown(rows: Sequence[dict[str, Any]], robots: Sequence[Robot], engines: Sequence[str]) -> str:
    """seeds.md: the values side by side (each with its place between its bounds), then per engine
    the cost and the gait numbers of every robot."""
    by = {(r["robot"], r["engine"]): r for r in rows}
    lines = ["| quantity (bounds) | " + " | ".join(rb.label for rb in robots) + " | spread / range |",
             "| --- |" + " --- |" * (len(robots) + 1)]
    for q in SEARCHED:
        places = [q.unit(rb.values[q.key]) for rb in robots]
        cells = [f"{rb.values[q.key]:.4g} ({p:.2f})" for rb, p in zip(robots, places)]
        lines.append(f"| `{q.key}` ({q.low:g} to {q.high:g}) | " + " | ".join(cells) +
                     f" | {max(places) - min(places):.2f} |")
    lines.append("| search: seed, candidates, cost | " + " | ".join(
        "-" if rb.seed is None else f"{rb.seed}, {rb.candidates}, {rb.search_cost:.1f}" for rb in robots) + " | |")
    lines += ["", "| robot | engine | cost | level: speed m/s / step m | 8 deg, theta0 0.10 | 8 deg, theta0 0.06 | "
                  "split (0.06 / 0.10) | level drift % | level heading deg |",
              "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for e in engines:
        for rb in robots:
            if (rb.label, e) not in by:
                continue
            r = by[(rb.label, e)]
            lines.append(f"| {rb.label} | {e} | {r['cost']:.1f} | {_gait(r)} | {_f(r['split'], 2)} | "
                         f"{_f(r['flat_drift_percent'], 1)} | {_f(r['flat_heading_deg'], 1)} |")
    if rows and "paper_distance" in rows[0]:
        lines += ["", "| robot | engine | paper trial: distance m | steepest slope walked after level ground, deg | "
                      "scenario A: forward m | scenario B: forward m | scenarios walked through |",
                  "| --- | --- | --- | --- | --- | --- | --- |"]
        lines += [f"| {r['robot']} | {r['engine']} | {r['paper_distance']:.2f} | {r['steepest_slope']:g} | "
                  f"{r['scenario_a']:.2f} | {r['scenario_b']:.2f} | {r['scenarios_walked']:g} of 2 |" for r in rows]
    return "\n".join(lines) + "\n"


MARKERS = "osD^v<>ph*"


def figure(rows: Sequence[dict[str, Any]], robots: Sequence[Robot], engines: Sequence[str], path: Path) -> None:
    """Left: each searched quantity's value between its bounds, one marker per robot. Right: the gait
    numbers of each robot in each engine (filled: the first engine, open: the second) beside the
    paper's (stars)."""
    by = {(r["robot"], r["engine"]): r for r in rows}
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(13, 5.2), layout="constrained", width_ratios=(1.1, 1))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, rb in enumerate(robots):
        ys = [i + 0.12 * (k - (len(robots) - 1) / 2) for i in range(len(SEARCHED))]
        ax.plot([q.unit(rb.values[q.key]) for q in SEARCHED], ys, MARKERS[k % len(MARKERS)], color=colours[k % len(colours)],
                ms=7, ls="none", label=rb.label)
    ax.set_yticks(range(len(SEARCHED)), [f"{q.name}\n({q.low:g} to {q.high:g})" for q in SEARCHED], fontsize=8)
    ax.invert_yaxis()
    ax.set_xlim(-0.03, 1.03)
    ax.set_xlabel("place between the bounds (0: low, 1: high)")
    ax.set_title("the chosen values of the searched quantities", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.11), ncols=min(len(robots), 5))
    numbers = (("flat_speed_mps", "level speed [m/s]", "flat_speed"), ("flat_step_m", "level step [m]", "flat_step"),
               ("up8_speed_mps", "8 deg speed [m/s]", "up8_speed"), ("up8_step_m", "8 deg step [m]", "up8_step"),
               ("up8-low_speed_mps", "8 deg speed, theta0 0.06 [m/s]", None))
    for i, (col, _, target) in enumerate(numbers):
        if target:
            bx.plot([TARGETS[target].value], [i], "k*", ms=12, label="paper" if i == 0 else None)
        for k, rb in enumerate(robots):
            for m, e in enumerate(engines):
                if (rb.label, e) not in by:
                    continue
                v = by[(rb.label, e)][col]
                y = i + 0.07 * (k - (len(robots) - 1) / 2) + (0.3 if m else 0.0)
                bx.plot([0.0 if v is None else v], [y], MARKERS[k % len(MARKERS)], color=colours[k % len(colours)], ms=7,
                        mfc="none" if m else colours[k % len(colours)], ls="none",
                        label=f"{e} (filled)" if (i, k) == (0, 0) and m == 0 else f"{e} (open)" if (i, k) == (0, 0) else None)
    bx.set_yticks([i + 0.15 for i in range(len(numbers))], [n[1] for n in numbers], fontsize=8)
    bx.invert_yaxis()
    bx.set_xlim(left=0)
    bx.set_xlabel("speed [m/s] or step [m] (a fall: 0)")
    bx.set_title("their cost walks in each engine (20 s from rest, 1 ms)", fontsize=10)
    bx.grid(alpha=0.3)
    bx.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.11), ncols=3)
    fig.suptitle("does the calibration identify the open quantities? the robots its searches chose", fontsize=11)
    save(fig, path)


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The calibration folders to compare and the engines to walk their robots in."""
    p.add_argument("--runs", nargs="+", required=True, metavar="[LABEL=]DIR",
                   help="folders of tailwalker study calibrate, each optionally named LABEL")
    p.add_argument("--engines", nargs="+", choices=ENGINES, default=list(ENGINES),
                   help="the engines every chosen robot walks in")
    p.add_argument("--no-default", action="store_true", help="leave the default robot's geometry out")
    p.add_argument("--claims", action="store_true",
                   help="also measure a controller's claims on every robot (the sensitivity study's claim "
                        "trials), with the default robot's reading of eq. 1 and ankle zero")
    p.add_argument("--genome", type=Path, default=sensitivity.READER,
                   help="the controller of --claims, with the trial settings it records (default: the "
                        "hand-made slope reader of docs/results.md)")
    p.add_argument("--only", nargs="+", default=[], metavar="LABEL=ENGINE[,ENGINE]",
                   help="the engines one robot walks in, when not all of --engines (e.g. a calibration "
                        "searched in Exudyn, whose own checks hold its Exudyn walks: exudyn-seed1=mujoco)")


def read_claims(genome: Path) -> Claims:
    """The controller of ``--claims``: a genome file and the trial settings it records (else the
    paper's)."""
    if not Path(genome).is_file():
        raise ValueError(f"--genome {genome}: no such file")
    genes, settings = sensitivity.claim_controller(genome)
    return Claims(tuple(float(g) for g in genes), settings)


def main(args: argparse.Namespace) -> int:
    """Read the folders, walk their robots and say how far apart they are; returns the exit status."""
    robots = [read_robot(t) for t in args.runs]
    readings = {r.reading for r in robots}
    if len(readings) != 1:
        raise ValueError(f"--runs: the calibrations read eq. 1 differently ({', '.join(sorted(readings))})")
    if not args.no_default:
        robots.append(default_robot(readings.pop()))
    only = {}
    for text in args.only:
        label, sep, names = text.partition("=")
        engines = [n for n in names.split(",") if n]
        if not sep or label not in {r.label for r in robots} or not engines or set(engines) - set(ENGINES):
            raise ValueError(f"--only {text}: expected LABEL=ENGINE[,ENGINE] with a robot's label and "
                             f"engines of {', '.join(ENGINES)}")
        only[label] = engines
    rows = study(args.out, robots, tuple(args.engines), args.workers, only=only,
                 claims=read_claims(args.genome) if args.claims else None)
    for r in rows:
        print(f"calibration-seeds: {r['robot']} in {r['engine']}: cost {r['cost']:.1f}")
    print(f"calibration-seeds: wrote {args.out / 'seeds.csv'}, seeds.md, seeds.png")
    return 0
