"""The controller's four physical outputs (the plant's :class:`~tailwalker.model.command.GaitCommand`)
and the linear map from the network's out_1..out_4.

out_k in (0, 1) (a sigmoid, paper eq. 12) maps linearly onto [low, high] of its output:
out_1 -> tail frequency f, out_2 -> ankle stiffness K, out_3 -> ankle spring offset theta0,
out_4 -> ankle damping b. The default ranges are the paper's Table 2 (theta0 spans both slope rows).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, fields
from functools import cached_property
from typing import Sequence

from tailwalker.model.command import GaitCommand


@dataclass(frozen=True)
class OutputSpec:
    """Name, unit and meaning of one physical output, in network output order."""

    name: str
    unit: str
    description: str


#: The outputs in the order of out_1..out_4.
OUTPUT_SPECS: tuple[OutputSpec, ...] = (
    OutputSpec("f", "Hz", "tail oscillation frequency"),
    OutputSpec("K", "N.m/rad", "ankle spring stiffness"),
    OutputSpec("theta0", "rad", "ankle spring equilibrium angle"),
    OutputSpec("b", "N.m.s/rad", "ankle damping"),
)


@dataclass(frozen=True)
class OutputRanges:
    """Physical (low, high) range of each output; out_k = 0 maps to low, 1 to high (paper Table 2)."""

    f: tuple[float, float] = (0.5, 0.7)
    K: tuple[float, float] = (9.0, 10.0)
    theta0: tuple[float, float] = (0.05, 0.12)
    b: tuple[float, float] = (0.4, 0.6)

    def __post_init__(self) -> None:
        for spec in OUTPUT_SPECS:
            bounds = getattr(self, spec.name)
            if len(bounds) != 2 or not all(math.isfinite(float(v)) for v in bounds):
                raise ValueError(
                    f"output range {spec.name} = {bounds!r} must be two finite numbers (low, high)"
                )

    def pairs(self) -> tuple[tuple[float, float], ...]:
        """The (low, high) pairs in output order f, K, theta0, b."""
        return self._pairs

    @cached_property
    def _pairs(self) -> tuple[tuple[float, float], ...]:
        # computed once: scale() runs every communication step
        return tuple((float(getattr(self, f.name)[0]), float(getattr(self, f.name)[1])) for f in fields(self))

    def flat(self) -> tuple[float, ...]:
        """(f_min, f_max, K_min, K_max, theta0_min, theta0_max, b_min, b_max)."""
        return tuple(v for pair in self.pairs() for v in pair)

    def scale(self, out: Sequence[float]) -> GaitCommand:
        """Map network outputs out_1..out_4 onto physical outputs."""
        (f0, f1), (k0, k1), (t0, t1), (b0, b1) = self.pairs()
        return GaitCommand(
            f0 + (f1 - f0) * out[0],
            k0 + (k1 - k0) * out[1],
            t0 + (t1 - t0) * out[2],
            b0 + (b1 - b0) * out[3],
        )
