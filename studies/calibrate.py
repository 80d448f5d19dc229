"""``tailwalker study calibrate``: identify what Table 1 leaves open from the paper's gait numbers.

CMA-ES (the ``cma`` package, seeded) searches the open quantities of studies/calibration.py inside
their bounds; each candidate walks the calibration's walks (in parallel, one job per walk) and is
scored by how far its gait is from the paper's numbers. Every walk's statistics go to
``results.jsonl`` as they arrive; a rerun on the folder replays the same search (same seed, same
costs) and redoes only the walks that had not finished, so a killed run loses at most the walks in
progress.

Writes, as it goes: ``calibrate.csv`` (every candidate: its values, cost and the parts of the cost,
each walk's speed, step and status) and ``calibrate.png`` (cost over evaluations). At the end, in
``chosen.csv`` and ``speed.png``: the best candidate's walks again at the model's own step and from
the tail's other starting side, its speed per slope, the walks held out of the cost (the paper
staircase with Table 2 schedules, level ground at 0.5 and 0.6 Hz) and the cost's walks with each
quantity the search held moved to its bounds; ``chosen.toml`` (the robot as a config every command
takes with ``--config``) and ``calibrate.json`` (its values, its cost and which targets it meets).
"""
from __future__ import annotations

import argparse
import dataclasses
import hashlib
import json
import math
import sys
import time
from concurrent.futures import Executor
from pathlib import Path
from typing import Any, Callable

from tailwalker.model.ankle import ANKLE_REFERENCES
from tailwalker.model.arguments import add_engine_option, float_list
from tailwalker.model.parameters import ActuatorParameters, ModelParameters
from tailwalker.model.plotting import plt, save
from tailwalker.model.status import OK

from .calibration import (DURATION, OPEN_QUANTITIES, SEARCH_STEP, SEARCHED, TARGETS, WALKS, Walk, candidate, cost,
                          searched, terms, walk)
from .jobs import Job, run_jobs
from .tables import write_rows

SIGMA0 = 0.15          #: initial step of the search, in the unit box of the open quantities
#: where the search starts (physical values; the ankle's zero at its default); the rest start at the centre
#: of their bounds
START: dict[str, float] = {"robot.foot_length": 0.24, "robot.foot_width": 0.135, "robot.foot_offset": 0.0,
                           "robot.tail_pivot_height": 0.074, "robot.tail_tip_mass_fraction": 0.45,
                           "robot.roll_stop_angle": 0.45, "robot.roll_stop_stiffness": 50.0,
                           "robot.roll_stop_damping": 0.5, "actuator.ankle_zero": ActuatorParameters().ankle_zero}
#: the held-out walks of the chosen robot: the paper staircase with Table 2 schedules of theta0
STAIRCASES: tuple[tuple[float, ...], ...] = ((0.06, 0.06, 0.06, 0.07, 0.10), (0.06, 0.06, 0.06, 0.10, 0.10),
                                             (0.05, 0.05, 0.06, 0.10, 0.12))
#: constant slopes of the speed-per-slope check, with the theta0 of Table 2's row for each
SLOPE_CHECK: tuple[tuple[float, float], ...] = ((0, 0.06), (2, 0.06), (4, 0.06), (6, 0.06), (6, 0.07),
                                                (8, 0.07), (8, 0.10), (8, 0.12))


