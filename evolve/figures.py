"""Figures of trials and runs: the paper's Fig. 10 (fitness), 11 (hidden neurons), 12 (network
outputs) and 13 (ankle signals), drawn from a trial's time series or a run's generation table."""
from __future__ import annotations

from pathlib import Path
from typing import Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def _finish(fig, path: Path, title: str) -> None:
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _slope_background(ax, series: dict[str, np.ndarray]) -> None:
    """Mark the times the slope changes."""
    t, s = series["t"], series["slope"]
    for i in np.flatnonzero(np.diff(s) != 0):
        ax.axvline(t[i + 1], color="gray", lw=0.6, ls=":")


def outputs_figure(series: dict[str, np.ndarray], path: Path, title: str = "") -> None:
    """Paper Fig. 12: tail frequency f, stiffness K, rest angle theta0 and damping b over time."""
    fig, axes = plt.subplots(4, 1, figsize=(8, 8), sharex=True)
    for ax, key, label in zip(axes, ("f", "K", "theta0", "b"),
                              ("f [Hz]", "K [N m/rad]", "theta0 [rad]", "b [N m s/rad]")):
        ax.plot(series["t"], series[key])
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        _slope_background(ax, series)
    axes[-1].set_xlabel("time [s]")
    _finish(fig, path, title or "network outputs (paper Fig. 12)")


def hidden_figure(series: dict[str, np.ndarray], path: Path, title: str = "") -> None:
    """Paper Fig. 11: state y and Delta (eq. 14) of both hidden neurons."""
    fig, axes = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
    for i, ax in zip((1, 2), axes):
        ax.plot(series["t"], series[f"y{i}"], label=f"y{i} (state)")
        ax.plot(series["t"], series[f"delta{i}"], label=f"Delta{i}")
        ax.set_ylabel(f"hidden neuron {i}")
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        _slope_background(ax, series)
    axes[-1].set_xlabel("time [s]")
    _finish(fig, path, title or "hidden neurons (paper Fig. 11)")


def ankle_figure(series: dict[str, np.ndarray], path: Path, title: str = "") -> None:
    """Paper Fig. 13: ankle angle, rate and spring torque of both ankles."""
    fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    for side in ("left", "right"):
        for ax, key, label in zip(axes, ("q", "qd", "torque"), ("q [rad]", "dq/dt [rad/s]", "torque [N m]")):
            ax.plot(series["t"], series[f"ankle_{side}_{key}"], label=side, lw=0.9)
            ax.set_ylabel(label)
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="upper right")
        _slope_background(ax, series)
    axes[-1].set_xlabel("time [s]")
    _finish(fig, path, title or "ankle springs (paper Fig. 13)")


def fitness_figure(generations: Sequence[int], best: Sequence[float], mean: Sequence[float], path: Path,
                   reference: float | None = 3.0, title: str = "") -> None:
    """Paper Fig. 10: best and mean fitness per generation (dashed: the paper's plateau)."""
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(generations, best, "o-", ms=3, label="best")
    ax.plot(generations, mean, "s-", ms=3, label="mean")
    if reference is not None:
        ax.axhline(reference, color="k", ls="--", lw=0.8, label=f"paper plateau ({reference} m)")
    ax.set_xlabel("generation")
    ax.set_ylabel("fitness: distance in 25 s [m]")
    ax.grid(alpha=0.3)
    ax.legend()
    _finish(fig, path, title or "fitness (paper Fig. 10)")
