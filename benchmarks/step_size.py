"""Is the solver step converged for the gait? Gait statistics and short trajectories at several steps.

Run: python benchmarks/step_size.py [--steps 0.002,0.001,0.0005,0.00025] [--duration 25] [--workers 2]

For a chaotic gait the meaningful check is on gait statistics: each walk (level ground at f 0.7 Hz,
theta0 0.06; 8 degrees at f 0.5 Hz, theta0 0.10; K 9.5, b 0.5, minimal variant) runs ``--duration``
seconds at every step, and the table gives its steady speed, step length and foot clearance with the
change against the walk at a quarter of its step. Over the first 2 s it also prints how far the torso
moves when the step is quartered, beside how far it moves at the same step when theta0 is nudged by
1e-9 rad for the first 10 ms (the start lean moves by about 1.4e-9 rad): the gait's own sensitivity,
below which no step check can be asked to go. Not a test:
docs/model.md records a run.
"""
from __future__ import annotations

import argparse
import math
from typing import Any

import numpy as np

from tailwalker.trial.processes import worker_pool

WALKS = {"level": (0.0, 0.7, 0.06), "8 deg": (8.0, 0.5, 0.10)}  #: slope [deg], f [Hz], theta0 [rad]


def walk(name: str, step: float, duration: float, nudge: float = 0.0) -> dict[str, Any]:
    """One walk's gait statistics and torso trajectory (``nudge`` added to theta0 for the first 10 ms)."""
    from tailwalker.model.parameters import ModelParameters
    from tailwalker.model.run import run
    from tailwalker.model.command import GaitCommand
    from tailwalker.model.slope import SlopeProfile

    slope, f, theta0 = WALKS[name]
    params = ModelParameters().replace(solver={"variant": "minimal", "step_size": step})
    plan = lambda t: GaitCommand(f, 9.5, theta0 + (nudge if t < 0.01 else 0.0), 0.5)  # noqa: E731
    r = run(params, plan, SlopeProfile.constant(math.radians(slope)), duration)
    s = r.summary
    return {"name": name, "step": step, "status": s["status"], "speed": s["steady_speed_mps"],
            "step_length": s["step_length_m"], "clearance": s["foot_clearance_m"],
            "torso": np.stack([r.series[f"torso_{k}"] for k in "xyz"]).tolist()}


def gap(a: dict[str, Any], b: dict[str, Any], until: int) -> float:
    """Largest torso distance between two walks over their first ``until`` samples."""
    x, y = np.asarray(a["torso"])[:, :until], np.asarray(b["torso"])[:, :until]
    n = min(x.shape[1], y.shape[1])
    return float(np.max(np.linalg.norm(x[:, :n] - y[:, :n], axis=0)))


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--steps", default="0.002,0.001,0.0005,0.00025")
    p.add_argument("--duration", type=float, default=25.0)
    p.add_argument("--workers", type=int, default=2)
    args = p.parse_args()
    steps = [float(x) for x in args.steps.split(",")]
    jobs = [(n, h, args.duration, 0.0) for n in WALKS for h in steps]
    jobs += [(n, h, 2.0, 1e-9) for n in WALKS for h in steps]
    with worker_pool(args.workers) as pool:
        results = list(pool.map(walk, *zip(*jobs)))
    long = {(r["name"], r["step"]): r for r in results[:len(WALKS) * len(steps)]}
    nudged = {(r["name"], r["step"]): r for r in results[len(WALKS) * len(steps):]}
    print(f"# {args.duration:g} s walks, minimal variant, K 9.5, b 0.5; change against the walk at a quarter of the step")
    print("| walk | step [ms] | status | steady speed [m/s] | step length [m] | clearance [mm] | "
          "speed change | step change | 2 s torso move at step/4 [mm] | 2 s move from a 1e-9 rad start [mm] |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for (name, h), r in long.items():
        fine = long.get((name, h / 4))

        def change(key: str) -> str:
            return f"{(r[key] / fine[key] - 1) * 100:+.2f} %" if fine and fine["status"] == "ok" else "-"

        until = int(round(2.0 / 0.01)) + 1
        quarter = f"{gap(r, fine, until) * 1e3:.3f}" if fine else "-"
        print(f"| {name} | {h * 1e3:g} | {r['status']} | {r['speed']:.4f} | {r['step_length']:.4f} | "
              f"{r['clearance'] * 1e3:.1f} | {change('speed')} | {change('step_length')} | {quarter} | "
              f"{gap(r, nudged[(name, h)], until) * 1e3:.3f} |")


if __name__ == "__main__":
    main()
