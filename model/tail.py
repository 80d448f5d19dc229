"""Reference trajectory of the tail servo (paper eq. 2) with a time-varying frequency.

q_ref(t) = A(t) sin(phi(t)), dphi/dt = 2 pi f(t). The frequency is piecewise constant (it changes
only when the controller says so), so the phase is integrated exactly: at each change the phase
reached so far is kept and the new frequency continues from it. ``sin(2 pi f t)`` with a new f would
jump instead.

The amplitude A(t) rises from 0 to pi/2 along a smoothstep 3u^2 - 2u^3 (u = t / ramp time), so
q_ref, its rate and the servo torque all start at zero: the tail starts from rest without a jerk.

The same reference exists twice: :meth:`TailReference.reference` in Python (for measurements) and
:func:`symbolic_servo_torque`, an Exudyn symbolic user function evaluated in C++ at every Newton
iteration, so no Python runs inside the solver's steps. A test checks that the two agree.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import exudyn as exu


@dataclass
class TailReference:
    """Phase-continuous sine reference with a smooth amplitude ramp."""

    amplitude: float = math.pi / 2
    ramp_time: float = 1.0
    direction: float = 1.0   #: +1 swings toward +z first, -1 toward -z first (mirror test)
    frequency: float = 0.6   #: current f [Hz]
    phase0: float = 0.0      #: phase reached at ``t0``
    t0: float = 0.0          #: time of the last frequency change

    def set_frequency(self, frequency: float, t: float) -> None:
        """From time ``t`` on, run at ``frequency`` [Hz], continuing the phase (and tell Exudyn)."""
        self.phase0 = self.phase(t)
        self.t0 = t
        self.frequency = frequency
        self.publish()

    def phase(self, t: float) -> float:
        return self.phase0 + 2 * math.pi * self.frequency * (t - self.t0)

    def envelope(self, t: float) -> tuple[float, float, float]:
        """A(t), A'(t), A''(t)."""
        if self.ramp_time <= 0 or t >= self.ramp_time:
            return self.amplitude, 0.0, 0.0
        if t <= 0:
            return 0.0, 0.0, 0.0
        T = self.ramp_time
        u = t / T
        return (self.amplitude * u * u * (3 - 2 * u), self.amplitude * 6 * u * (1 - u) / T,
                self.amplitude * (6 - 12 * u) / (T * T))

    def reference(self, t: float) -> tuple[float, float, float]:
        """(q_ref, qdot_ref, qddot_ref) at time ``t``."""
        a, da, dda = self.envelope(t)
        w = 2 * math.pi * self.frequency
        phi = self.phase(t)
        s, c = math.sin(phi), math.cos(phi)
        k = self.direction
        return k * a * s, k * (da * s + a * w * c), k * (dda * s + 2 * da * w * c - a * w * w * s)

    # ---- the same reference inside Exudyn ------------------------------------------------------
    @functools.cached_property
    def symbols(self) -> exu.symbolic.Vector:
        """(phase0, t0, 2 pi f) as one named symbolic vector that the servo torque reads at every
        Newton iteration. It belongs to this reference alone (Exudyn's global variable set is not
        used, so no names pile up over the trials of a worker), and :meth:`publish` sets all three
        in one call: this runs at every communication step that changes f."""
        return exu.symbolic.Vector("tail", self._values())

    def _values(self) -> list[float]:
        return [self.phase0, self.t0, 2 * math.pi * self.frequency]

    def publish(self) -> None:
        """Copy phase0, t0 and 2 pi f into :attr:`symbols`."""
        self.symbols.SetVector(self._values())


def symbolic_servo_torque(reference: TailReference, kp: float, kd: float, inertia: float):
    """Spring-torque user function of the tail servo, for ``exudyn.utilities.CreateSymbolicUserFunction``.

    PD on the reference plus the inertial feed-forward ``inertia * qddot_ref``, in the connector's
    sign convention (a positive value acts against a positive rotation of the tail).
    """
    sym = exu.symbolic
    reference.publish()
    values = reference.symbols
    A0, T, k = reference.amplitude, reference.ramp_time, reference.direction

    def springTorqueUserFunction(mbs, t, itemNumber, rotation, angularVelocity, stiffness, damping, offset):
        phi0, t0, w = values[0], values[1], values[2]
        phi = phi0 + w * (t - t0)
        s, c = sym.sin(phi), sym.cos(phi)
        if T > 0:
            u = sym.min(sym.max(t * (1.0 / T), 0.), 1.)
            a = A0 * u * u * (3. - 2. * u)
            da = (6. * A0 / T) * u * (1. - u)
            dda = sym.IfThenElse(t < T, (A0 / (T * T)) * (6. - 12. * u), sym.Real(0.))
        else:
            a, da, dda = sym.Real(A0), sym.Real(0.), sym.Real(0.)
        q = k * a * s
        qd = k * (da * s + a * w * c)
        qdd = k * (dda * s + 2. * da * w * c - a * w * w * s)
        return kp * (rotation - q) + kd * (angularVelocity - qd) - inertia * qdd

    return springTorqueUserFunction
