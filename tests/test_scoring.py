"""How several profiles' distances make one fitness ([trial] aggregate) and how CMA-ES keeps genes in
their search ranges ([evolution] search_ranges); no simulation."""
import numpy as np
import pytest

from tailwalker.controller.genome import GENES
from tailwalker.evolve.cmaes import CMAES
from tailwalker.evolve.evaluate import Score, Scoring
from tailwalker.evolve.parameters import GAParameters

SCORES = [Score(3.0, "ok"), Score(1.0, "fell"), Score(2.0, "ok")]


@pytest.mark.parametrize("aggregate, expected", [("mean", 2.0), ("min", 1.0), ("ok-mean", 5.0 / 3.0)])
def test_each_aggregate(aggregate, expected):
    """The mean of the distances; the smallest; the mean with the profile that fell counted 0."""
    assert Scoring((), aggregate).fitness(SCORES) == pytest.approx(expected, rel=1e-15)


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
