"""The co-simulation loop: FMU and Python reference give the same trial; the one-step delay."""
import numpy as np
import pytest

from tailwalker.controller.genome import random_genome
from tailwalker.controller.reference import ReferenceController
from tailwalker.trial.loop import cosimulate
from tailwalker.model.scenarios import get_scenario
from tailwalker.trial.trial import TrialSettings, run_trial
from tailwalker.model.parameters import ModelParameters

MODEL = ModelParameters().replace(solver={"variant": "minimal"})


def test_fmu_and_reference_give_the_same_fitness():
    genes = random_genome(np.random.default_rng(7))
    scenario = get_scenario("paper").with_duration(3.0)
    a = run_trial(genes, scenario, TrialSettings(model=MODEL, controller="fmu"))
    b = run_trial(genes, scenario, TrialSettings(model=MODEL, controller="reference"))
    assert a.status == b.status == "ok"
    assert a.fitness == pytest.approx(b.fitness, abs=1e-6)
    np.testing.assert_allclose(a.series["f"], b.series["f"], atol=1e-12)


def test_plant_sees_outputs_one_step_late():
    """The command applied over step n is the controller's output from its state at t_n."""
    genes = random_genome(np.random.default_rng(3))
    scenario = get_scenario("paper").with_duration(0.2)
    co = cosimulate(ReferenceController(), genes, MODEL, scenario.slope, scenario.duration, dt=0.01)
    ref = ReferenceController()
    expected = [ref.reset(genes).f]
    for _ in range(20):
        expected.append(ref.step(0.0, 0.01).f)
    # row k+1 is recorded at t_(k+1): the plant ran over step k with expected[k]
    np.testing.assert_allclose(co.series["f"][1:], expected[:20], atol=0)


def test_bad_communication_step():
    with pytest.raises(ValueError, match="communication step"):
        cosimulate(ReferenceController(), random_genome(np.random.default_rng(1)), MODEL,
                   get_scenario("paper").slope, 1.0, dt=0.0)


def test_sparse_recording_keeps_the_exact_distance():
    genes = random_genome(np.random.default_rng(9))
    scenario = get_scenario("paper").with_duration(1.05)
    a = cosimulate(ReferenceController(), genes, MODEL, scenario.slope, scenario.duration, record_every=1)
    b = cosimulate(ReferenceController(), genes, MODEL, scenario.slope, scenario.duration, record_every=10)
    assert b.series["t"][-1] == pytest.approx(a.series["t"][-1])
    assert b.series["torso_x"][-1] == a.series["torso_x"][-1]
    assert b.series["t"].size == 12  # t = 0, 0.1, ..., 1.0, and the end 1.05
    c = cosimulate(ReferenceController(), genes, MODEL, scenario.slope, scenario.duration, record_every=0)
    assert c.series["t"].tolist() == [0.0, a.series["t"][-1]]  # the GA's scoring: first and last state only
    assert c.series["torso_x"][-1] == a.series["torso_x"][-1] and c.series["torso_z"][-1] == a.series["torso_z"][-1]


def test_a_solver_failure_scores_the_distance_to_the_last_solved_state(monkeypatch):
    """A solver failure (injected at t = 2 s: the step is refused as Exudyn's failure would be)
    scores the distance to the last solved state at every recording rate, the GA's first-and-last
    scoring included, and that is the full series' own eq. 15 (earlier, that scoring gave 0)."""
    from tailwalker.model.simulation import BipedSimulation

    real = BipedSimulation.advance_to

    def failing(self, end):
        if end > 2.0 + 1e-9 and self.status == "ok":
            self._fail("injected failure")
            return False
        return real(self, end)

    monkeypatch.setattr(BipedSimulation, "advance_to", failing)
    genes = random_genome(np.random.default_rng(9))
    scenario = get_scenario("paper").with_duration(2.5)
    runs = {every: cosimulate(ReferenceController(), genes, MODEL, scenario.slope, scenario.duration, record_every=every)
            for every in (1, 7, 0)}
    full = runs[1]
    assert all(r.status == "solver-failed" and r.message == "injected failure" for r in runs.values())
    assert full.series["t"][-1] == pytest.approx(2.0)
    eq15 = float(np.hypot(full.series["torso_x"][-1] - full.series["torso_x"][0],
                          full.series["torso_z"][-1] - full.series["torso_z"][0]))
    assert eq15 > 0.005  # the robot moved: a score of 0 would be wrong
    assert [r.distance for r in runs.values()] == [eq15] * 3
    assert runs[0].series["t"].tolist() == [0.0]  # the failed state was not recorded


@pytest.mark.parametrize("every", [-1, 1.5, "10"])
def test_a_bad_recording_rate_is_named(every):
    with pytest.raises(ValueError, match="record_every"):
        cosimulate(ReferenceController(), random_genome(np.random.default_rng(1)), MODEL,
                   get_scenario("paper").slope, 0.1, record_every=every)


def test_one_gait_command_by_name_from_the_network_to_the_spring():
    """The controller's outputs are the plant's gait command (one type, its fields named as the
    paper names them), the FMUs' output and input names are those fields, and the spring's rest angle
    from the foot has a name of its own: theta0 plus q's zero (plus the slope when read from gravity)."""
    from tailwalker.controller.outputs import OUTPUT_SPECS, OutputRanges
    from tailwalker.fmu.plant_variables import COMMAND_INPUTS
    from tailwalker.model.ankle import ankle_spring
    from tailwalker.model.command import GaitCommand

    out = OutputRanges().scale([0.0, 1.0, 0.5, 0.25])
    assert type(out) is GaitCommand and out._asdict() == pytest.approx({"f": 0.5, "K": 10.0, "theta0": 0.085, "b": 0.45})
    assert tuple(o.name for o in OUTPUT_SPECS) == GaitCommand._fields == COMMAND_INPUTS == ("f", "K", "theta0", "b")
    spring = ankle_spring("foot", "each", out.K, out.theta0, out.b, 0.1, zero=0.08)
    assert spring.rest_angle == pytest.approx(0.085 + 0.08, abs=1e-12) and not hasattr(spring, "theta0")
    with pytest.raises(ValueError, match="K = -1"):
        GaitCommand(0.6, -1, 0.06, 0.5).checked()
