"""Walking physics: the two formulations agree, the step size is converged, the gait is a real gait
and mirror-symmetric, joints stay closed, and falls or solver failures are results, not crashes.

The gait is chaotic at the 2-3 % level over 25 s (docs/model.md), so trajectories are compared over
the first 2 s and gaits by their statistics. The default runs are short (a few seconds of CPU
each); ``-m slow`` runs the full 25 s versions.
"""
import functools
import math

import exudyn as exu
import numpy as np
import pytest

from tailwalker.model.parameters import ModelParameters
from tailwalker.model.run import run
from tailwalker.model.command import GaitCommand
from tailwalker.model.simulation import BipedSimulation
from tailwalker.model.slope import SlopeProfile

from conftest import WALK, walk


def torso_gap(a, b) -> float:
    """Largest distance between two runs' torso trajectories, sampled at the same times."""
    n = min(a.series["t"].size, b.series["t"].size)
    diff = np.stack([a.series[f"torso_{k}"][:n] - b.series[f"torso_{k}"][:n] for k in "xyz"])
    return float(np.max(np.linalg.norm(diff, axis=0)))


def test_variants_agree_on_a_short_horizon():
    """Redundant revolute joints (dense full-pivot LU) and minimal closing joints (sparse LU) are two
    formulations of one mechanism: torso trajectories within 0.1 mm over the first second, through
    the first touch-down (measured 0.081 mm; the gap grows with every contact event after, 1.3 mm at
    2 s, docs/model.md)."""
    assert torso_gap(walk("redundant", 1.0), walk("minimal", 1.0)) < 1e-4


def test_halving_the_step_changes_little():
    """1 ms against 0.5 ms: within 0.5 mm over the first second (measured 0.31 mm; 1.9 mm at 2 s,
    the touch-downs a step earlier or later); the gait statistics, the meaningful check of a chaotic
    gait, are the slow tests'."""
    assert torso_gap(walk("minimal", 1.0, step=1e-3), walk("minimal", 1.0, step=5e-4)) < 5e-4


def max_joint_error(sim: BipedSimulation) -> float:
    """Largest constrained relative displacement of any joint [m]."""
    worst = 0.0
    for j in sim.handles.joints:
        d = np.asarray(sim.mbs.GetObjectOutput(j, exu.OutputVariableType.DisplacementLocal))
        obj = sim.mbs.GetObject(j)
        mask = np.asarray(obj.get("constrainedAxes", [1, 1, 1, 1, 1, 1])[:3], dtype=bool)
        worst = max(worst, float(np.max(np.abs(d[mask]))) if mask.any() else 0.0)
    return worst


def walking_summary(variant: str, duration: float, **kw):
    return walk(variant, duration, **kw).summary


@pytest.mark.parametrize("variant", ["redundant", "minimal"])
def test_joints_stay_closed(variant):
    params = ModelParameters().replace(solver={"variant": variant})
    sim = BipedSimulation(params, WALK)
    worst = 0.0
    for k in range(1, 41):
        assert sim.advance_to(0.1 * k)
        worst = max(worst, max_joint_error(sim))
    assert worst < 1e-6


def real_gait(summary) -> None:
    assert summary["status"] == "ok"
    assert summary["step_count"] >= 4
    assert summary["min_foot_clearance_m"] > 5e-3          # the swing foot clears the ground
    assert summary["max_stance_slip_m"] < 1e-2             # the stance foot does not skate
    assert 0.05 < summary["step_length_m"] < 0.2
    assert summary["steady_speed_mps"] > 0.05


def test_a_real_gait_not_a_shuffle():
    real_gait(walking_summary("minimal", 10.0))


def test_mirror_symmetry():
    """Starting the tail to the other side mirrors the gait: same forward speed, opposite drift. The
    motion is mirrored to round-off while the tail ramps up (0.5 s) and to 2e-5 m over the first
    steps (1.5 s); from then on the gait's chaos amplifies the difference (6.6e-4 m by 2 s)."""
    a, b = walk("minimal", 10.0, direction=1.0), walk("minimal", 10.0, direction=-1.0)
    assert b.summary["steady_speed_mps"] == pytest.approx(a.summary["steady_speed_mps"], rel=0.05)
    assert b.summary["step_length_m"] == pytest.approx(a.summary["step_length_m"], rel=0.05)
    for seconds, atol in ((0.5, 1e-11), (1.5, 2e-5)):
        n = min(a.series["t"].size, b.series["t"].size, int(round(seconds * 100)))
        np.testing.assert_allclose(b.series["torso_z"][:n], -a.series["torso_z"][:n], atol=atol)
        np.testing.assert_allclose(b.series["torso_x"][:n], a.series["torso_x"][:n], atol=atol)


