"""Benchmark: the same GA-scoring trials in Exudyn and in MuJoCo, in one run, and what a paper-scale
evolution costs in each.

Each engine scores the same random genomes on the ``paper`` scenario (25 s, FMU controller, the GA's
scoring mode: only the first and last state recorded), interleaved engine by engine so both see the
same machine load. Prints per engine: CPU seconds per trial, trials per minute per core, the
simulated seconds per CPU second, and the CPU time of a paper-scale evolution (1055 trials, the
paper's GA from generation 0) at the mean simulated length of these trials, divided over 2 cores;
then where a MuJoCo step's time goes: the plant's loop (tail command and roll stop in Python, then
``mj_step``) against bare ``mj_step`` calls on the same walking state.
Not a test: run it on an otherwise idle machine and record its output in docs/performance.md.

    python benchmarks/bench_engines.py [--genomes 8] [--repeat 2]
"""
from __future__ import annotations

import argparse
import dataclasses
import platform
import time

import numpy as np

from tailwalker.controller.genome import random_genome
from tailwalker.evolve.config import evolution_settings
from tailwalker.model.scenarios import get_scenario
from tailwalker.trial.trial import run_trial
from tailwalker.model.engine import engine

#: trials of a paper-scale evolution: 20 in generation 0, then 15 new genomes in each of 69 more
PAPER_TRIALS = 20 + 69 * 15


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--genomes", type=int, default=8, help="random genomes, each scored once per engine and repeat")
    ap.add_argument("--repeat", type=int, default=2)
    args = ap.parse_args()
    base = evolution_settings()
    settings = {e: dataclasses.replace(base, model=base.model.replace(solver={"engine": e})) for e in ("exudyn", "mujoco")}
    rng = np.random.default_rng(11)
    genomes = [random_genome(rng) for _ in range(args.genomes)]
    scenario = get_scenario("paper")
    eng = engine()
    print(f"# {platform.machine()}, Python {platform.python_version()}, Exudyn {eng['exudyn']} ({eng['exudyn_module']}), "
          f"MuJoCo {eng.get('mujoco', 'not installed')}; paper scenario 25 s, FMU controller, GA scoring mode; "
          f"{args.genomes} random genomes x {args.repeat}")
    cpu = {e: 0.0 for e in settings}
    simulated = {e: 0.0 for e in settings}
    ended = {e: [] for e in settings}
    for name, s in settings.items():  # warm up: the FMU load and the first model build
        run_trial(genomes[0], scenario.with_duration(0.1), s, keep_series=False)
    for _ in range(args.repeat):
        for g in genomes:
            for name, s in settings.items():
                t = time.process_time()
                r = run_trial(g, scenario, s, keep_series=False)
                cpu[name] += time.process_time() - t
                simulated[name] += r.summary["simulated_time_s"]
                ended[name].append(r.status)
    n = args.genomes * args.repeat
    print("| engine | CPU s per trial | trials per minute per core | simulated s per CPU s | "
          "paper-scale evolution, CPU min / on 2 cores | trials ok |")
    print("| --- | --- | --- | --- | --- | --- |")
    for name in settings:
        per = cpu[name] / n
        print(f"| {name} | {per:.3f} | {60 / per:.0f} | {simulated[name] / cpu[name]:.1f} | "
              f"{PAPER_TRIALS * per / 60:.1f} / {PAPER_TRIALS * per / 120:.1f} | "
              f"{sum(x == 'ok' for x in ended[name])}/{n} |")
    print(f"# MuJoCo is {cpu['exudyn'] / cpu['mujoco']:.1f} times faster per trial (CPU time; the mean simulated length "
          f"of a trial: {simulated['exudyn'] / n:.1f} s in Exudyn, {simulated['mujoco'] / n:.1f} s in MuJoCo)")
    mujoco_step_cost()


def mujoco_step_cost(steps: int = 5000) -> None:
    """Microseconds per 1 ms step of a level walk (f 0.6, after 5 s): the plant's loop and bare
    ``mj_step`` from the same state, one after the other."""
    import mujoco

    from tailwalker.model.command import FLAT_GAIT
    from tailwalker.model.plant import open_plant

    sim = open_plant(evolution_settings().model.replace(solver={"engine": "mujoco"}), FLAT_GAIT)
    sim.advance_to(5.0)
    t = time.process_time()
    sim.advance_to(5.0 + steps * sim.model.opt.timestep)
    loop = (time.process_time() - t) / steps
    t = time.process_time()
    for _ in range(steps):
        mujoco.mj_step(sim.model, sim.data)
    bare = (time.process_time() - t) / steps
    print(f"# MuJoCo, level walk at 5 s ({sim.data.ncon} contacts, {sim.data.nefc} constraint rows): "
          f"{loop * 1e6:.1f} us per step in the plant's loop, {bare * 1e6:.1f} us of them in mj_step")


if __name__ == "__main__":
    main()
