"""The optimizer a run's ``[evolution] algorithm`` names, fresh or as its checkpoint left it.

Every optimizer offers ``first()`` (generation 0), ``tell(population, fitness, status)`` (a scored
generation), ``next(population, fitness)`` (the next generation and, per genome, the index of the
genome it copies unscored or -1), ``best_of(...)`` (the run's best genome) and ``state()`` (what
the checkpoint keeps). None of them imports the physics.
"""
from __future__ import annotations

from typing import Any, Protocol, Sequence

import numpy as np

from .ga import GeneticAlgorithm, Population
from .parameters import GAParameters


class Optimizer(Protocol):
    """What the run loop asks of an optimizer (the GA's and CMA-ES's classes)."""

    def first(self) -> Population:
        """Generation 0."""

    def tell(self, population: Population, fitness: np.ndarray, status: list[str]) -> None:
        """Learn from a scored generation."""

    def next(self, population: Population, fitness: np.ndarray) -> tuple[Population, np.ndarray]:
        """The next generation, and per genome the index it copies unscored or -1."""

    def best_of(self, population: Population, fitness: np.ndarray,
                status: list[str]) -> tuple[list[float], float, str]:
        """The run's best genome, its fitness and status."""

    def state(self) -> dict[str, Any]:
        """What the checkpoint keeps (``rng_state`` and ``optimizer``)."""


def fresh(params: GAParameters, tau_map: str = "linear", start: Sequence[float] | None = None) -> Optimizer:
    """A new run's optimizer, seeded with ``params.seed`` (CMA-ES with ``cma_start = "first-stage"``:
    its mean at ``start``, the first stage's genome)."""
    if params.algorithm == "cmaes":
        from .cmaes import CMAES

        return CMAES(params, tau_map, start)
    return GeneticAlgorithm(params, tau_map)


def restored(params: GAParameters, tau_map: str, rng_state: dict[str, Any], saved: dict[str, Any]) -> Optimizer:
    """The optimizer as a checkpoint left it (``rng_state`` and ``optimizer`` of the checkpoint)."""
    if params.algorithm == "cmaes":
        from .cmaes import CMAES

        return CMAES.restore(params, tau_map, saved)
    if saved:
        raise ValueError(f"the checkpoint holds the state of {saved.get('algorithm')!r}, the config names the GA")
    return GeneticAlgorithm.restore(params, tau_map, rng_state)