def test_a_fall_is_a_result():
    """Without the roll stop the frontal chain flips over within about 2 s (docs/model.md): the run
    stops with status 'fell' and the distance so far, it does not raise."""
    params = ModelParameters().replace(solver={"variant": "minimal"}, robot={"roll_stop": False})
    result = run(params, WALK, SlopeProfile.constant(0.0), 6.0)
    assert result.status == "fell"
    assert result.series["t"][-1] < 6.0
    assert math.isfinite(result.summary["distance_m"])


def test_fall_check_reads_the_torso_as_the_measurements_do():
    """The fall check's one-call torso reading (Euler parameters) gives the position and roll that
    body_position and roll() (Exudyn's rotation matrix) give, while the torso rolls by +-0.4 rad."""
    sim = BipedSimulation(ModelParameters().replace(solver={"variant": "minimal"}), WALK)
    rolls = []
    for k in range(1, 31):
        assert sim.advance_to(0.1 * k)
        x, height, z, roll = sim._torso_state()  # what the fall check reads
        assert [x, height, z] == [float(v) for v in sim.body_position("torso")]
        assert sim.torso_ground_position == (x, z)
        assert roll == pytest.approx(sim.roll(), abs=1e-14)
        rolls.append(roll)
    assert max(rolls) > 0.3 and min(rolls) < -0.3


def test_a_solver_failure_is_a_result(monkeypatch):
    params = ModelParameters().replace(solver={"variant": "minimal"})
    sim = BipedSimulation(params, WALK)

    def explode(*args):
        raise RuntimeError("Newton: maximum number of iterations reached\nmore detail")

    monkeypatch.setattr(sim, "solver", type("S", (), {"it": sim.solver.it, "SolveSteps": staticmethod(explode)})())
    assert sim.advance_to(sim.time + 0.01) is False
    assert sim.status == "solver-failed" and "Newton" in sim.message


# ---- the full 25 s checks ---------------------------------------------------------------------
@pytest.mark.slow
def test_variants_agree_on_gait_statistics_25s():
    a, b = walking_summary("redundant", 25.0), walking_summary("minimal", 25.0)
    for s in (a, b):
        real_gait(s)
    for key in ("steady_speed_mps", "step_length_m"):
        assert b[key] == pytest.approx(a[key], rel=0.05)


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="on the default robot this walk (level, f 0.6, theta0 0.06) settles at 1 ms "
                   "on a cycle 7 % faster than at 0.5 and 0.25 ms and than its own mirror at 1 ms (docs/model.md, Step size)")
def test_step_halving_on_gait_statistics_25s():
    a, b = walking_summary("minimal", 25.0), walking_summary("minimal", 25.0, step=5e-4)
    for key in ("steady_speed_mps", "step_length_m"):
        assert b[key] == pytest.approx(a[key], rel=0.05)


@pytest.mark.slow
def test_the_gait_statistics_converge_below_the_default_step_25s():
    """Halving 0.5 ms changes the same walk's statistics by under 1 %, and the tail started to the
    other side at 1 ms walks within 1 % of them: the faster 1 ms cycle of the test above is one
    that none of these runs reaches."""
    half, quarter = walking_summary("minimal", 25.0, step=5e-4), walking_summary("minimal", 25.0, step=2.5e-4)
    mirrored = walking_summary("minimal", 25.0, direction=-1.0)
    for key in ("steady_speed_mps", "step_length_m"):
        assert quarter[key] == pytest.approx(half[key], rel=0.01)
        assert mirrored[key] == pytest.approx(half[key], rel=0.01)


