"""``tailwalker fmu export`` (the CTRNN controller as an FMU for other tools), and the registration of
``fmu export-plant`` and ``fmu export-loop`` (:mod:`.plant_cli`)."""
from __future__ import annotations

import argparse
import math
from pathlib import Path

from tailwalker.controller.network import Integrator
from tailwalker.fmu.sources import FMI_VERSION, WRAPPERS
from tailwalker.evolve.replay import genome_settings
from tailwalker.model.arguments import positive

from tailwalker.fmu.export import export_fmu
from tailwalker.trial.loop import start_state


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``fmu`` command and its subcommands to the tailwalker command line."""
    fmu = subparsers.add_parser("fmu", help="the controller and the biped as FMUs, the loop as an SSP package",
                                description="The CTRNN controller (C) and the Exudyn biped (Python) as FMI "
                                            "co-simulation FMUs, and the closed loop of both as an SSP package.")
    sub = fmu.add_subparsers(dest="fmu_command", metavar="SUBCOMMAND")
    sub.required = True
    export = sub.add_parser("export", help="build and write the controller FMU",
                            description="Compile the controller with the system C compiler and write an FMU "
                                        "(sources included, so other platforms can rebuild it).")
    export.add_argument("--fmi-version", type=int, choices=tuple(WRAPPERS), default=FMI_VERSION, help=f"FMI version (default {FMI_VERSION})")
    export.add_argument("--genome", type=Path, metavar="FILE",
                        help='JSON file {"genes": [24 numbers in [0, 1]]}: the genes\' start values')
    export.add_argument("--integrator", choices=[i.name.lower() for i in Integrator],
                        help="start value of the integrator parameter (default: the genome file's run "
                             "config, else rk4)")
    export.add_argument("--internal-step", type=positive, metavar="SECONDS",
                        help="start value of the internal step (default: the genome file's run config, "
                             "else 0.001 s)")
    export.add_argument("--start-slope", type=float, default=0.0, metavar="DEG",
                        help="for a genome whose run settles its network before t = 0 ([trial] "
                             "network_settle): the slope the trial starts on, whose settled state "
                             "becomes the start values of y[1], y[2] (default 0)")
    export.add_argument("-o", "--output", type=Path, required=True, metavar="PATH.fmu", help="FMU to write")
    export.set_defaults(func=run_export)
    from .plant_cli import register as register_plant

    register_plant(sub)


def run_export(args: argparse.Namespace) -> int:
    """Export the FMU as the parsed arguments say; returns the exit status.

    From a genome file that records its run's config, the FMU's start values are the settings the
    genome was evolved with, so the FMU behaves in another tool as in the evolution."""
    genes, settings, run_cfg, source = genome_settings(args.genome, args.integrator, args.internal_step)
    if not math.isfinite(args.start_slope):
        raise ValueError(f"--start-slope {args.start_slope!r}: expected a finite slope in degrees")
    settle = run_cfg.settings.network_settle if run_cfg is not None else 0.0
    y0 = start_state(genes, settings, settle, math.radians(args.start_slope))
    path = export_fmu(args.output, args.fmi_version, genes, settings, y0)
    start = f"; y starts at the state settled on {args.start_slope:g} deg" if settle else ""
    print(f"wrote {path} (FMI {args.fmi_version}.0 co-simulation; settings from {source}{start})")
    return 0
