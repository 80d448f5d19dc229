"""One open-loop run: the biped with a given (constant or scheduled) gait command on a slope profile.

This is what ``tailwalker simulate`` does, and the physics tests' workhorse. The closed loop with the
CTRNN controller (trial/loop.py) drives :class:`~.simulation.BipedSimulation` the same way, with the
controller in place of the schedule.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from .engine import engine
from .gait import summarize
from .parameters import ModelParameters, to_dict
from .recording import Recorder
from .command import GaitCommand
from .plant import open_plant
from .status import SOLVER_FAILED
from .slope import SlopeProfile

Schedule = Callable[[float], GaitCommand]


@dataclass
class RunResult:
    """Time series, gait statistics and how the run ended."""

    series: dict[str, np.ndarray]
    summary: dict[str, object]
    status: str
    message: str = ""


def constant(command: GaitCommand) -> Schedule:
    """A schedule that never changes."""
    return lambda t: command


def run(params: ModelParameters, schedule: GaitCommand | Schedule, slope: SlopeProfile,
        duration: float, tail_direction: float = 1.0,
        progress: Callable[[float], None] | None = None) -> RunResult:
    """Simulate ``duration`` seconds; inputs change only at record steps (``solver.record_step``)."""
    if not (math.isfinite(duration) and duration > 0):
        raise ValueError(f"duration {duration!r}: expected a positive number of seconds")
    plan = constant(schedule) if isinstance(schedule, GaitCommand) else schedule
    sim = open_plant(params, plan(0.0), slope=slope(0.0), tail_direction=tail_direction)
    rec = Recorder()
    dt = params.solver.record_step
    rec.sample(sim)
    n = int(round(duration / dt))
    for k in range(n):
        t = k * dt
        sim.apply(plan(t))
        sim.set_slope(slope(t))
        alive = sim.advance_to((k + 1) * dt)
        if sim.status != SOLVER_FAILED:
            rec.sample(sim)
        if progress is not None:
            progress(sim.time)
        if not alive:
            break
    series = rec.arrays()
    summary: dict[str, object] = dict(summarize(series))
    summary.update(status=sim.status, message=sim.message, simulated_time_s=sim.time,
                   realtime_factor=sim.realtime_factor, engine=params.solver.engine, variant=params.solver.variant,
                   **engine(),
                   solver=sim.solver_statistics(), parameters=to_dict(params))
    return RunResult(series=series, summary=summary, status=sim.status, message=sim.message)
