"""Figures of a run: the gait figure of ``tailwalker simulate`` and drawings of the robot."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .geometry import SIDES, SIDE_NAMES, Pose, pose
from .parameters import RobotParameters
from .plotting import legend_outside, plt, save, slope_axis, span_axis, wrapped_title


def gait_figure(series: dict[str, np.ndarray], path: Path, title: str = "") -> None:
    """Ankle angles, foot heights, torso position, tail and roll over time, and the slope."""
    t = series["t"]
    fig, axes = plt.subplots(4, 1, figsize=(10, 9), sharex=True, layout="constrained")
    for side in SIDES:
        name = SIDE_NAMES[side]
        axes[0].plot(t, series[f"ankle_{name}_q"], label=f"ankle q, {name}")
        axes[1].plot(t, 1000 * series[f"foot_{name}_height"], label=f"{name} foot")
    axes[0].plot(t, series["theta0"], "k--", lw=0.8, label="theta0 (rest angle)")
    axes[0].set_ylabel("ankle angle [rad]")
    axes[1].set_ylabel("lowest sole corner [mm]")
    # forward and lateral on one scale, from the start: a drift of 5 cm beside 1.5 m of walking reads as
    # small (on an axis of its own it would fill the panel)
    axes[2].plot(t, series["torso_x"] - series["torso_x"][0], label="torso x (forward)")
    axes[2].plot(t, series["torso_z"] - series["torso_z"][0], color="tab:gray", lw=0.8, label="torso z (lateral)")
    axes[2].axhline(0, color="k", lw=0.5)
    span_axis(axes[2], np.concatenate([series["torso_x"] - series["torso_x"][0],
                                       series["torso_z"] - series["torso_z"][0]]), least=0.2, pad=0.05)
    axes[2].set_ylabel("torso from its start [m]")
    axes[3].plot(t, series["tail_q"], label="tail q")
    axes[3].plot(t, series["tail_q_ref"], "--", lw=0.8, label="tail q_ref")
    axes[3].plot(t, series["roll"], label="torso roll")
    axes[3].set_ylabel("angle [rad]")
    axes[3].set_xlabel("time [s]")
    ground = axes[3].twinx()
    slope = np.degrees(series["slope"])
    ground.plot(t, slope, "k:", label="slope (right axis)")
    slope_axis(ground, slope)
    for a, twins in zip(axes, ((), (), (), (ground,))):
        a.grid(alpha=0.3)
        legend_outside(a, *twins)
    if title:
        wrapped_title(fig, title)
    save(fig, path)


def _links(robot: RobotParameters, p: Pose) -> list[tuple[np.ndarray, np.ndarray, str]]:
    """Line segments (start, end, colour) of the robot's links."""
    segs: list[tuple[np.ndarray, np.ndarray, str]] = []
    for side in SIDES:
        leg = p.legs[side]
        half = np.array([robot.foot_length / 2, 0, 0])
        segs += [(leg.foot_center - half, leg.foot_center + half, "tab:brown"),
                 (leg.rear_ankle, leg.rear_hip, "tab:blue"), (leg.front_ankle, leg.front_hip, "tab:blue"),
                 (leg.rear_hip, leg.front_hip, "tab:cyan"), (leg.top_center, leg.paral_joint, "tab:cyan")]
    segs += [(p.legs[-1].top_center, p.legs[1].top_center, "k"),
             (p.legs[-1].paral_joint, p.legs[1].paral_joint, "tab:green"),
             (p.torso_center - np.array([0, robot.h_top / 2, 0]), p.torso_center + np.array([0, robot.torso_top, 0]), "dimgray"),
             (p.torso_center, p.tail_pivot, "k"),
             (p.tail_pivot, p.tail_pivot + (p.tail_com - p.tail_pivot) * robot.l_tail /
              max(np.linalg.norm(p.tail_com - p.tail_pivot), 1e-9), "tab:red")]
    return segs


def robot_drawing(robot: RobotParameters, path: Path, lean: float = 0.08, tail_angle: float = 0.6) -> None:
    """Sagittal (x-y) and frontal (z-y) drawing of the robot, made from the model's own geometry, with a
    legend of what each colour is. docs/figures/robot.png is this drawing of the default robot:
    ``python -m tailwalker.model.figures docs/figures/robot.png`` writes it again."""
    p = pose(robot, lean, tail_angle)
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 5.5))
    for a0, a1_, ax, label in ((0, 1, a1, "sagittal view (x forward, y up)"), (2, 1, a2, "frontal view (z right, y up)")):
        for s, e, c in _links(robot, p):
            ax.plot([s[a0], e[a0]], [s[a1_], e[a1_]], color=c, lw=3, solid_capstyle="round")
        for side in SIDES:
            leg = p.legs[side]
            if a0 == 2:
                w = robot.foot_width / 2
                zc = leg.foot_center[2]
                ax.plot([zc - w, zc + w], [leg.foot_center[1]] * 2, color="tab:brown", lw=5)
            for j in (leg.rear_ankle, leg.front_ankle, leg.rear_hip, leg.front_hip):
                ax.plot(j[a0], j[a1_], "o", color="k", ms=4)
        ax.plot(p.tail_com[a0], p.tail_com[a1_], "o", color="tab:red", ms=8)
        ax.axhline(0, color="gray", lw=1)
        ax.set_aspect("equal")
        ax.set_title(label)
        ax.grid(alpha=0.3)
        ax.set_xlabel("x [m]" if a0 == 0 else "z [m]")
        ax.set_ylabel("y [m]")
    from matplotlib.lines import Line2D

    keys = [Line2D([], [], color=c, lw=lw, marker=m, ms=ms, ls=ls, label=label) for c, lw, m, ms, ls, label in ROBOT_KEY]
    fig.legend(handles=keys, loc="lower center", ncol=3, fontsize=8, frameon=False)
    fig.suptitle(f"Zappa as modelled (ankle lean {lean:.2f} rad, tail at {tail_angle:.2f} rad)")
    fig.tight_layout(rect=(0, 0.14, 1, 1))
    save(fig, path)


#: the drawing's legend: colour, line width, marker, marker size, line style, what it is
ROBOT_KEY = (
    ("tab:brown", 5, "", 0, "-", "feet (flat soles on the ground)"),
    ("tab:blue", 3, "", 0, "-", "leg bars, rear and front (each leg's parallelogram)"),
    ("tab:cyan", 3, "", 0, "-", "top links of the legs"),
    ("k", 3, "", 0, "-", "torso: hip axle, post to the tail pivot"),
    ("dimgray", 3, "", 0, "-", "torso body"),
    ("tab:green", 3, "", 0, "-", "paral link (keeps the legs parallel)"),
    ("tab:red", 3, "", 0, "-", "tail (the one actuated joint swings it)"),
    ("k", 0, "o", 4, "none", "ankle and hip joints"),
    ("tab:red", 0, "o", 8, "none", "tail centre of mass"),
)


if __name__ == "__main__":  # pragma: no cover - regenerates docs/figures/robot.png
    import sys

    robot_drawing(RobotParameters(), Path(sys.argv[1] if len(sys.argv) > 1 else "robot.png"))
