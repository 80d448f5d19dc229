"""The energy balance of the multibody model (model/energy.py), measured in both engines.

The stored energies are checked against each engine's own (Exudyn's bodies' kinetic energy, MuJoCo's
mj_energyVel and mj_energyPos), the passive swing against energy conservation, and the walk's
balance (tail work = change of stored energy + dissipation) against the residual measured, each with
wrong physics (the tail's power with the wrong sign, the kinetic energy without its rotational
part) shown to fail the same check. The numbers are in docs/model.md ("Energy balance";
``python -m tailwalker.model.energy`` measures them).
"""
import math

import exudyn as exu
import mujoco  # the test extra installs it: a missing mujoco is a failure, not a skip
import numpy as np
import pytest

from tailwalker.model.energy import (ENGINES, WALK, balance, body_energies, energy_state, passive_balance,
                                     passive_case, walk_case)
from tailwalker.model.plant import open_plant

EXUDYN, MUJOCO = ENGINES["exudyn"], ENGINES["mujoco"]


def test_the_kinetic_and_potential_energies_are_each_engines_own():
    """At 2 s of the walk: Exudyn's kinetic energy of each body (its own output) and MuJoCo's
    1/2 v^T M v and potential (gravity and joint springs) equal ours to 1e-8 J; the rotational part is
    not negligible (measured 15 % of the kinetic energy in Exudyn), so leaving it out fails."""
    ex = open_plant(EXUDYN, WALK)
    ex.advance_to(2.0)
    trans, rot, _ = body_energies(ex, EXUDYN)
    own = sum(ex.mbs.GetObjectOutputBody(body, exu.OutputVariableType.KineticEnergy, [0.0, 0.0, 0.0])
              for body in ex.handles.bodies.values())
    assert trans + rot == pytest.approx(own, abs=1e-8)
    assert rot > 0.1 * (trans + rot)
    mj = open_plant(MUJOCO, WALK)
    mj.advance_to(2.0)
    mujoco.mj_forward(mj.model, mj.data)  # the bodies' poses at the state reached (changes this plant only)
    mujoco.mj_energyPos(mj.model, mj.data)
    mujoco.mj_energyVel(mj.model, mj.data)
    state = energy_state(mj)
    assert state.kinetic == pytest.approx(mj.data.energy[1], abs=1e-8)
    assert state.gravity + state.ankle_springs == pytest.approx(mj.data.energy[0], abs=1e-8)
    assert state.kinetic_rotational > 0.1 * state.kinetic


def test_exudyns_contact_torque_is_the_friction_at_the_contact_point():
    """The torque :meth:`contact_forces` reads (minus Exudyn's ``Torque`` output) is the contact force
    acting r + gap/2 below the sphere's centre, as Exudyn applies it; the contact power relies on it."""
    ex = open_plant(EXUDYN, WALK)
    ex.advance_to(2.0)
    r = EXUDYN.contact.sphere_radius
    rows = ex.contact_forces()
    touching = rows[rows[:, 0] < 0]
    assert len(touching) >= 2  # single support on a foot's edge at 2 s
    for gap, fx, fy, fz, *torque in touching:
        arm = np.array([0.0, -(r + 0.5 * gap), 0.0])
        np.testing.assert_allclose(torque, np.cross(arm, [fx, fy, fz]), atol=1e-12)
        assert fy > 0  # the ground pushes up


def test_the_passive_swing_keeps_its_energy_in_exudyn():
    """Tail held, b = 0, set swinging by the slope's change from 0.1 rad to level: over 2 s the
    energy (kinetic, gravity, springs, contacts' elastic) falls only by what the contacts' damping
    takes, and the rest is conserved to the integrator's accuracy at the default spectral radius 0.6
    (generalized-alpha's damping is negligible at the swing's 1.4 Hz; 1.0 is unstable here and
    fails the run). Measured (2 s): swing (largest kinetic energy) 8.42e-3 J, energy lost 5.85e-4 J
    (7 % of the swing), all of it the contacts' (5.85e-4 J), running residual at most 9.4e-7 J
    (1.1e-4 of the swing). Tolerance: 1e-3 of the swing."""
    b = passive_balance(passive_case(EXUDYN, 2.0))
    assert b["swing"] == pytest.approx(8.4e-3, rel=0.05)
    assert b["residual_drift"] < 1e-3 * b["swing"]
    assert 0.03 * b["swing"] < b["contacts"] < 0.15 * b["swing"]
    assert b["energy_lost"] == pytest.approx(b["contacts"], abs=1e-3 * b["swing"])
    assert b["ankle_dampers"] == 0.0 and abs(b["servo_damper"]) < 1e-12 and b["roll_stop"] == 0.0


