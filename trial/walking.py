"""What counts as walking, the signed progress it is measured by, and the slope limits that follow
from it.

Eq. 15's distance (the GA's fitness) has no sign: a torso that slid backwards or drifted sideways
scores as much as one that walked forward. Beside it the studies report the forward progress (along
+x, the walking direction, signed) and the lateral drift (along z, signed); a run walks only when it
ends ``ok`` and went forward.

Shared by ``tailwalker trial``, the slope studies (studies/slopes.py), the parameter-ranges study and
the report, which reads the studies' CSV files; light on purpose (no simulation imports), so the
report stays quick. It sits with the trial, below the studies, so the layers import downwards only.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from tailwalker.model.status import OK

MIN_SPEED = 0.01  #: m/s forward to count as walking (less is standing or sliding back)


@dataclass(frozen=True)
class Progress:
    """Where the torso went between the first and the last sample of a run [m]."""

    forward: float   #: along +x, the walking direction (negative: it went backwards)
    lateral: float   #: along z (sideways drift, signed)

    @classmethod
    def of(cls, series: dict[str, Any]) -> "Progress":
        """The progress of a recorded run: the torso's last sample less its first (NaN for an empty
        series)."""
        x, z = series["torso_x"], series["torso_z"]
        if len(x) == 0:
            return cls(math.nan, math.nan)
        return cls(float(x[-1] - x[0]), float(z[-1] - z[0]))

    def text(self) -> str:
        """E.g. ``forward -0.45 m, lateral 0.37 m``."""
        return f"forward {self.forward:+.2f} m, lateral {self.lateral:+.2f} m"


def speed_after(series: dict[str, Any], start: float) -> float:
    """The torso's mean forward speed [m/s] from ``start`` s to the run's last sample (NaN when
    the run ended before ``start``): the speed on a test slope, not counting the way onto it."""
    t, x = series["t"], series["torso_x"]
    i = int(np.searchsorted(t, start))
    return float((x[-1] - x[i]) / (t[-1] - t[i])) if i < len(t) - 1 else float("nan")


def start_speed_from(duration: float) -> float:
    """When a start at rest's speed is measured from [s]: after the first 5 s (half of a shorter
    trial), so getting going does not count."""
    return min(5.0, duration / 2)


def walks(status: Any, speed: Any) -> bool:
    """A run walks when it ended ``ok`` with a finite forward speed of at least :data:`MIN_SPEED`."""
    return status == OK and speed is not None and math.isfinite(speed) and speed >= MIN_SPEED


def walks_on(status: Any, speed: Any, forward: Any) -> bool:
    """A trial on a test slope walks when it :func:`walks` there (``speed``, measured on that slope
    alone) and did not end behind its start (``forward`` [m], None when not measured)."""
    return walks(status, speed) and (forward is None or forward > 0)


def contiguous_limits(walked: dict[float, bool]) -> tuple[float | None, float | None]:
    """From {slope [deg]: walked}, the steepest up and down slope reached from 0 without a gap
    (None where the first slope outward from 0 was not walked)."""
    limit: dict[int, float | None] = {1: None, -1: None}
    for sign in limit:
        for s in sorted((v for v in walked if sign * v >= 0), key=abs):
            if not walked[s]:
                break
            limit[sign] = s
    return limit[1], limit[-1]


def ending(status: str, series: dict[str, Any]) -> str:
    """How a trial ended: ``ok``, or e.g. ``fell at 13.2 s on 6 deg``."""
    if status == OK or len(series["t"]) == 0:
        return status
    return f"{status} at {float(series['t'][-1]):.1f} s on {math.degrees(float(series['slope'][-1])):g} deg"


#: what the built-in scenarios whose names could read as a claim are, for titles
SCENARIO_GLOSS = {"paper": "the paper's trial", "paper-reversed": "the paper's trial backwards"}


def scenario_label(name: str) -> str:
    """A scenario named as a scenario, so that its name never reads as a claim of the paper:
    ``scenario paper (the paper's trial)``, ``scenario scenario-a``, ``scenario hills``."""
    gloss = SCENARIO_GLOSS.get(name)
    return f"scenario {name}" + (f" ({gloss})" if gloss else "")


def trial_title(name: str, status: str, series: dict[str, Any], distance: float, part: str = "") -> str:
    """A figure title that names the scenario, says how the trial ended and where the torso went, e.g.
    ``scenario scenario-a: ok, forward -0.45 m, lateral +0.37 m (eq. 15 distance 0.58 m)``; ``part``
    says which part of the trial is shown (``first 5 s``)."""
    head = scenario_label(name) + (f", {part}" if part else "")
    return f"{head}: {ending(status, series)}, {Progress.of(series).text()} (eq. 15 distance {distance:.2f} m)"
