"""Real-time factor of the Exudyn biped: a 25 s flat walking run for both variants.

Run: python benchmarks/bench_model.py [--duration 25] [--repeats 3] [--compare [--compare-duration 10]] [--timers]
[--jacobian-reuse]

Prints, per variant, the median of ``--repeats`` runs of the real-time factor (simulated seconds per
wall-clock second spent in the solver, one core; "with I/O" also counts recording and the fall
checks) with the solver's counts and the gait statistics, so that a faster setting that changes the
physics shows up. ``--compare`` adds a table that changes one setting at a time from the defaults
(minimal variant); ``--timers`` a table of where the solver's time goes, from Exudyn's own timers
(5 s walk per variant; the fast build, ``EXUDYN_MODULE=fast``, has them compiled out);
``--jacobian-reuse`` whether longer ``SolveSteps`` calls or keeping the Jacobian across calls pay. Not a test: numbers depend on the machine and on what else runs on it;
docs/performance.md records a run.
"""
from __future__ import annotations

import argparse
import contextlib
import os
import platform
import statistics
import time
from typing import Any, Callable, Iterator

import exudyn as exu

import tailwalker.model.simulation as simulation
from tailwalker.model.engine import engine
from tailwalker.model.parameters import ModelParameters
from tailwalker.model.run import run
from tailwalker.model.command import FLAT_GAIT
from tailwalker.model.slope import SlopeProfile

#: the physics tests' gait (tests/conftest.py WALK), inside the paper's Table 2 ranges
WALK = FLAT_GAIT

Patch = Callable[[exu.SimulationSettings], None]


@contextlib.contextmanager
def patched_settings(patch: Patch | None) -> Iterator[None]:
    """Inside the block, every simulation built gets Exudyn settings with ``patch`` applied."""
    original = simulation.solver_settings
    if patch is not None:
        def patched(p: ModelParameters) -> exu.SimulationSettings:
            s = original(p)
            patch(s)
            return s
        simulation.solver_settings = patched
    try:
        yield
    finally:
        simulation.solver_settings = original


def measure(params: ModelParameters, duration: float, repeats: int, patch: Patch | None = None) -> dict[str, Any]:
    """Median real-time factors of ``repeats`` runs; counts and gait of the last (they are deterministic)."""
    with patched_settings(patch):
        rtf, total = [], []
        for _ in range(repeats):
            start = time.perf_counter()
            result = run(params, WALK, SlopeProfile.constant(0.0), duration)
            total.append(result.summary["simulated_time_s"] / (time.perf_counter() - start))
            rtf.append(result.summary["realtime_factor"])
    s = result.summary
    return {"rtf": statistics.median(rtf), "rtf_all": rtf, "rtf_total": statistics.median(total),
            "status": s["status"], "solver": s["solver"], "speed": s["steady_speed_mps"],
            "step_length": s["step_length_m"], "distance": s["distance_m"],
            "clearance": s["min_foot_clearance_m"], "slip": s["max_stance_slip_m"]}


def row(name: str, m: dict[str, Any], duration: float) -> str:
    c = m["solver"]
    steps, cut = (c["steps"], c["cut_steps"]) if "cut_steps" in c else ("?", "?")  # older solver_statistics
    per_step = f"{c['newton_iterations'] / steps:.2f}" if steps != "?" else "?"
    return (f"| {name} | {m['rtf']:.2f} | {m['rtf_total']:.2f} | {' '.join(f'{x:.2f}' for x in m['rtf_all'])} "
            f"| {steps} | {cut} | {c['newton_iterations']} | {c['jacobians']} "
            f"| {per_step} | {c['jacobians'] / duration:.0f} "
            f"| {m['status']} | {m['speed']:.4f} | {m['step_length']:.4f} | {m['distance']:.4f} |")


HEADER = ("| run | RTF (solver) | RTF (with I/O) | all runs | steps | cut steps | Newton it. | Jacobians "
          "| it./step | Jac./s | status | steady speed [m/s] | step length [m] | distance [m] |\n"
          "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")


def setting(path: str, value: Any) -> Patch:
    """A patch that sets one Exudyn setting, e.g. ``timeIntegration.newton.maxIterations``."""
    def apply(s: exu.SimulationSettings) -> None:
        obj = s
        *parents, leaf = path.split(".")
        for p in parents:
            obj = getattr(obj, p)
        setattr(obj, leaf, value)
    return apply


