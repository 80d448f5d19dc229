"""Eq. 1 as read: the spring each ankle holds, and the standing lean each reading gives."""
import math

import pytest

from tailwalker.model.ankle import ankle_spring
from tailwalker.model.geometry import GRAVITY, leaning_mass_moment, static_lean
from tailwalker.model.parameters import ModelParameters
from tailwalker.model.command import GaitCommand
from tailwalker.model.simulation import BipedSimulation


def test_the_foot_reading_is_the_joint_angle():
    s = ankle_spring("foot", "each", 9.5, 0.06, 0.5, math.radians(8))
    assert (s.stiffness, s.rest_angle, s.damping) == (9.5, 0.06, 0.5)


def test_the_gravity_reading_adds_the_slope_and_shared_halves_the_spring():
    gamma = math.radians(8)
    s = ankle_spring("gravity", "each", 9.5, 0.06, 0.5, gamma)
    assert s.rest_angle == pytest.approx(0.06 + gamma, abs=1e-15)
    half = ankle_spring("foot", "shared", 9.5, 0.06, 0.5, gamma)
    assert (half.stiffness, half.damping, half.rest_angle) == (4.75, 0.25, 0.06)


def test_the_zero_of_q_shifts_the_rest_angle_from_the_foot_in_either_reading():
    gamma = math.radians(8)
    assert ankle_spring("foot", "each", 9.5, 0.06, 0.5, gamma, zero=0.08).rest_angle == pytest.approx(0.14, abs=1e-15)
    assert ankle_spring("gravity", "each", 9.5, 0.06, 0.5, gamma, zero=-0.02).rest_angle == pytest.approx(
        0.04 + gamma, abs=1e-15)
    with pytest.raises(ValueError, match="ankle_zero"):
        ModelParameters().replace(actuator={"ankle_zero": 0.9})


def test_a_reading_that_does_not_exist_is_named():
    with pytest.raises(ValueError, match="ankle_reference"):
        ModelParameters().replace(actuator={"ankle_reference": "vertical"})
    with pytest.raises(ValueError, match="ankle_split"):
        ModelParameters().replace(actuator={"ankle_split": "both"})


def test_the_statics_of_each_reading():
    """With gravity tilted by gamma, 2 K (q - offset) = g M_lean sin(q - gamma), q from the foot.
    Linearised, the lean beyond gravity's vertical is q - gamma = (offset - gamma) / (1 - g M_lean / 2K):
    1.35 (theta0 - gamma) when theta0 is measured from the foot, so Table 2's theta0 0.07-0.12 leans
    the robot back on 8 degrees (0.140 rad); from gravity's vertical it is 1.35 theta0 on any slope."""
    robot = ModelParameters().robot
    gain = 1.0 / (1.0 - GRAVITY * leaning_mass_moment(robot) / (2 * 9.5))
    assert gain == pytest.approx(1.35, abs=0.01)
    gamma = math.radians(8)
    for theta0 in (0.07, 0.12):
        foot = ankle_spring("foot", "each", 9.5, theta0, 0.5, gamma)
        grav = ankle_spring("gravity", "each", 9.5, theta0, 0.5, gamma)
        back = static_lean(robot, foot.stiffness, foot.rest_angle, gamma) - gamma
        ahead = static_lean(robot, grav.stiffness, grav.rest_angle, gamma) - gamma
        assert back < 0 < ahead
        assert back == pytest.approx(gain * (theta0 - gamma), rel=0.02)
        assert ahead == pytest.approx(gain * theta0, rel=0.02)


@pytest.mark.parametrize("reference, split, slope_deg, zero", [
    ("foot", "each", 8.0, 0.0), ("foot", "each", 8.0, 0.08), ("gravity", "each", 8.0, 0.0),
    ("gravity", "shared", 4.0, 0.0)])
def test_the_model_stands_at_each_readings_analytic_lean(reference, split, slope_deg, zero):
    """The simulated robot, started 0.02 rad off, settles on the analytic lean of its reading (and
    of the zero of its q)."""
    gamma = math.radians(slope_deg)
    params = ModelParameters().replace(solver={"variant": "minimal", "step_size": 2e-3},
                                       actuator={"ankle_reference": reference, "ankle_split": split,
                                                 "ankle_zero": zero})
    K, theta0 = 9.5, 0.10
    spring = ankle_spring(reference, split, K, theta0, 2.0, gamma, zero)
    expected = static_lean(params.robot, spring.stiffness, spring.rest_angle, gamma)
    sim = BipedSimulation(params, GaitCommand(0.0, K, theta0 - 0.02, 2.0), slope=gamma)
    sim.apply(GaitCommand(0.0, K, theta0, 2.0))
    assert sim.advance_to(6.0)
    for side in (-1, 1):
        q, qd, tau = sim.ankle(side)
        assert q == pytest.approx(expected, abs=3e-4)
        assert tau == pytest.approx(-spring.stiffness * (q - spring.rest_angle) - spring.damping * qd, abs=1e-12)


def test_a_slope_change_moves_the_gravity_readings_rest_angle():
    params = ModelParameters().replace(solver={"variant": "minimal"},
                                       actuator={"ankle_reference": "gravity", "ankle_zero": 0.0})
    sim = BipedSimulation(params, GaitCommand(0.6, 9.5, 0.06, 0.5))
    spring = sim.handles.ankle_springs[1]
    assert sim.mbs.GetObjectParameter(spring, "offset") == 0.06
    sim.set_slope(math.radians(6))
    assert sim.mbs.GetObjectParameter(spring, "offset") == pytest.approx(0.06 + math.radians(6), abs=1e-15)
