"""studies/optimizers.py: optimizers compared by best fitness against trials, read from run folders."""
import csv
import json

import numpy as np
import pytest

from tailwalker.evolve.config import load_config, with_overrides
from tailwalker.evolve.evaluate import SerialEvaluator
from tailwalker.evolve.evolution import evolve
from tailwalker.studies.optimizers import best_at, curve, on_grid, study, summary


def row(best, trials, elapsed, algorithm="ga", seed=1):
    return {"run": f"{algorithm}{seed}", "algorithm": algorithm, "seed": seed, "best_per_generation": best,
            "trials_per_generation": trials, "elapsed_per_generation": elapsed, "finished": True,
            "fitness_label": "f"}


def test_the_best_so_far_against_trials_and_the_first_reaching_of_the_target():
    r = row([2.0, 3.1, 2.9, 3.3], [20, 15, 15, 15], [60.0, 100.0, 140.0, 180.0])
    trials, best = curve(r)
    assert trials.tolist() == [20, 35, 50, 65] and best.tolist() == [2.0, 3.1, 3.1, 3.3]  # never drops
    assert best_at(trials, best, 49) == 3.1 and best_at(trials, best, 65) == 3.3 and np.isnan(best_at(trials, best, 10))
    s = summary(r, budget=50, target=3.0)
    assert (s["trials_to_target"], s["generation_to_target"], s["wall_s_to_target"]) == (35, 1, 100.0)
    assert s["best_within_budget_m"] == 3.1 and s["best_m"] == 3.3
    assert summary(r, 50, 5.0)["trials_to_target"] is None
    grid = on_grid([r], np.array([10, 20, 34, 35, 65, 66]))
    np.testing.assert_array_equal(grid[0], [np.nan, 2.0, 2.0, 3.1, 3.3, np.nan])


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    out = []
    for algorithm in ("ga", "cmaes"):
        run = tmp_path_factory.mktemp(algorithm)
        cfg = with_overrides(load_config(None), generations=2, population=3, seed=3, duration=0.2)
        if algorithm == "cmaes":
            path = run.parent / f"{algorithm}.toml"
            path.write_text('[evolution]\nalgorithm = "cmaes"\n')
            cfg = with_overrides(load_config(path), generations=2, population=3, seed=3, duration=0.2)
        evolve(cfg, run, SerialEvaluator(), progress=lambda s: None, export_best=False)
        out.append(run)
    return out


def test_runs_of_both_optimizers_side_by_side(runs, tmp_path):
    lines = study(runs, tmp_path / "out", budget=5, target=0.0)
    assert [s["algorithm"] for s in lines] == ["ga", "cmaes"]
    assert [s["trials"] for s in lines] == [3 + 2, 3 + 3]  # the GA keeps its elite unscored
    for run, s in zip(runs, lines):
        with open(run / "generations.csv", newline="") as fh:
            gens = list(csv.DictReader(fh))
        assert s["wall_s"] == float(gens[-1]["elapsed_s"]) > 0
        assert s["trials_to_target"] == 3 and s["wall_s_to_target"] == float(gens[0]["elapsed_s"])
    saved = json.loads((tmp_path / "out" / "optimizers.json").read_text())
    assert saved["budget"] == 5 and len(saved["curves"]) == 2
    for name in ("optimizers.csv", "optimizers.png", "optimizers.json"):
        assert (tmp_path / "out" / name).stat().st_size > 0
