"""CMA-ES (the ``cma`` package) as the run's optimizer, seeded and resumable to the bit.

Genes live in [0, 1]; ``cma``'s bound handling keeps every sample inside. With ``cma_start =
"draw"`` the mean starts at a uniform random genome drawn from the run's seed (generation 0's draw
for one genome, so ``initial_ranges`` applies to it) and every gene's step at ``sigma0``; with
``"centre"`` the mean starts at the centre of each gene's generation-0 span and each gene's step at
``sigma0`` times that span's width (``cma``'s ``CMA_stds``), so a gene that ``initial_ranges``
narrows starts narrow, not only centred; with ``"first-stage"`` the mean starts at the genome the
first stage reported (``start``) and every gene's step at ``sigma0``. The offspring number is the
run's ``population``. ``cma`` maximises nothing, so it is told the negative distance. Its normal draws come from a
:class:`numpy.random.Generator` seeded with the run's seed, not from numpy's global state, and that
generator is part of the pickled strategy the checkpoint holds: a run resumed from its checkpoint
asks for the same genomes as one never stopped. ``cma`` never stops a run early
(its termination criteria are not consulted): a run has its number of generations, as the GA's.
"""
from __future__ import annotations

import base64
import pickle
from typing import Any, Sequence

import cma
import numpy as np

from .ga import Population, initial_population, ranking
from .parameters import GAParameters


class Normal:
    """``randn(*shape)`` for ``cma`` from a seeded generator (picklable, so it travels with the strategy)."""

    def __init__(self, rng: np.random.Generator) -> None:
        self.rng = rng

    def __call__(self, *shape: int) -> np.ndarray:
        return self.rng.standard_normal(shape)


class CMAES:
    """Ask/tell CMA-ES over genomes in [0, 1], keeping the best genome any generation scored."""

    def __init__(self, params: GAParameters, tau_map: str = "linear", start: Sequence[float] | None = None) -> None:
        rng = np.random.default_rng(params.seed)
        options: dict[str, Any] = {}
        low, high = params.search_bounds(tau_map)
        if (start is None) == (params.cma_start == "first-stage"):
            raise ValueError(f"evolution.cma_start = {params.cma_start!r}: CMA-ES starts at a given genome "
                             f"with \"first-stage\" only, and then needs one")
        if start is not None:
            x0 = np.asarray(start, dtype=float)
            if x0.shape != (len(low),) or not np.all((x0 >= 0.0) & (x0 <= 1.0)):
                raise ValueError(f"the first stage's genome {list(start)!r}: expected {len(low)} genes in [0, 1]")
        elif params.cma_start == "centre":
            first, last = params.initial_bounds(tau_map)
            first, last = np.maximum(first, low), np.minimum(last, high)  # generation 0 inside the search
            x0 = (first + last) / 2.0
            options["CMA_stds"] = list(last - first)
        else:
            x0 = initial_population(GAParameters(population=2, elites=0, initial_ranges=params.initial_ranges),
                                    rng, tau_map)[0]
        x0 = np.clip(x0, low, high)
        bounds = [0.0, 1.0] if not params.search_ranges else [list(low), list(high)]
        options |= {"popsize": params.population, "bounds": bounds, "randn": Normal(rng), "seed": np.nan,
                   "verbose": -9, "verb_log": 0, "verb_disp": 0, "verb_filenameprefix": "",
                   "maxiter": np.inf, "maxfevals": np.inf, "tolfun": 0, "tolfunhist": 0, "tolx": 0,
                   "tolflatfitness": np.inf, "tolstagnation": np.inf}
        self.es = cma.CMAEvolutionStrategy(list(x0), params.sigma0, options)
        self.best: dict[str, Any] | None = None   #: the best genome scored so far (genes, fitness, status)

    def first(self) -> Population:
        """Generation 0: ``population`` samples around the start."""
        return self._ask()

    def tell(self, population: Population, fitness: np.ndarray, status: list[str]) -> None:
        """Update the strategy with a scored generation (every genome in it is new)."""
        self.es.tell([np.asarray(x) for x in population], [-float(f) for f in fitness])
        b = int(ranking(fitness)[0])
        if self.best is None or float(fitness[b]) > self.best["fitness"]:
            self.best = {"genes": [float(x) for x in population[b]], "fitness": float(fitness[b]), "status": status[b]}

    def next(self, population: Population, fitness: np.ndarray) -> tuple[Population, np.ndarray]:
        """The next generation and, per genome, -1 (every one is new and scored)."""
        new = self._ask()
        return new, np.full(len(new), -1)

    def _ask(self) -> Population:
        return np.array(self.es.ask(), dtype=float)

    def best_of(self, population: Population, fitness: np.ndarray, status: list[str]) -> tuple[list[float], float, str]:
        """The run's best: the best genome scored in any generation."""
        if self.best is None:
            raise ValueError("no generation has been scored yet")
        return self.best["genes"], self.best["fitness"], self.best["status"]

    def state(self) -> dict[str, Any]:
        """What the checkpoint keeps: the pickled strategy (with its generator) and the best so far."""
        return {"rng_state": {}, "optimizer": {"algorithm": "cmaes", "cma": cma.__version__,
                                               "strategy": base64.b64encode(pickle.dumps(self.es)).decode("ascii"),
                                               "best": self.best}}

    @classmethod
    def restore(cls, params: GAParameters, tau_map: str, saved: dict[str, Any]) -> "CMAES":
        """The strategy a checkpoint's ``optimizer`` entry holds."""
        if saved.get("algorithm") != "cmaes" or "strategy" not in saved:
            raise ValueError("the checkpoint holds no CMA-ES state (was the run started with another algorithm?)")
        if saved.get("cma") != cma.__version__:
            raise ValueError(f"the checkpoint's CMA-ES state was written by cma {saved.get('cma')}, this is "
                             f"cma {cma.__version__}: it would not continue as it began")
        self = cls.__new__(cls)
        self.es = pickle.loads(base64.b64decode(saved["strategy"]))
        self.best = saved.get("best")
        return self
