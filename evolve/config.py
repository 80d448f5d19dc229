"""The evolution's configuration: every number of the paper's GA, the trial and the robot, in TOML.

The defaults reproduce the paper (section 4.3): population 20, 5 elites, roulette-wheel selection,
one-point recombination with probability 0.5 else mutation, 70 generations, fitness eq. 15 on the
``paper`` scenario (25 s, 0-8 degrees); ``trial.extra_scenarios`` adds scenarios, and the fitness is
then the mean distance over all of them. The paper leaves the mutation operator open; ours adds a
Gaussian step N(0, ``mutation_sigma``) to ``mutation_genes`` distinct genes chosen at random
(default one gene, sigma 0.1) and clamps to [0, 1] (see docs/evolution.md).

A config file has the tables ``[evolution]``, ``[trial]``, ``[ranges]`` (output ranges, Table 2) and
``[model.robot]``, ``[model.contact]``, ... (see docs/model.md); every key is optional.
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from tailwalker.controller.interface import ControllerInputError, ControllerSettings
from tailwalker.controller.outputs import OutputRanges
from tailwalker.model.config import read_toml
from tailwalker.model.parameters import EVOLUTION_VARIANT, ModelParameters, dataclass_from_table, to_dict, with_tables

from .evaluate import Scoring
from .jitter import check_draws, check_jitter, jittered
from .model_jitter import check_model_jitter, drawn_models
from .parameters import GAParameters
from tailwalker.model.scenarios import Scenario, get_scenario, recorded_spec
from tailwalker.trial.trial import TrialSettings


#: the [trial] keys that say how a trial runs (:class:`~.trial.TrialSettings`), and those that set the
#: controller's numerics (:class:`~tailwalker.controller.interface.ControllerSettings`); the rest of
#: the table (scenario, extra_scenarios, duration) is :class:`TrialConfig`
LOOP_KEYS = ("controller", "fmi_version", "communication_step", "network_settle")
CONTROLLER_KEYS = ("internal_step", "integrator", "slope_unit", "tau_map")
#: the form of the record :meth:`EvolutionConfig.to_dict` writes (its ``record_version``); a record
#: of an earlier form is read through :mod:`.records`, which upgrades it to this one
RECORD_VERSION = 12
VERSION_KEY = "record_version"


@dataclass(frozen=True)
class TrialConfig:
    """What every genome is scored on: the scenarios and their duration. How each trial runs is the
    config's :class:`~.trial.TrialSettings`; the ``[trial]`` table holds both (docs/evolution.md)."""

    #: a built-in scenario's name, or a scenario table (a profile file's content: a config loaded from
    #: TOML records a file as its table, :func:`~.scenarios.recorded_spec`)
    scenario: str | dict = "paper"
    #: more scenarios every genome is scored on; the fitness is then the mean distance over all
    extra_scenarios: tuple[str | dict, ...] = ()
    duration: float | None = None      #: override the scenarios' duration [s]
    #: how several scenarios' distances make the fitness (:data:`~.evaluate.AGGREGATES`)
    aggregate: str = "mean"
    #: each generation moves every slope change of the scenarios by up to this much [s] (evolve/jitter.py)
    timing_jitter: float = 0.0
    #: each generation scores every genome on this many draws of the moved scenarios (evolve/jitter.py)
    timing_draws: int = 1
    #: each draw scores its scenarios on a robot whose named parameters are drawn around the nominal
    #: ones: ``{group: {name: [low, high]}}``, spans of factors (evolve/model_jitter.py); empty: the nominal robot
    model_jitter: dict = field(default_factory=dict)
    #: each scenario's distance counts in the fitness up to this speed times its duration [m/s]; 0: no cap
    speed_cap: float = 0.0

    def __post_init__(self) -> None:
        d = self.duration
        if d is not None and (isinstance(d, bool) or not isinstance(d, (int, float)) or not math.isfinite(d) or d <= 0):
            raise ValueError(f"trial.duration = {d!r}: expected a positive number of seconds")
        if not isinstance(self.scenario, (str, dict)):
            raise ValueError(f"trial.scenario = {self.scenario!r}: expected a scenario name or file")
        if not (isinstance(self.extra_scenarios, tuple) and all(isinstance(x, (str, dict)) for x in self.extra_scenarios)):
            raise ValueError(f"trial.extra_scenarios = {self.extra_scenarios!r}: expected a list of scenario names or files")
        Scoring((), self.aggregate, speed_cap=self.speed_cap)  # names a bad aggregate or cap
        check_jitter(self.timing_jitter, ())  # names a bad number; the scenarios' bound is checked by the config
        check_model_jitter(self.model_jitter)  # names a bad table; the model's ranges are checked by the config
        check_draws(self.timing_draws, self.timing_jitter, bool(self.model_jitter))


