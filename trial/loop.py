"""The co-simulation loop (the trial engine): the CTRNN controller and the biped, in either engine, in lock-step
(paper Fig. 9).

Each communication step n (``dt``, default 10 ms) over [t_n, t_n+1]:

1. the outputs the controller returned last (computed from its state at t_n) set the ankle springs
   (K, theta0, b) and the tail frequency f of the plant;
2. the ground slope at t_n goes to the controller, which advances to t_n+1 (zero-order hold);
3. the plant (:mod:`~tailwalker.model.plant`) advances the biped to t_n+1 with the slope and command
   of step 1, keeping its solver state.

The controller has no direct feed-through, so there is no algebraic loop; the price is the usual
one-step delay: the plant sees outputs one communication step old. The controller may be the FMU
(:class:`~tailwalker.fmu.slave.FmuController`) or the Python reference; both satisfy
:class:`~tailwalker.controller.interface.Controller`.
"""
from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from tailwalker.controller.interface import COMMUNICATION_STEP, Controller, ControllerSettings
from tailwalker.controller.reference import ReferenceController
from tailwalker.model.parameters import ModelParameters
from tailwalker.model.recording import Recorder
from tailwalker.model.plant import open_plant
from tailwalker.model.solver import quiet
from tailwalker.model.slope import SlopeProfile
from tailwalker.model.status import SOLVER_FAILED

#: the longest a network may settle before a trial [s]: many times the slowest time constant a
#: search uses, and a bound that catches a settling time given in milliseconds
MAX_SETTLE = 60.0


@dataclass
class CosimulationResult:
    """One closed-loop trial: its series, how it ended, where the wall time went, the solver's counts and
    eq. 15's distance."""

    series: dict
    status: str
    message: str
    simulated_time: float
    wall_time: float
    controller_time: float   #: wall seconds inside the controller's step
    plant_time: float        #: wall seconds inside the engine
    setup_time: float        #: wall seconds to reset the controller and build and initialise the biped
    realtime_factor: float
    solver: dict
    #: paper eq. 15: the torso's straight-line ground-plane distance from the start to the end of the
    #: last successful step, whatever the recording rate (a solver failure's own state is not recorded)
    distance: float

    @property
    def overhead_share(self) -> float:
        """Share of the stepping loop's wall time spent outside the engine: the controller and the master
        loop (applying outputs and slope, fall checks, recording); the one-off setup is not counted."""
        loop = self.wall_time - self.setup_time
        return 1.0 - self.plant_time / loop if loop > 0 else float("nan")


def check_settle(settle: float) -> float:
    """A settling time is a finite number of seconds from 0 to :data:`MAX_SETTLE`; else an error naming it."""
    if isinstance(settle, bool) or not isinstance(settle, (int, float)) or not 0.0 <= settle <= MAX_SETTLE:
        raise ValueError(f"network_settle = {settle!r}: expected a time from 0 to {MAX_SETTLE:g} s "
                         f"(0: the network starts at y = 0)")
    return float(settle)


def settled_state(controller: Controller, slope_rad: float, settle: float, dt: float = COMMUNICATION_STEP
                  ) -> tuple[float, float]:
    """The state y the controller's network reaches after ``settle`` s of the slope ``slope_rad`` held,
    from y = 0, in steps of ``dt``: the network switched on with the robot held on the starting ground,
    so that the first command is the one it settles on there and not the output of y = 0. The
    controller must have been reset with the genome; it is left at that state and time."""
    for _ in range(int(round(check_settle(settle) / dt))):
        controller.step(slope_rad, dt)
    return tuple(controller.network_state()[0])


def start_state(genes: Sequence[float] | None, settings: ControllerSettings, settle: float, slope_rad: float
                ) -> tuple[float, float]:
    """The network's state at t = 0 of a trial that starts on ``slope_rad``, for a master outside this
    loop (the exported FMUs and SSP): 0 without a genome or settling, or for a run that settles its
    network (``settle`` s, [trial] network_settle) the state :func:`settled_state` gives there with
    the reference controller."""
    if not check_settle(settle) or genes is None:
        return (0.0, 0.0)
    controller = ReferenceController(settings)
    controller.reset(genes)
    return settled_state(controller, slope_rad, settle)


def cosimulate(controller: Controller, genes: Sequence[float], params: ModelParameters,
               slope: SlopeProfile, duration: float, dt: float = COMMUNICATION_STEP,
               record_every: int = 1, poses: bool = False, settle: float = 0.0) -> CosimulationResult:
    """Run one closed-loop trial; a fall or a solver failure ends it early, never raises.

    ``settle`` [s]: the network first runs this long on the starting slope with the robot held, and
    the trial starts at t = 0 from the state it reached (:func:`settled_state`); 0 starts it at y = 0.

    ``record_every`` samples the time series every that many communication steps; 0 records only the
    first and the last state (the GA's scoring: the distance of eq. 15 needs nothing else). The first
    and the last state are always recorded, so the distance is exact at any rate, and reading the
    state does not change it, so the trajectory is the same at every rate. A solver failure's own
    state is not recorded; :attr:`CosimulationResult.distance` is the distance to the last solved
    state at every rate (the series then ends at its last sample)."""
    if not dt > 0:
        raise ValueError(f"communication step {dt!r}: expected a positive number of seconds")
    if not (isinstance(record_every, int) and record_every >= 0):
        raise ValueError(f"record_every {record_every!r}: expected a whole number >= 0 (0: first and last state only)")
    settle = check_settle(settle)
    wall0 = time.perf_counter()
    out = controller.reset(genes)
    if settle:
        out = controller.reset(genes, settled_state(controller, slope(0.0), settle, dt))
    sim = open_plant(params, out, slope=slope(0.0))
    rec = Recorder(poses=poses)

    def network() -> dict[str, float]:
        y, d, o = controller.network_state()
        return {"y1": y[0], "y2": y[1], "delta1": d[0], "delta2": d[1],
                "out1": o[0], "out2": o[1], "out3": o[2], "out4": o[3]}

    rec.sample(sim, network())
    x0, z0 = sim.torso_ground_position
    setup = time.perf_counter() - wall0
    n = int(round(duration / dt))
    every = record_every or n + 1  # 0: never inside the run, only at its end
    t_controller = 0.0
    plant0 = sim.wall_time
    slopes = [slope(k * dt) for k in range(n)]  # the profile is a function of time only
    with quiet():
        for k in range(n):
            gamma = slopes[k]
            sim.apply(out)
            sim.set_slope(gamma)
            t0 = time.perf_counter()
            out = controller.step(gamma, dt)
            t_controller += time.perf_counter() - t0
            alive = sim.advance_to((k + 1) * dt)
            if sim.status != SOLVER_FAILED and ((k + 1) % every == 0 or not alive or k == n - 1):
                rec.sample(sim, network())
            if not alive:
                break
    wall = time.perf_counter() - wall0
    x1, z1 = sim.torso_ground_position
    return CosimulationResult(series=rec.arrays(), status=sim.status, message=sim.message,
                              simulated_time=sim.time, wall_time=wall, controller_time=t_controller,
                              plant_time=sim.wall_time - plant0, setup_time=setup, realtime_factor=sim.time / wall if wall else float("nan"),
                              solver=sim.solver_statistics(), distance=float(np.hypot(x1 - x0, z1 - z0)))
