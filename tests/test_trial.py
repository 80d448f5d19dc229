import json
import math

import numpy as np
import pytest

from tailwalker.controller.genome import GenomeError, random_genome
from tailwalker.model.scenarios import get_scenario
from tailwalker.trial.trial import TrialSettings, run_trial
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


def test_the_slope_reader_answers_the_slope_through_the_whole_loop():
    """studies/configs/slope-reader.json (hand-made, slope read in degrees): over the first 8 s of
    flat-steep (0 then 8 degrees) the FMU sets theta0 about 0.11 rad higher on the 8 degree step, and
    the robot climbs it; the same genes reading the slope in radians hardly move theta0 (their input
    changes by 0.07 instead of 4), as the docs say. Fails if the slope stops reaching the network,
    or its unit the FMU."""
    import dataclasses
    from pathlib import Path

    from tailwalker.evolve.records import config_of_genome_file
    from tailwalker.studies.paper_figures import segments

    path = Path(__file__).resolve().parents[1] / "studies" / "configs" / "slope-reader.json"
    cfg = config_of_genome_file(path)
    genes = json.loads(path.read_text())["genes"]
    scenario = cfg.scenarios()[1].with_duration(8.0)
    assert scenario.name == "flat-steep"
    settings = cfg.settings
    assert settings.controller_settings.slope_unit == "deg"
    deg = run_trial(genes, scenario, settings)
    level, steep = segments(deg.series)[:2]
    assert deg.status == "ok" and steep["mean_velocity_mps"] > 0.03
    assert steep["mean_theta0"] - level["mean_theta0"] > 0.08
    rad_settings = dataclasses.replace(settings, controller_settings=dataclasses.replace(
        settings.controller_settings, slope_unit="rad"))
    rad = run_trial(genes, scenario, rad_settings)
    level, steep = segments(rad.series)[:2]
    assert abs(steep["mean_theta0"] - level["mean_theta0"]) < 0.01


def test_an_evolution_config_given_to_trial_sets_its_ranges_and_scenario_a_model_config_the_model(tmp_path):
    """``tailwalker trial --config``: an evolution config (its [ranges], [trial] and [evolution]) runs the
    genome as a run of that config scores it (here theta0's range and the slope unit, the minimal
    variant, the first scenario); a config of [model.*] tables alone replaces the model only."""
    from tailwalker.evolve.replay import GIVEN, trial_inputs

    genome = tmp_path / "g.json"
    genome.write_text(json.dumps({"genes": [0.5] * 24}))
    evo = tmp_path / "evo.toml"
    evo.write_text('[trial]\nscenario = "ramp"\nslope_unit = "deg"\n\n[ranges]\ntheta0 = [0.0, 0.20]\n')
    genes, scenario, settings, source = trial_inputs(genome, config=evo)
    cs = settings.controller_settings
    assert source == GIVEN and scenario.name == "ramp" and cs.ranges.theta0 == (0.0, 0.20) and cs.slope_unit == "deg"
    assert settings.model.solver.variant == "minimal"
    model = tmp_path / "model.toml"
    model.write_text("[model.solver]\nvariant = \"minimal\"\n")
    _, scenario, settings, source = trial_inputs(genome, config=model)
    assert scenario.name == "paper" and settings.controller_settings.ranges.theta0 == (0.05, 0.12)
    assert settings.model.solver.variant == "minimal" and source != GIVEN


def test_the_summary_has_the_signed_forward_progress_beside_eq_15s_distance():
    """forward_m is the torso's x at the end less at the start, signed; the same whether the whole
    series is kept or only its first and last state (the GA's scoring)."""
    model = ModelParameters().replace(solver={"variant": "minimal"})
    genes, scenario = random_genome(np.random.default_rng(5)), get_scenario("paper").with_duration(1.5)
    full = run_trial(genes, scenario, TrialSettings(model=model))
    keys = list(full.summary)
    assert keys[keys.index("distance_m") + 1] == "forward_m"
    x = full.series["torso_x"]
    assert full.summary["forward_m"] == float(x[-1] - x[0])
    assert abs(full.summary["forward_m"]) <= full.summary["distance_m"] + 1e-12
    scored = run_trial(genes, scenario, TrialSettings(model=model), keep_series=False)
    assert scored.summary["forward_m"] == full.summary["forward_m"]
