"""The paper's result figures that need more than one signal: Fig. 14 (body velocity and step
length), 15 (distance, velocity and acceleration per slope), 16 (tail power and energy), 17 (ankle
limit cycles per slope) and 18 (trials on changing slopes). Figs. 10-13 are in evolve/figures.py."""
from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from tailwalker.model.gait import steps
from tailwalker.evolve.figures import OUTPUT_SPANS
from tailwalker.model.plotting import finish, legend_outside, plt, slope_axis, span_axis


def smoothed(t: np.ndarray, v: np.ndarray, window: float) -> np.ndarray:
    """Moving average over ``window`` seconds (one stride removes the gait's oscillation), at most
    over the whole series, so the result has the series' length even when it is shorter than a
    stride."""
    if t.size < 2:
        return v
    n = min(t.size, max(1, int(round(window / (t[1] - t[0])))))
    kernel = np.ones(n) / n
    return np.convolve(v, kernel, mode="same")


def stride_period(series: dict[str, np.ndarray]) -> float:
    """One tail cycle, two steps: 1 / mean tail frequency [s]."""
    f = float(np.mean(series["f"])) if series["f"].size else 0.0
    return 1.0 / f if f > 0 else 1.0


#: the commands a segment's means are taken of (series columns): f [Hz], K [N m/rad], theta0 [rad], b [N m s/rad]
COMMANDS = ("f", "K", "theta0", "b")


def segments(series: dict[str, np.ndarray]) -> list[dict[str, Any]]:
    """Per constant-slope segment: distance, mean velocity and mean acceleration of the centre of
    mass along x (paper Fig. 15), the steps taken in it, and the mean of each command the controller
    set (f, K, theta0, b): whether a controller answers the slope or the clock shows in these, e.g.
    theta0 on the level segments of a profile that returns to level ground."""
    t, s = series["t"], series["slope"]
    edges = [0] + [i + 1 for i in np.flatnonzero(np.diff(s) != 0)] + [t.size]
    found = steps(series)
    rows = []
    for a, b in zip(edges[:-1], edges[1:]):
        b = min(b, t.size - 1) if b == t.size else b
        if b - a < 2:
            continue
        t0, t1 = t[a], t[b - 1]
        x, v = series["com_x"], smoothed(t, series["com_vx"], stride_period(series))
        inside = [st for st in found if t0 <= st.touch_down <= t1]
        rows.append({"slope_deg": math.degrees(s[a]), "t_start_s": float(t0), "t_end_s": float(t1),
                     "distance_m": float(x[b - 1] - x[a]), "mean_velocity_mps": float((x[b - 1] - x[a]) / (t1 - t0)),
                     "mean_acceleration_mps2": float((v[b - 1] - v[a]) / (t1 - t0)), "steps": len(inside),
                     "step_length_m": float(np.mean([st.length for st in inside])) if inside else float("nan"),
                     **{f"mean_{name}": float(np.mean(series[name][a:b])) for name in COMMANDS if name in series}})
    return rows


def velocity_steps_figure(series: dict[str, np.ndarray], path: Path, title: str) -> None:
    """Fig. 14: (a) body velocity, (b) distance between the feet at each touch-down."""
    t = series["t"]
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    a1.plot(t, series["torso_vx"], lw=0.5, color="tab:gray", label="torso vx")
    a1.plot(t, smoothed(t, series["torso_vx"], stride_period(series)), lw=1.5, label="averaged\nover a stride")
    a1.set_ylabel("forward velocity [m/s]")
    legend_outside(a1)
    found = steps(series)
    lengths = [s.length for s in found]
    a2.plot([s.touch_down for s in found], lengths, "o-")
    span_axis(a2, lengths, (0.0, 0.0))  # from 0: a step 10 % longer reads as 10 % longer
    a2.set_ylabel("distance between feet at touch-down [m]")
    a2.set_xlabel("time [s]")
    for a in (a1, a2):
        a.grid(alpha=0.3)
        for i in np.flatnonzero(np.diff(series["slope"]) != 0):
            a.axvline(t[i + 1], color="gray", lw=0.6, ls=":")
    finish(fig, path, title, "paper Fig. 14")


