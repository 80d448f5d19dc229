"""Benchmark: a closed-loop ``paper`` trial (FMU controller + Exudyn biped), and where its time goes.

Prints the real-time factor (median of --repeat runs), the one-off setup time, and the share of the
stepping loop's wall time spent inside the FMU's step, inside Exudyn, and in the rest of the master
loop (applying outputs and slope, fall checks, recording), for the scoring mode the GA uses (only the
first and last state are recorded), 10 Hz recording and the full recording mode of ``tailwalker
trial``; and what re-initialising Exudyn's solver at every communication step would cost instead of
carrying its state over. Not a test: run it on an otherwise idle machine and record the output in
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
from tailwalker.model.parameters import ModelParameters
from tailwalker.model.simulation import BipedSimulation, GaitCommand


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
    print(f"# {platform.machine()}, Python {platform.python_version()}; variant {args.variant}; "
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
    sim = BipedSimulation(model, GaitCommand(0.6, 9.5, 0.06, 0.5))
    sim.advance_to(1.0)
    t0 = time.perf_counter()
    for _ in range(20):
        sim.solver.InitializeSolver(sim.mbs, sim.settings)
    init = (time.perf_counter() - t0) / 20
    steps = args.duration / 0.01
    print(f"# re-initialising the solver would cost {1e3 * init:.2f} ms per communication step, "
          f"{init * steps:.1f} s per {args.duration:g} s trial; carrying its state over costs nothing")


if __name__ == "__main__":
    main()
