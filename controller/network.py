"""CTRNN dynamics of paper eqs. 8-12 and 14, with fixed-step explicit Euler and RK4.

    x      = g * gamma                                    (8)   gamma: slope [rad]
    I_i    = w_(I->hi) sigma(x + theta_I)                 (10)
    Delta_i = sum_j w_(hj->hi) sigma(y_j + theta_hj) + I_i (14)
    tau_i dy_i/dt = -y_i + Delta_i                        (9)
    o_k    = sum_j w_(hj->ok) sigma(y_j + theta_hj)       (11)
    out_k  = sigma(o_k + theta_ok)                        (12)

The slope is held constant over a communication step (zero-order hold), so I is computed once per
communication step. The arithmetic is written out on plain floats, in the same order as the C core
(fmu/c/ctrnn_core.c), because (a) numpy costs microseconds per call on 2-element arrays and (b) the
two implementations then agree to rounding.
"""
from __future__ import annotations

import math
from enum import IntEnum

from .genome import Network


class Integrator(IntEnum):
    """Fixed-step integration scheme; the values are the FMU's ``integrator`` parameter."""

    EULER = 0
    RK4 = 1


def sigmoid(x: float) -> float:
    """Logistic function 1 / (1 + exp(-x)), written to never overflow (same branches as the C core)."""
    if x >= 0.0:
        return 1.0 / (1.0 + math.exp(-x))
    e = math.exp(x)
    return e / (1.0 + e)


def substeps(dt: float, h: float) -> int:
    """Number of equal internal steps for a communication step dt with nominal internal step h.

    ceil(dt / h) with a small tolerance so that dt = 10 ms, h = 1 ms gives exactly 10 steps.
    """
    return max(1, math.ceil(dt / h - 1e-9))


class CtrnnDynamics:
    """The right-hand side and the output map of one decoded network, on plain floats."""

    __slots__ = (
        "w_in1", "w_in2", "w11", "w12", "w21", "w22", "tau1", "tau2",
        "theta_in", "th1", "th2", "w_ho", "theta_o", "gain",
    )

    def __init__(self, net: Network) -> None:
        self.w_in1, self.w_in2 = (float(v) for v in net.w_in)
        (self.w11, self.w12), (self.w21, self.w22) = ((float(a), float(b)) for a, b in net.w_hh)
        self.tau1, self.tau2 = (float(v) for v in net.tau)
        self.theta_in = float(net.theta_in)
        self.th1, self.th2 = (float(v) for v in net.theta_h)
        self.w_ho = tuple((float(a), float(b)) for a, b in net.w_ho)
        self.theta_o = tuple(float(v) for v in net.theta_o)
        self.gain = float(net.gain)

    def input_current(self, slope: float) -> tuple[float, float]:
        """(I_1, I_2) for a slope in radians (eqs. 8, 10)."""
        s = sigmoid(self.gain * slope + self.theta_in)
        return self.w_in1 * s, self.w_in2 * s

    def delta(self, y1: float, y2: float, i1: float, i2: float) -> tuple[float, float]:
        """(Delta_1, Delta_2) of eq. 14 at state y and input current I."""
        s1 = sigmoid(y1 + self.th1)
        s2 = sigmoid(y2 + self.th2)
        return self.w11 * s1 + self.w12 * s2 + i1, self.w21 * s1 + self.w22 * s2 + i2

    def derivative(self, y1: float, y2: float, i1: float, i2: float) -> tuple[float, float]:
        """dy/dt = (Delta - y) / tau (eq. 9)."""
        d1, d2 = self.delta(y1, y2, i1, i2)
        return (d1 - y1) / self.tau1, (d2 - y2) / self.tau2

    def out(self, y1: float, y2: float) -> tuple[float, float, float, float]:
        """out_1..out_4 in (0, 1) (eqs. 11, 12): functions of the state only."""
        s1 = sigmoid(y1 + self.th1)
        s2 = sigmoid(y2 + self.th2)
        return tuple(  # type: ignore[return-value]
            sigmoid(w1 * s1 + w2 * s2 + th) for (w1, w2), th in zip(self.w_ho, self.theta_o)
        )

    def euler_step(self, y1: float, y2: float, i1: float, i2: float, h: float) -> tuple[float, float]:
        """One explicit Euler step of size h."""
        k1, k2 = self.derivative(y1, y2, i1, i2)
        return y1 + h * k1, y2 + h * k2

    def rk4_step(self, y1: float, y2: float, i1: float, i2: float, h: float) -> tuple[float, float]:
        """One classical fourth-order Runge-Kutta step of size h (input held constant)."""
        f = self.derivative
        half = 0.5 * h
        a1, a2 = f(y1, y2, i1, i2)
        b1, b2 = f(y1 + half * a1, y2 + half * a2, i1, i2)
        c1, c2 = f(y1 + half * b1, y2 + half * b2, i1, i2)
        d1, d2 = f(y1 + h * c1, y2 + h * c2, i1, i2)
        sixth = h / 6.0
        return (
            y1 + sixth * (a1 + 2.0 * b1 + 2.0 * c1 + d1),
            y2 + sixth * (a2 + 2.0 * b2 + 2.0 * c2 + d2),
        )

    def advance(
        self, y1: float, y2: float, slope: float, dt: float, h: float, integrator: Integrator
    ) -> tuple[float, float]:
        """Advance the state by dt with the slope held constant, in substeps(dt, h) equal steps."""
        n = substeps(dt, h)
        hs = dt / n
        i1, i2 = self.input_current(slope)
        step = self.rk4_step if integrator == Integrator.RK4 else self.euler_step
        for _ in range(n):
            y1, y2 = step(y1, y2, i1, i2, hs)
        return y1, y2
