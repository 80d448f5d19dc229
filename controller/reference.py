"""The reference controller: the CTRNN in pure Python, implementing :class:`Controller`.

It is the yardstick the FMU is tested against and a dependency-free controller for quick runs.
"""
from __future__ import annotations

from typing import Sequence

from .genome import decode
from .interface import ControllerSettings, NetworkState, StateProperties, check_finite
from .network import CtrnnDynamics
from tailwalker.model.command import GaitCommand



class ReferenceController(StateProperties):
    """CTRNN controller in Python (see :mod:`tailwalker.controller.interface` for the timing contract)."""

    def __init__(self, settings: ControllerSettings | None = None) -> None:
        self.settings = settings or ControllerSettings()
        self._dyn: CtrnnDynamics | None = None
        self._y = (0.0, 0.0)
        self._slope = 0.0
        self._time = 0.0

    def reset(self, genes: Sequence[float], y0: Sequence[float] | None = None) -> GaitCommand:
        """Decode the genome (raises GenomeError if invalid) and start at t = 0, y = y0 (default 0)."""
        self._dyn = CtrnnDynamics(decode(genes, self.settings.tau_map))
        if y0 is None:
            self._y = (0.0, 0.0)
        else:
            if len(y0) != 2:
                raise ValueError(f"y0 has {len(y0)} values, expected 2")
            self._y = (check_finite("y0[1]", y0[0]), check_finite("y0[2]", y0[1]))
        self._slope = 0.0
        self._time = 0.0
        return self.outputs

    def _dynamics(self) -> CtrnnDynamics:
        if self._dyn is None:
            raise RuntimeError("ReferenceController.reset(genes) must be called before stepping")
        return self._dyn

    def step(self, slope_rad: float, dt: float) -> GaitCommand:
        """Advance by dt with the slope held; return the outputs from the new state."""
        dyn = self._dynamics()
        slope = check_finite("slope", slope_rad)
        dt = check_finite("dt", dt, positive=True)
        s = self.settings
        self._y = dyn.advance(self._y[0], self._y[1], s.slope_scale * slope, dt, s.internal_step, s.integrator)
        self._slope = slope
        self._time += dt
        return self.outputs

    def network_state(self) -> NetworkState:
        """y, delta (eq. 14 with the slope of the last step) and out (eq. 12) from the current state."""
        dyn = self._dynamics()
        y1, y2 = self._y
        return self._y, dyn.delta(y1, y2, *dyn.input_current(self.settings.slope_scale * self._slope)), dyn.out(y1, y2)

    @property
    def y(self) -> tuple[float, float]:
        """Hidden neuron states y_1, y_2 (also before the first reset: the start state)."""
        return self._y

    @property
    def outputs(self) -> GaitCommand:
        return self.settings.ranges.scale(self.out)
