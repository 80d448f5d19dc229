"""A trial: (genome, scenario, settings) -> fitness, status and every signal the figures need.

A pure function of its inputs (:func:`run_trial`), so the GA and every study can hand trials to any
``concurrent.futures`` executor. Each worker process keeps one controller instance (one loaded FMU)
and resets it per trial: :func:`worker_controller` caches it per process and settings.
"""
from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass, field
from typing import Literal, Sequence

from tailwalker.controller.genome import check_genome
from tailwalker.controller.interface import COMMUNICATION_STEP, Controller, ControllerSettings
from tailwalker.fmu.sources import FMI_VERSION
from tailwalker.controller.reference import ReferenceController
from tailwalker.model.engine import engine
from tailwalker.model.gait import summarize
from tailwalker.model.parameters import ModelParameters
from tailwalker.model.status import SOLVER_FAILED

from .loop import check_settle, cosimulate
from tailwalker.model.scenarios import Scenario
from .walking import Progress

ControllerKind = Literal["fmu", "reference"]


@dataclass(frozen=True, repr=False)
class TrialSettings:
    """How trials are simulated: the robot, the controller implementation, the communication step."""

    model: ModelParameters = field(default_factory=ModelParameters)
    controller: ControllerKind = "fmu"
    fmi_version: int = FMI_VERSION
    controller_settings: ControllerSettings = field(default_factory=ControllerSettings)
    communication_step: float = COMMUNICATION_STEP  #: s
    #: how long the network runs on the starting slope, the robot held, before t = 0 [s]
    #: (:func:`~.loop.settled_state`); 0, the paper's start, begins every trial at y = 0
    network_settle: float = 0.0

    def __repr__(self) -> str:
        """The dataclass's repr, with ``network_settle`` left out while it is 0: the studies key their
        recorded trials by their arguments' reprs (studies/jobs.py), so trials made before the key
        existed keep their keys, and a settled trial gets its own."""
        shown = [f for f in dataclasses.fields(self) if f.name != "network_settle" or self.network_settle]
        return f"{type(self).__name__}({', '.join(f'{f.name}={getattr(self, f.name)!r}' for f in shown)})"

    def __post_init__(self) -> None:
        check_settle(self.network_settle)
        if self.controller not in ("fmu", "reference"):
            raise ValueError(f"controller {self.controller!r}: expected 'fmu' or 'reference'")
        if self.fmi_version not in (2, 3):
            raise ValueError(f"fmi_version {self.fmi_version!r}: expected 2 or 3")
        if not (math.isfinite(self.communication_step) and 0 < self.communication_step <= 0.1):
            raise ValueError(f"communication_step {self.communication_step!r}: expected a number in (0, 0.1] s")


@dataclass
class TrialResult:
    """Fitness (paper eq. 15, m), how the trial ended, gait statistics and time series."""

    fitness: float
    status: str
    message: str
    summary: dict
    series: dict


@functools.lru_cache(maxsize=4)
def worker_controller(kind: ControllerKind, fmi_version: int, settings: ControllerSettings) -> Controller:
    """This process's controller instance for these settings (one FMU load per worker)."""
    if kind == "reference":
        return ReferenceController(settings)
    from tailwalker.fmu.slave import FmuController

    return FmuController(fmi_version=fmi_version, settings=settings)


def run_trial(genes: Sequence[float], scenario: Scenario, settings: TrialSettings | None = None,
              keep_series: bool = True, poses: bool = False) -> TrialResult:
    """Simulate one genome on one scenario. Bad genes raise GenomeError before any simulation;
    a fall or a solver failure is a result (status), scored with the distance reached."""
    settings = settings or TrialSettings()
    genes = check_genome(genes)
    controller = worker_controller(settings.controller, settings.fmi_version, settings.controller_settings)
    # scoring needs only the distance (eq. 15): record the first and last state; the gait statistics of
    # the summary are then not available (NaN)
    co = cosimulate(controller, genes, settings.model, scenario.slope, scenario.duration,
                    dt=settings.communication_step, poses=poses, record_every=1 if keep_series else 0,
                    settle=settings.network_settle)
    gait = summarize(co.series)
    # eq. 15 to the last solved state: equal to the series' own distance, except after a solver
    # failure when not every step was recorded
    gait["distance_m"] = co.distance
    # beside it the signed forward progress: the torso's x at the last sample less at the first
    # (negative: it went backwards), which eq. 15's distance cannot tell; unknown (NaN) after a solver
    # failure when only the first state was recorded
    unrecorded_end = co.status == SOLVER_FAILED and not keep_series
    forward = math.nan if unrecorded_end else Progress.of(co.series).forward
    keys = list(gait)
    keys.insert(keys.index("distance_m") + 1, "forward_m")
    gait = {k: forward if k == "forward_m" else gait[k] for k in keys}
    if not keep_series:  # two samples: the tail energy's trapezoid would be meaningless
        gait["tail_energy_J"] = float("nan")
    summary = {**gait, "fitness_m": gait["distance_m"], "status": co.status, "message": co.message,
               "simulated_time_s": co.simulated_time, "wall_time_s": co.wall_time,
               "realtime_factor": co.realtime_factor, "controller_share": co.controller_time / co.wall_time,
               "overhead_share": co.overhead_share, "solver": co.solver, "scenario": scenario.describe(),
               "genes": list(genes), "controller": settings.controller, "engine": settings.model.solver.engine,
               "variant": settings.model.solver.variant,
               "communication_step_s": settings.communication_step, **engine()}
    return TrialResult(fitness=float(gait["distance_m"]), status=co.status, message=co.message, summary=summary,
                       series=co.series if keep_series else {})
