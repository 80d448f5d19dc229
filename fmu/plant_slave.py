"""The plant FMU's slave: the Exudyn biped behind pythonfmu's FMI 2.0 co-simulation interface.

pythonfmu's binary imports this file from the FMU's resources folder (as a top-level module, so it
imports tailwalker absolutely) inside the host's Python; tailwalker and Exudyn must be installed
there. The slave reads its setup from ``resources/plant.json`` (:mod:`tailwalker.fmu.plant_setup`).

Each ``do_step(t, dt)`` is one communication step of tailwalker's own master
(:func:`~tailwalker.trial.loop.cosimulate`): the inputs f, K, theta0, b and the slope at t are applied,
then the biped advances to t + dt. Times within a nanosecond of a multiple of the first step size
count as that multiple (:func:`~tailwalker.fmu.plant_setup.communication_time`): a master that sums
its steps in floating point, or steps by differences of its time grid (fmpy: 0.01 s, then
0.009999999999999998 s, ...), sees the slope change on the same step and the biped advances to the
same end times as tailwalker's own master. A fall or a solver failure sets ``status``
and the plant stays where it was; the step still returns OK (it is a result). An error (a bad
scenario, an input that is not finite or a negative K) is logged and the call returns an error.
"""
from __future__ import annotations

import math
import sys
from pathlib import Path

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real, String
from pythonfmu.enums import Fmi2Status

try:
    from tailwalker.controller.interface import check_finite
    from tailwalker.fmu.plant_setup import RESOURCE_NAME, PlantSetup, communication_time, parse_scenario
    from tailwalker.fmu.plant_variables import (COMMAND_INPUTS, PLANT_IDENTIFIER, PLANT_VARIABLES,
                                                SLOPE_FROM_INPUT, STATUS_CODES)
    from tailwalker.model.command import GaitCommand
    from tailwalker.model.plant import Plant, open_plant
    from tailwalker.model.status import OK, SOLVER_FAILED
except ImportError as exc:  # the host's Python lacks tailwalker or Exudyn: say so in the FMU's log
    raise ImportError(f"the tailwalker plant FMU runs in the host's Python ({sys.executable}), which needs "
                      f"tailwalker and Exudyn installed: {exc}") from None

_TYPES = {"Real": Real, "Integer": Integer, "String": String}


class TailwalkerPlant(Fmi2Slave):
    """The biped as an FMI 2.0 co-simulation slave (one Exudyn system per instance)."""

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self.modelName = PLANT_IDENTIFIER
        self.setup = PlantSetup.from_json((Path(self.resources) / RESOURCE_NAME).read_text(encoding="utf-8"))
        c = self.setup.command
        self.f, self.K, self.theta0, self.b = c
        self.slope_in = 0.0
        self.slope_source = self.setup.slope_source
        self.scenario = self.setup.scenario
        self.torso_x = self.torso_y = self.torso_z = self.hip_height = self.roll = 0.0
        self.distance = self.progress = self.tail_power = self.tail_energy = self.plant_time = 0.0
        self.status = STATUS_CODES[OK]
        self.sim: Plant | None = None
        self._profile = None
        self._start_time = 0.0
        self._grid: float | None = None  # the first step size: communication points are its multiples
        self._start = (0.0, 0.0)  # torso (x, z) at the start [m]
        for v in PLANT_VARIABLES:
            extra = {"getter": self._current_slope} if v.name == "slope" else {}
            self.register_variable(_TYPES[v.type](v.name, causality=getattr(Fmi2Causality, v.causality),
                                                  variability=getattr(Fmi2Variability, v.variability),
                                                  description=v.description, **extra))

    # ---- the slope -----------------------------------------------------------------------------
    def _slope_at(self, t: float) -> float:
        """The ground slope [rad] at master time ``t``: the scenario's or the slope_in input's."""
        if self.slope_source == SLOPE_FROM_INPUT:
            return check_finite("slope_in", self.slope_in)
        if self._profile is None or self._profile[0] != self.scenario:
            self._profile = (self.scenario, parse_scenario(self.scenario).slope)
        return self._profile[1](t)

    def _current_slope(self) -> float:
        """The slope output: the slope the next step uses (before initialisation: the start one)."""
        return self.sim.slope if self.sim is not None and self.slope_source != SLOPE_FROM_INPUT else \
            self._slope_at(self.plant_time + self._start_time)

    # ---- FMI life cycle ------------------------------------------------------------------------
    def setup_experiment(self, start_time: float, stop_time=None, tolerance=None) -> None:
        self._start_time = float(start_time)

    def exit_initialization_mode(self) -> None:
        """Build the biped at rest on the start slope with the inputs as they are now."""
        self.sim = open_plant(self.setup.model, self._command(), slope=self._slope_at(self._start_time))
        self._start = self.sim.torso_ground_position
        self._read_outputs(power_before=None)
        if self.sim.status != OK:
            self._stopped()

    def do_step(self, current_time: float, step_size: float) -> bool:
        sim = self.sim
        if sim is None:
            self.log("do_step before initialisation", Fmi2Status.error)
            return False
        if sim.status != OK:  # a fall or a solver failure ended the walk: the plant stays
            return True
        if self._grid is None:
            self._grid = step_size
        start = communication_time(current_time, self._grid)
        end = communication_time(current_time + step_size, self._grid)
        here = sim.time + self._start_time
        if abs(start - here) > 1e-6:
            self.log(f"do_step at t = {current_time!r} s, but the plant is at {here!r} s", Fmi2Status.error)
            return False
        try:
            sim.apply(self._command())
            sim.set_slope(self._slope_at(start))
        except ValueError as exc:
            self.log(f"do_step at t = {current_time!r} s: {exc}", Fmi2Status.error)
            return False
        power = self.tail_power
        sim.advance_to(end - self._start_time)
        if sim.status != SOLVER_FAILED:  # a failed state is not a physical one: keep the last solved outputs
            self._read_outputs(power_before=power)
        if sim.status != OK:
            self._stopped()
        elif self.slope_source != SLOPE_FROM_INPUT:
            sim.set_slope(self._slope_at(end))  # the slope output is the one in force from t + dt on
        return True

    # ---- the command and the outputs ----------------------------------------------------------
    def _command_values(self) -> tuple[float, float, float, float]:
        return tuple(float(getattr(self, name)) for name in COMMAND_INPUTS)  # type: ignore[return-value]

    def _command(self) -> GaitCommand:
        return GaitCommand(*self._command_values())

    def _stopped(self) -> None:
        self.status = STATUS_CODES[self.sim.status]
        self.log(f"the walk ended at t = {self.plant_time:g} s: {self.sim.status}"
                 + (f" ({self.sim.message})" if self.sim.message else ""), Fmi2Status.warning)

    def _read_outputs(self, power_before: float | None) -> None:
        sim = self.sim
        x, y, z = (float(v) for v in sim.body_position("torso"))
        self.torso_x, self.torso_y, self.torso_z, self.hip_height = x, y, z, y
        self.roll = sim.roll()
        gx, gz = sim.torso_ground_position
        self.distance = math.hypot(gx - self._start[0], gz - self._start[1])
        self.progress = gx - self._start[0]
        _, qd, _, torque = sim.tail_state()
        self.tail_power = torque * qd
        if power_before is not None:
            self.tail_energy += 0.5 * (abs(self.tail_power) + abs(power_before)) * (sim.time - self.plant_time)
        self.plant_time = sim.time
