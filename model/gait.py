"""Gait statistics from a run's time series.

- distance (paper eq. 15): straight-line distance of the torso (the hip centre) in the ground
  plane (x, z) from the first to the last sample;
- mean speed: that distance over the run's duration; steady speed: forward (x) progress per second
  after a warm-up that skips the tail's ramp and the first strides;
- steps: a foot's swing is a stretch off the ground that lasts at least ``MIN_SWING`` and rises at
  least ``MIN_CLEARANCE``; at its touch-down the step length is the forward distance between the two
  feet (the quantity of the paper's Fig. 14b), the clearance is the swing's highest sole corner,
  and the stance slip is how far the other foot's centre moved along x while this one swung.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from .geometry import SIDE_NAMES, SIDES

MIN_SWING = 0.05      #: s; shorter lifts are contact chatter, not steps
MIN_CLEARANCE = 1e-3  #: m; lower lifts are rocking on an edge, not steps
DEFAULT_WARMUP = 5.0  #: s


@dataclass(frozen=True)
class Step:
    """One swing of one foot, ended by its touch-down."""

    foot: str
    lift_off: float
    touch_down: float
    length: float      #: forward distance between the feet at touch-down [m]
    clearance: float   #: highest point of the swing foot's lowest corner [m]
    slip: float        #: |x motion| of the stance foot during the swing [m]


def steps(series: dict[str, np.ndarray]) -> list[Step]:
    """Every real step of a run, in time order."""
    t = series["t"]
    found: list[Step] = []
    for side in SIDES:
        name, other = SIDE_NAMES[side], SIDE_NAMES[-side]
        contact = series[f"foot_{name}_contact"] > 0.5
        change = np.flatnonzero(np.diff(contact.astype(int)))
        lifts = [i + 1 for i in change if not contact[i + 1]]
        for i0 in lifts:
            later = np.flatnonzero(contact[i0:])
            if later.size == 0:
                break
            i1 = i0 + int(later[0])
            clearance = float(series[f"foot_{name}_height"][i0:i1].max())
            if t[i1] - t[i0] < MIN_SWING or clearance < MIN_CLEARANCE:
                continue
            length = abs(float(series[f"foot_{name}_x"][i1] - series[f"foot_{other}_x"][i1]))
            slip = abs(float(series[f"foot_{other}_x"][i1] - series[f"foot_{other}_x"][i0]))
            found.append(Step(name, float(t[i0]), float(t[i1]), length, clearance, slip))
    return sorted(found, key=lambda s: s.touch_down)


def distance(series: dict[str, np.ndarray]) -> float:
    """Paper eq. 15 on the torso: sqrt((x_f - x_0)^2 + (z_f - z_0)^2)."""
    x, z = series["torso_x"], series["torso_z"]
    return float(np.hypot(x[-1] - x[0], z[-1] - z[0])) if x.size else 0.0


def steady_speed(series: dict[str, np.ndarray], warmup: float = DEFAULT_WARMUP) -> float:
    """Forward speed [m/s] after ``warmup`` (half the run if the run is shorter than twice it)."""
    t, x = series["t"], series["torso_x"]
    if t.size < 2:
        return float("nan")
    start = min(warmup, 0.5 * (t[-1] - t[0]) + t[0])
    i = int(np.searchsorted(t, start))
    if i >= t.size - 1:
        return float("nan")
    return float((x[-1] - x[i]) / (t[-1] - t[i]))


def summarize(series: dict[str, np.ndarray], warmup: float = DEFAULT_WARMUP) -> dict[str, float | int]:
    """The run's gait statistics (see the module docstring); NaN where a run has no steps."""
    t = series["t"]
    duration = float(t[-1] - t[0]) if t.size else 0.0
    found = [s for s in steps(series) if s.touch_down >= min(warmup, 0.5 * duration)]
    mean = lambda xs: float(np.mean(xs)) if xs else float("nan")  # noqa: E731
    return {
        "distance_m": distance(series),
        "mean_speed_mps": distance(series) / duration if duration > 0 else float("nan"),
        "steady_speed_mps": steady_speed(series, warmup),
        "step_length_m": mean([s.length for s in found]),
        "step_count": len(steps(series)),
        "foot_clearance_m": mean([s.clearance for s in found]),
        "min_foot_clearance_m": min((s.clearance for s in found), default=float("nan")),
        "stance_slip_m": mean([s.slip for s in found]),
        "max_stance_slip_m": max((s.slip for s in found), default=float("nan")),
        "tail_energy_J": float(series["tail_energy"][-1]) if t.size else 0.0,
        "lateral_drift_m": float(series["torso_z"][-1] - series["torso_z"][0]) if t.size else 0.0,
        **heading_change(series),
    }


def heading_change(series: dict[str, np.ndarray]) -> dict[str, float]:
    """How far the robot turned: the torso's heading at the end and at most, from its start [rad]
    (NaN for an empty series)."""
    if not series["heading"].size:
        return {"heading_change_rad": float("nan"), "max_heading_change_rad": float("nan")}
    turn = np.unwrap(series["heading"]) - series["heading"][0]
    return {"heading_change_rad": float(turn[-1]), "max_heading_change_rad": float(np.abs(turn).max())}


def steps_table(series: dict[str, np.ndarray]) -> list[dict[str, float | str]]:
    """Every step as a dict (for CSV)."""
    return [asdict(s) for s in steps(series)]
