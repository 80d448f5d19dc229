import numpy as np
import pytest

from tailwalker.evolve.parameters import GAParameters
from tailwalker.evolve.ga import crossover, initial_population, mutate, next_generation, ranking, roulette


def test_initial_population_is_uniform_in_the_unit_cube():
    pop = initial_population(GAParameters(population=2000), np.random.default_rng(0))
    assert pop.shape == (2000, 24)
    assert pop.min() >= 0 and pop.max() <= 1
    assert pop.mean() == pytest.approx(0.5, abs=0.01)


def test_initial_ranges_draw_some_genes_in_a_span():
    """evolution.initial_ranges: tau_1 in [0.1, 5] s decodes into that span for every genome of
    generation 0; every other gene is the paper's draw for the seed, and with no entry the population
    is the paper's exactly."""
    from tailwalker.controller.genome import decode

    paper = initial_population(GAParameters(population=500), np.random.default_rng(3))
    ga = GAParameters(population=500, initial_ranges={"tau_1": [0.1, 5.0]})
    pop = initial_population(ga, np.random.default_rng(3))
    taus = np.array([decode(g).tau[0] for g in pop])
    assert taus.min() >= 0.1 - 1e-12 and taus.max() <= 5.0 + 1e-12 and taus.max() > 4.5
    assert np.array_equal(np.delete(pop, 14, axis=1), np.delete(paper, 14, axis=1))
    assert np.array_equal(initial_population(GAParameters(population=500), np.random.default_rng(3)), paper)
    with pytest.raises(ValueError, match="tau_3"):
        GAParameters(initial_ranges={"tau_3": [0.1, 5]})
    with pytest.raises(ValueError, match="tau_1"):
        GAParameters(initial_ranges={"tau_1": [0.05, 5]})  # below the gene's map


def test_initial_ranges_under_the_log_map_are_log_uniform():
    """With tau_map = "log" the span [0.1, 10] s is drawn uniformly in the gene, so tau is log-uniform:
    about half the draws lie below the geometric mean, 1 s (a linear draw would put 9 % there)."""
    from tailwalker.controller.genome import decode

    ga = GAParameters(population=2000, initial_ranges={"tau_2": [0.1, 10.0]})
    pop = initial_population(ga, np.random.default_rng(3), "log")
    taus = np.array([decode(g, "log").tau[1] for g in pop])
    assert taus.min() >= 0.1 - 1e-12 and taus.max() <= 10.0 + 1e-9
    assert np.mean(taus < 1.0) == pytest.approx(0.5, abs=0.04)
    linear = np.array([decode(g).tau[1] for g in initial_population(ga, np.random.default_rng(3))])
    assert np.mean(linear < 1.0) == pytest.approx(0.9 / 9.9, abs=0.03)


def test_roulette_is_fitness_proportional():
    rng = np.random.default_rng(1)
    fitness = np.array([1.0, 3.0, 0.0, 6.0])
    counts = np.bincount([roulette(fitness, rng) for _ in range(20000)], minlength=4) / 20000
    assert counts == pytest.approx([0.1, 0.3, 0.0, 0.6], abs=0.015)
    # all zero (every robot fell at once): uniform
    zero = np.bincount([roulette(np.zeros(4), rng) for _ in range(8000)], minlength=4) / 8000
    assert zero == pytest.approx([0.25] * 4, abs=0.03)


def test_one_point_crossover_and_clamped_mutation():
    rng = np.random.default_rng(2)
    a, b = np.zeros(24), np.ones(24)
    child = crossover(a, b, rng)
    cut = int(np.argmax(child))
    assert 1 <= cut <= 23 and np.all(child[:cut] == 0) and np.all(child[cut:] == 1)
    m = mutate(np.full(24, 0.99), GAParameters(mutation_sigma=5.0, mutation_genes=3), rng)
    assert np.sum(m != 0.99) == 3 and m.max() <= 1.0 and m.min() >= 0.0


def test_elites_pass_unchanged_and_the_rest_is_new():
    ga = GAParameters(population=20, elites=5)
    rng = np.random.default_rng(3)
    pop = initial_population(ga, rng)
    fitness = rng.uniform(0, 3, 20)
    new, origin = next_generation(pop, fitness, ga, rng)
    best5 = ranking(fitness)[:5]
    assert list(origin[:5]) == list(best5) and np.all(origin[5:] == -1)
    np.testing.assert_array_equal(new[:5], pop[best5])
    assert new.shape == pop.shape and new.min() >= 0 and new.max() <= 1


def test_one_seed_one_generation():
    ga = GAParameters()
    runs = []
    for _ in range(2):
        rng = np.random.default_rng(42)
        pop = initial_population(ga, rng)
        runs.append(next_generation(pop, np.arange(20.0), ga, rng)[0])
    np.testing.assert_array_equal(runs[0], runs[1])


@pytest.mark.parametrize("kw, word", [({"population": 1}, "population"), ({"elites": 20}, "elites"),
                                      ({"crossover_probability": 1.5}, "crossover"), ({"mutation_sigma": 0.0}, "sigma")])
def test_bad_parameters(kw, word):
    with pytest.raises(ValueError, match=word):
        GAParameters(**kw)
