"""The controller interface the co-simulation master drives, and the settings both implementations share.

Timing contract (same for :class:`~tailwalker.controller.reference.ReferenceController` and
:class:`~tailwalker.fmu.slave.FmuController`):

- Outputs (f, K, theta0, b) and out_1..out_4 are functions of the network state y only: there is no
  direct feed-through from the slope to the outputs.
- ``reset(genes)`` sets t = 0, y = y0 (default 0) and the slope to 0, and returns the outputs at t = 0.
- ``step(slope, dt)`` holds ``slope`` constant over [t_n, t_n + dt] (zero-order hold), advances the
  state, and returns the outputs computed from y(t_n + dt).
- A master therefore applies, during its step n, the outputs returned by the previous call (computed
  from y(t_n)), then calls ``step(slope(t_n), dt)``: the usual one-step delay of co-simulation.
- ``delta`` (eq. 14) depends on the input too; it is evaluated at the current y with the slope of the
  last step (0 after reset), i.e. the value that drove dy/dt at the end of that step.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Protocol, Sequence, runtime_checkable

from .genome import TAU_MAPS, check_tau_map
from .network import Integrator
from tailwalker.model.command import GaitCommand

from .outputs import OutputRanges


#: the communication step of the co-simulation loop [s]: the controller holds the slope and the plant
#: the gait command over it (a tenth of the fastest time constant, far below a stride of about 1.7 s)
COMMUNICATION_STEP = 0.01

#: slope unit -> factor from radians (the controller's input is always given in radians)
SLOPE_SCALES = {"rad": 1.0, "deg": 180.0 / math.pi}


class ControllerInputError(ValueError):
    """A slope, step size or setting that is not a finite number in its allowed range."""


def check_finite(name: str, value: float, positive: bool = False) -> float:
    """Return value as float if finite (and > 0 when ``positive``), else raise ControllerInputError."""
    v = float(value)
    if not math.isfinite(v) or (positive and v <= 0.0):
        expected = "a finite number > 0" if positive else "a finite number"
        raise ControllerInputError(f"{name} = {value!r}, expected {expected}")
    return v


@dataclass(frozen=True)
class ControllerSettings:
    """Integration settings and output ranges shared by every controller implementation."""

    integrator: Integrator = Integrator.RK4
    internal_step: float = 1e-3  # nominal internal step [s]; each communication step is split evenly
    ranges: OutputRanges = field(default_factory=OutputRanges)
    #: the unit the network reads the slope in, x = g * gamma (eq. 8): "rad" (our reading, the default)
    #: or "deg" (the paper gives every slope in degrees and leaves eq. 8's unit open; with g in
    #: [-5, 5], 8 degrees gives x up to 0.7 in radians but 40 in degrees, a saturating input)
    slope_unit: str = "rad"
    #: how the genes of the two time constants map onto [0.1, 100] s: "linear" (the paper, the default)
    #: or "log" (tau = 0.1 * 1000**gene; :data:`~.genome.TAU_MAPS`)
    tau_map: str = "linear"

    def __post_init__(self) -> None:
        check_finite("internal_step", self.internal_step, positive=True)
        object.__setattr__(self, "integrator", Integrator(self.integrator))
        if self.slope_unit not in SLOPE_SCALES:
            raise ControllerInputError(f"slope_unit = {self.slope_unit!r}, expected one of {', '.join(SLOPE_SCALES)}")
        try:
            check_tau_map(self.tau_map)
        except ValueError as exc:  # the genome's own check, as this module's error
            raise ControllerInputError(str(exc)) from None

    @property
    def slope_scale(self) -> float:
        """What the slope in radians is multiplied by before the gain: 1 or 180/pi."""
        return SLOPE_SCALES[self.slope_unit]

    @property
    def tau_map_code(self) -> int:
        """The FMU's integer for :attr:`tau_map`: its index in :data:`~.genome.TAU_MAPS` (0 linear, 1 log)."""
        return TAU_MAPS.index(self.tau_map)


#: the network's state as :class:`Controller` shows it: (y_1, y_2), (Delta_h1, Delta_h2), out_1..out_4
NetworkState = tuple[tuple[float, float], tuple[float, float], tuple[float, float, float, float]]


class StateProperties:
    """``time``, ``y``, ``delta`` and ``out`` of :class:`Controller` for an implementation that keeps
    its time in ``_time`` and reads its whole network state in one call of :meth:`network_state`:
    what both implementations share."""

    _time: float

    def network_state(self) -> NetworkState:
        """y, delta and out now, read together."""
        raise NotImplementedError

    @property
    def time(self) -> float:
        """Current time [s] since reset."""
        return self._time

    @property
    def y(self) -> tuple[float, float]:
        """Hidden neuron states y_1, y_2."""
        return self.network_state()[0]

    @property
    def delta(self) -> tuple[float, float]:
        """Delta_h1, Delta_h2 of eq. 14 (current y, slope of the last step)."""
        return self.network_state()[1]

    @property
    def out(self) -> tuple[float, float, float, float]:
        """Network outputs out_1..out_4 in (0, 1)."""
        return self.network_state()[2]


@runtime_checkable
class Controller(Protocol):
    """What the co-simulation master needs from a controller (see the module docstring for timing)."""

    def reset(self, genes: Sequence[float], y0: Sequence[float] | None = None) -> GaitCommand:
        """Start a trial with this genome at t = 0; return the outputs at t = 0."""

    def step(self, slope_rad: float, dt: float) -> GaitCommand:
        """Advance by one communication step dt [s] with the slope [rad] held; return new outputs."""

    @property
    def time(self) -> float:
        """Current time [s] since reset."""

    @property
    def outputs(self) -> GaitCommand:
        """Physical outputs at the current state."""

    @property
    def y(self) -> tuple[float, float]:
        """Hidden neuron states y_1, y_2."""

    @property
    def delta(self) -> tuple[float, float]:
        """Delta_h1, Delta_h2 of eq. 14 (current y, slope of the last step)."""

    @property
    def out(self) -> tuple[float, float, float, float]:
        """Network outputs out_1..out_4 in (0, 1)."""

    def network_state(self) -> NetworkState:
        """y, delta and out now, read together (a recording reads all three)."""
