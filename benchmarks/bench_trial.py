"""Benchmark: a closed-loop ``paper`` trial (FMU controller + Exudyn biped), and where its time goes.

Prints the real-time factor (median of --repeat runs), the one-off setup time, and the share of the
stepping loop's wall time spent inside the FMU's step, inside Exudyn, and in the rest of the master
loop (applying outputs and slope, fall checks, recording), for the scoring mode the GA uses (only the
first and last state are recorded), 10 Hz recording and the full recording mode of ``tailwalker
trial``; the floor (what a bare loop of ``SolveSteps`` calls spends outside Exudyn, see
:func:`bare_loop_share`); and what re-initialising Exudyn's solver at every communication step would
cost instead of carrying its state over. Not a test: run it on an otherwise idle machine and record the output in
docs/performance.md.

    python benchmarks/bench_trial.py [--duration 25] [--repeat 3] [--variant minimal] [--cold] [--genomes N]

``--cold`` adds what single calls cost right after ``SolveSteps`` returns and warm; ``--genomes N``
the real-time factor of N random genomes' GA-scoring trials in a row (what a GA worker does; run it
under both Exudyn builds, ``EXUDYN_MODULE=fast`` or not, to compare them).
"""
from __future__ import annotations

import argparse
import platform
import statistics
import time

import exudyn as exu
import numpy as np

from tailwalker.controller.genome import random_genome
from tailwalker.trial.loop import cosimulate
from tailwalker.model.scenarios import get_scenario
from tailwalker.trial.trial import TrialSettings, run_trial, worker_controller
from tailwalker.model.engine import engine
from tailwalker.model.parameters import ModelParameters
from tailwalker.model.command import FLAT_GAIT
from tailwalker.model.simulation import BipedSimulation
from tailwalker.model.solver import quiet

#: the flat walk of the benchmarks without a controller (bench_model.py's, inside Table 2's ranges)
FLAT_WALK = FLAT_GAIT
#: the communication step of every loop timed here [s] (the master's default)
STEP = 0.01


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=25.0)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--variant", default="minimal", choices=("minimal", "redundant"))
    ap.add_argument("--cold", action="store_true", help="also time single calls right after SolveSteps and warm")
    ap.add_argument("--genomes", type=int, default=0, help="also run N random genomes' trials in a row")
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
          "rest of the loop share | outside Exudyn per step |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    modes = (("first and last state (GA scoring)", 0), ("every 100 ms", 10), ("every 10 ms (full series)", 1))
    for label, every in modes:
        rows = []
        for _ in range(args.repeat):
            co = cosimulate(controller, genes, model, scenario.slope, scenario.duration, dt=STEP, record_every=every)
            loop = co.wall_time - co.setup_time
            steps = co.simulated_time / STEP
            rows.append((co.realtime_factor, co.setup_time, co.controller_time / loop, co.plant_time / loop,
                         (loop - co.plant_time) / steps))
        rtf, setup, fmu, plant, outside = (statistics.median(x) for x in zip(*rows))
        print(f"| {label} | {rtf:.2f} | {setup:.3f} s | {100 * fmu:.2f} % | {100 * plant:.1f} % | "
              f"{100 * (1 - fmu - plant):.2f} % | {1e6 * outside:.1f} us |")
    floors = [bare_loop_share(model, args.duration) for _ in range(args.repeat)]
    print(f"# floor: a bare loop of SolveSteps calls every 10 ms (no controller, no inputs, no checks, a flat walk) "
          f"spends {100 * statistics.median(floors):.2f} % of its wall time outside Exudyn (median of {args.repeat})")
    sim = BipedSimulation(model, FLAT_WALK)
    sim.advance_to(1.0)
    t0 = time.perf_counter()
    for _ in range(20):
        sim.solver.InitializeSolver(sim.mbs, sim.settings)
    init = (time.perf_counter() - t0) / 20
    steps = args.duration / STEP
    print(f"# re-initialising the solver would cost {1e3 * init:.2f} ms per communication step, "
          f"{init * steps:.1f} s per {args.duration:g} s trial; carrying its state over costs nothing")
    if args.cold:
        print_cold_costs(model)
    if args.genomes:
        print_genome_batch(settings, scenario, args.genomes)


