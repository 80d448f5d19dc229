"""Runs with restarts (``[evolution] restarts``, evolve/restarts.py): each search is, to the bit, the
one-search run of its seed; the reported genome is the validation's choice among all searches'
walkers and replays as its search scored it; a copied-in search resumes with nothing to run; bad
values are named; and a resume keeps the run's seed unless --seed is given."""
import json
import shutil

import pytest

from tailwalker.evolve.config import from_mapping, load_config, with_overrides
from tailwalker.evolve.evaluate import SerialEvaluator
from tailwalker.evolve.evolution import evolve
from tailwalker.evolve.loading import load_run_config
from tailwalker.evolve.restarts import search_config, search_seed
from tailwalker.evolve.validation import select_validated
from tailwalker.studies.cli import main
from tailwalker.studies.controller_source import of_run

SHORT = {"steps_deg": [3.0], "step_times_s": [0.6], "starts_deg": [2.0], "duration_s": 1.5}
QUIET = dict(progress=lambda s: None, export_best=False)


def small(seed: int, restarts: int = 1):
    """CMA-ES, 4 genomes, 2 generations of 1 s trials in MuJoCo, confirmed each generation and validated."""
    evo = {"algorithm": "cmaes", "population": 4, "elites": 1, "generations": 2, "seed": seed,
           "confirm": "each-generation", "validation": SHORT, "restarts": restarts}
    return with_overrides(from_mapping({"evolution": evo, "trial": {"duration": 1.0}}), engine="mujoco")


def test_search_r_of_seed_s_has_seed_restarts_times_s_minus_1_plus_r():
    assert [search_seed(1, 3, r) for r in (1, 2, 3)] == [1, 2, 3]
    assert [search_seed(2, 3, r) for r in (1, 2, 3)] == [4, 5, 6]
    cfg = search_config(small(2, restarts=2), 2)
    assert cfg.ga.seed == 4 and cfg.ga.restarts == 1 and cfg.digest() == small(4).digest()
    with pytest.raises(ValueError, match="search 3: expected a whole number from 1 to 2"):
        search_seed(1, 2, 3)


@pytest.mark.parametrize("value", [0, 1001, 1.5, True, "3"])
def test_a_bad_restarts_is_named(value):
    with pytest.raises(ValueError, match=rf"evolution.restarts = {value!r}: expected a whole number"):
        from_mapping({"evolution": {"restarts": value}})


