"""CMA-ES as the run's optimizer: seeded, inside the genes' bounds, resumable to the bit from its
checkpoint state, learning (it climbs a known peak), and a run of it has the GA's outputs."""
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from tailwalker.evolve.cmaes import CMAES
from tailwalker.evolve.config import load_config, with_overrides
from tailwalker.evolve.evaluate import SerialEvaluator
from tailwalker.evolve.evolution import evolve
from tailwalker.evolve.optimizers import fresh, restored
from tailwalker.evolve.parameters import GAParameters

PEAK = np.linspace(0.2, 0.8, 24)


def peak_height(population):
    """A smooth landscape with its top (0) at PEAK."""
    return -np.sum((np.asarray(population) - PEAK) ** 2, axis=1)


def climb(opt, generations, population=None):
    pop = opt.first() if population is None else population
    for _ in range(generations):
        fit = peak_height(pop)
        opt.tell(pop, fit, ["ok"] * len(pop))
        pop, origin = opt.next(pop, fit)
        assert np.all(origin == -1)
    return pop


def test_one_seed_one_search_and_another_seed_another():
    params = GAParameters(algorithm="cmaes", population=8, seed=3)
    a, b = climb(CMAES(params), 5), climb(CMAES(params), 5)
    np.testing.assert_array_equal(a, b)
    other = climb(CMAES(GAParameters(algorithm="cmaes", population=8, seed=4)), 5)
    assert not np.array_equal(a, other)


def test_samples_stay_in_the_genes_bounds():
    opt = CMAES(GAParameters(algorithm="cmaes", population=30, sigma0=2.0, seed=1))  # far wider than [0, 1]
    pop = climb(opt, 3)
    assert pop.shape == (30, 24) and pop.min() >= 0.0 and pop.max() <= 1.0


def test_it_climbs_a_known_peak():
    """60 generations of 12 on a 24-gene bowl: the best genome is far nearer the top than the start."""
    opt = CMAES(GAParameters(algorithm="cmaes", population=12, seed=2))
    start = float(np.max(peak_height(opt.first())))
    climb(opt, 60, opt.first())
    genes, best, status = opt.best_of(None, None, None)
    assert best > 0.01 * start and status == "ok"  # start is about -1 or lower; the top is 0
    assert np.max(np.abs(np.array(genes) - PEAK)) < 0.1


def test_resumed_from_its_state_it_asks_what_it_would_have():
    """The state a checkpoint keeps (through JSON) gives the same next generations as no stop."""
    params = GAParameters(algorithm="cmaes", population=6, seed=9)
    whole = CMAES(params)
    pop = climb(whole, 4)
    after = climb(whole, 3, pop)
    cut = CMAES(params)
    pop_cut = climb(cut, 4)
    saved = json.loads(json.dumps(cut.state()))
    again = restored(params, "linear", saved["rng_state"], saved["optimizer"])
    np.testing.assert_array_equal(pop_cut, pop)
    np.testing.assert_array_equal(climb(again, 3, np.array(json.loads(json.dumps(pop_cut.tolist())))), after)


def test_a_state_is_not_taken_by_the_other_optimizer():
    cma_state = CMAES(GAParameters(algorithm="cmaes")).state()
    with pytest.raises(ValueError, match="cmaes"):
        restored(GAParameters(), "linear", {}, cma_state["optimizer"])
    with pytest.raises(ValueError, match="no CMA-ES state"):
        restored(GAParameters(algorithm="cmaes"), "linear", {}, {})


def test_bad_algorithm_and_sigma0_are_named():
    with pytest.raises(ValueError, match="evolution.algorithm = 'pso'"):
        GAParameters(algorithm="pso")
    with pytest.raises(ValueError, match="evolution.sigma0"):
        GAParameters(algorithm="cmaes", sigma0=-1.0)


def test_a_ga_runs_record_names_its_optimizer_and_its_committed_run_resumes():
    """A GA run's record names its algorithm; the paper's config on the gravity reading's robot has
    the digest of the committed run made with it (whose record predates CMA-ES), so it resumes."""
    from tailwalker.evolve.loading import load_run_config

    ga = load_config(None)
    assert ga.to_dict()["evolution"]["algorithm"] == "ga"
    root = Path(__file__).resolve().parent.parent
    gravity = load_config(root / "studies/configs/robot-gravity-reading.toml")
    run = root / "docs/figures/results/calibrated-gravity/paper-seed1"
    assert "algorithm" not in json.loads((run / "checkpoint.json").read_text())["config"]["evolution"]
    assert gravity.digest() == load_run_config(run).digest()
    assert isinstance(fresh(ga.ga), type(fresh(GAParameters())))


