"""What a genome file replays as: its genes with the settings its run scored it with.

An evolution's ``best.json`` records its run's config; the command lines that take a genome file
(``trial``, ``fmu export``, ``fmu export-plant``, ``fmu export-loop``) read it here, so each of them
runs the genome as the GA scored it unless an option overrides a part."""
from __future__ import annotations

import dataclasses
import json
import sys
from pathlib import Path

from tailwalker.controller.interface import ControllerSettings
from tailwalker.controller.network import Integrator

from .config import EvolutionConfig
from .loading import Loaded, load
from tailwalker.model.scenarios import Scenario, get_scenario
from tailwalker.trial.trial import TrialSettings

#: where a genome file's settings come from, as the commands report it
GIVEN, RECORDED, DEFAULTS = "the config given", "the genome file's run config", "the defaults"


def read_genome_file(genome: Path, config: Path | None = None) -> tuple[tuple[float, ...], EvolutionConfig | None, str]:
    """Genes, run config and where the config came from, for a genome file: every command that takes
    a genome file resolves it here, with one precedence: an evolution config given (``config``, TOML
    with [evolution], [trial], [ranges], [model.*]) over the run config the file records (an
    evolution's ``best.json``) over none (the caller's defaults). The genes are checked here, once."""
    found = load(genome)
    if config is not None:
        return found.genes, load(config).run_config(), GIVEN
    return (found.genes, *_recorded(found))


def _recorded(found: Loaded) -> tuple[EvolutionConfig | None, str]:
    """The run config a genome file records, and where the settings then come from."""
    return found.config, RECORDED if found.config is not None else DEFAULTS


def genome_settings(genome: Path | None, integrator: str | None = None, internal_step: float | None = None
                    ) -> tuple[tuple[float, ...] | None, ControllerSettings, EvolutionConfig | None, str]:
    """Genes, controller settings, run config and where the settings came from, for a genome file.

    A genome file that records its run's config (an evolution's ``best.json``) gives the controller
    settings the genome was evolved with (output ranges, integrator, internal step, slope unit,
    time-constant map); ``integrator`` and ``internal_step`` override their part."""
    genes, run_cfg, source = read_genome_file(genome) if genome else (None, None, DEFAULTS)
    settings = run_cfg.settings.controller_settings if run_cfg is not None else ControllerSettings()
    overrides = {k: v for k, v in (("integrator", Integrator[integrator.upper()] if integrator else None),
                                   ("internal_step", internal_step)) if v is not None}
    return genes, dataclasses.replace(settings, **overrides), run_cfg, source


def trial_inputs(genome: Path, scenario: str | None = None, duration: float | None = None,
                 config: Path | None = None, variant: str | None = None, controller: str | None = None,
                 fmi_version: int | None = None, communication_step: float | None = None,
                 engine: str | None = None) -> tuple[tuple[float, ...], Scenario, TrialSettings, str]:
    """Genome, scenario and settings of a trial of a genome file, and where the settings came from.

    A genome file that records its run's config (an evolution's ``best.json``) is replayed as it was
    scored: its first scenario, model, output ranges, controller and communication step; each
    argument given (not None) overrides its part. Without one, the defaults (redundant variant, the
    paper's ranges) apply, and a GA-written file from before configs were recorded gets a note, since
    its run most likely used other settings (the GA's default is the minimal variant).

    ``config`` is either an evolution config (TOML with an [evolution], [trial] or [ranges] table):
    its settings and first scenario replace the genome file's as a whole, so the genome runs as a run
    of that config would score it; or a model config, which replaces the model alone."""
    given, found = load(config) if config is not None else None, load(genome)
    run_cfg, source = (given.run_config(), GIVEN) if given is not None and given.configures_run else _recorded(found)
    if run_cfg is None and "code_version" in json.loads(genome.read_text(encoding="utf-8")):
        print(f"trial: note: {genome} does not record the settings its run scored it with; using the "
              "defaults and the options given (see the run's checkpoint.json for its config)", file=sys.stderr)
    chosen = get_scenario(scenario) if scenario else run_cfg.scenario() if run_cfg else get_scenario("paper")
    if duration:
        chosen = chosen.with_duration(duration)
    base = run_cfg.settings if run_cfg else TrialSettings()
    model = given.model if given is not None and not given.configures_run else base.model
    if variant:
        model = model.replace(solver={"variant": variant})
    if engine:
        model = model.replace(solver={"engine": engine})
    options = {"controller": controller, "fmi_version": fmi_version, "communication_step": communication_step}
    settings = dataclasses.replace(base, model=model, **{k: v for k, v in options.items() if v is not None})
    return found.genes, chosen, settings, source
