"""Benchmark: a closed-loop ``paper`` trial (FMU controller + Exudyn biped), and where its time goes.

Prints the real-time factor (median of --repeat runs), the one-off setup time, and the share of the
stepping loop's wall time spent inside the FMU's step, inside Exudyn, and in the rest of the master
loop (applying outputs and slope, fall checks, recording), for the scoring mode the GA uses (only the
first and last state are recorded), 10 Hz recording and the full recording mode of ``tailwalker
trial``; the floor (what a bare loop of ``SolveSteps`` calls spends outside Exudyn, see
:func:`bare_loop_share`); and what re-initialising Exudyn's solver at every communication step would
cost instead of carrying its state over. Not a test: run it on an otherwise idle machine and record the output in
docs/performance.md.

    python benchmarks/bench_trial.py [--duration 25] [--repeat 3] [--variant minimal]
"""
from __future__ import annotations

import argparse
import platform
import statistics
import time

import numpy as np

from tailwalker.controller.genome import random_genome
from tailwalker.evolve.scenarios import get_scenario
from tailwalker.evolve.trial import TrialSettings, worker_controller
from tailwalker.fmu.master import cosimulate
from tailwalker.model.engine import engine
from tailwalker.model.parameters import ModelParameters
from tailwalker.model.simulation import BipedSimulation, GaitCommand, quiet


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=25.0)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--variant", default="minimal", choices=("minimal", "redundant"))
    args = ap.parse_args()
    model = ModelParameters().replace(solver={"variant": args.variant})
    settings = TrialSettings(model=model)
    controller = worker_controller(settings.controller, settings.fmi_version, settings.controller_settings)
    genes = random_genome(np.random.default_rng(2))
    scenario = get_scenario("paper").with_duration(args.duration)
    eng = engine()
    print(f"# {platform.machine()}, Python {platform.python_version()}, Exudyn {eng['exudyn']} ({eng['exudyn_module']}); variant {args.variant}; "
          f"paper scenario {args.duration:g} s; communication step 10 ms; median of {args.repeat}")
    print("| recording | real-time factor | setup (reset, build, init) | FMU step share | Exudyn share | "
          "rest of the loop share |")
    print("| --- | --- | --- | --- | --- | --- |")
    modes = (("first and last state (GA scoring)", 0), ("every 100 ms", 10), ("every 10 ms (full series)", 1))
    for label, every in modes:
        rows = []
        for _ in range(args.repeat):
            co = cosimulate(controller, genes, model, scenario.slope, scenario.duration, record_every=every)
            loop = co.wall_time - co.setup_time
            rows.append((co.realtime_factor, co.setup_time, co.controller_time / loop, co.plant_time / loop))
        rtf, setup, fmu, plant = (statistics.median(x) for x in zip(*rows))
        print(f"| {label} | {rtf:.2f} | {setup:.3f} s | {100 * fmu:.2f} % | {100 * plant:.1f} % | "
              f"{100 * (1 - fmu - plant):.2f} % |")
    floors = [bare_loop_share(model, args.duration) for _ in range(args.repeat)]
    print(f"# floor: a bare loop of SolveSteps calls every 10 ms (no controller, no inputs, no checks, a flat walk) "
          f"spends {100 * statistics.median(floors):.2f} % of its wall time outside Exudyn (median of {args.repeat})")
    sim = BipedSimulation(model, GaitCommand(0.6, 9.5, 0.06, 0.5))
    sim.advance_to(1.0)
    t0 = time.perf_counter()
    for _ in range(20):
        sim.solver.InitializeSolver(sim.mbs, sim.settings)
    init = (time.perf_counter() - t0) / 20
    steps = args.duration / 0.01
    print(f"# re-initialising the solver would cost {1e3 * init:.2f} ms per communication step, "
          f"{init * steps:.1f} s per {args.duration:g} s trial; carrying its state over costs nothing")


def bare_loop_share(model: ModelParameters, duration: float, dt: float = 0.01) -> float:
    """Share of wall time outside Exudyn of the least a Python master can do per communication step
    (set the end time, call ``SolveSteps``): what returning to Python costs by itself. On a CPU whose
    caches Exudyn's solver refills, the first Python after each call runs several times slower than
    warm code (docs/performance.md), so this floor is a property of the machine, not of the loop."""
    sim = BipedSimulation(model, GaitCommand(0.6, 9.5, 0.06, 0.5))
    solver, mbs, settings, it = sim.solver, sim.mbs, sim.settings, sim.solver.it
    inside = 0.0
    with quiet():
        start = time.perf_counter()
        for k in range(int(round(duration / dt))):
            it.endTime = (k + 1) * dt
            t0 = time.perf_counter()
            solver.SolveSteps(mbs, settings)
            inside += time.perf_counter() - t0
        total = time.perf_counter() - start
    return 1.0 - inside / total


if __name__ == "__main__":
    main()
