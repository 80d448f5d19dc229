"""``tailwalker fmu export-plant`` (the biped as an FMU) and ``tailwalker fmu export-loop`` (the closed
loop as an SSP package): what each is built from, resolved as ``fmu export`` and ``trial`` do."""
from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any, Sequence

from tailwalker.controller.interface import ControllerSettings
from tailwalker.controller.reference import ReferenceController
from tailwalker.evolve.loading import load
from tailwalker.evolve.replay import genome_settings, trial_inputs
from tailwalker.model.scenarios import BUILT_IN, get_scenario, recorded_spec
from tailwalker.trial.loop import start_state
from tailwalker.model.arguments import positive
from tailwalker.model.parameters import VARIANTS, ModelParameters
from tailwalker.model.command import FLAT_GAIT, GaitCommand

from tailwalker.fmu.plant_setup import FLAT_GROUND_COMMAND, PlantSetup, scenario_text
from tailwalker.fmu.plant_variables import SLOPE_FROM_INPUT, SLOPE_FROM_SCENARIO

SLOPE_SOURCES = {"scenario": SLOPE_FROM_SCENARIO, "input": SLOPE_FROM_INPUT}


def _common(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--config", type=Path, metavar="FILE",
                        help="TOML model configuration (replaces the genome file's model)")
    parser.add_argument("--variant", choices=VARIANTS, help="default: the genome file's, else redundant")
    parser.add_argument("--scenario", help=f"{', '.join(BUILT_IN)}, or a .toml/.csv profile (default: the "
                                           "genome file's first scoring scenario, else paper)")


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``export-plant`` and ``export-loop`` to the ``fmu`` command."""
    plant = sub.add_parser("export-plant", help="the Exudyn biped as an FMI 2.0 co-simulation FMU",
                           description="Write the biped as an FMI 2.0 co-simulation FMU (pythonfmu): inputs f, "
                                       "K, theta0, b and optionally the slope; outputs torso position, distance, "
                                       "tail power, status. It runs in Python-based masters with tailwalker and "
                                       "Exudyn installed.")
    plant.add_argument("--genome", type=Path, metavar="FILE",
                       help="a genome file: the inputs' start values are its controller's outputs at t = 0 (a "
                            "run's best.json also brings its model and scenario); default: the paper's "
                            f"flat-ground gait f {FLAT_GAIT.f:g}, K {FLAT_GAIT.K:g}, theta0 {FLAT_GAIT.theta0:g}, b {FLAT_GAIT.b:g}")
    _common(plant)
    plant.add_argument("--slope-source", choices=tuple(SLOPE_SOURCES), default="scenario",
                       help="start value of slope_source: the scenario parameter (default) or the slope_in input")
    plant.add_argument("-o", "--output", type=Path, required=True, metavar="PATH.fmu", help="FMU to write")
    plant.set_defaults(func=run_export_plant)

    loop = sub.add_parser("export-loop", help="controller and biped in closed loop as an SSP 1.0 package",
                          description="Write the closed loop of `tailwalker trial` as an SSP 1.0 package: the "
                                      "controller FMU (FMI 2.0), the plant FMU, their five connections, the "
                                      "genome as parameter values and the trial's duration and communication "
                                      "step.")
    loop.add_argument("--genome", type=Path, required=True, metavar="FILE",
                      help="the genome file (a run's best.json also brings its settings, as for trial)")
    _common(loop)
    loop.add_argument("--duration", type=positive, help="override the scenario's duration [s]")
    loop.add_argument("-o", "--output", type=Path, required=True, metavar="PATH.ssp", help="SSP package to write")
    loop.set_defaults(func=run_export_loop)


def scenario_spec(scenario: str | None, run_cfg: Any) -> str | dict:
    """The scenario as the plant's parameter records it: the option's (a profile file read now), else
    the genome file's run's first scenario, else ``paper``."""
    if scenario:
        return recorded_spec(scenario)
    return run_cfg.trial.scenario if run_cfg is not None else "paper"


def start_command(genes: Sequence[float] | None, settings: ControllerSettings,
                  y0: Sequence[float] = (0.0, 0.0)) -> GaitCommand:
    """The inputs' start values: the controller's outputs at t = 0 (from the network state ``y0``)
    for a genome, else the paper's flat-ground gait."""
    if genes is None:
        return FLAT_GROUND_COMMAND
    return GaitCommand(*ReferenceController(settings).reset(genes, y0))


def plant_setup(args: argparse.Namespace) -> tuple[PlantSetup, str]:
    """The plant FMU's setup from ``export-plant``'s options, and where the settings came from."""
    genes, settings, run_cfg, source = genome_settings(args.genome)
    model = load(args.config).model if args.config else run_cfg.model if run_cfg is not None else ModelParameters()
    if args.variant:
        model = model.replace(solver={"variant": args.variant})
    spec = scenario_spec(args.scenario, run_cfg)
    settle = run_cfg.settings.network_settle if run_cfg is not None else 0.0
    y0 = start_state(genes, settings, settle, get_scenario(spec).slope(0.0))
    return PlantSetup(model=model, command=start_command(genes, settings, y0),
                      scenario=scenario_text(spec),
                      slope_source=SLOPE_SOURCES[args.slope_source]), source


def run_export_plant(args: argparse.Namespace) -> int:
    from tailwalker.fmu.plant_export import export_plant_fmu

    setup, source = plant_setup(args)
    path = export_plant_fmu(args.output, setup)
    print(f"wrote {path} (FMI 2.0 co-simulation, {setup.model.solver.variant} variant, scenario "
          f"{setup.scenario[:40]}; settings from {source})")
    return 0


def run_export_loop(args: argparse.Namespace) -> int:
    """The package runs what ``tailwalker trial`` runs for the same options: the same genome, model,
    controller settings, scenario, duration and communication step (:func:`~tailwalker.evolve.replay.trial_inputs`)."""
    from tailwalker.fmu.ssp import Loop, export_loop_ssp

    genes, scenario, settings, source = trial_inputs(args.genome, args.scenario, args.duration, args.config,
                                                     args.variant)
    spec = scenario_spec(args.scenario, load(args.genome).config)
    cs = settings.controller_settings
    y0 = start_state(genes, cs, settings.network_settle, scenario.slope(0.0))
    setup = PlantSetup(model=settings.model, command=start_command(genes, cs, y0), scenario=scenario_text(spec))
    loop = Loop(genes=genes, controller_settings=cs, plant=setup, duration=scenario.duration,
                communication_step=settings.communication_step, y0=y0)
    path = export_loop_ssp(args.output, loop)
    print(f"wrote {path} (SSP 1.0: controller FMI 2.0 + plant, {scenario.name}, {scenario.duration:g} s at "
          f"{settings.communication_step:g} s; settings from {source})")
    return 0
