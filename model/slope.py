"""Ground slope as a function of time: piecewise constant or piecewise linear.

The slope acts through gravity (paper eq. 13, :func:`~.geometry.gravity_vector`), so it can change
while the robot walks. Values are radians inside; :meth:`SlopeProfile.staircase` takes degrees, the
user's unit at the command line.
"""
from __future__ import annotations

import bisect
import math
from dataclasses import dataclass
from typing import Literal, Sequence

Interpolation = Literal["constant", "linear"]


@dataclass(frozen=True)
class SlopeProfile:
    """Slope ``values[i]`` [rad] from ``times[i]`` [s]; held (``constant``) or ramped to the next
    value (``linear``). Before the first time the first value holds, after the last the last."""

    times: tuple[float, ...]
    values: tuple[float, ...]
    interpolation: Interpolation = "constant"

    def __post_init__(self) -> None:
        if len(self.times) == 0 or len(self.times) != len(self.values):
            raise ValueError(f"slope profile needs as many times as values and at least one; "
                             f"got {len(self.times)} times and {len(self.values)} values")
        for t, v in zip(self.times, self.values):
            if not (math.isfinite(t) and math.isfinite(v)):
                raise ValueError(f"slope profile point (t={t}, slope={v}): expected finite numbers")
            if abs(v) >= math.pi / 2:
                raise ValueError(f"slope {math.degrees(v):.1f} deg: expected less than 90 deg in magnitude")
        if any(b <= a for a, b in zip(self.times, self.times[1:])):
            raise ValueError(f"slope profile times {list(self.times)}: expected strictly increasing")
        if self.interpolation not in ("constant", "linear"):
            raise ValueError(f"slope interpolation {self.interpolation!r}: expected 'constant' or 'linear'")

    @classmethod
    def constant(cls, slope: float) -> "SlopeProfile":
        """One slope [rad] for ever."""
        return cls((0.0,), (slope,))

    @classmethod
    def staircase(cls, degrees: Sequence[float], period: float, start: float = 0.0) -> "SlopeProfile":
        """Slopes ``degrees`` held for ``period`` seconds each, from time ``start``."""
        if not period > 0:
            raise ValueError(f"slope period {period}: expected a positive number of seconds")
        return cls(tuple(start + i * period for i in range(len(degrees))),
                   tuple(math.radians(d) for d in degrees))

    def __call__(self, t: float) -> float:
        """Slope [rad] at time ``t``."""
        i = bisect.bisect_right(self.times, t) - 1
        if i < 0:
            return self.values[0]
        if self.interpolation == "constant" or i >= len(self.times) - 1:
            return self.values[i]
        t0, t1 = self.times[i], self.times[i + 1]
        return self.values[i] + (self.values[i + 1] - self.values[i]) * (t - t0) / (t1 - t0)

    def segments(self, duration: float) -> list[tuple[float, float, float]]:
        """(start, end, slope at start) of each piece inside [0, duration]."""
        edges = [t for t in self.times if 0 < t < duration]
        starts = [0.0] + edges
        ends = edges + [duration]
        return [(a, b, self(a)) for a, b in zip(starts, ends)]
