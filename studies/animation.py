"""``animation``: a GIF of the controller walking, side and front view, drawn from the model's bodies.

Each body is drawn as its main axis (feet, bars, top links, torso, paral link, tail) placed by the
position and rotation Exudyn computed for it, so the picture is the simulation, not a sketch.
Writes ``walk.gif`` and ``poses.npz`` (every body's position and rotation matrix over time).
"""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from matplotlib.animation import FuncAnimation, PillowWriter

from tailwalker.model.scenarios import get_scenario
from tailwalker.trial.trial import run_trial
from tailwalker.trial.walking import trial_title
from tailwalker.model.geometry import tail_com_distance
from tailwalker.model.parameters import RobotParameters
from tailwalker.model.plotting import plt, wrapped_title

from . import controller_source

COLOURS = {"foot": "tab:brown", "bar": "tab:blue", "top": "tab:cyan", "torso": "k", "paral": "tab:green",
           "tail": "tab:red"}


def body_axes(robot: RobotParameters) -> dict[str, tuple[np.ndarray, np.ndarray, str]]:
    """Per body kind: two points on its main axis in its own frame (centre of mass at 0), and a colour."""
    back = -1.0 if robot.tail_backward else 1.0
    d = tail_com_distance(robot)
    x, y, z = np.eye(3)
    return {"foot": (-x * robot.foot_length / 2, x * robot.foot_length / 2, COLOURS["foot"]),
            "bar": (-y * robot.l_bar / 2, y * robot.l_bar / 2, COLOURS["bar"]),
            "top": (-x * robot.h_bar / 2, x * robot.h_bar / 2, COLOURS["top"]),
            "torso": (-z * robot.d_body / 2, z * robot.d_body / 2, COLOURS["torso"]),
            "paral": (-z * robot.d_body / 2, z * robot.d_body / 2, COLOURS["paral"]),
            "tail": (-back * d * x, (-back * d + back * robot.l_tail) * x, COLOURS["tail"])}


def kind(name: str) -> str:
    """The body kind (foot, bar, top, torso, paral, tail) of a recorded body's name, for its axis and
    colour."""
    return next(k for k in ("foot", "bar", "top", "torso", "paral", "tail") if k in name)


def segments(series: dict[str, np.ndarray], robot: RobotParameters, i: int) -> list[tuple[np.ndarray, np.ndarray, str]]:
    """The drawn segment (start, end, colour) of every body at sample ``i``, from the recorded poses."""
    axes = body_axes(robot)
    names = sorted(k[len("pose_"):-len("_p0")] for k in series if k.startswith("pose_") and k.endswith("_p0"))
    out = []
    for n in names:
        p = np.array([series[f"pose_{n}_p{j}"][i] for j in range(3)])
        R = np.array([series[f"pose_{n}_R{j}"][i] for j in range(9)]).reshape(3, 3)
        a, b, c = axes[kind(n)]
        out.append((p + R @ a, p + R @ b, c))
    return out


def animate(series: dict[str, np.ndarray], robot: RobotParameters, path: Path, fps: int = 20,
            title: str = "") -> int:
    """Write the GIF; returns the number of frames."""
    t = series["t"]
    every = max(1, int(round(1.0 / (fps * (t[1] - t[0]))))) if t.size > 1 else 1
    frames = list(range(0, t.size, every))
    fig, (side, front) = plt.subplots(1, 2, figsize=(9, 4.2), gridspec_kw={"width_ratios": [1.6, 1]})
    lines_side = [side.plot([], [], lw=3, color=c)[0] for *_, c in segments(series, robot, 0)]
    lines_front = [front.plot([], [], lw=3, color=c)[0] for *_, c in segments(series, robot, 0)]
    label = side.text(0.02, 0.95, "", transform=side.transAxes, fontsize=8, va="top")
    for ax, name in ((side, "side (x forward)"), (front, "front (z right)")):
        ax.set_aspect("equal")
        ax.set_ylim(-0.05, 0.55)
        ax.set_title(name, fontsize=9)
        ax.grid(alpha=0.3)
    front.set_xlim(-0.3, 0.3)

    def draw(i: int):
        segs = segments(series, robot, i)
        xc = series["torso_x"][i]
        side.set_xlim(xc - 0.45, xc + 0.45)
        gamma = series["slope"][i]
        for ln, (a, b, _) in zip(lines_side, segs):
            ln.set_data([a[0], b[0]], [a[1], b[1]])
        for ln, (a, b, _) in zip(lines_front, segs):
            ln.set_data([a[2], b[2]], [a[1], b[1]])
        label.set_text(f"t = {t[i]:.2f} s, slope {np.degrees(gamma):.0f} deg (gravity tilted)")
        return lines_side + lines_front + [label]

    for ax in (side, front):
        ax.axhline(0, color="gray", lw=1)
    if title:
        wrapped_title(fig, title, fontsize=9)
    anim = FuncAnimation(fig, draw, frames=frames, blit=False)
    anim.save(path, writer=PillowWriter(fps=fps))
    plt.close(fig)
    return len(frames)


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The animation's options: the controller, the scenario, how long and how many frames a second."""
    controller_source.add_arguments(p)
    p.add_argument("--scenario", default="paper", help="scenario to walk (a name or a .toml/.csv profile)")
    p.add_argument("--duration", type=float, default=10.0, help="seconds to animate")
    p.add_argument("--fps", type=int, default=20, help="frames per second of the GIF")


def main(args: argparse.Namespace) -> int:
    """Walk the scenario with poses recorded and write ``poses.npz`` and ``walk.gif``; returns the exit
    status."""
    source = controller_source.from_args(args)
    scenario = get_scenario(args.scenario).with_duration(args.duration)
    args.out.mkdir(parents=True, exist_ok=True)
    r = run_trial(source.genes, scenario, source.settings, poses=True)
    np.savez_compressed(args.out / "poses.npz", **{k: v for k, v in r.series.items() if k.startswith("pose_") or k == "t"})
    n = animate(r.series, source.config.model.robot, args.out / "walk.gif", args.fps,
                trial_title(scenario.name, r.status, r.series, r.fitness, f"first {scenario.duration:g} s"))
    print(f"animation: {n} frames; wrote {args.out / 'walk.gif'}")
    return 0
