"""Measurement: the loop's SSP package in libcosim against ``tailwalker trial``, and the spread of the
25 s distance under a one-ulp change of the communication step.

For a genome file: exports the package as ``tailwalker fmu export-loop --genome FILE`` does, runs it
in libcosim for the trial's duration, and compares with the trial ``tailwalker trial --genome FILE``
runs (same genome, model, controller settings, scenario, step): the torso over the first second and
the whole run, the controller's outputs, the distance at the end. Then the same trial with the
communication step one ulp above and below (the gait is chaotic: this is how far the distance moves
for a change no master should make). Not a test (minutes of simulation); the numbers are in
docs/fmu.md.

    python benchmarks/loop_in_libcosim.py GENOME.json [--out loop.ssp]
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import math
import tempfile
import time
from pathlib import Path

import numpy as np

from tailwalker.trial.trial import run_trial
from tailwalker.fmu.libcosim_run import run_ssp
from tailwalker.evolve.replay import trial_inputs
from tailwalker.studies.cli import main as tailwalker

PLANT = ("torso_x", "torso_y", "torso_z")
CONTROLLER = ("f", "K", "theta0", "b")


def measure(genome: Path, package: Path) -> dict:
    assert tailwalker(["fmu", "export-loop", "--genome", str(genome), "-o", str(package)]) == 0
    genes, scenario, settings, _ = trial_inputs(genome)
    dt = settings.communication_step
    t0 = time.perf_counter()
    own = run_trial(genes, scenario, settings)
    result = {"genome": str(genome), "scenario": scenario.name, "duration_s": scenario.duration,
              "variant": settings.model.solver.variant,
              "trial": {"distance_m": own.fitness, "status": own.status, "wall_s": time.perf_counter() - t0}}
    names = [f"plant.{n}" for n in PLANT + ("distance", "status")] + [f"controller.{n}" for n in CONTROLLER]
    t0 = time.perf_counter()
    got = run_ssp(package, dt, scenario.duration, names)
    s, n1, n = own.series, int(round(1.0 / dt)), min(len(got.time), len(own.series["t"]) - 1)
    result["libcosim"] = {"distance_m": float(got.values["plant.distance"][-1]),
                          "status": int(got.values["plant.status"][-1]), "wall_s": time.perf_counter() - t0}
    result["torso_first_second_max_abs_m"] = max(
        float(np.abs(got.values[f"plant.{k}"][:n1] - s[k][1:n1 + 1]).max()) for k in PLANT)
    result["torso_whole_run_max_abs_m"] = max(
        float(np.abs(got.values[f"plant.{k}"][:n] - s[k][1:n + 1]).max()) for k in PLANT)
    # the controller's outputs after step k are the command the plant applies over step k + 1 (series row k + 2)
    result["controller_outputs_identical"] = all(
        np.array_equal(got.values[f"controller.{k}"][:n - 1], s[k][2:n + 1]) for k in CONTROLLER)
    result["distance_relative_difference"] = result["libcosim"]["distance_m"] / own.fitness - 1
    for label, step in (("step_one_ulp_up", math.nextafter(dt, 1.0)), ("step_one_ulp_down", math.nextafter(dt, 0.0))):
        other = run_trial(genes, scenario, dataclasses.replace(settings, communication_step=step), keep_series=False)
        result[label] = {"step_s": step, "distance_m": other.fitness, "status": other.status,
                         "relative": other.fitness / own.fitness - 1}
    return result


def cli() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("genome", type=Path)
    parser.add_argument("--out", type=Path, help="where to write the package (default: a temporary folder)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        print(json.dumps(measure(args.genome, args.out or Path(tmp) / "loop.ssp"), indent=1))


if __name__ == "__main__":
    cli()