def segments_figure(rows: list[dict[str, Any]], path: Path, title: str) -> None:
    """Fig. 15: distance, mean velocity and mean acceleration per slope."""
    s = [r["slope_deg"] for r in rows]
    fig, axes = plt.subplots(1, 3, figsize=(11, 3.6))
    for ax, key, label in zip(axes, ("distance_m", "mean_velocity_mps", "mean_acceleration_mps2"),
                              ("distance [m]", "average velocity [m/s]", "average acceleration [m/s^2]")):
        ax.bar([f"{x:g}" for x in s], [r[key] for r in rows])
        ax.set_xlabel("slope [deg]")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    finish(fig, path, title, "paper Fig. 15")


def power_figure(series: dict[str, np.ndarray], path: Path, title: str) -> None:
    """Fig. 16: tail power tau qdot (eq. 15) and energy integral |tau qdot| dt (eq. 16)."""
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
    a1.plot(series["t"], series["tail_power"], lw=0.8)
    a1.set_ylabel("tail power [W]")
    a2.plot(series["t"], series["tail_energy"])
    a2.set_ylabel("energy [J]")
    a2.set_xlabel("time [s]")
    for a in (a1, a2):
        a.grid(alpha=0.3)
    finish(fig, path, title, "paper Fig. 16")


def limit_cycle_figure(series: dict[str, np.ndarray], path: Path, title: str) -> None:
    """Fig. 17: ankle phase portraits (q, qdot), one colour per slope, the right ankle."""
    fig, ax = plt.subplots(figsize=(6.5, 5.5))
    s = series["slope"]
    for value in np.unique(s):
        m = s == value
        ax.plot(series["ankle_right_q"][m], series["ankle_right_qd"][m], lw=0.7, label=f"{math.degrees(value):g} deg")
    ax.set_xlabel("right ankle angle q [rad]")
    ax.set_ylabel("right ankle dq/dt [rad/s]")
    legend_outside(ax)
    ax.grid(alpha=0.3)
    finish(fig, path, title, "paper Fig. 17")


def slope_trial_figure(series: dict[str, np.ndarray], path: Path, title: str, source: str = "paper Fig. 18") -> None:
    """Fig. 18: torso progress and speed on a changing slope, and the ankle rest angle the controller
    set (its answer to the slope, if it has one; over at least Table 2's theta0 range). ``source``
    captions it: the paper's figure it reproduces, or what a profile beyond the paper is."""
    t = series["t"]
    fig, (a1, a2, a3) = plt.subplots(3, 1, figsize=(8, 7.5), sharex=True)
    a1.plot(t, series["torso_x"] - series["torso_x"][0], label="forward progress (torso x)")
    a1.plot(t, series["torso_z"] - series["torso_z"][0], color="tab:orange", lw=0.9, label="lateral drift (torso z)")
    a1.axhline(0, color="k", lw=0.5)
    ax = a1.twinx()
    slope = np.degrees(series["slope"])
    ax.plot(t, slope, "k:", label="slope (right axis)")
    slope_axis(ax, slope)
    a1.set_ylabel("from the start [m]")
    legend_outside(a1, ax)
    a2.plot(t, smoothed(t, series["torso_vx"], stride_period(series)))
    a2.axhline(0, color="k", lw=0.5)
    a2.set_ylabel("forward velocity,\nstride average [m/s]")
    a3.plot(t, series["theta0"], color="tab:green")
    span_axis(a3, series["theta0"], OUTPUT_SPANS["theta0"])
    a3.set_ylabel("ankle rest angle\ntheta0 [rad]")
    a3.set_xlabel("time [s]")
    for a in (a1, a2, a3):
        a.grid(alpha=0.3)
    finish(fig, path, title, source)