def _key(overrides: dict[str, Any], spec: dict[str, Any], tail_direction: float = 1.0,
         staircase: tuple[float, ...] = ()) -> str:
    text = json.dumps([overrides, spec, tail_direction, list(staircase)], sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def _jobs(overrides: dict[str, Any], walks: list[Walk], tail_direction: float = 1.0,
          staircase: tuple[float, ...] = ()) -> list[Job]:
    return [Job(_key(overrides, dataclasses.asdict(w), tail_direction, staircase), walk,
                {"overrides": overrides, "walk_spec": dataclasses.asdict(w), "tail_direction": tail_direction,
                 "staircase": staircase}) for w in walks]


def _row(index: int, iteration: int, values: dict[str, float], stats: dict[str, dict[str, Any]]) -> dict[str, Any]:
    parts = terms(stats)
    row: dict[str, Any] = {"evaluation": index, "iteration": iteration, "cost": sum(parts.values())}
    row.update(values)
    row.update({f"cost_{k}": v for k, v in parts.items()})
    for name, s in stats.items():
        for k in ("status", "simulated_time_s", "steady_speed_mps", "step_length_m", "distance_m", "lateral_drift_m",
                  "heading_change_rad"):
            row[f"{name}_{k}"] = s.get(k)
    return row


def _searched(overrides: dict[str, dict[str, Any]]) -> dict[str, dict[str, Any]]:
    """A candidate as the search walks it: at the search's solver step in Exudyn (MuJoCo keeps its
    1 ms step, which its loop-closing constraints are tuned to)."""
    if overrides.get("solver", {}).get("engine", "exudyn") != "exudyn":
        return overrides
    return {**overrides, "solver": {**overrides.get("solver", {}), "step_size": SEARCH_STEP}}


def _walks(duration: float) -> list[Walk]:
    return [dataclasses.replace(w, duration=duration) for w in WALKS]


def search(out: Path, workers: int, budget: int, seed: int, popsize: int | None = None,
           duration: float = DURATION, say: Callable[[str], None] | None = None,
           executor: Executor | None = None, reading: str = "gravity",
           search_zero: bool = False, engine: str = "exudyn") -> list[dict[str, Any]]:
    """Run (or replay and continue) the CMA-ES search; one row per candidate, in order; the walks on
    ``executor`` when given (a Dask client's), else on ``workers`` processes; the ankle's zero is
    searched too when ``search_zero``."""
    quantities = searched(search_zero)
    import cma

    say = say or (lambda s: print(s, file=sys.stderr, flush=True))
    x0 = [q.unit(START.get(q.key, 0.5 * (q.low + q.high))) for q in quantities]
    options = {"seed": seed, "bounds": [0.0, 1.0], "verbose": -9, "maxfevals": budget}
    if popsize:
        options["popsize"] = popsize
    es = cma.CMAEvolutionStrategy(x0, SIGMA0, options)
    rows: list[dict[str, Any]] = []
    iteration, started = 0, time.perf_counter()
    while not es.stop() and len(rows) + es.popsize <= budget:
        iteration += 1
        points = es.ask()
        values = [{q.key: q.value(u) for q, u in zip(quantities, x)} for x in points]
        jobs = [_jobs(_searched(candidate(v, reading, engine)), _walks(duration)) for v in values]
        t0 = time.perf_counter()
        results = run_jobs([j for js in jobs for j in js], out, workers, label="calibrate", progress=lambda s: None,
                           executor=executor)
        by_key = {r["key"]: r for r in results}
        costs = []
        for v, js in zip(values, jobs):
            stats = {w.name: by_key[j.key] for w, j in zip(WALKS, js)}
            rows.append(_row(len(rows) + 1, iteration, v, stats))
            costs.append(cost(stats))
        es.tell(points, costs)
        best = min(rows, key=lambda r: r["cost"])
        rate = (time.perf_counter() - t0) / len(points)
        say(f"calibrate: iteration {iteration}, {len(rows)}/{budget} candidates, best cost {best['cost']:.2f} "
            f"(flat {best['flat_steady_speed_mps']:.3f} m/s, step {best['flat_step_length_m']:.3f} m; "
            f"8 deg {best['up8_steady_speed_mps']:.3f} m/s), about {(budget - len(rows)) * rate / 60:.0f} min left")
        write_rows(rows, out / "calibrate.csv")
        _cost_figure(rows, out / "calibrate.png")
    say(f"calibrate: search done after {len(rows)} candidates ({(time.perf_counter() - started) / 60:.1f} min)")
    return rows


def default_values() -> dict[str, float]:
    """The default robot's value of every searched quantity (physical units)."""
    params = ModelParameters()
    return {q.key: float(getattr(getattr(params, q.group), q.name)) for q in searched(True)}


def parse_scan(text: str) -> tuple[str, list[float]]:
    """``group.name=V1,V2,...`` of ``--scan``: a parameter of the model and the values to walk it at."""
    key, sep, rest = text.partition("=")
    group, dot, name = key.strip().partition(".")
    groups = {g: type(v) for g, v in vars(ModelParameters()).items()}
    if not sep or not dot or group not in groups or name not in {f.name for f in dataclasses.fields(groups[group])}:
        raise ValueError(f"--scan {text!r}: expected group.name=V1,V2,... with a model parameter "
                         "(e.g. actuator.ankle_zero=0.06,0.08)")
    try:
        values = float_list(rest)
    except argparse.ArgumentTypeError as exc:
        raise ValueError(f"--scan {text!r}: after '=', {exc}") from None
    return key.strip(), values


def scan(out: Path, workers: int, key: str, values: list[float], duration: float = DURATION,
         say: Callable[[str], None] | None = None, executor: Executor | None = None,
         reading: str = "gravity", engine: str = "exudyn") -> list[dict[str, Any]]:
    """The cost of the default robot with one quantity ``key`` at each of ``values`` (the rest as the
    defaults hold them): one row per value, scored and recorded as :func:`search` does."""
    say = say or (lambda s: print(s, file=sys.stderr, flush=True))
    base = default_values()
    points = [{**base, key: v} for v in values]
    jobs = [_jobs(_searched(candidate(p, reading, engine)), _walks(duration)) for p in points]
    results = run_jobs([j for js in jobs for j in js], out, workers, label="calibrate scan", progress=say,
                       executor=executor)
    by_key = {r["key"]: r for r in results}
    rows = [_row(i + 1, 1, p, {w.name: by_key[j.key] for w, j in zip(WALKS, js)})
            for i, (p, js) in enumerate(zip(points, jobs))]
    write_rows(rows, out / "calibrate.csv")
    _scan_figure(rows, key, out / "calibrate.png")
    return rows


def check(out: Path, workers: int, values: dict[str, float], duration: float = DURATION,
          executor: Executor | None = None, reading: str = "gravity", engine: str = "exudyn") -> list[dict[str, Any]]:
    """The chosen candidate's checks: the cost walks again (at the model's step, and from the tail's
    other side), constant slopes with Table 2's theta0, flat ground at 0.5 and 0.6 Hz, the paper
    staircase with Table 2 schedules, and the cost walks with each quantity the search held moved to
    either end of its bounds."""
    overrides = candidate(values, reading, engine)
    plan: list[tuple[str, list[Job]]] = [("checked: " + w.name, _jobs(overrides, [w])) for w in _walks(duration)]
    plan += [("other side: " + w.name, _jobs(overrides, [w], -1.0)) for w in _walks(duration)]
    plan += [(f"{s:g} deg, theta0 {th:g}", _jobs(overrides, [Walk(f"up{s}", s, th, duration=duration)]))
             for s, th in SLOPE_CHECK]
    plan += [(f"flat, f {f:g} Hz", _jobs(overrides, [Walk("flat", 0.0, 0.06, frequency=f, duration=duration)]))
             for f in (0.5, 0.6)]
    plan += [("staircase, theta0 " + "/".join(f"{t:g}" for t in st),
              _jobs(overrides, [Walk("staircase", 0.0, st[0], duration=25.0 * duration / DURATION)], staircase=st))
             for st in STAIRCASES]
    for q in OPEN_QUANTITIES:  # the ones the search held: does the gait care? each at its two bounds
        if not q.searched:
            for bound in (q.low, q.high):
                moved = {**overrides, q.group: {**overrides.get(q.group, {}), q.name: bound}}
                plan += [(f"held {q.key} = {bound:g}: {w.name}", _jobs(moved, [w])) for w in _walks(duration)]
    unique = list({j.key: j for _, js in plan for j in js}.values())  # a walk two checks share runs once
    results = run_jobs(unique, out, workers, label="calibrate check", progress=lambda s: None, executor=executor)
    by_key = {r["key"]: r for r in results}
    rows = []
    for label, js in plan:
        r = by_key[js[0].key]
        rows.append({"walk": label, **{k: v for k, v in r.items() if k != "key"}})
    return rows


def targets_met(checks: list[dict[str, Any]]) -> dict[str, bool]:
    """Which of the paper's targets the chosen robot meets, from its checks at the model's own step."""
    def ok(s: dict[str, Any]) -> bool:
        return s.get("status") == OK

    by = {c["walk"]: c for c in checks}
    low_rows = [by[f"{s:g} deg, theta0 0.06"] for s in (2, 4, 6)]
    flat, up8, low = (by["checked: " + name] for name in ("flat", "up8", "up8-low"))
    v8, s8 = up8.get("steady_speed_mps") or 0.0, up8.get("step_length_m") or 0.0
    drift = abs(flat.get("lateral_drift_m") or 0.0) / max(flat.get("distance_m") or 1e-9, 1e-9)
    return {
        "level speed 0.15-0.19 m/s": ok(flat) and 0.15 <= (flat.get("steady_speed_mps") or 0) <= 0.19,
        "level steps 0.11-0.13 m": ok(flat) and 0.11 <= (flat.get("step_length_m") or 0) <= 0.13,
        "2, 4, 6 deg walked with theta0 0.06": all(ok(r) and (r.get("steady_speed_mps") or 0) >= 0.01 for r in low_rows),
        "8 deg at >= 0.07 m/s with theta0 0.10": ok(up8) and v8 >= 0.07,
        "8 deg steps near 0.08 m (0.07-0.09)": ok(up8) and 0.07 <= s8 <= 0.09,
        "Table 2's split on 8 deg (theta0 0.06 <= 0.8 x the speed of 0.10, or falls)":
            not ok(low) or (low.get("steady_speed_mps") or 0) <= 0.8 * v8,
        "walks straight (drift < 5 % of the distance, heading < 5 deg)":
            ok(flat) and drift < 0.05 and abs(flat.get("heading_change_rad") or 0) < math.radians(5),
    }


def write_config(values: dict[str, float], path: Path, header: str, reading: str = "gravity") -> None:
    """The chosen robot as a TOML config (``[model.<group>]`` tables), read by every ``--config``."""
    groups = candidate(values, reading)
    groups.pop("solver", None)  # the variant stays the command's own choice
    lines = [f"# {line}" for line in header.splitlines()]
    for group, table in groups.items():
        lines += ["", f"[model.{group}]"]
        for name, value in table.items():
            text = ("true" if value else "false") if isinstance(value, bool) else (
                f'"{value}"' if isinstance(value, str) else repr(float(value)))
            lines.append(f"{name} = {text}")
    path.write_text("\n".join(lines) + "\n")


def _cost_figure(rows: list[dict[str, Any]], path: Path) -> None:
    fig, ax = plt.subplots(figsize=(7, 4))
    n = [r["evaluation"] for r in rows]
    c = [r["cost"] for r in rows]
    best, run = [], math.inf
    for x in c:
        run = min(run, x)
        best.append(run)
    ax.scatter(n, c, s=8, color="tab:gray", alpha=0.6, label="candidate")
    ax.plot(n, best, color="tab:blue", label="best so far")
    ax.set_yscale("log")
    ax.set_xlabel("candidates evaluated")
    ax.set_ylabel("cost (sum of squared misses, in target tolerances)")
    ax.set_title("calibration of the open quantities against the paper's gait numbers", fontsize=10)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig.tight_layout()
    save(fig, path)


def _scan_figure(rows: list[dict[str, Any]], key: str, path: Path) -> None:
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 4))
    x = [r[key] for r in rows]
    ax.semilogy(x, [max(r["cost"], 1e-3) for r in rows], "o-", color="k")
    ax.set_xlabel(key)
    ax.set_ylabel("cost (log)")
    ax.set_title("calibration cost", fontsize=10)
    for w in WALKS:
        bx.plot(x, [r[f"{w.name}_steady_speed_mps"] if r[f"{w.name}_status"] == OK else float("nan") for r in rows],
                "o-", label=f"{w.name} ({w.slope_deg:g} deg, theta0 {w.theta0:g}, f {w.frequency:g} Hz)")
    for name in ("flat_speed", "up8_speed"):
        bx.axhline(TARGETS[name].value, color="0.6", lw=0.8, ls="--")
    bx.set_xlabel(key)
    bx.set_ylabel("steady speed [m/s] (a fall: no point)")
    bx.legend(fontsize=8)
    bx.set_title("the cost's walks (dashed: the paper's 0.17 and 0.08 m/s)", fontsize=10)
    fig.tight_layout()
    save(fig, path)