def test_the_passive_balance_detects_a_missing_rotational_energy():
    """The same check with the rotational kinetic energy left out fails by far: the bars' rotation
    carries 6 % of the swing's kinetic energy. Measured (1 s): residual 1.1e-4 of the swing, 5.9e-2
    without the rotational part; the check fails above 2e-2."""
    states = passive_case(EXUDYN, 1.0)
    assert passive_balance(states)["residual_drift"] < 1e-3 * passive_balance(states)["swing"]
    wrong = passive_balance(states, rotational=False)
    assert wrong["residual_drift"] > 2e-2 * wrong["swing"]


def test_the_passive_swing_keeps_its_energy_in_mujoco_to_first_order_in_the_step():
    """The same swing in MuJoCo: its semi-implicit integrator leaves a residual (energy gained, beside
    the constraints' work) that shrinks with the step, first order. Measured (2 s): at 1 ms the
    running residual reaches 0.078 of the swing, at 0.25 ms 0.0195 (4.0 times less); tolerances
    0.15 and 0.04, and at least 2.5 times less. The contacts' soft constraints do work here
    (their elastic energy is not exposed), so the energy itself is not checked alone."""
    coarse = passive_balance(passive_case(MUJOCO, 2.0))
    fine = passive_balance(passive_case(MUJOCO.replace(solver={"step_size": 2.5e-4}), 2.0))
    assert coarse["swing"] == pytest.approx(8.4e-3, rel=0.05)
    assert coarse["residual_drift"] < 0.15 * coarse["swing"]
    assert fine["residual_drift"] < 0.04 * fine["swing"]
    assert coarse["residual_drift"] > 2.5 * fine["residual_drift"]


@pytest.mark.parametrize("engine, low, high", [("exudyn", -0.02, 0.01), ("mujoco", 0.01, 0.06)])
def test_the_walks_tail_work_is_what_the_robot_stores_and_dissipates(engine, low, high):
    """Over 5-10 s of the walk (f 0.6, K 9.5, theta0 0.06, b 0.5, level), the tail's work equals the
    change of stored energy plus the ankle dampers', roll stop's and contacts' dissipation, all
    computed from the physics, up to a residual. Measured (5-10 s): Exudyn tail work 5.53 J, ankle
    dampers 3.02 J (55 %), roll stop 1.35 J (24 %), contacts 1.20 J (22 %), residual -0.030 J
    (-0.54 %: at the touch-downs, where a corner's contact force switches on between two samples);
    MuJoCo tail work 5.92 J, ankle dampers 3.20 J (54 %), roll stop 1.78 J (30 %), contacts and loop
    constraints 0.79 J (13 %), residual +0.161 J (+2.7 %: its integrator's dissipation, 0.58 % at
    0.25 ms over 5-15 s). Tolerances: Exudyn -2 % to +1 %, MuJoCo +1 % to +6 %; the tail's power
    with the wrong sign leaves a residual of 197-201 %."""
    states = walk_case(ENGINES[engine], 5.0, 5.0)
    b = balance(states)
    assert b["tail_work"] > 4.0  # the servo drives the walk
    assert low < b["residual_fraction"] < high
    assert 0.45 < b["ankle_dampers"] / b["tail_work"] < 0.65
    assert 0.15 < b["roll_stop"] / b["tail_work"] < 0.4
    assert 0.05 < b["contacts"] / b["tail_work"] < 0.35
    wrong = balance(states, tail_sign=-1.0)
    assert not low < wrong["residual_fraction"] < high
    assert math.isfinite(b["residual"])
