"""``tailwalker trial``: one genome on one scenario, closed loop through the FMU controller."""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from tailwalker.controller.genome import load_genome
from tailwalker.model.cli import positive
from tailwalker.model.config import load_model
from tailwalker.model.parameters import VARIANTS
from tailwalker.model.recording import finite_or_none, save_series

from .figures import ankle_figure, hidden_figure, outputs_figure
from .scenarios import BUILT_IN, get_scenario
from .trial import TrialSettings, run_trial


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("trial", help="one genome on one scenario (closed loop, FMU controller)", description=__doc__)
    p.add_argument("--genome", type=Path, required=True, help='JSON file {"genes": [24 numbers in [0, 1]]}')
    p.add_argument("--scenario", default="paper", help=f"{', '.join(BUILT_IN)}, or a .toml/.csv profile")
    p.add_argument("--duration", type=positive, help="override the scenario's duration [s]")
    p.add_argument("--controller", choices=("fmu", "reference"), default="fmu")
    p.add_argument("--fmi-version", type=int, choices=(2, 3), default=2)
    p.add_argument("--communication-step", type=positive, default=0.01, help="co-simulation step [s]")
    p.add_argument("--variant", choices=VARIANTS)
    p.add_argument("--config", type=Path, help="TOML model configuration")
    p.add_argument("--format", choices=("csv", "npz"), default="csv")
    p.add_argument("--out", "-o", type=Path, required=True)
    p.set_defaults(func=main)


def json_ready(value):
    """Replace NaN and infinity (not JSON) by null, recursively."""
    if isinstance(value, float):
        return finite_or_none(value)
    if isinstance(value, dict):
        return {k: json_ready(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_ready(v) for v in value]
    return value


def main(args: argparse.Namespace) -> int:
    genes = load_genome(args.genome)
    scenario = get_scenario(args.scenario)
    if args.duration:
        scenario = scenario.with_duration(args.duration)
    model = load_model(args.config, overrides={"solver": {"variant": args.variant}} if args.variant else None)
    settings = TrialSettings(model=model, controller=args.controller, fmi_version=args.fmi_version,
                             communication_step=args.communication_step)
    args.out.mkdir(parents=True, exist_ok=True)
    print(f"trial: {scenario.name}, {scenario.duration:g} s ...", file=sys.stderr, flush=True)
    result = run_trial(genes, scenario, settings)
    (args.out / "summary.json").write_text(json.dumps(json_ready(result.summary), indent=2) + "\n")
    save_series(result.series, args.out / f"series.{args.format}")
    title = f"{scenario.name}: {result.status}, fitness {result.fitness:.3f} m"
    outputs_figure(result.series, args.out / "outputs.png", title)
    hidden_figure(result.series, args.out / "hidden.png", title)
    ankle_figure(result.series, args.out / "ankles.png", title)
    print(f"{result.status}: fitness {result.fitness:.3f} m, real-time factor "
          f"{result.summary['realtime_factor']:.2f}; wrote {args.out}")
    return 0
