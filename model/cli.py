"""``tailwalker simulate``: one open-loop run with constant or scheduled f, K, b and theta0."""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import TextIO

from .ankle import ANKLE_REFERENCES
from .arguments import add_engine_option, float_list, positive
from .config import load_model
from .figures import gait_figure
from .gait import steps_table
from .parameters import VARIANTS, engine_label
from .recording import finite_or_none, save_series
from .run import run
from .command import FLAT_GAIT, GaitCommand
from .slope import SlopeProfile


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("simulate", help="one run of the biped with constant or scheduled gait parameters",
                       description=__doc__)
    p.add_argument("--config", type=Path, help="TOML file with [robot], [contact], [actuator], [solver], [fall] tables")
    p.add_argument("--f", type=float_list, default=[FLAT_GAIT.f], help="tail frequency [Hz]; a list gives one value per "
                                                             "slope of --slopes (as many values as slopes)")
    p.add_argument("--K", type=float_list, default=[FLAT_GAIT.K], help="ankle stiffness [N m/rad]; list as for --f")
    p.add_argument("--b", type=float_list, default=[FLAT_GAIT.b], help="ankle damping [N m s/rad]; list as for --f")
    p.add_argument("--theta0", type=float_list, default=[FLAT_GAIT.theta0], help="eq. 1's theta0 [rad]; list as for --f")
    p.add_argument("--slopes", type=float_list, default=[0.0], help="slopes [deg], one per period of --slope-period, e.g. 0,2,4,6,8")
    p.add_argument("--slope-period", type=positive, default=5.0, help="seconds per slope value [s]")
    p.add_argument("--slope-interpolation", choices=("constant", "linear"), default="constant",
                   help="between the slope values: steps, or a ramp over each period")
    p.add_argument("--duration", type=positive, default=25.0, help="simulated time [s]")
    p.add_argument("--variant", choices=VARIANTS, help="joint formulation (default: the config's, else redundant)")
    add_engine_option(p, "the config's, else exudyn")
    p.add_argument("--step", type=positive, help="largest solver step [s]")
    p.add_argument("--tail-direction", type=int, choices=(-1, 1), default=1, help="side the tail swings to first")
    p.add_argument("--ankle-reference", choices=ANKLE_REFERENCES,
                   help="what eq. 1's q and theta0 are measured from (default: the config's, else the foot)")
    p.add_argument("--ankle-zero", type=float, metavar="RAD",
                   help="the joint angle from the foot at which q reads 0 [rad] (default: the config's)")
    p.add_argument("--format", choices=("csv", "npz"), default="csv", help="time-series file format")
    p.add_argument("--out", "-o", type=Path, required=True, help="output folder")
    p.set_defaults(func=main)


#: the schedulable options: the gait command's fields, each its own command-line option
SCHEDULED = GaitCommand._fields


