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
    """More training scenarios: all of them get the duration override; a config without any has the
    same dict and digest as before the option existed (old runs can still be resumed)."""
    path = tmp_path / "two.toml"
    path.write_text('[trial]\nextra_scenarios = ["paper-reversed", "constant:2"]\nduration = 3\n')
    cfg = load_config(path)
    assert [s.name for s in cfg.scenarios()] == ["paper", "paper-reversed", "constant:2"]
    assert [s.duration for s in cfg.scenarios()] == [3, 3, 3] and cfg.scenario().name == "paper"
    assert cfg.to_dict()["trial"]["extra_scenarios"] == ["paper-reversed", "constant:2"]
    again = with_overrides(cfg)
    assert again.digest() == cfg.digest()
    plain = load_config(None)
    assert "extra_scenarios" not in plain.to_dict()["trial"] and len(plain.scenarios()) == 1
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
])
def test_bad_configs_name_the_key(tmp_path, text, word):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(ValueError, match=word):
        load_config(path)