def test_a_cmaes_run_has_the_outputs_of_a_ga_run(tmp_path):
    cfg = tmp_path / "c.toml"
    cfg.write_text('[evolution]\nalgorithm = "cmaes"\n')
    run_cfg = with_overrides(load_config(cfg), generations=3, population=4, seed=5, duration=0.3)
    lines = []
    result = evolve(run_cfg, tmp_path / "run", SerialEvaluator(), progress=lines.append)
    run = tmp_path / "run"
    for name in ("checkpoint.json", "generations.csv", "fitness.png", "best.json", "best.fmu", "config.json"):
        assert (run / name).stat().st_size > 0
    assert "CMA-ES, 4 genomes per generation" in lines[0] and "12 trials to run" in lines[0]
    cp = json.loads((run / "checkpoint.json").read_text())
    assert [h["trials"] for h in cp["history"]] == [4, 4, 4]
    best = json.loads((run / "best.json").read_text())
    assert best["config"]["evolution"]["algorithm"] == "cmaes"
    assert best["fitness_m"] == max(h["best"] for h in cp["history"]) == result.best_fitness
    assert all(h["elapsed_s"] > 0 for h in cp["history"])
    with pytest.raises(ValueError, match="algorithm"):
        evolve(with_overrides(load_config(None), generations=3, population=4, seed=5, duration=0.3), run,
               SerialEvaluator(), resume=True, force=True, progress=lambda s: None)


def test_the_optimizers_import_no_physics():
    """The GA, CMA-ES and the [evolution] table are a layer of their own: importing them loads no Exudyn."""
    code = ("import sys, tailwalker.evolve.ga, tailwalker.evolve.cmaes, tailwalker.evolve.optimizers, "
            "tailwalker.evolve.parameters; print(sorted(m for m in sys.modules if 'exudyn' in m.lower()))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_a_centre_start_sits_at_the_spans_centre_with_their_widths():
    """cma_start = "centre": the mean at each gene's generation-0 span centre, each gene's spread
    sigma0 times its span width (a narrowed gene starts narrow); "draw" keeps the earlier start."""
    params = GAParameters(algorithm="cmaes", population=400, sigma0=0.2, seed=4, cma_start="centre",
                          initial_ranges={"g": [-0.5, 0.5]})
    pop = CMAES(params).first()
    g = 23  # the slope gain, range +-5: the span is gene values 0.45-0.55
    np.testing.assert_allclose(np.delete(pop, g, axis=1).mean(axis=0), 0.5, atol=0.05)
    np.testing.assert_allclose(np.delete(pop, g, axis=1).std(axis=0), 0.2, rtol=0.2)
    assert abs(pop[:, g].mean() - 0.5) < 0.005 and abs(pop[:, g].std() - 0.02) < 0.004
    drawn = CMAES(GAParameters(algorithm="cmaes", population=400, sigma0=0.2, seed=4)).first()
    assert abs(drawn.mean(axis=0) - 0.5).max() > 0.1  # the mean of one random genome, not the centre


def test_a_bad_cma_start_is_named_and_a_run_from_before_it_resumes():
    """A committed CMA-ES run whose record has no cma_start started as "draw" does: its config file's
    digest is its record's."""
    from tailwalker.evolve.loading import load_run_config

    with pytest.raises(ValueError, match="evolution.cma_start = 'middle'"):
        GAParameters(algorithm="cmaes", cma_start="middle")
    root = Path(__file__).resolve().parent.parent
    cmaes = load_config(root / "studies/configs/every-claim.toml")
    run = root / "docs/figures/results/calibrated-foot/every-claim-seed1"
    assert "cma_start" not in json.loads((run / "checkpoint.json").read_text())["config"]["evolution"]
    assert cmaes.to_dict()["evolution"]["cma_start"] == "draw" and cmaes.digest() == load_run_config(run).digest()
    centre = load_config(Path(__file__).resolve().parent.parent / "studies/configs/every-claim-centre.toml")
    assert centre.to_dict()["evolution"]["cma_start"] == "centre"