def schedule(args: argparse.Namespace):
    """The gait command as a function of time: list values change every slope period. A list must
    have one value, or one per slope of ``--slopes``: any other length is refused, since the values
    past the last slope, or the slopes past the last value, would apply silently."""
    lists = {field: getattr(args, field) for field in SCHEDULED}
    for option, values in lists.items():
        if len(values) not in (1, len(args.slopes)):
            raise ValueError(f"--{option} {','.join(f'{v:g}' for v in values)}: {len(values)} values for "
                             f"{len(args.slopes)} slopes (--slopes {','.join(f'{v:g}' for v in args.slopes)}); "
                             "expected one value, or one per slope")
    period = args.slope_period

    def at(t: float) -> GaitCommand:
        i = int(t // period)
        return GaitCommand(**{k: v[min(i, len(v) - 1)] for k, v in lists.items()})

    at(0.0).checked()  # validates the first values before any simulation, and then every other one
    for k, v in lists.items():
        for x in v:
            GaitCommand(**{**{kk: vv[0] for kk, vv in lists.items()}, k: x}).checked()
    return at


#: in a log (standard error not a terminal): one progress line per this many simulated seconds
LOG_EVERY = 5.0


class Progress:
    """The run's progress on ``stream`` (standard error by default): on a terminal a counter redrawn
    in place every simulated second; in a log, where a carriage return would run every update into
    one line, a plain line every :data:`LOG_EVERY` simulated seconds."""

    def __init__(self, duration: float, stream: TextIO | None = None, terminal: bool | None = None) -> None:
        self.duration = duration
        self.stream = stream if stream is not None else sys.stderr
        self.terminal = (bool(getattr(self.stream, "isatty", lambda: False)()) if terminal is None else terminal)
        self._last = -1

    def __call__(self, t: float) -> None:
        if self.terminal:
            if int(t) != self._last:
                self._last = int(t)
                self.stream.write(f"\rsimulate: {t:5.1f} / {self.duration:.1f} s")
                self.stream.flush()
        elif int(t // LOG_EVERY) != self._last:
            self._last = int(t // LOG_EVERY)
            self.stream.write(f"simulate: {t:.1f} / {self.duration:.1f} s\n")
            self.stream.flush()

    def close(self) -> None:
        """End the redrawn line on a terminal (a log's lines are whole already)."""
        if self.terminal:
            self.stream.write("\n")
            self.stream.flush()


def with_forward(summary: dict, forward: float) -> dict:
    """The summary with ``forward_m`` (the torso's x at the end less at the start, signed: negative
    when it went backwards) right after eq. 15's unsigned ``distance_m``."""
    out = {}
    for k, v in summary.items():
        out[k] = v
        if k == "distance_m":
            out["forward_m"] = finite_or_none(forward)
    out.setdefault("forward_m", finite_or_none(forward))
    return out


def main(args: argparse.Namespace) -> int:
    solver = {}
    if args.variant:
        solver["variant"] = args.variant
    if args.engine:
        solver["engine"] = args.engine
    if args.step:
        solver["step_size"] = args.step
    overrides = {"solver": solver}
    actuator = {}
    if args.ankle_reference:
        actuator["ankle_reference"] = args.ankle_reference
    if args.ankle_zero is not None:
        actuator["ankle_zero"] = args.ankle_zero
    if actuator:
        overrides["actuator"] = actuator
    params = load_model(args.config, overrides=overrides)
    plan = schedule(args)
    slope = SlopeProfile(tuple(i * args.slope_period for i in range(len(args.slopes))),
                         tuple(math.radians(d) for d in args.slopes), args.slope_interpolation)
    args.out.mkdir(parents=True, exist_ok=True)
    progress = Progress(args.duration)
    result = run(params, plan, slope, args.duration, tail_direction=args.tail_direction, progress=progress)
    progress.close()
    forward = float(result.series["torso_x"][-1] - result.series["torso_x"][0])  # signed, unlike eq. 15
    summary = with_forward({k: finite_or_none(v) if isinstance(v, float) else v for k, v in result.summary.items()},
                           forward)
    summary["inputs"] = {"f_Hz": args.f, "K_Nm_per_rad": args.K, "b_Nms_per_rad": args.b, "theta0_rad": args.theta0,
                         "slopes_deg": args.slopes, "slope_period_s": args.slope_period,
                         "slope_interpolation": args.slope_interpolation, "duration_s": args.duration,
                         "tail_direction": args.tail_direction}
    (args.out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    save_series(result.series, args.out / f"series.{args.format}")
    with open(args.out / "steps.csv", "w") as fh:
        rows = steps_table(result.series)
        fh.write("foot,lift_off_s,touch_down_s,length_m,clearance_m,slip_m\n")
        for r in rows:
            fh.write(f"{r['foot']},{r['lift_off']:.4f},{r['touch_down']:.4f},{r['length']:.5f},{r['clearance']:.5f},{r['slip']:.6f}\n")
    gait_figure(result.series, args.out / "gait.png",
                title=f"{engine_label(params)}: {summary['status']}, forward {forward:+.2f} m, lateral "
                      f"{result.summary['lateral_drift_m']:+.2f} m (eq. 15 distance {result.summary['distance_m']:.2f} m)")
    print(f"{summary['status']}: distance {result.summary['distance_m']:.3f} m, steady speed "
          f"{result.summary['steady_speed_mps']:.3f} m/s, step {result.summary['step_length_m']:.3f} m, "
          f"real-time factor {result.summary['realtime_factor']:.2f}; wrote {args.out}")
    return 0