def comparisons() -> list[tuple[str, dict[str, dict[str, Any]], Patch | None]]:
    """One change at a time from the defaults (minimal variant): (label, parameter overrides, settings patch)."""
    return [
        ("defaults", {}, None),
        ("step 1 ms", {"solver": {"step_size": 1e-3}}, None),
        ("step 2.5 ms", {"solver": {"step_size": 2.5e-3}}, None),
        ("step 5 ms", {"solver": {"step_size": 5e-3}}, None),
        ("friction zone 1e-3 m/s (old)", {"contact": {"friction_zone": 1e-3}}, None),
        ("friction zone 1e-2 m/s", {"contact": {"friction_zone": 1e-2}}, None),
        ("spectral radius 0.8 (old)", {"solver": {"spectral_radius": 0.8}}, None),
        ("spectral radius 0.95", {"solver": {"spectral_radius": 0.95}}, None),
        ("Newton maxIterations 25 (old)", {"solver": {"newton_max_iterations": 25}}, None),
        ("Newton rel. tol. 3e-3", {"solver": {"newton_relative_tolerance": 3e-3}}, None),
        ("Newton rel. tol. 3e-4", {"solver": {"newton_relative_tolerance": 3e-4}}, None),
        ("contact k 1e4, d 58", {"contact": {"stiffness": 1e4, "damping": 58.0}}, None),
        ("no recommended step size", {}, setting("timeIntegration.discontinuous.useRecommendedStepSize", False)),
        ("discontinuous maxIterations 2", {}, setting("timeIntegration.discontinuous.maxIterations", 2)),
        ("modified Newton contractivity 0.8", {}, setting("timeIntegration.newton.modifiedNewtonContractivity", 0.8)),
        ("maxModifiedNewtonIterations 20", {}, setting("timeIntegration.newton.maxModifiedNewtonIterations", 20)),
        ("jacobianConnectorDerivative off", {}, setting("timeIntegration.newton.numericalDifferentiation.jacobianConnectorDerivative", False)),
        ("EigenDense (partial pivot LU)", {}, setting("linearSolver.solverType", exu.LinearSolverType.EigenDense)),
        ("reuseAnalyzedPattern off", {}, setting("linearSolver.reuseAnalyzedPattern", False)),
        ("adaptiveStepRecoverySteps 1", {}, setting("timeIntegration.adaptiveStepRecoverySteps", 1)),
        ("adaptiveStepRecoverySteps 3", {}, setting("timeIntegration.adaptiveStepRecoverySteps", 3)),
        ("adaptiveStepRecoveryIterations 20", {}, setting("timeIntegration.adaptiveStepRecoveryIterations", 20)),
        ("adaptiveStepIncrease 10", {}, setting("timeIntegration.adaptiveStepIncrease", 10.0)),
    ]


def solver_timers(params: ModelParameters, duration: float) -> tuple[float, dict[str, float]]:
    """Wall seconds of a flat walk stepped every 10 ms, and Exudyn's own timers of its parts [s]."""
    with patched_settings(setting("show.computationTime", True)):
        sim = simulation.BipedSimulation(params, WALK)
    n = int(round(duration / 0.01))
    start = time.perf_counter()
    with simulation.quiet():
        for k in range(n):
            if not sim.advance_to((k + 1) * 0.01):
                break
    wall = time.perf_counter() - start
    timer = sim.solver.timer
    parts = {name: getattr(timer, name) for name in dir(timer)
             if not name.startswith("_") and isinstance(getattr(timer, name), float)}
    return wall, parts


def print_timers(variants: list[str], duration: float = 5.0) -> None:
    measured = {v: solver_timers(ModelParameters().replace(solver={"variant": v}), duration) for v in variants}
    names = sorted({n for _, parts in measured.values() for n in parts},
                   key=lambda n: -max(parts.get(n, 0.0) for _, parts in measured.values()))
    names = [n for n in names if max(parts.get(n, 0.0) for _, parts in measured.values()) >= 0.001]
    print(f"\n# Exudyn's timers, {duration:g} s flat walk stepped every 10 ms [s]")
    print("| part | " + " | ".join(f"{v} ({measured[v][0]:.2f} s wall)" for v in variants) + " |")
    print("| --- |" + " --- |" * len(variants))
    for n in names:
        print(f"| {n} | " + " | ".join(f"{measured[v][1].get(n, 0.0):.3f}" for v in variants) + " |")
    if not names:
        print("# all timers read 0: this Exudyn build has them compiled out (the fast build does)")


