"""The multibody model itself: mobility, statics, standing still, the counterbalance of section 2."""
import math

import numpy as np
import pytest

from tailwalker.model.ankle import ankle_spring
from tailwalker.model.geometry import static_lean
from tailwalker.model.parameters import ModelParameters
from tailwalker.model.recording import Recorder
from tailwalker.model.command import GaitCommand
from tailwalker.model.simulation import BipedSimulation

STAND = GaitCommand(f=0.0, K=9.5, theta0=0.06, b=0.5)


@pytest.mark.parametrize("variant, redundant", [("redundant", 9), ("minimal", 0)])
def test_degrees_of_freedom(variant, redundant):
    """6 floating + 2 leg shears + 1 frontal roll + 1 tail = 10; the redundant variant keeps 3
    redundant constraints in each of its 3 planar four-bar loops."""
    sim = BipedSimulation(ModelParameters().replace(solver={"variant": variant}), STAND)
    dof = sim.mbs.ComputeSystemDegreeOfFreedom(verbose=False)
    assert dof["degreeOfFreedom"] == 10
    assert dof["redundantConstraints"] == redundant
    assert len(sim.handles.bodies) == 11 and len(sim.handles.joints) == 13


@pytest.mark.parametrize("variant", ["redundant", "minimal"])
def test_standing_still_costs_nothing(variant):
    """Tail centred and still: the robot neither drifts (< 1 mm in 10 s) nor spends tail energy."""
    params = ModelParameters().replace(solver={"variant": variant, "step_size": 2e-3})
    sim = BipedSimulation(params, STAND)
    rec = Recorder()
    x0 = sim.body_position("torso").copy()
    rec.sample(sim)
    for k in range(1, 21):
        assert sim.advance_to(0.5 * k)
        rec.sample(sim)
    assert np.linalg.norm(sim.body_position("torso") - x0) < 1e-3
    assert rec.arrays()["tail_energy"][-1] == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("K, theta0, slope_deg", [(9.5, 0.06, 0.0), (9.0, 0.12, 0.0), (10.0, 0.05, 6.0)])
def test_static_lean_matches_the_analytic_equilibrium(K, theta0, slope_deg):
    """Both feet flat, tail centred. Shearing both parallelograms by q lifts everything above the bars
    by l_bar cos q and tilts the bars about their feet, so with gravity tilted by the slope gamma
    V(q) = g M_lean cos(q - gamma) + K (q - theta0)^2, M_lean = l_bar (M_above + 2 M_bar); dV/dq = 0 gives
    2 K (q - theta0) = g M_lean sin(q - gamma). The model starts slightly off that angle and must
    settle onto it (to 2e-4 rad: the feet tilt by ~4e-5 rad on their corner springs)."""
    slope = math.radians(slope_deg)
    params = ModelParameters().replace(solver={"variant": "minimal", "step_size": 2e-3})
    a = params.actuator
    spring = ankle_spring(a.ankle_reference, a.ankle_split, K, theta0, 2.0, slope, a.ankle_zero)
    expected = static_lean(params.robot, spring.stiffness, spring.rest_angle, slope)
    # start 0.02 rad away from the equilibrium: the model must find it by itself
    sim = BipedSimulation(params, GaitCommand(0.0, K, theta0 - 0.02 * (1 + 2 * K / 19), 2.0), slope=slope)
    sim.apply(GaitCommand(0.0, K, theta0, 2.0))
    assert sim.advance_to(6.0)
    for side in (-1, 1):
        q, qd, _ = sim.ankle(side)
        assert q == pytest.approx(expected, abs=2e-4)
        assert abs(qd) < 1e-3


def test_counterbalance_holds_a_foot_up():
    """Section 2: with the tail held to one side the opposite foot rises and the robot can stay on
    one foot indefinitely. Tail to +z (right): the left foot must leave the ground and stay up. The
    legs stand 0.06 rad from their feet (Table 2's level theta0 on a zero square to the foot); at the
    default's 0.14 (0.06 plus the zero) the robot leans on its toes and both feet stay down."""
    params = ModelParameters().replace(solver={"variant": "minimal", "step_size": 2e-3},
                                       actuator={"tail_ramp_time": 1.5})
    theta0 = 0.06 - params.actuator.ankle_zero
    sim = BipedSimulation(params, GaitCommand(0.0, 9.5, theta0, 0.5), tail_phase=math.pi / 2)
    heights = []
    for k in range(1, 41):
        assert sim.advance_to(0.1 * k), sim.status
        if sim.time >= 2.5:
            heights.append(sim.foot_corner_heights(-1).min())
    assert sim.status == "ok"
    assert min(heights) > 5e-3                       # left foot clearly off the ground
    assert sim.foot_corner_heights(1).min() < 5e-4   # standing on the right foot
    assert sim.tail_state()[0] == pytest.approx(math.pi / 2, abs=0.05)
