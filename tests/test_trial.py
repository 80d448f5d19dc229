import math

import numpy as np
import pytest

from tailwalker.controller.genome import GenomeError, random_genome
from tailwalker.evolve.scenarios import get_scenario
from tailwalker.evolve.trial import TrialSettings, run_trial
from tailwalker.model.parameters import ModelParameters


def test_bad_genes_fail_before_simulating():
    with pytest.raises(GenomeError):
        run_trial([0.5] * 23, get_scenario("paper"))
    genes = list(random_genome(np.random.default_rng(0)))
    genes[4] = 1.5
    with pytest.raises(GenomeError, match="1.5"):
        run_trial(genes, get_scenario("paper"))


def test_a_fall_ends_the_trial_and_keeps_the_distance():
    """Without its roll stop the robot tips over early: the trial stops there and scores the
    distance it reached, instead of raising or running on."""
    model = ModelParameters().replace(solver={"variant": "minimal"}, robot={"roll_stop": False})
    r = run_trial(random_genome(np.random.default_rng(2)), get_scenario("paper").with_duration(8.0),
                  TrialSettings(model=model, controller="reference"))
    assert r.status == "fell"
    assert r.summary["simulated_time_s"] < 8.0
    assert math.isfinite(r.fitness) and r.fitness == pytest.approx(r.summary["distance_m"])


@pytest.mark.parametrize("kw, word", [({"controller": "matlab"}, "controller"), ({"fmi_version": 4}, "fmi_version"),
                                      ({"communication_step": 0.0}, "communication_step")])
def test_bad_settings(kw, word):
    with pytest.raises(ValueError, match=word):
        TrialSettings(**kw)


def test_a_trial_is_a_pure_function_of_its_inputs():
    """The same genome and scenario give the same fitness bit for bit, also after another trial
    has used (and reset) the same worker's FMU instance."""
    rng = np.random.default_rng(11)
    g1, g2 = random_genome(rng), random_genome(rng)
    scenario = get_scenario("paper").with_duration(1.5)
    settings = TrialSettings(model=ModelParameters().replace(solver={"variant": "minimal"}))
    first = run_trial(g1, scenario, settings).fitness
    run_trial(g2, scenario, settings)
    assert run_trial(g1, scenario, settings).fitness == first
