import json

import pytest

from tailwalker.evolve.config import load_config, with_overrides


def test_defaults_are_the_papers():
    cfg = load_config(None)
    ga = cfg.ga
    assert (ga.population, ga.elites, ga.generations, ga.crossover_probability) == (20, 5, 70, 0.5)
    assert cfg.scenario().name == "paper" and cfg.scenario().duration == 25.0
    assert cfg.ranges.f == (0.5, 0.7) and cfg.ranges.theta0 == (0.05, 0.12)


def test_toml_and_overrides(tmp_path):
    path = tmp_path / "c.toml"
    path.write_text('[evolution]\ngenerations = 5\nseed = 9\n[trial]\nduration = 2\n'
                    '[ranges]\nf = [0.4, 0.8]\n[model.solver]\nvariant = "minimal"\n')
    cfg = load_config(path)
    assert cfg.ga.generations == 5 and cfg.ga.seed == 9 and cfg.scenario().duration == 2
    assert cfg.ranges.f == (0.4, 0.8) and cfg.model.solver.variant == "minimal"
    quick = with_overrides(cfg, population=4, generations=2, seed=1, duration=0.5)
    assert (quick.ga.population, quick.ga.generations, quick.ga.elites) == (4, 2, 1)
    assert quick.digest() != cfg.digest()


def test_extra_scenarios(tmp_path):
    """More training scenarios: all of them get the duration override and the record lists them; a
    config without any records an empty list."""
    path = tmp_path / "two.toml"
    path.write_text('[trial]\nextra_scenarios = ["paper-reversed", "constant:2"]\nduration = 3\n')
    cfg = load_config(path)
    assert [s.name for s in cfg.scenarios()] == ["paper", "paper-reversed", "constant:2"]
    assert [s.duration for s in cfg.scenarios()] == [3, 3, 3] and cfg.scenario().name == "paper"
    assert cfg.to_dict()["trial"]["extra_scenarios"] == ["paper-reversed", "constant:2"]
    again = with_overrides(cfg)
    assert again.digest() == cfg.digest()
    plain = load_config(None)
    assert plain.to_dict()["trial"]["extra_scenarios"] == [] and len(plain.scenarios()) == 1
    assert plain.digest() != with_overrides(cfg, duration=25.0).digest()


@pytest.mark.parametrize("text, word", [
    ("[evolution]\npopulation = 'many'\n", "evolution.population"),
    ("[evolution]\nsize = 3\n", "size"),
    ("[trial]\nscenario = 'moon'\n", "moon"),
    ("[trial]\nduration = 'long'\n", "trial.duration"),
    ("[trial]\nextra_scenarios = ['paper', 'moon']\n", "moon"),
    ("[trial]\nextra_scenarios = [3]\n", "trial.extra_scenarios"),
    ("[trial]\nextra_scenarios = 'paper'\n", "trial.extra_scenarios"),
    ("[trial]\nduration = -3\n", "trial.duration"),
    ("[trial]\nintegrator = 'leapfrog'\n", "leapfrog"),
    ("[ranges]\nK = [9]\n", "range K"),
    ("[ranges]\nK = 9\n", "ranges.K"),
    ("[model.robot]\nm_tail = -1.0\n", "m_tail"),
    ("[extra]\na = 1\n", "extra"),
    ("not toml [", "TOML"),
    ("[trial]\nslope_unit = 'grad'\n", "trial.slope_unit"),
    ("[trial]\ntau_map = 'exp'\n", "trial.tau_map"),
    ("[trial]\nextra_scenarios = [{name = 'x', duration = 2, times = [0]}]\n", "missing key"),
    ("[trial]\nextra_scenarios = [{name = 'x', duration = 2, times = [0], slopes_deg = [1], v = 3}]\n", "unknown key"),
    ("[trial]\nextra_scenarios = [{name = 'x', duration = 2, times = [0], slopes_deg = ['up']}]\n", "not a number"),
    ("[trial]\nscenario = {name = 'x', duration = -2, times = [0], slopes_deg = [1]}\n", "duration"),
])
def test_bad_configs_name_the_key(tmp_path, text, word):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(ValueError, match=word):
        load_config(path)


def test_shipped_study_configs_load(monkeypatch):
    """Every file in studies/configs/ is an evolution config or a slope profile that loads from the
    repository root (where docs/results.md runs them), and each config's scenarios resolve."""
    from pathlib import Path

    from tailwalker.model.config import read_toml
    from tailwalker.model.scenarios import get_scenario

    root = Path(__file__).resolve().parents[1]
    monkeypatch.chdir(root)
    files = sorted((root / "studies" / "configs").glob("*.toml"))
    assert files
    profiles = configs = 0
    for path in files:
        rel = str(path.relative_to(root))
        if "slopes_deg" in read_toml(path):  # a profile's own key, not one inside a config's table
            scenario = get_scenario(rel)
            assert scenario.duration > 0 and len(scenario.slope.values) > 0
            profiles += 1
        else:
            cfg = load_config(path)
            assert cfg.scenarios()[0].name == "paper"
            configs += 1
    assert profiles and configs


PROFILE = "duration = 2\ntimes = [0, 1]\nslopes_deg = [0, 7.3]\n"


