"""Cost per communication step of the CTRNN controller: FMU through fmpy (FMI 2 and 3) and the Python reference.

Run: python benchmarks/bench_fmu.py [--steps N]. Prints one table (microseconds per call, best of 5
repeats). Not a test: numbers depend on the machine; docs/performance.md records a run.
"""
from __future__ import annotations

import argparse
import platform
import time
from typing import Callable

import numpy as np

from tailwalker.controller import ControllerSettings, Integrator, ReferenceController, random_genome
from tailwalker.fmu.cache import cached_fmu
from tailwalker.fmu.slave import FmuController


def best_per_call(fn: Callable[[], object], calls: int, repeats: int = 5) -> float:
    """Best mean time of ``calls`` calls over ``repeats`` runs, in microseconds."""
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(calls):
            fn()
        best = min(best, (time.perf_counter() - start) / calls)
    return best * 1e6


def fmpy_api_step(version: int, genes) -> Callable[[], object]:
    """setReal + doStep + getReal through fmpy's own FMU2Slave/FMU3Slave methods (for comparison)."""
    import fmpy
    from fmpy.fmi2 import FMU2Slave
    from fmpy.fmi3 import FMU3Slave

    path = str(cached_fmu(version))
    md = fmpy.read_model_description(path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    cls = FMU2Slave if version == 2 else FMU3Slave
    fmu = cls(guid=md.guid, unzipDirectory=fmpy.extract(path), modelIdentifier="tailwalker_ctrnn")
    fmu.instantiate()
    set_, get = (fmu.setReal, fmu.getReal) if version == 2 else (fmu.setFloat64, fmu.getFloat64)
    set_([vr[f"gene[{i}]"] for i in range(1, 25)], list(genes))
    if version == 2:
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
    else:
        fmu.enterInitializationMode(startTime=0.0)
    fmu.exitInitializationMode()
    slope, outputs = [vr["slope"]], [vr[n] for n in ("f", "K", "theta0", "b")]
    state = {"t": 0.0}

    def step():
        set_(slope, [0.05])
        fmu.doStep(state["t"], 1e-3)
        state["t"] += 1e-3
        return get(outputs)

    return step


def agreement(version: int, seeds=(1, 2, 3)) -> float:
    """max |FMU - reference| of the outputs over the paper's 25 s staircase, dt 10 ms, RK4 1 ms."""
    worst = 0.0
    with FmuController(fmi_version=version) as fmu:
        ref = ReferenceController(fmu.settings)
        for seed in seeds:
            genes = random_genome(np.random.default_rng(seed))
            fmu.reset(genes)
            ref.reset(genes)
            for n in range(2500):
                slope = np.radians(2.0 * min(n // 500, 4))
                a, b = fmu.step(slope, 0.01), ref.step(slope, 0.01)
                worst = max(worst, max(abs(x - y) for x, y in zip(a, b)))
    return worst


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=20000, help="calls per timing run")
    args = parser.parse_args()
    genes = random_genome(np.random.default_rng(1))
    settings = ControllerSettings(Integrator.RK4, 1e-3)
    n = args.steps
    print(f"# {platform.processor() or platform.machine()}, Python {platform.python_version()}; "
          f"RK4, internal step 1 ms; best of 5 x {n} calls")
    print("| what | dt = 1 ms (1 internal step) [us] | dt = 10 ms (10 internal steps) [us] |")
    print("| --- | --- | --- |")
    for version in (2, 3):
        with FmuController(fmi_version=version, settings=settings) as ctrl:
            ctrl.reset(genes)
            one = best_per_call(lambda: ctrl.step(0.05, 1e-3), n)
            ten = best_per_call(lambda: ctrl.step(0.05, 1e-2), n)
            reset = best_per_call(lambda: ctrl.reset(genes), n // 10)
        print(f"| FmuController FMI {version} step | {one:.2f} | {ten:.2f} |")
        print(f"| FmuController FMI {version} reset (per trial) | {reset:.2f} | |")
        print(f"| fmpy FMU{version}Slave set/doStep/get | {best_per_call(fmpy_api_step(version, genes), n):.2f} | |")
    ref = ReferenceController(settings)
    ref.reset(genes)
    one = best_per_call(lambda: ref.step(0.05, 1e-3), n // 4)
    ten = best_per_call(lambda: ref.step(0.05, 1e-2), n // 10)
    print(f"| ReferenceController (Python) step | {one:.2f} | {ten:.2f} |")
    print(f"| ReferenceController reset | {best_per_call(lambda: ref.reset(genes), n // 10):.2f} | |")
    for version in (2, 3):
        print(f"# FMI {version} vs reference, 25 s staircase, 3 genomes: max |difference| of outputs = "
              f"{agreement(version):.3g}")


if __name__ == "__main__":
    main()
