import math

import exudyn as exu
import exudyn.utilities as eu
import numpy as np
import pytest

from tailwalker.model.tail import TailReference, symbolic_servo_torque


def test_starts_from_rest_and_reaches_full_amplitude():
    ref = TailReference(ramp_time=1.0, frequency=0.6)
    assert ref.reference(0.0) == (0.0, 0.0, 0.0)
    # peaks after the ramp reach pi/2
    t = np.linspace(1.0, 4.0, 3001)
    assert max(abs(ref.reference(x)[0]) for x in t) == pytest.approx(math.pi / 2, rel=1e-4)


def test_rate_and_acceleration_are_derivatives_of_the_reference():
    ref = TailReference(ramp_time=1.0, frequency=0.55)
    h = 1e-6
    for t in (0.3, 0.7, 1.5, 2.2):
        q0, qd, qdd = ref.reference(t)
        assert (ref.reference(t + h)[0] - ref.reference(t - h)[0]) / (2 * h) == pytest.approx(qd, abs=1e-6)
        assert (ref.reference(t + h)[1] - ref.reference(t - h)[1]) / (2 * h) == pytest.approx(qdd, abs=1e-4)


def test_phase_is_continuous_when_the_frequency_changes():
    ref = TailReference(ramp_time=0.0, frequency=0.5)
    before = ref.reference(3.3)[0]
    ref.set_frequency(0.7, 3.3)
    assert ref.reference(3.3)[0] == pytest.approx(before, abs=1e-12)
    # and it then runs at the new frequency
    assert ref.phase(4.3) - ref.phase(3.3) == pytest.approx(2 * math.pi * 0.7)


def test_symbolic_servo_torque_matches_python():
    """The C++-side servo torque equals the Python reference formula at any time and state."""
    ref = TailReference(ramp_time=1.0, frequency=0.6, direction=-1.0)
    ref.set_frequency(0.65, 0.4)
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    kp, kd, inertia = 20.0, 0.5, 0.0053
    fn = eu.CreateSymbolicUserFunction(mbs, symbolic_servo_torque(ref, kp, kd, inertia), "springTorqueUserFunction",
                                       itemTypeName="ObjectConnectorTorsionalSpringDamper")
    for t, q, qd in [(0.2, 0.1, -0.3), (0.9, -0.5, 1.0), (2.5, 1.2, 0.4)]:
        qr, qdr, qddr = ref.reference(t)
        expected = kp * (q - qr) + kd * (qd - qdr) - inertia * qddr
        assert fn.Evaluate(mbs, t, 0, q, qd, kp, kd, 0.0) == pytest.approx(expected, abs=1e-12)


def test_symbolic_servo_torque_follows_later_frequency_changes():
    """The compiled user function reads the reference's symbols at every call: a frequency change
    after it was created reaches it, and another reference's values do not."""
    ref, other = TailReference(ramp_time=0.0, frequency=0.6), TailReference(ramp_time=0.0, frequency=0.6)
    mbs = exu.SystemContainer().AddSystem()
    fn = eu.CreateSymbolicUserFunction(mbs, symbolic_servo_torque(ref, 20.0, 0.5, 0.0), "springTorqueUserFunction",
                                       itemTypeName="ObjectConnectorTorsionalSpringDamper")
    names_before = exu.symbolic.variables.GetNames()
    ref.set_frequency(0.9, 1.3)
    other.set_frequency(0.2, 0.7)
    for t in (1.3, 2.0, 3.1):
        qr, qdr, _ = ref.reference(t)
        assert fn.Evaluate(mbs, t, 0, 0.0, 0.0, 20.0, 0.5, 0.0) == pytest.approx(-20.0 * qr - 0.5 * qdr, abs=1e-12)
    # no global symbolic variables: a worker's thousands of trials leave nothing behind
    assert exu.symbolic.variables.GetNames() == names_before