def reuse_run(params: ModelParameters, duration: float, chunk: float, keep_first_jacobian: bool) -> dict[str, Any]:
    """A flat walk advanced in ``SolveSteps`` calls of ``chunk`` seconds. Exudyn computes a Jacobian
    at the start of every call; ``keep_first_jacobian`` clears that request in a pre-step function
    on each call's first step (Python at every step), so Newton goes on with the last one."""
    sim = simulation.BipedSimulation(params, WALK)
    if keep_first_jacobian:
        it, conv = sim.solver.it, sim.solver.conv

        def keep(mbs: Any, t: float) -> bool:
            if it.currentStepIndex == 1:
                conv.jacobianUpdateRequested = False
            return True

        sim.mbs.SetPreStepUserFunction(keep)
    n = int(round(duration / chunk))
    start = time.perf_counter()
    with simulation.quiet():
        for k in range(n):
            if not sim.advance_to((k + 1) * chunk):
                break
    wall = time.perf_counter() - start
    c = sim.solver_statistics()
    return {"rtf": sim.time / wall, "status": sim.status, "iterations": c["newton_iterations"],
            "jacobians": c["jacobians"], "x": sim.torso_ground_position[0]}


def print_jacobian_reuse(variants: list[str], duration: float = 10.0) -> None:
    """Does keeping the Jacobian across communication steps pay? Longer calls and the pre-step hook."""
    print(f"\n# keeping the Jacobian across SolveSteps calls, {duration:g} s flat walk, one run each")
    print("| variant | calls every | first Jacobian of a call | RTF | Newton it. | Jacobians | status | torso x [m] |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    cases = [(0.01, False), (0.05, False), (0.25, False), (1.0, False), (0.01, True)]
    for v in variants:
        params = ModelParameters().replace(solver={"variant": v})
        for chunk, keep in cases:
            m = reuse_run(params, duration, chunk, keep)
            print(f"| {v} | {chunk * 1e3:g} ms | {'kept (pre-step hook)' if keep else 'computed'} | {m['rtf']:.2f} "
                  f"| {m['iterations']} | {m['jacobians']} | {m['status']} | {m['x']:.4f} |", flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=25.0, help="simulated seconds per run (default 25)")
    ap.add_argument("--repeats", type=int, default=3, help="runs per measurement; the median is printed")
    ap.add_argument("--variants", nargs="+", default=["redundant", "minimal"])
    ap.add_argument("--compare", action="store_true", help="also change one setting at a time (minimal)")
    ap.add_argument("--compare-duration", type=float, default=10.0)
    ap.add_argument("--timers", action="store_true", help="also print Exudyn's timers of a 5 s walk per variant")
    ap.add_argument("--jacobian-reuse", action="store_true",
                    help="also measure longer SolveSteps calls and keeping the Jacobian across calls (10 s walks)")
    args = ap.parse_args()

    d = ModelParameters()
    print(f"# {platform.machine()}, Python {platform.python_version()}, Exudyn {exu.__version__} ({engine()['exudyn_module']}), "
          f"{os.cpu_count()} cores, load average {os.getloadavg()[0]:.2f} at start")
    print(f"# {args.duration:g} s flat walk (f {WALK.f}, K {WALK.K}, theta0 {WALK.theta0}, "
          f"b {WALK.b}); defaults: step {d.solver.step_size * 1e3:g} ms, Newton rel. tol. "
          f"{d.solver.newton_relative_tolerance:g}, max. it. {getattr(d.solver, 'newton_max_iterations', 25)}, spectral radius "
          f"{d.solver.spectral_radius:g}, contact k {d.contact.stiffness:g} d {d.contact.damping:g}, "
          f"friction zone {d.contact.friction_zone:g} m/s; median of {args.repeats}")
    print(HEADER)
    for variant in args.variants:
        params = ModelParameters().replace(solver={"variant": variant})
        print(row(variant, measure(params, args.duration, args.repeats), args.duration), flush=True)
    if args.compare:
        print(f"\n# one change at a time, minimal variant, {args.compare_duration:g} s, median of {args.repeats}")
        print(HEADER)
        for label, overrides, patch in comparisons():
            overrides = {k: dict(v) for k, v in overrides.items()}
            overrides.setdefault("solver", {})["variant"] = "minimal"
            params = ModelParameters().replace(**overrides)
            print(row(label, measure(params, args.compare_duration, args.repeats, patch), args.compare_duration),
                  flush=True)
    if args.timers:
        print_timers(args.variants)
    if args.jacobian_reuse:
        print_jacobian_reuse(args.variants)


if __name__ == "__main__":
    main()
