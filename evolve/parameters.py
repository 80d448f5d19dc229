"""The ``[evolution]`` table: which optimizer evolves the genomes, and its numbers.

The default is the paper's generational GA (section 4.3): population 20, 5 elites, roulette wheel,
one-point crossover with probability 0.5, else mutation, 70 generations (0..69). ``algorithm =
"cmaes"`` selects CMA-ES (the ``cma`` package) instead, with ``population`` as its offspring number
and ``sigma0`` as its initial step size in gene units; the GA's elites, crossover and mutation
settings do not apply to it. This module imports nothing of the physics, so the optimizers can be
used and tested without Exudyn.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from tailwalker.controller.genome import GENES

from .validation_set import ValidationSet

#: the optimizers ``algorithm`` names: the paper's GA, or CMA-ES
ALGORITHMS = ("ga", "cmaes")
#: where CMA-ES starts (``cma_start``): "draw", its mean at one genome of generation 0's uniform draw
#: and every gene's step ``sigma0``; "centre", its mean at the centre of each gene's generation-0 span
#: (``initial_ranges``, else [0, 1]) and each gene's step ``sigma0`` times that span's width;
#: "first-stage", its mean at the genome another run reports (``first_stage``, that run's config,
#: evolved first with the same seed and engine) and every gene's step ``sigma0``: a refinement
CMA_STARTS = ("draw", "centre", "first-stage")
#: when a run screened in a fast engine scores genomes in the reference, Exudyn (``confirm``): "end",
#: its best genome and the last generation's best few, once, when it ends (best.json stays the fast
#: engine's best, unless a validation set chooses among them); "each-generation", after
#: every generation the genomes that walked every scenario in the fast engine and the generation's
#: best, and the run's best.json is the genome the reference scores highest among those that walk
#: every scenario in it (evolve/confirm.py)
CONFIRM_MODES = ("end", "each-generation")
#: what a run confirmed each generation tells its optimizer about a genome Exudyn scored (``tell``):
#: "fast", its fast-engine fitness, so the search is the fast engine's alone; "lower", the lower of
#: that and its Exudyn estimate (evolve/confirm.py, :func:`~.confirm.reference_estimate`), so the
#: search moves away from genomes that walk in the fast engine only
TELL_MODES = ("fast", "lower")
#: how a validated run breaks a tie among the walkers that walk the most validation profiles
#: (``validation_tie``): "exudyn-fitness", the higher Exudyn score on the training profiles, which
#: the search fitted; "forward", the longer forward progress summed over the validation profiles,
#: which it never saw (evolve/validation.py)
VALIDATION_TIES = ("exudyn-fitness", "forward")


@dataclass(frozen=True)
class GAParameters:
    """The optimizer and its numbers (the paper's GA unless ``algorithm = "cmaes"``)."""

    population: int = 20
    elites: int = 5
    generations: int = 70
    crossover_probability: float = 0.5
    mutation_genes: int = 1
    mutation_sigma: float = 0.1
    seed: int = 1
    #: beyond the paper: where generation 0 draws some genes, in physical units, e.g.
    #: ``{tau_1 = [0.1, 5], tau_2 = [0.1, 5]}`` (gene names as in docs/controller.md); each such gene is
    #: uniform over its range instead of over the gene's full map. Mutation and crossover are unchanged.
    initial_ranges: dict = field(default_factory=dict)
    #: "ga" (the paper's) or "cmaes" (CMA-ES from the ``cma`` package, docs/evolution.md)
    algorithm: str = "ga"
    #: CMA-ES only: the initial step size, in gene units (genes live in [0, 1])
    sigma0: float = 0.3
    #: CMA-ES only: where it starts, one of :data:`CMA_STARTS`
    cma_start: str = "draw"
    #: CMA-ES with ``cma_start = "first-stage"`` only: the config (as a run records it) of the run
    #: evolved first, with this run's seed and engine, whose reported genome this run starts at
    first_stage: dict = field(default_factory=dict)
    #: CMA-ES only, beyond the paper: the physical span the search keeps some genes inside for the
    #: whole run, e.g. ``{tau_1 = [0.1, 1], tau_2 = [0.1, 1]}`` (``initial_ranges`` only sets where
    #: generation 0 draws); the genome and its map are unchanged, so every controller replays as usual
    search_ranges: dict = field(default_factory=dict)
    #: a run in a fast engine: when its genomes are scored in Exudyn, one of :data:`CONFIRM_MODES`
    confirm: str = "end"
    #: a run in a fast engine: the profiles its confirmed Exudyn walkers are validated on before one
    #: is reported (evolve/validation_set.py); empty, the walker Exudyn scores highest is reported
    validation: dict = field(default_factory=dict)
    #: a validated run: how a tie on the most validation profiles walked is broken, one of
    #: :data:`VALIDATION_TIES`
    validation_tie: str = "exudyn-fitness"
    #: a run confirmed each generation: what its optimizer is told, one of :data:`TELL_MODES`
    tell: str = "fast"
    #: a run confirmed each generation: how many of each generation's best genomes, by the fast
    #: engine's fitness, are scored in Exudyn beside those that walked every scenario in it (1: the
    #: generation's best alone); the search is unchanged, only the genomes the run can report grow
    confirm_best: int = 1
    #: how many independent searches one seed's run is (evolve/restarts.py): search r of seed s is
    #: the run of seed restarts * (s - 1) + r with restarts = 1, and the run reports the walker
    #: chosen among all of theirs; 1: the run is one search
    restarts: int = 1

    def __post_init__(self) -> None:
        if self.algorithm not in ALGORITHMS:
            raise ValueError(f"evolution.algorithm = {self.algorithm!r}: expected one of {', '.join(ALGORITHMS)}")
        if self.cma_start not in CMA_STARTS:
            raise ValueError(f"evolution.cma_start = {self.cma_start!r}: expected one of {', '.join(CMA_STARTS)}")
        if self.confirm not in CONFIRM_MODES:
            raise ValueError(f"evolution.confirm = {self.confirm!r}: expected one of {', '.join(CONFIRM_MODES)}")
        if (self.cma_start == "first-stage") != bool(self.first_stage):
            raise ValueError("evolution.first_stage names the run whose genome CMA-ES starts at: expected it "
                             "with cma_start = \"first-stage\" and neither without the other, not "
                             f"cma_start = {self.cma_start!r} and first_stage = {self.first_stage or None!r}")
        if self.first_stage and self.algorithm != "cmaes":
            raise ValueError(f"evolution.first_stage: only CMA-ES starts at a genome (algorithm = \"cmaes\"), "
                             f"not {self.algorithm!r}")
        if self.validation_tie not in VALIDATION_TIES:
            raise ValueError(f"evolution.validation_tie = {self.validation_tie!r}: expected one of "
                             f"{', '.join(VALIDATION_TIES)}")
        if self.tell not in TELL_MODES:
            raise ValueError(f"evolution.tell = {self.tell!r}: expected one of {', '.join(TELL_MODES)}")
        if self.tell != "fast" and (self.confirm != "each-generation" or self.algorithm != "cmaes"):
            raise ValueError(f"evolution.tell = {self.tell!r} tells CMA-ES the Exudyn scores of the genomes "
                             f"confirmed each generation: expected algorithm = \"cmaes\" and confirm = "
                             f"\"each-generation\", not {self.algorithm!r} and {self.confirm!r}")
        ints = {"population": (2, 10_000), "elites": (0, self.population - 1), "generations": (1, 100_000),
                "mutation_genes": (1, 24), "seed": (0, 2**63 - 1), "confirm_best": (1, self.population),
                "restarts": (1, 1000)}
        for name, (lo, hi) in ints.items():
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or not lo <= v <= hi:
                raise ValueError(f"evolution.{name} = {v!r}: expected a whole number in [{lo}, {hi}]")
        if self.restarts > 1 and not 1 <= self.seed <= (2**63 - 1) // self.restarts:
            raise ValueError(f"evolution.seed = {self.seed!r} with restarts = {self.restarts}: expected a whole number "
                             f"in [1, {(2**63 - 1) // self.restarts}] (search r of seed s has seed "
                             f"restarts * (s - 1) + r)")
        if not 0.0 <= self.crossover_probability <= 1.0:
            raise ValueError(f"evolution.crossover_probability = {self.crossover_probability!r}: expected a number in [0, 1]")
        for name in ("mutation_sigma", "sigma0"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not (math.isfinite(v) and v > 0):
                raise ValueError(f"evolution.{name} = {v!r}: expected a positive number")
        genes = {g.name: g for g in GENES}
        for table in ("initial_ranges", "search_ranges"):
            for name, span in getattr(self, table).items():
                if name not in genes:
                    raise ValueError(f"evolution.{table}: unknown gene {name!r}; expected some of {', '.join(genes)}")
                g = genes[name]
                if not (isinstance(span, (list, tuple)) and len(span) == 2
                        and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in span)
                        and g.low <= span[0] < span[1] <= g.high):
                    raise ValueError(f"evolution.{table}.{name} = {span!r}: expected [low, high] with "
                                     f"{g.low:g} <= low < high <= {g.high:g} {g.unit}")
        if self.search_ranges and self.algorithm != "cmaes":
            raise ValueError("evolution.search_ranges: only CMA-ES (algorithm = \"cmaes\") keeps genes inside a span; "
                             "the paper's GA searches every gene's whole range")

    def validation_set(self) -> ValidationSet:
        """The ``validation`` table, read and checked (a bad key or value is an error naming it)."""
        return ValidationSet.from_table(self.validation)

    def initial_gene_spans(self, tau_map: str = "linear", table: str = "initial_ranges") -> dict[int, tuple[float, float]]:
        """Gene index -> (first, last) gene value of generation 0's draw, from ``initial_ranges`` (or
        of the search, from ``search_ranges``); the physical spans are mapped back through the genes'
        map (``tau_map`` for the time constants)."""
        index = {g.name: i for i, g in enumerate(GENES)}
        spans = {}
        for name, span in getattr(self, table).items():
            g = GENES[index[name]]
            spans[index[name]] = tuple(g.encode(v, tau_map) for v in span)  # low < high: checked
        return spans

    def initial_bounds(self, tau_map: str = "linear") -> tuple[np.ndarray, np.ndarray]:
        """Per gene, the first and last gene value of generation 0's draw ([0, 1] unless
        ``initial_ranges`` names the gene)."""
        first, last = np.zeros(len(GENES)), np.ones(len(GENES))
        for i, (a, b) in self.initial_gene_spans(tau_map).items():
            first[i], last[i] = a, b
        return first, last

    def search_bounds(self, tau_map: str = "linear") -> tuple[np.ndarray, np.ndarray]:
        """Per gene, the lowest and highest gene value the search may take ([0, 1] unless
        ``search_ranges`` names the gene)."""
        low, high = np.zeros(len(GENES)), np.ones(len(GENES))
        for i, (a, b) in self.initial_gene_spans(tau_map, "search_ranges").items():
            low[i], high[i] = a, b
        return low, high

    @property
    def kept(self) -> int:
        """Genomes a generation after the first carries over unscored: the GA's elites; none for CMA-ES."""
        return self.elites if self.algorithm == "ga" else 0

    def trials_in(self, generation: int) -> int:
        """Genomes scored in ``generation`` (0 = the first: every genome)."""
        return self.population if generation == 0 else self.population - self.kept

    def trials_after(self, generation: int) -> int:
        """Genomes scored in the generations after ``generation`` (-1: in the whole run)."""
        return sum(self.trials_in(g) for g in range(generation + 1, self.generations))