def _speed_figure(checks: list[dict[str, Any]], path: Path) -> None:
    fig, ax = plt.subplots(figsize=(7, 4))
    for th, marker in ((0.06, "o"), (0.07, "s"), (0.10, "^"), (0.12, "v")):
        pts = [(s, c) for s, t in SLOPE_CHECK if t == th for c in checks if c["walk"] == f"{s:g} deg, theta0 {t:g}"]
        if not pts:
            continue
        xs = [s for s, _ in pts]
        ys = [c["steady_speed_mps"] if c["status"] == OK else 0.0 for _, c in pts]
        ax.plot(xs, ys, marker=marker, ls="", ms=7, label=f"this robot, theta0 {th:g} rad")
        for (s, c), y in zip(pts, ys):
            if c["status"] != OK:
                ax.annotate("fell", (s, y), textcoords="offset points", xytext=(4, 4), fontsize=8)
    for name, w in (("flat", WALKS[0]), ("up8", WALKS[1])):
        c = next(c for c in checks if c["walk"] == "checked: " + name)
        if c["status"] == OK:
            ax.plot([w.slope_deg], [c["steady_speed_mps"]], "D", color="tab:red", ms=8,
                    label="this robot, the cost's walks (f 0.7 Hz level, 0.5 Hz on 8 deg)" if name == "flat" else None)
    ax.plot([0, 8], [TARGETS["flat_speed"].value, TARGETS["up8_speed"].value], "k*", ms=12, label="paper (Fig. 14a)")
    ax.set_xlabel("constant slope [deg]")
    ax.set_ylabel("steady speed [m/s]")
    ax.set_xticks([0, 2, 4, 6, 8])
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("speed per slope of the chosen robot (K 9.5, b 0.5; f 0.6 Hz unless noted)", fontsize=10)
    fig.tight_layout()
    save(fig, path)


