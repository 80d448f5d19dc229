"""What the studies count as walking, and the slope limits that follow from it.

Shared by the slope studies (studies/slopes.py), the parameter-ranges study and the report, which
reads the studies' CSV files; light on purpose (no simulation imports), so the report stays quick.
"""
from __future__ import annotations

import math
from typing import Any

MIN_SPEED = 0.01  #: m/s forward to count as walking (less is standing or sliding back)


def walks(status: Any, speed: Any) -> bool:
    """A run walks when it ended ``ok`` with a finite forward speed of at least :data:`MIN_SPEED`."""
    return status == "ok" and speed is not None and math.isfinite(speed) and speed >= MIN_SPEED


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