def evolution_model() -> ModelParameters:
    """The robot for evolution: the ``minimal`` joint variant, which tests/test_simulation.py shows
    to move like the redundant reference (0.1 mm over 2 s, gait statistics within 5 %) at about
    2.5 times its speed. ``[model.solver] variant = "redundant"`` selects the reference."""
    return ModelParameters().replace(solver={"variant": EVOLUTION_VARIANT})


def evolution_settings() -> TrialSettings:
    """How the GA's trials run by default: the evolution's robot, the FMU controller, Table 2's ranges."""
    return TrialSettings(model=evolution_model())


@dataclass(frozen=True)
class EvolutionConfig:
    """Everything a run depends on: the optimizer, what genomes are scored on, and how trials run."""

    ga: GAParameters = field(default_factory=GAParameters)
    trial: TrialConfig = field(default_factory=TrialConfig)
    settings: TrialSettings = field(default_factory=evolution_settings)

    @property
    def model(self) -> ModelParameters:
        """The robot the trials simulate."""
        return self.settings.model

    @property
    def ranges(self) -> OutputRanges:
        """The controller's output ranges (Table 2)."""
        return self.settings.controller_settings.ranges

    @property
    def tau_map(self) -> str:
        """How the time-constant genes map (generation 0's spans and the decoding depend on it)."""
        return self.settings.controller_settings.tau_map

    def scenario(self) -> Scenario:
        """The (first) scenario genomes are scored on."""
        return self.scenarios()[0]

    def scenarios(self) -> tuple[Scenario, ...]:
        """Every scenario genomes are scored on: ``trial.scenario``, then ``trial.extra_scenarios``."""
        found = [get_scenario(name) for name in (self.trial.scenario, *self.trial.extra_scenarios)]
        return tuple(s.with_duration(self.trial.duration) if self.trial.duration else s for s in found)

    def scoring(self, generation: int | None = None) -> Scoring:
        """What genomes are scored on: :meth:`scenarios` and ``trial.aggregate``; for a ``generation``
        of the search, the scenarios of each of its ``trial.timing_draws`` draws, with that draw's
        ``trial.timing_jitter`` (evolve/jitter.py) on that draw's robot (``trial.model_jitter``,
        evolve/model_jitter.py)."""
        scenarios = self.scenarios()
        if generation is None:
            return Scoring(scenarios, self.trial.aggregate, speed_cap=self.trial.speed_cap)
        robots = drawn_models(self.trial.model_jitter, self.model, self.ga.seed, generation, self.trial.timing_draws)
        models = tuple(robot for robot in robots for _ in scenarios)
        moved = jittered(scenarios, self.trial.timing_jitter, self.ga.seed, generation, self.trial.timing_draws)
        return Scoring(moved, self.trial.aggregate, models, self.trial.speed_cap)

    def trials_per_genome(self) -> int:
        """How many trials the search gives each genome: every scenario, once per draw (more than one
        draw needs a jitter, :func:`~.jitter.check_draws`)."""
        return len(self.scenarios()) * self.trial.timing_draws

    def trial_table(self) -> dict[str, Any]:
        """The ``[trial]`` table as a config file and a run's record hold it: every key."""
        cs, loop = self.settings.controller_settings, self.settings
        return {"scenario": self.trial.scenario, "extra_scenarios": list(self.trial.extra_scenarios),
                "duration": self.trial.duration, "aggregate": self.trial.aggregate,
                "timing_jitter": self.trial.timing_jitter, "timing_draws": self.trial.timing_draws,
                "model_jitter": {g: {n: [float(v) for v in span] for n, span in sorted(fields.items())}
                                 for g, fields in sorted(self.trial.model_jitter.items())},
                "speed_cap": self.trial.speed_cap,
                **{k: getattr(loop, k) for k in LOOP_KEYS},
                "internal_step": cs.internal_step, "integrator": cs.integrator.name.lower(),
                "slope_unit": cs.slope_unit, "tau_map": cs.tau_map}

    def to_dict(self) -> dict[str, Any]:
        """The config as a run records it (checkpoint, config.json, best.json) and its digest hashes:
        every key of every table, and the form's :data:`RECORD_VERSION`."""
        evolution = dataclasses.asdict(self.ga)
        for table in ("initial_ranges", "search_ranges"):
            evolution[table] = {k: [float(v) for v in span] for k, span in sorted(evolution[table].items())}
        evolution["validation"] = self.ga.validation_set().table()
        return {VERSION_KEY: RECORD_VERSION, "evolution": evolution, "trial": self.trial_table(),
                "ranges": {k: list(v) for k, v in dataclasses.asdict(self.ranges).items()},
                "model": to_dict(self.model)}

    def digest(self) -> str:
        """Hash of everything that changes results (all of the config)."""
        return hashlib.sha256(json.dumps(self.to_dict(), sort_keys=True).encode()).hexdigest()[:16]

    def first_stage(self) -> "EvolutionConfig | None":
        """The run evolved first (``evolution.first_stage``), with this run's seed and engine; None
        without one. Its record is read as any run's is (:func:`~.records.config_of_record`)."""
        if not self.ga.first_stage:
            return None
        from .records import config_of_record

        try:
            first = config_of_record(self.ga.first_stage)
        except (ValueError, TypeError, KeyError) as exc:
            raise ValueError(f"evolution.first_stage: {exc}") from None
        return with_overrides(first, seed=self.ga.seed, engine=self.model.solver.engine)

    def validate(self) -> "EvolutionConfig":
        """Build the scenarios once, so a bad one (or a jitter that would reorder their slope changes)
        fails before any trial (the settings check themselves); the first stage, if any, too."""
        self.first_stage()
        check_jitter(self.trial.timing_jitter, self.scenarios())
        check_model_jitter(self.trial.model_jitter, self.model)
        for name, kind, spec, at in self.ga.validation_set().profiles():
            if kind == "scenario":
                get_scenario(spec)
            elif kind == "moved":
                get_scenario(spec["scenario"]).with_change_at(spec["change"], at)
        for h in self.ga.validation_set().step_sizes_s:
            try:
                self.model.replace(solver={"step_size": h})
            except ValueError as exc:
                raise ValueError(f"evolution.validation.step_sizes_s: {exc}") from None
        return self


