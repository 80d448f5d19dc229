"""Figures of trials and runs: the paper's Fig. 10 (fitness), 11 (hidden neurons), 12 (network
outputs) and 13 (ankle signals), drawn from a trial's time series or a run's generation table."""
from __future__ import annotations

from pathlib import Path
from typing import Sequence

import numpy as np

from tailwalker.model.scenarios import spec_name
from tailwalker.model.plotting import finish, legend_outside, plt, save, span_axis, wrapped_ylabel

from .paper_numbers import TABLE_2
from .validation_set import milliseconds, trial_name


def _slope_background(ax, series: dict[str, np.ndarray]) -> None:
    """Mark the times the slope changes."""
    t, s = series["t"], series["slope"]
    for i in np.flatnonzero(np.diff(s) != 0):
        ax.axvline(t[i + 1], color="gray", lw=0.6, ls=":")


#: the span each output's axis covers at least: its range in the paper's Table 2 (theta0: both rows'),
#: so that an output the network holds nearly constant reads as nearly constant
OUTPUT_SPANS = {"f": TABLE_2["f"], "K": TABLE_2["K"], "b": TABLE_2["b"],
                "theta0": (TABLE_2["theta0_0_6"][0], TABLE_2["theta0_6_8"][1])}


def outputs_figure(series: dict[str, np.ndarray], path: Path, title: str = "") -> None:
    """Paper Fig. 12: tail frequency f, stiffness K, rest angle theta0 and damping b over time, each
    over at least its Table 2 range (widened to the data)."""
    fig, axes = plt.subplots(4, 1, figsize=(8, 8), sharex=True)
    for ax, key, label in zip(axes, ("f", "K", "theta0", "b"),
                              ("f [Hz]", "K [N m/rad]", "theta0 [rad]", "b [N m s/rad]")):
        ax.plot(series["t"], series[key])
        span_axis(ax, series[key], OUTPUT_SPANS[key])
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        _slope_background(ax, series)
    axes[-1].set_xlabel("time [s]")
    finish(fig, path, title or "network outputs", "paper Fig. 12")


def hidden_figure(series: dict[str, np.ndarray], path: Path, title: str = "") -> None:
    """Paper Fig. 11: state y and Delta (eq. 14) of both hidden neurons."""
    fig, axes = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
    for i, ax in zip((1, 2), axes):
        ax.plot(series["t"], series[f"y{i}"], label=f"y{i} (state)")
        ax.plot(series["t"], series[f"delta{i}"], label=f"Delta{i}")
        ax.set_ylabel(f"hidden neuron {i}")
        legend_outside(ax)
        ax.grid(alpha=0.3)
        _slope_background(ax, series)
    axes[-1].set_xlabel("time [s]")
    finish(fig, path, title or "hidden neurons", "paper Fig. 11")


def ankle_figure(series: dict[str, np.ndarray], path: Path, title: str = "") -> None:
    """Paper Fig. 13: ankle angle, rate and spring torque of both ankles."""
    fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    for side in ("left", "right"):
        for ax, key, label in zip(axes, ("q", "qd", "torque"), ("q [rad]", "dq/dt [rad/s]", "torque [N m]")):
            ax.plot(series["t"], series[f"ankle_{side}_{key}"], label=side, lw=0.9)
            ax.set_ylabel(label)
    legend_outside(axes[0])  # the same two ankles in every panel
    for ax in axes:
        ax.grid(alpha=0.3)
        _slope_background(ax, series)
    axes[-1].set_xlabel("time [s]")
    finish(fig, path, title or "ankle springs", "paper Fig. 13")


def fitness_figure(generations: Sequence[int], best: Sequence[float], mean: Sequence[float], path: Path,
                   ylabel: str, reference: float | None = None, title: str = "", total: int | None = None) -> None:
    """Paper Fig. 10: best and mean fitness per generation (0: the random initial population).

    ``ylabel`` names the run's own fitness (its trials' length); ``reference``, the paper's plateau,
    is drawn dashed only when given (for a run on the paper's trial); ``total`` generations set the
    axis, so an unfinished run shows how far it got."""
    fig, ax = plt.subplots(figsize=(7, 4), layout="constrained")
    ax.plot(generations, best, "o-", ms=3, label="best")
    ax.plot(generations, mean, "s-", ms=3, label="mean")
    if reference is not None:
        ax.axhline(reference, color="k", ls="--", lw=0.8, label=f"paper's plateau ({reference:g} m, Fig. 10)")
    last = (total - 1) if total else max(generations, default=0)
    ax.set_xlim(-0.5, last + 0.5)
    ax.xaxis.get_major_locator().set_params(integer=True)
    ax.set_xlabel("generation (0: the random initial population)")
    wrapped_ylabel(ax, ylabel)
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right")
    ax.set_title(title or "best and mean fitness per generation (paper Fig. 10)")
    save(fig, path)


