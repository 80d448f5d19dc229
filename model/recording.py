"""Time series of a run: what is sampled at each record step, and how it is saved.

One :class:`Recorder` per run. :meth:`Recorder.sample` reads the simulation at the current time
(torso, centre of mass, both feet, both ankles, the tail, roll, slope and the gait command) and
integrates the tail's energy (paper eq. 16, E = integral of |tau qdot| dt, trapezoidal between
samples); extra columns (a controller's state) can be passed in. The result is a dict of numpy
arrays, written as CSV (one column per signal) or NPZ.
"""
from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import Any

import numpy as np

from .geometry import SIDES, SIDE_NAMES
from .plant import Plant

#: A foot counts as on the ground while its lowest sole corner is below this height [m]
#: (the static penetration of the corner contacts is about 0.1 mm).
CONTACT_HEIGHT = 5e-4


class Recorder:
    """Collects samples of a :class:`~.plant.Plant` (any engine) into columns."""

    def __init__(self, poses: bool = False) -> None:
        self.columns: dict[str, list[float]] = {}
        self.poses = poses  #: also record every body's position and rotation matrix (animations)
        self._energy = 0.0
        self._last_power: float | None = None
        self._last_time: float | None = None
        self._body_names: list[str] | None = None

    def sample(self, sim: Plant, extra: dict[str, float] | None = None) -> None:
        """Append one row read from ``sim`` at its current time."""
        names = self._names(sim)
        pos = np.array([sim.body_position(n) for n in names])
        vel = np.array([sim.body_velocity(n) for n in names])
        m = self._masses
        com, vcom = m @ pos, m @ vel
        torso, vtorso = pos[self._torso], vel[self._torso]
        row: dict[str, float] = {"t": sim.time, "slope": sim.slope,
                                 "torso_x": torso[0], "torso_y": torso[1], "torso_z": torso[2],
                                 "torso_vx": vtorso[0], "torso_vy": vtorso[1], "torso_vz": vtorso[2],
                                 "com_x": com[0], "com_y": com[1], "com_z": com[2],
                                 "com_vx": vcom[0], "com_vy": vcom[1], "com_vz": vcom[2]}
        row["roll"], row["heading"] = sim.roll_and_heading()
        for side in SIDES:
            name = SIDE_NAMES[side]
            foot = pos[self._feet[side]]
            row[f"foot_{name}_x"], row[f"foot_{name}_y"], row[f"foot_{name}_z"] = foot
            height = float(sim.foot_corner_heights(side).min())
            row[f"foot_{name}_height"] = height
            row[f"foot_{name}_contact"] = float(height < CONTACT_HEIGHT)
            q, qd, tau = sim.ankle(side)
            row[f"ankle_{name}_q"], row[f"ankle_{name}_qd"], row[f"ankle_{name}_torque"] = q, qd, tau
        q, qd, qr, tau = sim.tail_state()
        power = tau * qd  # paper eq. 15
        if self._last_power is not None:
            self._energy += 0.5 * (abs(power) + abs(self._last_power)) * (sim.time - self._last_time)
        self._last_power, self._last_time = power, sim.time
        row.update(tail_q=q, tail_qd=qd, tail_q_ref=qr, tail_torque=tau, tail_power=power, tail_energy=self._energy)
        c = sim.command
        row.update(f=c.f, K=c.K, theta0=c.theta0, b=c.b)
        if extra:
            row.update(extra)
        if self.poses:
            for k, n in enumerate(names):
                R = sim.body_rotation(n).ravel()
                for j in range(3):
                    row[f"pose_{n}_p{j}"] = pos[k, j]
                for j in range(9):
                    row[f"pose_{n}_R{j}"] = R[j]
        columns = self.columns
        for key, value in row.items():
            columns.setdefault(key, []).append(float(value))

    def _names(self, sim: Plant) -> list[str]:
        """Body names in a fixed order, with the mass weights and row indices the sample needs."""
        if self._body_names is None:
            masses = sim.body_masses
            self._body_names = list(masses)
            self._masses = np.array([masses[n] for n in self._body_names]) / sum(masses.values())
            self._torso = self._body_names.index("torso")
            self._feet = {side: self._body_names.index(f"foot_{SIDE_NAMES[side]}") for side in SIDES}
        return self._body_names

    def arrays(self) -> dict[str, np.ndarray]:
        """The recorded columns as numpy arrays."""
        return {k: np.asarray(v) for k, v in self.columns.items()}


def save_csv(series: dict[str, np.ndarray], path: Path) -> None:
    """One column per signal, one row per sample, SI units (see docs/commands.md, output files)."""
    keys = list(series)
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(keys)
        for row in zip(*(series[k] for k in keys)):
            w.writerow([f"{v:.9g}" for v in row])


def load_csv(path: Path) -> dict[str, np.ndarray]:
    """Read back a file written by :func:`save_csv`."""
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    if not rows:
        raise ValueError(f"{path}: empty time-series file")
    data = np.array([[float(x) for x in r] for r in rows[1:]]) if len(rows) > 1 else np.zeros((0, len(rows[0])))
    return {k: data[:, i] for i, k in enumerate(rows[0])}


def save_series(series: dict[str, np.ndarray], path: Path) -> None:
    """Write CSV or NPZ by the file's suffix."""
    path = Path(path)
    if path.suffix == ".npz":
        np.savez_compressed(path, **series)
    elif path.suffix == ".csv":
        save_csv(series, path)
    else:
        raise ValueError(f"time-series file {path}: expected a .csv or .npz suffix")


def finite_or_none(value: float) -> float | None:
    """JSON has no NaN: missing statistics become null."""
    return value if isinstance(value, (int, float)) and math.isfinite(value) else None


def json_ready(value: Any) -> Any:
    """``value`` with NaN and infinity (not JSON) replaced by null, recursively through dicts, lists
    and tuples, so a summary with missing statistics can be written as JSON."""
    if isinstance(value, float):
        return finite_or_none(value)
    if isinstance(value, dict):
        return {k: json_ready(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_ready(v) for v in value]
    return value