def study(out: Path, workers: int, budget: int, seed: int, popsize: int | None = None,
          duration: float = DURATION, executor: Executor | None = None, reading: str = "gravity",
          scanned: tuple[str, list[float]] | None = None, search_zero: bool = False,
          engine: str = "exudyn") -> dict[str, Any]:
    """Search (or, with ``scanned``, walk one quantity along its values), check the best candidate,
    and write every output; returns calibrate.json's content. ``reading``: the reading of eq. 1
    every candidate has (gravity or foot)."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    if scanned:
        rows = scan(out, workers, *scanned, duration, executor=executor, reading=reading, engine=engine)
    else:
        rows = search(out, workers, budget, seed, popsize, duration, executor=executor, reading=reading,
                      search_zero=search_zero, engine=engine)
    best = min(rows, key=lambda r: r["cost"])
    keys = [q.key for q in searched(search_zero)]
    keys += [scanned[0]] if scanned and scanned[0] not in keys else []
    values = {k: best[k] for k in keys}
    checks = check(out, workers, values, duration, executor, reading, engine)
    write_rows(checks, out / "chosen.csv")
    _speed_figure(checks, out / "speed.png")
    met = targets_met(checks)

    def checked(prefix: str) -> dict[str, dict[str, Any]]:
        return {w.name: next(c for c in checks if c["walk"] == prefix + w.name) for w in WALKS}

    held = {f"{q.key} = {bound:g}": cost(checked(f"held {q.key} = {bound:g}: "))
            for q in OPEN_QUANTITIES if not q.searched for bound in (q.low, q.high)}

    summary = {"seed": seed, "budget": len(rows) if scanned else budget, "scanned": scanned[0] if scanned else None,
               "walk_duration_s": duration, "candidates": len(rows), "chosen_evaluation": best["evaluation"],
               "cost": best["cost"], "values": values, "fixed": candidate({}, reading)["robot"] | candidate({}, reading)["actuator"],
               "search_step_s": SEARCH_STEP, "targets_met": met,
               "checked_cost": cost(checked("checked: ")), "other_side_cost": cost(checked("other side: ")),
               "held_quantities_cost": held}
    (out / "calibrate.json").write_text(json.dumps(summary, indent=2) + "\n")
    how = f"{scanned[0]} scanned over {len(rows)} values" if scanned else f"seed {seed}, {len(rows)} candidates"
    write_config(values, out / "chosen.toml",
                 f"robot identified by `tailwalker study calibrate` ({how}, "
                 f"candidate {best['evaluation']}, cost {best['cost']:.3g})", reading)
    return summary


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The calibration's options: the search's budget, seed and population, Dask, the walks' length."""
    p.add_argument("--budget", type=int, default=104, help="candidates to evaluate (each walks %d walks of %g s)"
                   % (len(WALKS), WALKS[0].duration))
    p.add_argument("--seed", type=int, default=1, help="seed of the search")
    p.add_argument("--popsize", type=int, default=None, help="candidates per CMA-ES iteration (default: cma's, 10 here)")
    p.add_argument("--dask", metavar="ADDRESS", help="run the walks on the Dask scheduler at ADDRESS "
                   "(its workers need tailwalker installed) instead of --workers local processes")
    p.add_argument("--ankle-reference", choices=ANKLE_REFERENCES, default="gravity",
                   help="the reading of eq. 1 every candidate has: theta0 from gravity's vertical (the reading "
                        "the default robot's geometry was identified with, q's zero square to the foot) or from "
                        "the foot (the default robot's; docs/model.md)")
    p.add_argument("--search-zero", action="store_true",
                   help="search the ankle's zero (actuator.ankle_zero) beside the geometry")
    p.add_argument("--scan", metavar="GROUP.NAME=V1,V2,...",
                   help="instead of the search: the default robot with this one quantity at each value "
                        "(e.g. actuator.ankle_zero=0.06,0.07,0.08), scored by the same walks and cost")
    add_engine_option(p, "exudyn, the reference; mujoco is about 8 times faster, with its own contact model")
    p.add_argument("--walk-duration", type=float, default=DURATION,
                   help="seconds per walk; shorter than 10 s only for a smoke test (the statistics skip 5 s)")


