"""The gait command: the four quantities a controller sets on the biped (paper eqs. 1-2).

Its own module, with no engine behind it, so that every plant (:mod:`.plant`), the controllers and
the plant FMU share one type without loading a simulation."""
from __future__ import annotations

import math
from dataclasses import dataclass

from .status import FELL


@dataclass(frozen=True)
class GaitCommand:
    """The four quantities the controller sets (paper eqs. 1-2): tail frequency and ankle spring."""

    frequency: float  #: tail frequency f [Hz]
    stiffness: float  #: ankle stiffness K [N m/rad]
    theta0: float     #: ankle rest angle theta0 [rad]
    damping: float    #: ankle damping b [N m s/rad]

    def __post_init__(self) -> None:
        for name in ("frequency", "stiffness", "theta0", "damping"):
            value = getattr(self, name)
            if not math.isfinite(value):
                raise ValueError(f"{name} = {value!r}: expected a finite number")
        for name in ("frequency", "stiffness", "damping"):
            if getattr(self, name) < 0:
                raise ValueError(f"{name} = {getattr(self, name)!r}: expected a non-negative number")


class GaitInputs:
    """The gait command a plant holds and how it takes a new one: what every engine's plant shares.

    The plant keeps ``_inputs`` (f, K, theta0, b), its ``tail`` reference (:class:`~.tail.TailReference`)
    and ``time``, and passes the ankle springs on to its engine in ``_set_springs``."""

    _inputs: tuple[float, float, float, float]
    time: float
    status: str

    def _set_springs(self) -> None:
        raise NotImplementedError

    def apply(self, command: GaitCommand) -> None:
        """Set new ankle spring parameters and tail frequency from now on."""
        self.set_inputs(command.frequency, command.stiffness, command.theta0, command.damping)

    def set_inputs(self, frequency: float, stiffness: float, theta0: float, damping: float) -> None:
        """:meth:`apply` without building a :class:`GaitCommand`: the co-simulation master calls this
        at every communication step. Only what changed is passed on to the engine; a value that is
        not finite, or a negative f, K or b, raises as :class:`GaitCommand` would."""
        if not (frequency >= 0 and stiffness >= 0 and damping >= 0
                and math.isfinite(frequency + stiffness + theta0 + damping)):
            GaitCommand(frequency, stiffness, theta0, damping)  # raises, naming the value
            raise ValueError(f"gait inputs {(frequency, stiffness, theta0, damping)!r}: expected finite numbers")
        f, K, t0, b = self._inputs
        if frequency != f:
            self.tail.set_frequency(frequency, self.time)  # type: ignore[attr-defined]
        self._inputs = (frequency, stiffness, theta0, damping)
        if stiffness != K or theta0 != t0 or damping != b:
            self._set_springs()

    @property
    def command(self) -> GaitCommand:
        """The ankle spring parameters and tail frequency in force now."""
        return GaitCommand(*self._inputs)

    def _is_up(self) -> bool:
        raise NotImplementedError

    def _arrive(self, end: float) -> bool:
        """A solved step reached ``end``: the time moves on, and a fall ends the run (status ``fell``)."""
        self.time = end
        if not self._is_up():
            self.status = FELL
            return False
        return True
