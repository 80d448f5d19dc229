"""The gait command: the four quantities a controller sets on the biped (paper eqs. 1-2).

Its own module, with no engine behind it, so that every plant (:mod:`.plant`), the controllers and
the plant FMU share one type without loading a simulation."""
from __future__ import annotations

import math
from typing import NamedTuple

from .status import FELL


class GaitCommand(NamedTuple):
    """The four quantities the controller sets (paper eqs. 1-2), by the paper's names: the tail
    frequency and eq. 1's ankle spring. The controller's outputs are this type (controller/outputs.py)
    and every plant takes it (:meth:`GaitInputs.apply`), so a value keeps its name from the CTRNN to
    the spring. A NamedTuple: the loop builds one per communication step, and a tuple is the cheapest."""

    f: float       #: tail frequency [Hz]
    K: float       #: ankle stiffness [N m/rad]
    theta0: float  #: eq. 1's theta0 [rad] (the spring's rest angle from the foot follows from it, :mod:`.ankle`)
    b: float       #: ankle damping [N m s/rad]

    def checked(self) -> "GaitCommand":
        """This command, if every value is finite and f, K and b are not negative; else a ValueError
        that names the value."""
        for name in self._fields:
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value)):
                raise ValueError(f"{name} = {value!r}: expected a finite number")
        for name in ("f", "K", "b"):
            if getattr(self, name) < 0:
                raise ValueError(f"{name} = {getattr(self, name)!r}: expected a non-negative number")
        return self


#: the flat-ground gait inside Table 2's ranges (f 0.5-0.7 Hz, K 9-10, b 0.4-0.6, theta0 0.05-0.07 on
#: 0-6 degrees): what every command, study and test that needs one fixed gait walks
FLAT_GAIT = GaitCommand(f=0.6, K=9.5, theta0=0.06, b=0.5)


class GaitInputs:
    """The gait command a plant holds and how it takes a new one: what every engine's plant shares.

    The plant keeps ``_command`` (f, K, theta0, b), its ``tail`` reference (:class:`~.tail.TailReference`)
    and ``time``, and passes the ankle springs on to its engine in ``_set_springs``."""

    _command: GaitCommand
    time: float
    status: str

    def _set_springs(self) -> None:
        raise NotImplementedError

    def apply(self, command: GaitCommand) -> None:
        """Set the ankle springs and the tail frequency from now on: the co-simulation master calls
        this at every communication step, so only what changed is passed on to the engine; a value
        that is not finite, or a negative f, K or b, raises naming it."""
        f, K, theta0, b = command
        if not (f >= 0 and K >= 0 and b >= 0 and math.isfinite(f + K + theta0 + b)):
            GaitCommand(*command).checked()  # raises, naming the value
            raise ValueError(f"gait command {tuple(command)!r}: expected finite numbers")
        old = self._command
        if f != old.f:
            self.tail.set_frequency(f, self.time)  # type: ignore[attr-defined]
        self._command = command
        if K != old.K or theta0 != old.theta0 or b != old.b:
            self._set_springs()

    @property
    def command(self) -> GaitCommand:
        """The ankle spring parameters and tail frequency in force now."""
        return self._command

    def _is_up(self) -> bool:
        raise NotImplementedError

    def _arrive(self, end: float) -> bool:
        """A solved step reached ``end``: the time moves on, and a fall ends the run (status ``fell``)."""
        self.time = end
        if not self._is_up():
            self.status = FELL
            return False
        return True