def _dask_client(address: str):
    """A client of the Dask scheduler at ``address``, or a one-line error naming what is missing."""
    try:
        from dask.distributed import Client
    except ImportError:
        raise ValueError("--dask needs Dask: pip install 'tailwalker[dask]'") from None
    try:
        return Client(address, timeout=10)
    except OSError as exc:
        raise ValueError(f"--dask {address}: no Dask scheduler answered ({exc})") from None


def main(args: argparse.Namespace) -> int:
    """Check the options, run the calibration (locally or on Dask) and say what it chose; returns the exit
    status."""
    if args.budget < 2:
        raise ValueError(f"--budget {args.budget}: expected at least 2 candidates")
    if not (math.isfinite(args.walk_duration) and args.walk_duration > 0):
        raise ValueError(f"--walk-duration {args.walk_duration}: expected a positive number of seconds")
    scanned = parse_scan(args.scan) if args.scan else None
    client = _dask_client(args.dask) if args.dask else None
    try:
        summary = study(args.out, args.workers, args.budget, args.seed, args.popsize, args.walk_duration,
                        client.get_executor() if client else None, args.ankle_reference, scanned, args.search_zero,
                        args.engine or "exudyn")
    finally:
        if client is not None:
            client.close()
    print(f"calibrate: cost {summary['cost']:.3g} after {summary['candidates']} candidates; "
          f"{sum(summary['targets_met'].values())} of {len(summary['targets_met'])} targets met; "
          f"wrote {args.out / 'chosen.toml'}, calibrate.csv, calibrate.png, chosen.csv, speed.png, calibrate.json")
    return 0
