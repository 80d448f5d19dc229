"""The generational genetic algorithm of paper section 4.3, as pure functions of a seeded generator.

One generation: the ``elites`` best genomes pass unchanged; each of the others is produced from a
roulette-wheel (fitness-proportional) parent: with probability ``crossover_probability`` it is
recombined with a second roulette-wheel parent at one random cut point, otherwise it is mutated.
Genes are clamped to [0, 1]. Draws happen in a fixed order, so one seed gives one evolution.
"""
from __future__ import annotations

import numpy as np

from tailwalker.controller.genome import GENE_COUNT

from .parameters import GAParameters

Population = np.ndarray  #: shape (population, 24), values in [0, 1]


def initial_population(ga: GAParameters, rng: np.random.Generator, tau_map: str = "linear") -> Population:
    """Uniform random genomes in [0, 1] (paper: continuous uniform distribution); a gene with an
    ``initial_ranges`` entry is the same draw mapped onto its span (uniform in the gene, so under
    ``tau_map = "log"`` a time constant is log-uniform in its span), so the other genes (and, with no
    entry, the whole population) are those of the paper's draw for the seed."""
    population = rng.uniform(0.0, 1.0, size=(ga.population, GENE_COUNT))
    for i, (first, last) in ga.initial_gene_spans(tau_map).items():
        population[:, i] = first + (last - first) * population[:, i]
    return population


def ranking(fitness: np.ndarray) -> np.ndarray:
    """Indices from best to worst; ties keep the earlier genome first (stable)."""
    return np.argsort(-np.asarray(fitness, dtype=float), kind="stable")


def roulette(fitness: np.ndarray, rng: np.random.Generator) -> int:
    """Index drawn with probability proportional to fitness (negative counts as 0; all zero: uniform)."""
    w = np.clip(np.nan_to_num(np.asarray(fitness, dtype=float), nan=0.0), 0.0, None)
    total = w.sum()
    if total <= 0:
        return int(rng.integers(len(w)))
    return int(min(np.searchsorted(np.cumsum(w) / total, rng.uniform(0.0, 1.0), side="right"), len(w) - 1))


def crossover(a: np.ndarray, b: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """One-point recombination: genes before a random cut (1..23) from ``a``, the rest from ``b``."""
    cut = int(rng.integers(1, len(a)))
    return np.concatenate([a[:cut], b[cut:]])


def mutate(a: np.ndarray, ga: GAParameters, rng: np.random.Generator) -> np.ndarray:
    """Gaussian step on ``mutation_genes`` distinct random genes, clamped to [0, 1]."""
    child = a.copy()
    idx = rng.choice(len(a), size=ga.mutation_genes, replace=False)
    child[idx] = np.clip(child[idx] + rng.normal(0.0, ga.mutation_sigma, size=len(idx)), 0.0, 1.0)
    return child


def next_generation(population: Population, fitness: np.ndarray, ga: GAParameters,
                    rng: np.random.Generator) -> tuple[Population, np.ndarray]:
    """The next population and, for each member, the index of the old member it copies (elites)
    or -1 (new genomes, to be evaluated)."""
    order = ranking(fitness)
    elites = order[: ga.elites]
    children = [population[i].copy() for i in elites]
    origin = list(elites)
    while len(children) < ga.population:
        parent = population[roulette(fitness, rng)]
        if rng.uniform() < ga.crossover_probability:
            child = crossover(parent, population[roulette(fitness, rng)], rng)
        else:
            child = mutate(parent, ga, rng)
        children.append(np.clip(child, 0.0, 1.0))
        origin.append(-1)
    return np.array(children), np.array(origin)


class GeneticAlgorithm:
    """The paper's GA over a run: its seeded generator, generation after generation."""

    def __init__(self, params: GAParameters, tau_map: str = "linear",
                 rng: np.random.Generator | None = None) -> None:
        self.params, self.tau_map = params, tau_map
        self.rng = np.random.default_rng(params.seed) if rng is None else rng

    def first(self) -> Population:
        """Generation 0: uniform random genomes."""
        return initial_population(self.params, self.rng, self.tau_map)

    def tell(self, population: Population, fitness: np.ndarray, status: list[str]) -> None:
        """Nothing to learn beyond the population itself, which the run keeps."""

    def next(self, population: Population, fitness: np.ndarray) -> tuple[Population, np.ndarray]:
        """The next generation and, per genome, the index of the elite it copies or -1 (new)."""
        return next_generation(population, fitness, self.params, self.rng)

    def best_of(self, population: Population, fitness: np.ndarray, status: list[str]) -> tuple[list[float], float, str]:
        """The run's best: the best of the last generation (the elites keep the best ever in it)."""
        b = int(ranking(fitness)[0])
        return [float(x) for x in population[b]], float(fitness[b]), status[b]

    def state(self) -> dict:
        """What the checkpoint keeps: the generator's state after the last draw."""
        return {"rng_state": self.rng.bit_generator.state, "optimizer": {}}

    @classmethod
    def restore(cls, params: GAParameters, tau_map: str, rng_state: dict) -> "GeneticAlgorithm":
        """The GA as a checkpoint left it."""
        rng = np.random.default_rng()
        rng.bit_generator.state = rng_state
        return cls(params, tau_map, rng)