@pytest.mark.slow
def test_walks_the_paper_staircase():
    """0-8 degrees in steps of 2 every 5 s, steeper posture on the steep steps: no fall."""
    thetas = [0.06, 0.06, 0.07, 0.12, 0.12]
    plan = lambda t: GaitCommand(0.6, 9.5, thetas[min(int(t // 5), 4)], 0.5)  # noqa: E731
    params = ModelParameters().replace(solver={"variant": "minimal"})
    result = run(params, plan, SlopeProfile.staircase([0, 2, 4, 6, 8], 5.0), 25.0)
    assert result.status == "ok"
    assert result.summary["distance_m"] > 1.0


#: the paper's level gait (docs/model.md, the calibration's targets): f 0.7 Hz, 0.15-0.19 m/s with
#: steps of 0.11-0.13 m (Fig. 14b: 0.12 m at the start of the trial)
PAPER_LEVEL_SPEED, PAPER_LEVEL_STEP = (0.15, 0.19), (0.11, 0.13)


@functools.lru_cache(maxsize=None)
def default_level_walk() -> dict:
    """The default robot (minimal variant) on level ground, 20 s at f 0.7 Hz, theta0 0.06: its summary."""
    params = ModelParameters().replace(solver={"variant": "minimal"})
    return run(params, GaitCommand(0.7, 9.5, 0.06, 0.5), SlopeProfile.constant(0.0), 20.0).summary


@pytest.mark.slow
def test_the_default_robot_walks_like_the_papers():
    """The calibrated robot's gait against the paper's numbers (docs/model.md): level ground at
    f 0.7 Hz 0.15-0.19 m/s, straight (drift < 5 % of the distance, heading < 5 degrees); 8 degrees
    at f 0.5 Hz with theta0 0.10 at 0.07 m/s or more, and Table 2's split: theta0 0.06 there at
    most 0.8 of that speed. The level step length is the next test's (an expected failure)."""
    params = ModelParameters().replace(solver={"variant": "minimal"})
    level = default_level_walk()
    assert level["status"] == "ok"
    assert PAPER_LEVEL_SPEED[0] <= level["steady_speed_mps"] <= PAPER_LEVEL_SPEED[1]
    assert abs(level["lateral_drift_m"]) < 0.05 * level["distance_m"]
    assert abs(level["heading_change_rad"]) < math.radians(5)
    up8 = run(params, GaitCommand(0.5, 9.5, 0.10, 0.5), SlopeProfile.constant(math.radians(8)), 20.0).summary
    assert up8["status"] == "ok" and up8["steady_speed_mps"] >= 0.07
    low = run(params, GaitCommand(0.5, 9.5, 0.06, 0.5), SlopeProfile.constant(math.radians(8)), 20.0).summary
    assert low["status"] != "ok" or low["steady_speed_mps"] <= 0.8 * up8["steady_speed_mps"]


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="the calibrated robot's level step is 0.107 m, short of the paper's "
                                       "0.11-0.13 m (0.12 at the start of the trial): the one calibration "
                                       "target the default misses (docs/model.md, \"The ankle's zero\")")
def test_the_default_robots_level_step_is_the_papers():
    """The same level walk's step length in the paper's band. Strict: a robot whose step reaches
    the band passes, which fails the run until the mark is taken off (a fall is the test above's)."""
    level = default_level_walk()
    assert PAPER_LEVEL_STEP[0] <= level["step_length_m"] <= PAPER_LEVEL_STEP[1]


@pytest.mark.slow
@pytest.mark.parametrize("variant", ["redundant", "minimal"])
def test_joints_stay_closed_25s(variant):
    sim = BipedSimulation(ModelParameters().replace(solver={"variant": variant}), WALK)
    worst = 0.0
    for k in range(1, 101):
        assert sim.advance_to(0.25 * k)
        worst = max(worst, max_joint_error(sim))
    assert worst < 1e-6


#: a genome of the seed-1 paper run (docs/results.md, generation 52) whose trial Exudyn refused at 1.47 s
CHATTER_GENES = [0.4637235983983427, 0.35102386263458685, 0.9741344294864881, 0.17020617447974906, 0.7533654181283584,
                 0.33785420277925504, 0.13217884161919569, 0.4030815170063091, 0.3927293976673866, 0.8744412014424732,
                 0.41160560154239245, 0.08204500601562204, 0.7965972722817363, 0.6304850337513488, 0.10299519574461202,
                 0.11317416004642233, 0.46593324116426427, 0.09208896568911618, 0.6317521922027585, 0.6163837910949103,
                 0.46324003628737986, 0.884521531618113, 0.3166584421740133, 0.021463876277191374]


def test_a_refused_contact_step_is_solved_again_not_a_solver_failure(monkeypatch):
    """At 1.47 s of this trial the torso hits the roll stop and a sole corner's contact keeps
    switching however small the step, so Exudyn refuses the step. Solving that communication step
    again without the contacts' recommended step sizes goes on and the robot walks; without the
    retry the same trial ends 'solver-failed' there."""
    from pathlib import Path

    from tailwalker.evolve.config import load_config
    from tailwalker.model.scenarios import get_scenario
    from tailwalker.trial.trial import run_trial

    # the trial was found on the robot before the calibration, and is kept on it
    root = Path(__file__).resolve().parents[1]
    settings = load_config(root / "studies" / "configs" / "robot-foot-reading.toml").settings
    scenario = get_scenario("paper").with_duration(2.0)
    rescued = run_trial(CHATTER_GENES, scenario, settings, keep_series=False)
    assert rescued.status == "ok" and rescued.summary["solver"]["contact_retries"] == 1
    monkeypatch.setattr(BipedSimulation, "_retry_without_contact_step_cuts", lambda self: False)
    refused = run_trial(CHATTER_GENES, scenario, settings, keep_series=False)
    assert refused.status == "solver-failed"
    assert 1.4 < refused.summary["simulated_time_s"] < 1.5