def test_seed_0_has_no_searches_with_restarts():
    with pytest.raises(ValueError, match=r"evolution.seed = 0 with restarts = 2: expected a whole number in \[1, "):
        from_mapping({"evolution": {"restarts": 2, "seed": 0}})


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Seeds 3 and 4 as one-search runs, and seed 2 with two restarts, whose first search is the
    seed-3 run copied in before it starts."""
    root = tmp_path_factory.mktemp("restarts")
    for seed in (3, 4):
        evolve(small(seed), root / f"seed{seed}", SerialEvaluator(), **QUIET)
    lines = []
    shutil.copytree(root / "seed3", root / "pooled" / "search-1")
    evolve(small(2, restarts=2), root / "pooled", SerialEvaluator(), progress=lines.append, export_best=False)
    return root, lines


def test_each_search_is_the_one_search_run_of_its_seed_to_the_bit(runs):
    root, lines = runs
    for r, seed in ((1, 3), (2, 4)):
        a, b = (json.loads((d / "checkpoint.json").read_text()) for d in (root / f"seed{seed}",
                                                                          root / "pooled" / f"search-{r}"))
        assert a["population"] == b["population"] and a["fitness"] == b["fitness"]
        assert a["confirmed"] == b["confirmed"]
    assert any(line.startswith("search 1 of 2 (seed 3): resuming") and "generations 0-1 are done" in line
               for line in lines)  # the copied-in search had nothing left to run


def test_the_run_reports_the_validations_choice_among_every_searchs_walkers(runs):
    root, _ = runs
    rows = [{**r, "search": i} for i, seed in ((1, 3), (2, 4))
            for r in json.loads((root / f"seed{seed}" / "confirm.json").read_text())["rows"]]
    expected = select_validated(rows)
    best = json.loads((root / "pooled" / "best.json").read_text())
    assert best["genes"] == expected["genes"] and best["restarts"]["search"] == expected["search"]
    assert best["restarts"] == {"seed": 2, "restarts": 2, "search": expected["search"],
                                "folder": f"search-{expected['search']}"}
    assert best["seed"] == 2 + expected["search"] and best["config"]["evolution"]["restarts"] == 1
    assert best["selected"]["source"].startswith(f"search {expected['search']}: ")
    pooled = json.loads((root / "pooled" / "confirm.json").read_text())["rows"]
    assert len(pooled) == len(rows) and sum(r["selected"] for r in pooled) == 1
    summary = json.loads((root / "pooled" / "restarts.json").read_text())
    assert [s["seed"] for s in summary["searches"]] == [3, 4]
    assert [s["reported"] for s in summary["searches"]] == [s["search"] == expected["search"]
                                                            for s in summary["searches"]]
    assert len((root / "pooled" / "restarts.csv").read_text().splitlines()) == 3
    walkers = sum(s["walkers"] for s in summary["searches"])
    assert len((root / "pooled" / "validation.csv").read_text().splitlines()) == 1 + 2 * walkers


def test_studies_read_a_run_with_restarts_as_a_run(runs):
    root, _ = runs
    run = root / "pooled"
    assert load_run_config(run).digest() == small(2, restarts=2).digest()
    best = json.loads((run / "best.json").read_text())
    assert list(of_run(run).genes) == best["genes"]
    from tailwalker.studies.report import figures
    shown = [f.path.relative_to(run).as_posix() for f in figures(run)]
    assert shown[:3] == ["search-1/fitness.png", "search-2/fitness.png", "validation.png"]
    from tailwalker.studies.report import scale_notes
    assert scale_notes(run)[0].startswith("2 generations of 4 genomes in each of 2 searches (the paper: 70 of 20)")
    # the reported genome replays as its search scored it: its best.json names that search's config
    assert load_run_config(run / "best.json").digest() == small(best["seed"]).digest()


def test_a_finished_run_with_restarts_resumes_to_the_same_result_and_refuses_another_config(runs, tmp_path):
    root, _ = runs
    copy = tmp_path / "copy"
    shutil.copytree(root / "pooled", copy)
    evolve(small(2, restarts=2), copy, SerialEvaluator(), resume=True, **QUIET)
    assert (copy / "best.json").read_text() == (root / "pooled" / "best.json").read_text()
    with pytest.raises(ValueError, match="was started with another config"):
        evolve(with_overrides(small(2, restarts=2), generations=3), copy, SerialEvaluator(), resume=True, **QUIET)
    with pytest.raises(ValueError, match="already holds a run: use --resume"):
        evolve(small(2, restarts=2), copy, SerialEvaluator(), **QUIET)


def test_a_resume_with_a_config_keeps_the_runs_seed_unless_seed_is_given(tmp_path):
    config = tmp_path / "c.toml"
    config.write_text('[evolution]\nalgorithm = "cmaes"\npopulation = 4\nelites = 1\ngenerations = 1\n'
                      'seed = 1\n[trial]\nduration = 0.5\n')
    run = tmp_path / "run"
    assert main(["evolve", "--config", str(config), "--seed", "5", "--engine", "mujoco", "--workers", "1",
                 "--no-fmu-export", "--out", str(run)]) == 0
    config.write_text(config.read_text().replace("generations = 1", "generations = 2"))
    assert main(["evolve", "--resume", str(run), "--config", str(config), "--engine", "mujoco", "--workers", "1",
                 "--no-fmu-export", "--force"]) == 0
    assert load_run_config(run).ga.seed == 5 and load_run_config(run).ga.generations == 2
    assert load_config(config).ga.seed == 1


def test_restarts3s_searches_are_every_claim_updown_f70s_seeds():
    from pathlib import Path

    configs = Path(__file__).resolve().parents[1] / "studies" / "configs"
    pooled, single = (load_config(configs / n) for n in ("every-claim-updown-f70-restarts3.toml",
                                                          "every-claim-updown-f70.toml"))
    assert pooled.ga.restarts == 3
    for seed in (1, 2, 3):
        for r in (1, 2, 3):
            search = search_config(with_overrides(pooled, seed=seed), r)
            assert search.digest() == with_overrides(single, seed=3 * (seed - 1) + r).digest()


def test_an_earlier_run_folder_is_a_search_of_a_run_with_restarts():
    """every-claim-updown-f70's committed seed-2 run (a record of an earlier version) upgrades to restarts = 1
    and is, config and all, search 2 of restarts3's seed 1 run in MuJoCo."""
    from pathlib import Path

    from tailwalker.evolve.evolution import config_of_run

    root = Path(__file__).resolve().parents[1]
    run = root / "docs" / "figures" / "results" / "calibrated-foot" / "every-claim-updown-f70-seed2"
    assert json.loads((run / "checkpoint.json").read_text())["config"]["record_version"] < 8
    pooled = with_overrides(load_config(root / "studies" / "configs" / "every-claim-updown-f70-restarts3.toml"),
                            engine="mujoco")  # it was run with --engine mujoco
    assert config_of_run(run).ga.restarts == 1
    assert config_of_run(run).digest() == search_config(pooled, 2).digest()