def _trial_config(table: dict[str, Any], base: Path | None) -> TrialConfig:
    """The scoring part of ``[trial]``, with its scenario specs as a run records them (a profile file
    becomes its table)."""
    specs: dict[str, Any] = {}
    if "scenario" in table:
        specs["scenario"] = recorded_spec(table.pop("scenario"), base)
    if "extra_scenarios" in table:
        extra = table.pop("extra_scenarios")
        specs["extra_scenarios"] = tuple(recorded_spec(x, base) for x in extra) if isinstance(extra, list) else extra
    return dataclasses.replace(dataclass_from_table(TrialConfig, table, "trial"), **specs)  # checks the specs' types


def _controller_settings(table: dict[str, Any], ranges: OutputRanges) -> ControllerSettings:
    """The controller's part of ``[trial]`` with the ``[ranges]`` table; a bad value names its key."""
    from tailwalker.controller.network import Integrator

    integrators = {i.name.lower(): i for i in Integrator}
    values = dict(table)
    if "integrator" in values:
        name = values["integrator"]
        if not isinstance(name, str) or name not in integrators:
            raise ValueError(f"trial.integrator = {name!r}: expected one of {', '.join(integrators)}")
        values["integrator"] = integrators[name]
    for key in ("slope_unit", "tau_map"):
        if key in values and not isinstance(values[key], str):
            raise ValueError(f"trial.{key} = {values[key]!r}: expected a str")
    if "internal_step" in values:
        v = values["internal_step"]
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise ValueError(f"trial.internal_step = {v!r}: expected a float")
        values["internal_step"] = float(v)
    try:
        return ControllerSettings(ranges=ranges, **values)
    except ControllerInputError as exc:  # it names the setting; the config's key is trial.<setting>
        raise ValueError(f"trial.{exc}") from None


def _trial_settings(table: dict[str, Any], model: ModelParameters, controller: ControllerSettings) -> TrialSettings:
    """The loop's part of ``[trial]``: the controller implementation, FMI version, communication step."""
    loop = dataclass_from_table(TrialSettings, table, "trial")  # checks types, names the key
    return dataclasses.replace(loop, model=model, controller_settings=controller)


def _split_trial(table: Any) -> tuple[dict[str, Any], dict[str, Any], dict[str, Any]]:
    """``[trial]`` into its scoring, loop and controller keys; an unknown key names every known one."""
    if not isinstance(table, dict):
        raise ValueError(f"[trial]: expected a table of parameters, got {table!r}")
    scoring_keys = tuple(f.name for f in dataclasses.fields(TrialConfig))
    known = (*scoring_keys, *LOOP_KEYS, *CONTROLLER_KEYS)
    unknown = sorted(set(table) - set(known))
    if unknown:
        raise ValueError(f"[trial] has unknown key(s) {', '.join(unknown)}; expected some of {', '.join(known)}")
    part = lambda keys: {k: v for k, v in table.items() if k in keys}  # noqa: E731
    return part(scoring_keys), part(LOOP_KEYS), part(CONTROLLER_KEYS)


