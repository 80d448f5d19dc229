"""The genome: 24 genes in [0, 1], their order, their physical ranges, and decoding to a network.

This module is the single definition of the gene layout (paper section 4.3; docs/controller.md).
Everything else (the Python reference network, the FMU's C code and modelDescription.xml, the docs)
reads :data:`GENES`, so the order cannot drift between implementations.

Weights are named ``w_<from>_<to>``: ``w_h1_h2`` is the synapse from hidden neuron 1 to hidden
neuron 2, i.e. the weight ``w_(h1->h2)`` that multiplies ``sigma(y_1 + theta_h1)`` in the equation of
``y_2`` (paper eq. 9).
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass
from os import PathLike
from typing import Sequence

import numpy as np

#: Physical range of each kind of gene (paper section 4.3): gene 0 maps to the low end, 1 to the high.
KIND_RANGES: dict[str, tuple[float, float]] = {
    "weight": (-6.0, 6.0),
    "time_constant": (0.1, 100.0),
    "bias": (-4.0, 4.0),
    "gain": (-5.0, 5.0),
}

#: Physical unit of each kind of gene (time constants in seconds, the rest dimensionless).
KIND_UNITS: dict[str, str] = {"weight": "1", "time_constant": "s", "bias": "1", "gain": "1/rad"}

#: How the time-constant genes map onto [0.1, 100] s: "linear" (the paper) or "log" (beyond the paper:
#: tau = 0.1 * 1000**gene, so a mutation step changes tau by the same factor at 0.2 s as at 20 s; under
#: the linear map a random gene gives tau below 5 s with probability 4.9 %, under "log" 57 %).
#: Every other gene maps linearly either way.
TAU_MAPS: tuple[str, ...] = ("linear", "log")


def check_tau_map(tau_map: str) -> str:
    """Return ``tau_map`` if it is one of :data:`TAU_MAPS`, else raise ValueError naming it."""
    if tau_map not in TAU_MAPS:
        raise ValueError(f"tau_map = {tau_map!r}, expected one of {', '.join(TAU_MAPS)}")
    return tau_map


@dataclass(frozen=True)
class Gene:
    """One entry of the gene table: its name, what it is, and the range it maps onto."""

    name: str
    kind: str
    description: str

    @property
    def low(self) -> float:
        """Physical value of gene value 0."""
        return KIND_RANGES[self.kind][0]

    @property
    def high(self) -> float:
        """Physical value of gene value 1."""
        return KIND_RANGES[self.kind][1]

    @property
    def unit(self) -> str:
        """Unit of the decoded value."""
        return KIND_UNITS[self.kind]

    def is_logarithmic(self, tau_map: str = "linear") -> bool:
        """True if this gene maps logarithmically under ``tau_map`` (time constants with "log")."""
        return self.kind == "time_constant" and check_tau_map(tau_map) == "log"

    def decode(self, value: float, tau_map: str = "linear") -> float:
        """Map a gene value in [0, 1] onto the physical range: linearly, or for a time constant under
        ``tau_map = "log"`` as low * (high / low) ** value (the FMU's C code computes the same)."""
        if self.is_logarithmic(tau_map):
            return self.low * (self.high / self.low) ** value
        return self.low + (self.high - self.low) * value

    def encode(self, physical: float, tau_map: str = "linear") -> float:
        """The gene value that :meth:`decode` maps onto ``physical`` (inside the range)."""
        if self.is_logarithmic(tau_map):
            return math.log(physical / self.low) / math.log(self.high / self.low)
        return (physical - self.low) / (self.high - self.low)


def _table() -> tuple[Gene, ...]:
    """Build the gene table in the paper's order (genes 1-24)."""
    genes = [Gene(f"w_I_h{i}", "weight", f"weight input -> hidden {i}") for i in (1, 2)]
    genes += [
        Gene(f"w_h{j}_h{i}", "weight", f"weight hidden {j} -> hidden {i}")
        for j, i in ((1, 1), (1, 2), (2, 1), (2, 2))
    ]
    genes += [
        Gene(f"w_h{j}_o{k}", "weight", f"weight hidden {j} -> output {k}")
        for j in (1, 2)
        for k in (1, 2, 3, 4)
    ]
    genes += [Gene(f"tau_{i}", "time_constant", f"time constant of hidden {i}") for i in (1, 2)]
    genes.append(Gene("theta_I", "bias", "bias of the input neuron"))
    genes += [Gene(f"theta_h{i}", "bias", f"bias of hidden {i}") for i in (1, 2)]
    genes += [Gene(f"theta_o{k}", "bias", f"bias of output {k}") for k in (1, 2, 3, 4)]
    genes.append(Gene("g", "gain", "gain of the slope input, x = g * gamma"))
    return tuple(genes)


#: The 24 genes in genome order (index 0 is the paper's gene 1).
GENES: tuple[Gene, ...] = _table()
#: Number of genes in a genome.
GENE_COUNT: int = len(GENES)
#: Index of each gene by name.
GENE_INDEX: dict[str, int] = {gene.name: i for i, gene in enumerate(GENES)}


class GenomeError(ValueError):
    """A genome that is not 24 finite numbers in [0, 1], or a genome file that cannot be read."""


@dataclass(frozen=True)
class Network:
    """Decoded CTRNN parameters (paper eqs. 8-12), physical values.

    ``w_hh[i, j]`` is the weight from hidden j to hidden i, ``w_ho[k, j]`` from hidden j to output k.
    """

    w_in: np.ndarray  # (2,) input -> hidden
    w_hh: np.ndarray  # (2, 2) hidden -> hidden, [to, from]
    w_ho: np.ndarray  # (4, 2) hidden -> output, [to, from]
    tau: np.ndarray  # (2,) time constants [s]
    theta_in: float  # input bias
    theta_h: np.ndarray  # (2,) hidden biases
    theta_o: np.ndarray  # (4,) output biases
    gain: float  # slope gain [1/rad]


def check_genome(genes: Sequence[float]) -> tuple[float, ...]:
    """Return the genome as a tuple of floats, or raise :class:`GenomeError` naming the bad gene."""
    try:
        values = tuple(float(v) for v in genes)
    except (TypeError, ValueError) as exc:
        raise GenomeError(f"genome must be a sequence of {GENE_COUNT} numbers: {exc}") from None
    if len(values) != GENE_COUNT:
        raise GenomeError(f"genome has {len(values)} genes, expected {GENE_COUNT}")
    for i, v in enumerate(values):
        if not (0.0 <= v <= 1.0):  # also rejects NaN
            raise GenomeError(
                f"gene {i + 1} ({GENES[i].name}) = {v!r} is outside [0, 1]"
            )
    return values


def decode_values(genes: Sequence[float], tau_map: str = "linear") -> tuple[float, ...]:
    """Check the genome and map each gene onto its physical range, in genome order (a bad
    ``tau_map`` raises at the first time constant, :meth:`Gene.is_logarithmic`)."""
    return tuple(gene.decode(v, tau_map) for gene, v in zip(GENES, check_genome(genes)))


def decode(genes: Sequence[float], tau_map: str = "linear") -> Network:
    """Decode a genome into a :class:`Network` (raises :class:`GenomeError` if invalid); ``tau_map``
    is how the time constants map (:data:`TAU_MAPS`)."""
    p = dict(zip((gene.name for gene in GENES), decode_values(genes, tau_map)))
    return Network(
        w_in=np.array([p["w_I_h1"], p["w_I_h2"]]),
        w_hh=np.array([[p[f"w_h{j}_h{i}"] for j in (1, 2)] for i in (1, 2)]),
        w_ho=np.array([[p[f"w_h{j}_o{k}"] for j in (1, 2)] for k in (1, 2, 3, 4)]),
        tau=np.array([p["tau_1"], p["tau_2"]]),
        theta_in=p["theta_I"],
        theta_h=np.array([p["theta_h1"], p["theta_h2"]]),
        theta_o=np.array([p[f"theta_o{k}"] for k in (1, 2, 3, 4)]),
        gain=p["g"],
    )


def random_genome(rng: np.random.Generator) -> tuple[float, ...]:
    """A genome drawn uniformly from [0, 1]^24, as the GA's first generation (paper section 4.3)."""
    return tuple(float(v) for v in rng.uniform(0.0, 1.0, GENE_COUNT))


def load_genome(path: str | PathLike[str]) -> tuple[float, ...]:
    """Read a genome from a JSON file ``{"genes": [24 numbers], ...}`` (other keys are ignored)."""
    try:
        with open(path, encoding="utf-8") as handle:
            data = json.load(handle)
    except FileNotFoundError:
        raise FileNotFoundError(f"genome file {str(path)!r} does not exist") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise GenomeError(f"genome file {str(path)!r} is not valid JSON: {exc}") from None
    if not isinstance(data, dict) or not isinstance(data.get("genes"), list):
        raise GenomeError(
            f"genome file {str(path)!r} must hold an object with a list \"genes\" of {GENE_COUNT} numbers"
        )
    if not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in data["genes"]):
        raise GenomeError(f"genome file {str(path)!r}: \"genes\" must contain only numbers")
    try:
        return check_genome(data["genes"])
    except GenomeError as exc:
        raise GenomeError(f"genome file {str(path)!r}: {exc}") from None


def save_genome(path: str | PathLike[str], genes: Sequence[float], **extra: object) -> None:
    """Write a genome as JSON ``{"genes": [...], **extra}`` (checked first)."""
    values = check_genome(genes)
    with open(path, "w", encoding="utf-8") as handle:
        json.dump({"genes": list(values), **extra}, handle, indent=1)
        handle.write("\n")

