import math

import pytest

from tailwalker.model.parameters import ModelParameters, from_dict, parameter_table, to_dict


def test_masses_add_up_to_table_1():
    robot = ModelParameters().robot
    assert robot.m_leg == pytest.approx(0.450)
    assert robot.m_total == pytest.approx(1.955)


def test_round_trip_and_overrides():
    p = ModelParameters()
    assert from_dict(to_dict(p)) == p
    q = p.replace(solver={"variant": "minimal"}, contact={"friction": 0.5})
    assert q.solver.variant == "minimal" and q.contact.friction == 0.5 and q.robot == p.robot


@pytest.mark.parametrize("data, words", [
    ({"robot": {"m_tail": -1.0}}, ["robot.m_tail", "-1.0"]),
    ({"robot": {"foot_width": math.nan}}, ["robot.foot_width", "finite"]),
    ({"robot": {"nonsense": 1.0}}, ["nonsense", "unknown"]),
    ({"solver": {"variant": "exotic"}}, ["exotic", "redundant"]),
    ({"contact": {"friction": "high"}}, ["contact.friction", "expected a number"]),
    ({"gravity": {}}, ["gravity", "unknown"]),
])
def test_bad_values_name_the_key(data, words):
    with pytest.raises(ValueError) as err:
        from_dict(data)
    for w in words:
        assert w in str(err.value)


def test_table_lists_every_parameter_with_unit_and_source():
    table = parameter_table()
    for group, values in to_dict(ModelParameters()).items():
        for name in values:
            assert f"`{group}.{name}`" in table
    assert "Table 1" in table and "assumed" in table


def test_every_table_1_length_is_used_h_t_included():
    """H_T (510 mm) is the robot's total height: the torso reaches from the hip axes up to it."""
    robot = ModelParameters().robot
    assert robot.torso_to_h_t
    assert robot.total_height == pytest.approx(0.510)
    assert robot.hip_height == pytest.approx(robot.ankle_height + robot.l_bar)
    assert robot.tail_pivot_height + robot.h_tail / 2 <= robot.torso_top


def test_the_torso_block_of_the_first_reading_is_unchanged():
    """With ``torso_to_h_t`` off the torso is the old block on the hip axes, to the bit (so runs made
    with it replay), and its inertia about the hip axes is the same box's."""
    from tailwalker.model.builder import body_inertias

    robot = ModelParameters().replace(robot={"torso_to_h_t": False}).robot
    torso = body_inertias(robot)["torso"]
    assert list(torso.COM()) == [0.0, 0.0, 0.0]
    assert robot.torso_top == robot.h_top / 2
    tall = body_inertias(ModelParameters().replace(robot={"torso_to_h_t": True}).robot)["torso"]
    assert tall.COM()[1] == pytest.approx((0.510 - 0.410 - 0.015) / 2)
    assert tall.Mass() == pytest.approx(torso.Mass())