#: the top-level tables of an evolution config that configure the run, not the robot
RUN_TABLES = ("evolution", "trial", "ranges")
#: every top-level table an evolution config may have
CONFIG_TABLES = (*RUN_TABLES, "model")


def from_mapping(data: dict[str, Any], base: Path | None = None) -> EvolutionConfig:
    """Validated config from a parsed TOML file: every key is optional and takes its default. (A
    run's record is read by :func:`.records.config_of_record`, which upgrades it first.)

    A scenario given as a profile file is read now and kept as its table (a relative path counts
    from ``base``, the config file's folder, else from the working directory): the config, its
    digest and everything that records it (checkpoint, ``best.json``) then hold the profile itself."""
    data = dict(data)
    unknown = sorted(set(data) - set(CONFIG_TABLES))
    if unknown:
        raise ValueError(f"unknown config table(s) {', '.join(unknown)}; expected {', '.join(CONFIG_TABLES)}")
    scoring, loop, controller = _split_trial(data.get("trial", {}))
    model = with_tables(evolution_model(), data.get("model", {}))
    ranges = dataclass_from_table(OutputRanges, data.get("ranges", {}), "ranges")
    evolution = dict(data.get("evolution", {}))
    if isinstance(evolution.get("validation"), dict):
        evolution["validation"] = _recorded_validation(evolution["validation"], base)
    if isinstance(evolution.get("first_stage"), str):
        evolution["first_stage"] = _recorded_first_stage(evolution["first_stage"], base)
    cfg = EvolutionConfig(ga=dataclass_from_table(GAParameters, evolution, "evolution"),
                          trial=_trial_config(scoring, base),
                          settings=_trial_settings(loop, model, _controller_settings(controller, ranges)))
    return cfg.validate()


def _recorded_validation(table: dict[str, Any], base: Path | None) -> dict[str, Any]:
    """The validation table with each profile file it names (in ``scenarios`` and ``moved``) as its
    table, as the run records it; anything malformed is left for the validation set to name."""
    table = dict(table)
    if isinstance(table.get("scenarios"), list):
        table["scenarios"] = [recorded_spec(x, base) for x in table["scenarios"]]
    if isinstance(table.get("moved"), list):
        table["moved"] = [{**m, "scenario": recorded_spec(m["scenario"], base)}
                          if isinstance(m, dict) and isinstance(m.get("scenario"), (str, dict)) else m
                          for m in table["moved"]]
    return table


def _recorded_first_stage(name: str, base: Path | None) -> dict[str, Any]:
    """The config file ``evolution.first_stage`` names (relative to ``base``, the config's folder, else
    to the working directory), read and checked, as the run records it: a run then holds the whole
    first stage, and its digest changes with it."""
    path = Path(name) if base is None or Path(name).is_absolute() else Path(base) / name
    if not path.is_file():
        raise ValueError(f"evolution.first_stage = {name!r}: expected an evolution config file, found none at {path}")
    try:
        return load_config(path).to_dict()
    except ValueError as exc:
        raise ValueError(f"evolution.first_stage = {name!r}: {exc}") from None


def load_config(path: Path | None) -> EvolutionConfig:
    """The paper's defaults, or a TOML file on top of them; profile files it names count from its folder."""
    if path is None:
        return from_mapping({})
    return from_mapping(read_toml(path), base=Path(path).parent)


def with_overrides(cfg: EvolutionConfig, **kw: Any) -> EvolutionConfig:
    """Command-line overrides: generations, population, seed (GA), duration (trial), and engine and
    solver step (``step_size`` [s], the model's solver)."""
    solver = {k: kw[k] for k in ("engine", "step_size") if kw.get(k) is not None}
    if solver:
        cfg = dataclasses.replace(cfg, settings=dataclasses.replace(
            cfg.settings, model=cfg.settings.model.replace(solver=solver)))
    ga = {k: v for k, v in kw.items() if k in ("generations", "population", "seed") and v is not None}
    trial = {k: v for k, v in kw.items() if k in ("duration",) and v is not None}
    if ga.get("population") is not None and cfg.ga.elites >= ga["population"]:
        ga["elites"] = max(ga["population"] // 4, 1) if ga["population"] > 1 else 0
    new = dataclasses.replace(cfg, ga=dataclasses.replace(cfg.ga, **ga), trial=dataclasses.replace(cfg.trial, **trial))
    return new.validate()
