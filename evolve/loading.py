"""From a file to the settings objects, for every command: a TOML config, a run folder or a genome file.

:func:`load` reads any of them once: an evolution config (TOML with ``[evolution]``, ``[trial]``,
``[ranges]`` or ``[model.*]`` tables), a model config (TOML with ``[robot]``, ``[contact]``, ...
tables, :mod:`tailwalker.model.config`), a run folder (the config its checkpoint was started with and
its best genome, :func:`best_of_run`) or a genome file (its genes and the run config it records, if any: an evolution's
``best.json``, a study's ``genome.json``). A run's record is read through :mod:`.records`, which
upgrades it to today's form, so every command sees an old run as a new one.
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

from tailwalker.controller.genome import check_genome, load_genome
from tailwalker.model.config import model_tables, read_toml
from tailwalker.model.parameters import ModelParameters, iter_fields, with_tables

from . import checkpoint as ckpt
from .config import RUN_TABLES, EvolutionConfig, from_mapping
from .evolution import config_of_run
from .records import config_of_genome_file

#: what :func:`load` read
DEFAULTS, RUN_CONFIG, MODEL_CONFIG, RUN, GENOME = "defaults", "run config", "model config", "run", "genome file"


@dataclass(frozen=True)
class Loaded:
    """What one file sets: the run config (None for a model config, or a genome file that records
    none), the model a model config's reader takes from it, and a genome file's genes (a run's best
    genome is :func:`best_of_run`)."""

    kind: str
    path: Path | None
    config: EvolutionConfig | None
    model: ModelParameters
    genes: tuple[float, ...] | None = None

    @property
    def configures_run(self) -> bool:
        """Whether the file sets how a run scores genomes (not only a model): an evolution config with
        ``[evolution]``, ``[trial]`` or ``[ranges]``, a run, a genome file that records its config."""
        return self.kind in (RUN_CONFIG, RUN) or (self.kind == GENOME and self.config is not None)

    def run_config(self) -> EvolutionConfig:
        """:attr:`config`, or an error naming the file when it gives none."""
        if self.config is None:
            raise ValueError(f"{self.path} is a {self.kind} that sets no evolution config: expected a TOML with "
                             f"{', '.join(f'[{t}]' for t in RUN_TABLES)} and [model.*] tables, a run folder or a "
                             "run's best.json")
        return self.config


def load(path: Path | str | None) -> Loaded:
    """The settings a TOML file, a run folder or a genome file gives (None: the defaults)."""
    if path is None:
        return Loaded(DEFAULTS, None, from_mapping({}), ModelParameters())
    path = Path(path)
    if path.is_dir():
        return _run(path)
    if path.suffix == ".toml":
        return _toml(path)
    genes = load_genome(path)
    config = config_of_genome_file(path)
    return Loaded(GENOME, path, config, config.model if config else ModelParameters(), genes)


def load_run_config(path: Path | str | None) -> EvolutionConfig:
    """The evolution config a TOML file, a run folder or a run's genome file gives (None: the paper's
    defaults); a model config or a genome file without one is an error naming it."""
    return load(path).run_config()


def _toml(path: Path) -> Loaded:
    """A TOML config, parsed once: a run config when it has a run table; else a model config, whose
    ``[model.*]`` tables (or top-level ``[robot]``, ``[contact]``, ...) set the model on the plain
    defaults, and which gives an evolution config too when it has no top-level model tables."""
    data = read_toml(path)
    model = with_tables(ModelParameters(), model_tables(data))
    if set(RUN_TABLES) & set(data):
        return Loaded(RUN_CONFIG, path, from_mapping(data, base=path.parent), model)
    top_level_model = set(data) & {name for name, _, _ in iter_fields(model)}
    return Loaded(MODEL_CONFIG, path, None if top_level_model else from_mapping(data, base=path.parent), model)


def _run(run: Path) -> Loaded:
    """A run folder: the config its checkpoint was started with."""
    config = config_of_run(run)
    return Loaded(RUN, run, config, config.model)


def best_of_run(run: Path) -> tuple[float, ...]:
    """The best genome of an evolution run: its ``best.json``, or the best so far in its checkpoint when
    unfinished."""
    best = run / "best.json"
    if best.is_file():
        return load_genome(best)
    cp = run / ckpt.CHECKPOINT
    if not cp.is_file():
        raise FileNotFoundError(f"{run} holds neither best.json nor checkpoint.json: is it an evolution run?")
    data = json.loads(cp.read_text())
    if data.get("generation", 0) < 0:
        raise ValueError(f"{run}: generation 0 is not evaluated yet, so the run has no best genome "
                         f"(continue it with: tailwalker evolve --resume {run})")
    i = max(range(len(data["fitness"])), key=lambda k: data["fitness"][k])
    return check_genome(data["population"][i])