def bare_loop_share(model: ModelParameters, duration: float, dt: float = STEP) -> float:
    """Share of wall time outside Exudyn of the least a Python master can do per communication step
    (set the end time, call ``SolveSteps``): what returning to Python costs by itself. On a CPU whose
    caches Exudyn's solver refills, the first Python after each call runs several times slower than
    warm code (docs/performance.md), so this floor is a property of the machine, not of the loop."""
    sim = BipedSimulation(model, FLAT_WALK)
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


def print_cold_costs(model: ModelParameters, steps: int = 300) -> None:
    """Microseconds of single calls made right after ``SolveSteps`` returns (in a loop of 10 ms
    communication steps) and of the same calls repeated at once (warm)."""
    sim = BipedSimulation(model, FLAT_WALK)
    sim.advance_to(0.5)
    mbs, solver, settings, it = sim.mbs, sim.solver, sim.settings, sim.solver.it
    node, springs, coords, rotation = sim._torso_node, sim._springs, exu.OutputVariableType.Coordinates, exu.OutputVariableType.Rotation
    names = ("first attribute read (it.currentStepIndex)", "torso node coordinates (GetNodeOutput)",
             "first ankle angle (GetObjectOutput)", "second ankle angle", "torso node coordinates again (warm)")
    cold = dict.fromkeys(names, 0.0)
    t = time.perf_counter
    with quiet():
        for k in range(steps):
            it.endTime = 0.5 + (k + 1) * STEP
            solver.SolveSteps(mbs, settings)
            t0 = t(); int(it.currentStepIndex)
            t1 = t(); mbs.GetNodeOutput(node, coords)
            t2 = t(); mbs.GetObjectOutput(springs[0], rotation)
            t3 = t(); mbs.GetObjectOutput(springs[1], rotation)
            t4 = t(); mbs.GetNodeOutput(node, coords)
            t5 = t()
            for name, dt in zip(names, (t1 - t0, t2 - t1, t3 - t2, t4 - t3, t5 - t4)):
                cold[name] += dt
        sim.time = 0.5 + steps * STEP
        inputs_cold = 0.0
        for k in range(steps):
            it.endTime = sim.time + STEP
            solver.SolveSteps(mbs, settings)
            sim.time += STEP
            t0 = t(); sim.apply(FLAT_GAIT._replace(K=9.5 + 1e-9 * (k % 2))); inputs_cold += t() - t0
    n = 2000
    t0 = t()
    for k in range(n):
        sim.apply(FLAT_GAIT._replace(K=9.5 + 1e-9 * (k % 2)))
    inputs_warm = (t() - t0) / n
    t0 = t()
    for _ in range(n):
        sim._is_up()
    fall_warm = (t() - t0) / n
    print(f"# right after SolveSteps ({model.solver.variant}, mean of {steps} communication steps) [us]: "
          + "; ".join(f"{name} {1e6 * v / steps:.1f}" for name, v in cold.items())
          + f"; apply (six SetObjectParameter) {1e6 * inputs_cold / steps:.1f}")
    print(f"# warm, repeated {n} times [us]: apply {1e6 * inputs_warm:.1f}; the fall check {1e6 * fall_warm:.1f}")


def print_genome_batch(settings: TrialSettings, scenario, n: int, seed: int = 11) -> None:
    """Real-time factor of ``n`` random genomes' GA-scoring trials run one after the other."""
    rng = np.random.default_rng(seed)
    genomes = [random_genome(rng) for _ in range(n)]
    start, simulated, statuses = time.perf_counter(), 0.0, []
    for genes in genomes:
        result = run_trial(genes, scenario, settings)
        simulated += result.summary["simulated_time_s"]
        statuses.append(result.status)
    wall = time.perf_counter() - start
    print(f"# {n} random genomes (seed {seed}), {scenario.name} trials in a row, GA scoring: {simulated:.1f} s "
          f"simulated in {wall:.1f} s, real-time factor {simulated / wall:.2f} ({statuses.count('ok')} ok, "
          f"{statuses.count('fell')} fell, {statuses.count('solver-failed')} solver-failed)")


if __name__ == "__main__":
    main()