def _column_groups(profiles: Sequence[tuple]) -> list[tuple[str, list[str]]]:
    """The validation's columns in groups, each a label and its columns' tick labels: the steps
    from level ground to one slope (ticked with the step's time), the starts at rest (ticked with the
    slope), the further profiles (ticked with their names), then each moved change of a profile
    (ticked with the change's time)."""
    groups: list[tuple[str, list[str]]] = []
    for name, kind, slope, at in profiles:
        if kind == "step":
            label, tick = f"{np.degrees(slope):g} deg\nat [s]", f"{at:g}"
        elif kind == "start":
            label, tick = "start on\n[deg]", f"{np.degrees(slope):g}"
        elif kind == "moved":
            label, tick = f"{spec_name(slope['scenario'])}\nchange {slope['change']} at [s]", f"{at:g}"
        else:
            label, tick = "profiles", name
        if groups and groups[-1][0] == label:
            groups[-1][1].append(tick)
        else:
            groups.append((label, [tick]))
    return groups


def validation_figure(path: Path, walkers: Sequence[dict], vs, selected: dict | None, run: str,
                      own_step: float = 1e-3) -> None:
    """The validation grid (evolve/validation.py): one row per confirmed walker (and, when the set
    runs several solver steps, one per walker and step, the steps of a walker together), one column
    per validation profile, green where it walks and red where it does not; the reported walker's
    row is marked; ``run`` names the run in the title ("seed 3"), ``own_step`` is the run's own
    solver step [s]. Columns come in groups (:func:`_column_groups`), labelled along the top, so that
    many step times stay narrow columns."""
    profiles, steps = vs.profiles(), vs.steps(own_step)
    grid = np.array([[trial_name(p[0], h, own_step) not in r["validation_fails"] for p in profiles]
                     for r in walkers for h in steps], dtype=float)
    labels = [(f"{'> ' if r is selected else ''}{r['source']} ({r['validation_walked']}/"
               f"{r['validation_of']}, {r['exudyn_fitness_m']:.3f} m)" if i == 0 else "")
              + (f"{' ' if i == 0 else ''}{milliseconds((h,))} ms" if len(steps) > 1 else "")
              for r in walkers for i, h in enumerate(steps)]
    rows = len(labels)
    groups = _column_groups(profiles)
    named = sum(len(ticks) for label, ticks in groups if label == "profiles")
    width = 0.24 * (len(profiles) - named) + 0.45 * named + 3.5
    fig, ax = plt.subplots(figsize=(max(6.0, width), max(2.6, 0.4 * rows + 2.4)))
    ax.imshow(grid.reshape(rows, len(profiles)), cmap="RdYlGn", vmin=0, vmax=1, aspect="auto")
    ax.set_xticks(range(len(profiles)))
    ax.set_xticklabels([t for _, ticks in groups for t in ticks], rotation=90, fontsize=7)
    ax.set_yticks(range(rows))
    ax.set_yticklabels(labels, fontsize=8)
    ax.set_xticks(np.arange(len(profiles) + 1) - 0.5, minor=True)
    ax.set_yticks(np.arange(rows + 1) - 0.5, minor=True)
    ax.grid(which="minor", color="white", lw=1.0)
    ax.tick_params(which="minor", length=0)
    edges = np.cumsum([0] + [len(ticks) for _, ticks in groups])
    for x in edges[1:-1]:
        ax.axvline(x - 0.5, color="white", lw=4)
    for y in range(len(steps), rows, len(steps)) if len(steps) > 1 else ():  # between walkers
        ax.axhline(y - 0.5, color="white", lw=4)
    top = ax.secondary_xaxis("top")
    top.set_xticks((edges[:-1] + edges[1:]) / 2 - 0.5, [label for label, _ in groups], fontsize=8)
    top.tick_params(length=0)
    finish(fig, path, f"{run}: the confirmed walkers on the validation profiles in Exudyn: a step from level "
                      f"ground to each slope, or a profile's slope change, at the times ticked; starts at rest; "
                      f"further profiles (green walks; > the one reported)")