def test_a_profile_file_is_recorded_as_its_table(tmp_path, monkeypatch):
    """A config naming a profile file keeps the file's content (relative paths count from the
    config's folder): the digest does not depend on the working directory, the config rebuilt from
    its own dict (a checkpoint's copy) needs no file and gives the same slopes to the bit, and an
    edited file is a changed config."""
    from tailwalker.evolve.records import config_of_record
    from tailwalker.model.scenarios import get_scenario

    (tmp_path / "cfg").mkdir()
    (tmp_path / "cfg" / "steep.toml").write_text(PROFILE)
    path = tmp_path / "cfg" / "run.toml"
    path.write_text('[trial]\nextra_scenarios = ["paper-reversed", "steep.toml"]\n')
    cfg = load_config(path)
    recorded = cfg.to_dict()["trial"]["extra_scenarios"]
    assert recorded[0] == "paper-reversed"
    assert recorded[1] == {"name": "steep", "duration": 2.0, "times": [0.0, 1.0], "slopes_deg": [0.0, 7.3],
                           "interpolation": "constant"}
    monkeypatch.chdir(tmp_path)  # another working directory: same config
    assert load_config(path).digest() == cfg.digest()
    (tmp_path / "cfg" / "steep.toml").unlink()
    again = config_of_record(json.loads(json.dumps(cfg.to_dict())))
    assert again.digest() == cfg.digest() and again.to_dict() == cfg.to_dict()
    (tmp_path / "steep.toml").write_text(PROFILE)
    from_file = get_scenario(str(tmp_path / "steep.toml"))
    from_table = again.scenarios()[2]
    assert (from_table.name, from_table.duration) == (from_file.name, from_file.duration)
    assert from_table.slope.values == from_file.slope.values and from_table.slope.times == from_file.slope.times
    (tmp_path / "cfg" / "steep.toml").write_text(PROFILE.replace("7.3", "7.4"))
    assert load_config(path).digest() != cfg.digest()


def test_a_missing_profile_file_is_named(tmp_path):
    path = tmp_path / "run.toml"
    path.write_text('[trial]\nextra_scenarios = ["nowhere.csv"]\n')
    with pytest.raises(FileNotFoundError, match="nowhere.csv"):
        load_config(path)


@pytest.mark.parametrize("key, value", [("slope_unit", "deg"), ("tau_map", "log")])
def test_controller_setting_keys(tmp_path, key, value):
    """[trial] slope_unit = "deg" and tau_map = "log" reach the controller settings and the recorded
    config, which records their defaults ("rad", "linear") too."""
    path = tmp_path / "c.toml"
    path.write_text(f'[trial]\n{key} = "{value}"\n')
    cfg = load_config(path)
    assert getattr(cfg.settings.controller_settings, key) == value
    assert cfg.to_dict()["trial"][key] == value and cfg.digest() != load_config(None).digest()
    assert load_config(None).to_dict()["trial"][key] == {"slope_unit": "rad", "tau_map": "linear"}[key]


def test_initial_ranges_follow_the_tau_map(tmp_path):
    """initial_ranges of the time constants are mapped back through the run's tau_map: [0.1, 10] s is
    the first two thirds of the gene under "log" (0.1 * 1000**(2/3) = 10), 9.9 / 99.9 of it linearly."""
    path = tmp_path / "log.toml"
    path.write_text('[evolution]\ninitial_ranges = {tau_1 = [0.1, 10.0]}\n[trial]\ntau_map = "log"\n')
    cfg = load_config(path)
    assert cfg.ga.initial_gene_spans(cfg.tau_map)[14] == pytest.approx((0.0, 2.0 / 3.0), abs=1e-15)
    assert cfg.ga.initial_gene_spans()[14] == pytest.approx((0.0, 9.9 / 99.9), abs=1e-15)


def test_one_settings_type_per_concern_and_the_record_unchanged():
    """[trial] is read into what is scored (TrialConfig), how a trial runs (TrialSettings) and the
    controller's numerics (ControllerSettings) with no copy in between, and written back as the same
    table, so a record of it reads back to the same config, and a committed run's record to its own
    [trial] table with the keys it left out at their values."""
    import json
    from pathlib import Path

    from tailwalker.controller.network import Integrator
    from tailwalker.evolve.config import from_mapping
    from tailwalker.evolve.records import V0_LEFT_OUT, config_of_record

    cfg = from_mapping({"trial": {"scenario": "paper", "duration": 10, "controller": "reference", "fmi_version": 3,
                                  "communication_step": 0.005, "internal_step": 0.0005, "integrator": "euler",
                                  "slope_unit": "deg", "tau_map": "log"}, "ranges": {"f": [0.4, 0.6]}})
    assert (cfg.trial.scenario, cfg.trial.duration) == ("paper", 10.0)
    assert (cfg.settings.controller, cfg.settings.fmi_version, cfg.settings.communication_step) == ("reference", 3, 0.005)
    cs = cfg.settings.controller_settings
    assert (cs.internal_step, cs.integrator, cs.slope_unit, cs.tau_map, cs.ranges.f) == (0.0005, Integrator.EULER, "deg", "log", (0.4, 0.6))
    assert cfg.model is cfg.settings.model and cfg.model.solver.variant == "minimal"
    assert config_of_record(cfg.to_dict()) == cfg
    root = Path(__file__).resolve().parents[1]
    best = json.loads((root / "docs" / "figures" / "results" / "three-profiles-deg-fast" / "best.json").read_text())
    assert config_of_record(best["config"]).to_dict()["trial"] == {**V0_LEFT_OUT["trial"], "timing_jitter": 0.0,
                                                                   "timing_draws": 1, "model_jitter": {},  # versions 2, 5 and 10's keys
                                                                   "speed_cap": 0.0,  # version 11's
                                                                   "network_settle": 0.0,  # version 12's
                                                                   **best["config"]["trial"]}
    with pytest.raises(ValueError, match="trial.integrator = 'rk5'"):
        from_mapping({"trial": {"integrator": "rk5"}})
    with pytest.raises(ValueError, match=r"\[trial\] has unknown key\(s\) step"):
        from_mapping({"trial": {"step": 1}})
