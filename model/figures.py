"""Figures of a run: the gait figure of ``tailwalker simulate`` and drawings of the robot."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .geometry import SIDES, SIDE_NAMES, Pose, pose
from .parameters import RobotParameters
from .plotting import legend_outside, plt, save, slope_axis, wrapped_title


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
    axes[2].plot(t, series["torso_x"], label="torso x (forward)")
    axes[2].set_ylabel("torso x [m]")
    height = axes[2].twinx()
    height.plot(t, series["torso_z"], color="tab:gray", lw=0.8, label="torso z (lateral, right axis)")
    height.set_ylabel("torso z [m]")
    axes[3].plot(t, series["tail_q"], label="tail q")
    axes[3].plot(t, series["tail_q_ref"], "--", lw=0.8, label="tail q_ref")
    axes[3].plot(t, series["roll"], label="torso roll")
    axes[3].set_ylabel("angle [rad]")
    axes[3].set_xlabel("time [s]")
    ground = axes[3].twinx()
    slope = np.degrees(series["slope"])
    ground.plot(t, slope, "k:", label="slope (right axis)")
    slope_axis(ground, slope)
    for a, twins in zip(axes, ((), (), (height,), (ground,))):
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
    """Sagittal (x-y) and frontal (z-y) drawing of the robot, made from the model's own geometry."""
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
        ax.plot(p.tail_com[a0], p.tail_com[a1_], "o", color="tab:red", ms=8, label="tail centre of mass")
        ax.axhline(0, color="gray", lw=1)
        ax.set_aspect("equal")
        ax.set_title(label)
        ax.grid(alpha=0.3)
        ax.set_xlabel("x [m]" if a0 == 0 else "z [m]")
        ax.set_ylabel("y [m]")
    a1.legend(loc="center", fontsize=8)
    fig.suptitle(f"Zappa as modelled (ankle lean {lean:.2f} rad, tail at {tail_angle:.2f} rad)")
    fig.tight_layout()
    save(fig, path)
