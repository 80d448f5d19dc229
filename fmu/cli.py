"""``tailwalker fmu export`` (the CTRNN controller as an FMU for other tools), and the registration of
``fmu export-plant`` and ``fmu export-loop`` (:mod:`.plant_cli`)."""
from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path
from typing import TYPE_CHECKING

from tailwalker.controller.genome import load_genome
from tailwalker.controller.interface import ControllerSettings
from tailwalker.controller.network import Integrator

from .export import export_fmu

if TYPE_CHECKING:
    from tailwalker.evolve.config import EvolutionConfig


def _positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not value > 0 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"{text!r} must be a finite number > 0")
    return value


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
    export.add_argument("--fmi-version", type=int, choices=(2, 3), default=2, help="FMI version (default 2)")
    export.add_argument("--genome", type=Path, metavar="FILE",
                        help='JSON file {"genes": [24 numbers in [0, 1]]}: the genes\' start values')
    export.add_argument("--integrator", choices=[i.name.lower() for i in Integrator],
                        help="start value of the integrator parameter (default: the genome file's run "
                             "config, else rk4)")
    export.add_argument("--internal-step", type=_positive_float, metavar="SECONDS",
                        help="start value of the internal step (default: the genome file's run config, "
                             "else 0.001 s)")
    export.add_argument("-o", "--output", type=Path, required=True, metavar="PATH.fmu", help="FMU to write")
    export.set_defaults(func=run_export)
    from .plant_cli import register as register_plant

    register_plant(sub)


def genome_settings(genome: Path | None, integrator: str | None = None, internal_step: float | None = None
                    ) -> tuple[tuple[float, ...] | None, ControllerSettings, "EvolutionConfig | None", str]:
    """Genes, controller settings, run config and where the settings came from, for a genome file.

    A genome file that records its run's config (an evolution's ``best.json``) gives the controller
    settings the genome was evolved with (output ranges, integrator, internal step, slope unit,
    time-constant map); ``integrator`` and ``internal_step`` override their part."""
    genes = load_genome(genome) if genome else None
    settings, run_cfg, source = ControllerSettings(), None, "the defaults"
    if genome:
        from tailwalker.evolve.config import config_of_genome_file

        run_cfg = config_of_genome_file(genome)
        if run_cfg is not None:
            settings, source = run_cfg.trial_settings().controller_settings, "the genome file's run config"
    overrides = {k: v for k, v in (("integrator", Integrator[integrator.upper()] if integrator else None),
                                   ("internal_step", internal_step)) if v is not None}
    return genes, dataclasses.replace(settings, **overrides), run_cfg, source


def run_export(args: argparse.Namespace) -> int:
    """Export the FMU as the parsed arguments say; returns the exit status.

    From a genome file that records its run's config, the FMU's start values are the settings the
    genome was evolved with, so the FMU behaves in another tool as in the evolution."""
    genes, settings, _, source = genome_settings(args.genome, args.integrator, args.internal_step)
    path = export_fmu(args.output, args.fmi_version, genes, settings)
    print(f"wrote {path} (FMI {args.fmi_version}.0 co-simulation; settings from {source})")
    return 0
