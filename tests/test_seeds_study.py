"""studies/seeds.py: several runs side by side, read from their folders (no simulation)."""
import csv

import pytest

from tailwalker.evolve.config import load_config, with_overrides
from tailwalker.evolve.evaluate import SerialEvaluator
from tailwalker.evolve.evolution import evolve
from tailwalker.studies.seeds import study


@pytest.fixture(scope="module")
def two_runs(tmp_path_factory):
    runs = []
    for seed in (3, 4):
        run = tmp_path_factory.mktemp(f"seed{seed}")
        cfg = with_overrides(load_config(None), generations=2, population=3, seed=seed, duration=0.2)
        evolve(cfg, run, SerialEvaluator(), progress=lambda s: None)
        runs.append(run)
    return runs


def test_one_row_per_run_with_its_seed_and_best(two_runs, tmp_path):
    rows = study(two_runs, tmp_path / "out")
    assert [r["seed"] for r in rows] == [3, 4]
    for run, r in zip(two_runs, rows):
        with open(run / "generations.csv", newline="") as fh:
            best = [float(g["best_m"]) for g in csv.DictReader(fh)]
        assert r["best_m"] == max(best) and r["best_per_generation"] == best
        assert best[r["reached_in_generation"]] == max(best)
        assert r["generations"] == 2 and r["trials"] == 3 + 2 and r["finished"]  # 3, then 2 besides the elite
    for name in ("seeds.csv", "seeds.png", "seeds.json"):
        assert (tmp_path / "out" / name).stat().st_size > 0


def test_a_folder_that_is_not_a_run_is_named(tmp_path):
    with pytest.raises(FileNotFoundError, match="not-a-run"):
        study([tmp_path / "not-a-run"], tmp_path / "out")
    assert not (tmp_path / "out").exists()
