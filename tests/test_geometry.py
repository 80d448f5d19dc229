import math

import numpy as np
import pytest

from tailwalker.model.geometry import gravity_vector, leaning_mass_moment, pose, static_lean
from tailwalker.model.parameters import RobotParameters


def test_gravity_rotates_with_slope_eq13():
    g = gravity_vector(math.radians(8))
    assert np.linalg.norm(g) == pytest.approx(9.81)
    assert g[0] == pytest.approx(-9.81 * math.sin(math.radians(8)))
    assert g[1] == pytest.approx(-9.81 * math.cos(math.radians(8)))


def test_parallelogram_pose_keeps_link_lengths():
    robot = RobotParameters()
    p = pose(robot, lean=0.1)
    for leg in p.legs.values():
        assert np.linalg.norm(leg.rear_hip - leg.rear_ankle) == pytest.approx(robot.l_bar)
        assert np.linalg.norm(leg.front_hip - leg.front_ankle) == pytest.approx(robot.l_bar)
        assert leg.front_hip - leg.rear_hip == pytest.approx(leg.front_ankle - leg.rear_ankle)
    assert p.legs[1].top_center[2] - p.legs[-1].top_center[2] == pytest.approx(robot.d_body)


def test_static_lean_solves_the_moment_balance():
    robot = RobotParameters()
    gm = 9.81 * leaning_mass_moment(robot)
    for K, th, slope in [(9.5, 0.06, 0.0), (9.0, 0.12, math.radians(8)), (10.0, 0.05, -0.03)]:
        q = static_lean(robot, K, th, slope)
        assert 2 * K * (q - th) == pytest.approx(gm * math.sin(q - slope), abs=1e-12)
    # uphill gravity pulls the robot back: smaller lean than on flat ground
    assert static_lean(robot, 9.5, 0.06, 0.1) < static_lean(robot, 9.5, 0.06, 0.0)


def test_too_soft_ankles_are_rejected():
    with pytest.raises(ValueError, match="cannot hold"):
        static_lean(RobotParameters(), 1.0, 0.06)


def test_a_walk_in_another_engine_has_its_own_key():
    """A folder's Exudyn walks keep their keys; a MuJoCo walk of the same geometry is another result."""
    from tailwalker.studies.geometry import key

    robot = {"foot_width": 0.1}
    assert key(robot, "flat") == key(robot, "flat", "exudyn") == "flat:foot_width=0.1"
    assert key(robot, "flat", "mujoco") == "flat:foot_width=0.1:mujoco"
