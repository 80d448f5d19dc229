"""How several profiles' distances make one fitness ([trial] aggregate) and how CMA-ES keeps genes in
their search ranges ([evolution] search_ranges); no simulation."""
import numpy as np
import pytest

from tailwalker.controller.genome import GENES
from tailwalker.evolve.cmaes import CMAES
from tailwalker.evolve.evaluate import Score, Scoring
from tailwalker.evolve.parameters import GAParameters

SCORES = [Score(3.0, "ok"), Score(1.0, "fell"), Score(2.0, "ok")]


@pytest.mark.parametrize("aggregate, expected", [("mean", 2.0), ("min", 1.0), ("ok-mean", 5.0 / 3.0),
                                                  ("lower-half", 1.5)])
def test_each_aggregate(aggregate, expected):
    """The mean of the distances; the smallest; the mean with the profile that fell counted 0; the
    mean of the two shorter of three (ceil(3/2))."""
    assert Scoring((), aggregate).fitness(SCORES) == pytest.approx(expected, rel=1e-15)


def test_the_lower_half_of_an_even_count_is_half_of_them_whatever_their_order():
    scores = [Score(d, "ok") for d in (3.4, 0.5, 3.2, 3.3, 1.0, 3.1)]
    assert Scoring((), "lower-half").fitness(scores) == pytest.approx((0.5 + 1.0 + 3.1) / 3, rel=1e-15)
    assert Scoring((), "lower-half").fitness(scores[::-1]) == Scoring((), "lower-half").fitness(scores)


def test_the_lower_half_ranks_a_fast_faller_below_a_slower_walker_the_mean_ranks_above():
    """Twelve trials: a genome 3.6 m on eleven and falling at 1.0 m on one against one 3.2 m on all
    twelve. The mean prefers the faller (3.383 m against 3.2), the lower half the walker (3.2 against
    3.167); a faller that walks longer before its fall still scores higher, and the lower half tells
    apart two fallers that fall at the same distance and walk the rest at different speeds, which the
    minimum does not."""
    faller = [Score(3.6, "ok")] * 11 + [Score(1.0, "fell")]
    walker = [Score(3.2, "ok")] * 12
    mean, lower, least = Scoring((), "mean"), Scoring((), "lower-half"), Scoring((), "min")
    assert mean.fitness(faller) > mean.fitness(walker)
    assert lower.fitness(faller) < lower.fitness(walker)
    longer = [Score(3.6, "ok")] * 11 + [Score(2.0, "fell")]
    shorter_still = [Score(3.0, "ok")] * 11 + [Score(2.0, "fell")]
    assert lower.fitness(longer) > lower.fitness(faller)
    assert least.fitness(longer) == least.fitness(shorter_still) and lower.fitness(longer) > lower.fitness(shorter_still)


def test_an_unknown_aggregate_is_named():
    with pytest.raises(ValueError, match="trial.aggregate = 'median'"):
        Scoring((), "median")


def test_cmaes_keeps_the_searched_genes_inside_their_ranges():
    """Every sample of every generation keeps tau_1 and tau_2 inside 0.1-0.5 s (their genes inside
    [0, 0.004] under the paper's linear map); the other genes range over [0, 1]."""
    params = GAParameters(algorithm="cmaes", population=8, cma_start="centre", sigma0=0.3, seed=4,
                          search_ranges={"tau_1": [0.1, 0.5], "tau_2": [0.1, 0.5]})
    es = CMAES(params)
    index = [i for i, g in enumerate(GENES) if g.name in ("tau_1", "tau_2")]
    pop = es.first()
    for _ in range(5):
        taus = np.array([[GENES[i].decode(x[i]) for i in index] for x in pop])
        assert taus.min() >= 0.1 - 1e-12 and taus.max() <= 0.5 + 1e-12
        es.tell(pop, np.random.default_rng(0).random(len(pop)), ["ok"] * len(pop))
        pop, _ = es.next(pop, None)
    others = np.delete(pop, index, axis=1)
    assert others.max() > 0.5


def test_the_ga_refuses_search_ranges():
    with pytest.raises(ValueError, match="only CMA-ES"):
        GAParameters(search_ranges={"tau_1": [0.1, 0.5]})
