"""Run records read in today's form: the one place that knows the forms a run's record ever had.

Every record a run writes holds its config as :meth:`~.config.EvolutionConfig.to_dict` gives it
(``checkpoint.json``'s ``config``, ``config.json``, ``best.json``'s ``config``, and the study
records that embed one: a slope reader's ``genome.json``, ``fast-neurons.json``): every key of every
table, and ``record_version``, the form's number. :func:`upgrade` brings a config of any earlier
form to today's, one step per version (:data:`UPGRADES`, each step's docstring says what changed),
and :func:`config_of_record` loads it; a config without ``record_version`` is of version 0. A
run's digest hashes the upgraded config, so a run resumed with the config it was started with
continues, whichever form its checkpoint holds.

A new form (a key added to a table, a default that changes what an absent key meant) is a new
:data:`~.config.RECORD_VERSION` and a new step here; the dataclasses and ``to_dict`` only ever
describe today's form.
"""
from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Any, Callable, Mapping

from .config import CONFIG_TABLES, RECORD_VERSION, VERSION_KEY, EvolutionConfig, from_mapping

#: what a version-0 record left out while it held it: the value every record that lacks the key
#: was made with (the robot before its calibration, the paper's GA, one scenario, the first readings)
V0_LEFT_OUT: dict[str, Any] = {
    "evolution": {"algorithm": "ga", "sigma0": 0.3, "cma_start": "draw", "confirm": "end", "initial_ranges": {},
                  "search_ranges": {}},
    "trial": {"extra_scenarios": [], "slope_unit": "rad", "tau_map": "linear", "aggregate": "mean"},
    "model": {"robot": {"h_t": 0.510, "foot_offset": 0.0, "torso_to_h_t": False},
              "actuator": {"ankle_reference": "foot", "ankle_split": "each", "ankle_zero": 0.0},
              "solver": {"engine": "exudyn"}},
}


def _fill(record: dict[str, Any], values: Mapping[str, Any]) -> None:
    """Give ``record`` each of ``values``' keys it lacks, table by table (the model's group by group;
    a value that is itself a table, such as a scenario's, is set whole)."""
    for table, keys in values.items():
        held = record.setdefault(table, {})
        for key, value in keys.items():
            if table == "model":
                for name, v in value.items():
                    held.setdefault(key, {}).setdefault(name, copy.deepcopy(v))
            else:
                held.setdefault(key, copy.deepcopy(value))


def _v0_to_v1(record: dict[str, Any]) -> dict[str, Any]:
    """Version 1 writes every key, and ``record_version``. Version 0 left a key out while it held
    the value it had before the key existed (:data:`V0_LEFT_OUT`): [evolution] ``algorithm`` and
    ``sigma0`` for the paper's GA (sigma0 does not apply to it), ``cma_start`` "draw", ``confirm``
    "end", empty
    ``initial_ranges`` and ``search_ranges``; [trial] no ``extra_scenarios``, ``slope_unit`` "rad",
    ``tau_map`` "linear", ``aggregate`` "mean"; the robot's ``h_t`` 0.510 m, ``foot_offset`` 0 and
    ``torso_to_h_t`` false, the ankle read from the foot (``ankle_reference`` "foot",
    ``ankle_split`` "each") with its zero square to the foot (``ankle_zero`` 0), the Exudyn engine.
    Those come back with those values; any other key a version-0 record lacks did not exist when
    it was written and takes the value a new config gives it, which is what it did then."""
    _fill(record, V0_LEFT_OUT)
    _fill(record, {k: v for k, v in EvolutionConfig().to_dict().items() if k != VERSION_KEY})
    return record


def _v1_to_v2(record: dict[str, Any]) -> dict[str, Any]:
    """Version 2 adds [trial] ``timing_jitter``, how far each generation moves the training
    profiles' slope changes (evolve/jitter.py). Every run of version 1 scored every generation on its
    profiles as given, which is a jitter of 0: the record gets ``timing_jitter = 0.0`` and replays,
    resumes and reuses its scores as it did."""
    _fill(record, {"trial": {"timing_jitter": 0.0}})
    return record


def _v2_to_v3(record: dict[str, Any]) -> dict[str, Any]:
    """Version 3 adds [evolution] ``validation``, the profiles a run's confirmed walkers are validated
    on before one is reported (evolve/validation_set.py). Every run of version 2 reported the walker
    Exudyn scores highest, which is an empty validation: the record gets ``validation = {}`` and
    replays, resumes and reuses its scores as it did."""
    _fill(record, {"evolution": {"validation": {}}})
    return record


def _v3_to_v4(record: dict[str, Any]) -> dict[str, Any]:
    """Version 4 adds [evolution] ``tell``, what a run confirmed each generation tells its optimizer.
    Every run of version 3 told it the fast engine's fitness alone: the record gets ``tell =
    "fast"`` and replays, resumes and reuses its scores as it did."""
    _fill(record, {"evolution": {"tell": "fast"}})
    return record


def _v4_to_v5(record: dict[str, Any]) -> dict[str, Any]:
    """Version 5 adds [trial] ``timing_draws``, how many draws of the moved training profiles each
    generation scores every genome on. Every run of version 4 scored one draw (or the profiles as
    given, without a jitter): the record gets ``timing_draws = 1`` and replays, resumes and reuses
    its scores as it did."""
    _fill(record, {"trial": {"timing_draws": 1}})
    return record


def _v5_to_v6(record: dict[str, Any]) -> dict[str, Any]:
    """Version 6 adds [evolution] ``first_stage``, the config of a run evolved first whose reported
    genome CMA-ES starts at (``cma_start = "first-stage"``). No run of version 5 had one: the record
    gets ``first_stage = {}`` and replays, resumes and reuses its scores as it did."""
    _fill(record, {"evolution": {"first_stage": {}}})
    return record


def _v6_to_v7(record: dict[str, Any]) -> dict[str, Any]:
    """Version 7 adds [evolution] ``confirm_best``, how many of each generation's best genomes a run
    confirmed each generation scores in Exudyn. Every run of version 6 scored the generation's best
    alone (beside the fast engine's walkers): the record gets ``confirm_best = 1`` and replays,
    resumes and reuses its scores as it did."""
    _fill(record, {"evolution": {"confirm_best": 1}})
    return record


def _v7_to_v8(record: dict[str, Any]) -> dict[str, Any]:
    """Version 8 adds [evolution] ``restarts``, how many independent searches one seed's run is
    (evolve/restarts.py). Every run of version 7 was one search: the record gets ``restarts = 1``
    and replays, resumes and reuses its scores as it did; a version-7 run folder is, to the bit, a
    search of a run with restarts, and can be copied in as one."""
    _fill(record, {"evolution": {"restarts": 1}})
    return record


def _v8_to_v9(record: dict[str, Any]) -> dict[str, Any]:
    """Version 9 adds [evolution] ``validation_tie``, how a validated run breaks a tie among the
    walkers that walk the most validation profiles. Every run of version 8 broke it by the higher
    Exudyn score on the training profiles: the record gets ``validation_tie = "exudyn-fitness"`` and
    replays, resumes and chooses as it did."""
    _fill(record, {"evolution": {"validation_tie": "exudyn-fitness"}})
    return record


def _v9_to_v10(record: dict[str, Any]) -> dict[str, Any]:
    """Version 10 adds [trial] ``model_jitter``, the robot's parameters drawn around the nominal ones
    for each draw of each generation. Every run of version 9 scored every draw on the nominal robot,
    which is an empty table: the record gets ``model_jitter = {}`` and replays, resumes and reuses
    its scores as it did."""
    _fill(record, {"trial": {"model_jitter": {}}})
    return record


def _v10_to_v11(record: dict[str, Any]) -> dict[str, Any]:
    """Version 11 adds [trial] ``speed_cap``, the speed up to which each profile's distance counts in
    the fitness. Every run of version 10 counted each distance whole, which is a cap of 0 (none):
    the record gets ``speed_cap = 0.0`` and replays, resumes and reuses its scores as it did."""
    _fill(record, {"trial": {"speed_cap": 0.0}})
    return record


def _v11_to_v12(record: dict[str, Any]) -> dict[str, Any]:
    """Version 12 adds [trial] ``network_settle``, how long the network runs on the starting slope
    before a trial's t = 0. Every run of version 11 started its network at y = 0, which is a settling
    time of 0: the record gets ``network_settle = 0.0`` and replays, resumes and reuses its scores as
    it did."""
    _fill(record, {"trial": {"network_settle": 0.0}})
    return record


#: ``UPGRADES[v]`` brings a config of version ``v`` to version ``v + 1``: one step per version
UPGRADES: tuple[Callable[[dict[str, Any]], dict[str, Any]], ...] = (
    _v0_to_v1, _v1_to_v2, _v2_to_v3, _v3_to_v4, _v4_to_v5, _v5_to_v6, _v6_to_v7, _v7_to_v8, _v8_to_v9, _v9_to_v10,
    _v10_to_v11, _v11_to_v12)


def version_of(record: Mapping[str, Any]) -> int:
    """The form a recorded config is in: its ``record_version``, 0 when it has none; a version that
    is not a whole number from 0 to :data:`~.config.RECORD_VERSION` is an error naming it."""
    version = record.get(VERSION_KEY, 0)
    if isinstance(version, bool) or not isinstance(version, int) or not 0 <= version <= RECORD_VERSION:
        raise ValueError(f"{VERSION_KEY} = {version!r}: expected a whole number from 0 to {RECORD_VERSION} "
                         f"(a record of a newer tailwalker needs that version to be read)")
    return version


def upgrade(record: Any) -> dict[str, Any]:
    """A recorded config (of any version) in today's form, a new dict: each step from its version
    on, then checked to hold every key of today's (a key it lacks is named)."""
    if not isinstance(record, Mapping):
        raise ValueError(f"a run's config: expected an object of tables ({', '.join(CONFIG_TABLES)}), "
                         f"got {type(record).__name__}")
    version = version_of(record)
    out = json.loads(json.dumps(dict(record)))  # a deep copy, as JSON would give it back
    for table in CONFIG_TABLES:
        if not isinstance(out.get(table, {}), dict):
            raise ValueError(f"a run's config: [{table}] = {out[table]!r}: expected a table")
    for step in UPGRADES[version:]:
        out = step(out)
    out[VERSION_KEY] = RECORD_VERSION
    missing = _missing(EvolutionConfig().to_dict(), out)
    if missing:
        raise ValueError(f"a run's config of {VERSION_KEY} {version} lacks {', '.join(missing)}: "
                         f"expected every key a record of that version holds")
    return out


def _missing(full: Mapping[str, Any], record: Mapping[str, Any], prefix: str = "") -> list[str]:
    """The dotted keys of today's form ``full`` that ``record`` lacks (tables and the model's groups
    are followed; a value that is a table, such as a scenario, counts as one key)."""
    out = []
    for key, value in full.items():
        if key not in record:
            out.append(prefix + key)
        elif isinstance(value, dict) and prefix in ("", "model.") and isinstance(record[key], dict):
            out += _missing(value, record[key], f"{prefix}{key}.")
    return out


def config_of_record(record: Any) -> EvolutionConfig:
    """The config a run recorded, upgraded to today's form and validated as a config file is."""
    full = upgrade(record)
    del full[VERSION_KEY]
    return from_mapping(full)


def config_of_genome_file(path: Path) -> EvolutionConfig | None:
    """The run config a genome file records under ``"config"`` (an evolution's ``best.json``, a
    study's genome file), or None when it records none; a malformed one raises naming the file.
    Call after :func:`~tailwalker.controller.genome.load_genome` has checked that the file is a
    JSON object."""
    data = json.loads(Path(path).read_text(encoding="utf-8"))
    if "config" not in data:
        return None
    if not isinstance(data["config"], dict):
        raise ValueError(f"genome file {str(path)!r}: \"config\" must be an object (a run's config), "
                         f"not {type(data['config']).__name__}")
    try:
        return config_of_record(data["config"])
    except ValueError as exc:
        raise ValueError(f"genome file {str(path)!r}: config: {exc}") from None


def checkpoint_record(data: Any) -> dict[str, Any]:
    """A checkpoint's fields in today's form: its config upgraded (:func:`upgrade`) and every
    history row with ``elapsed_s`` (None where the run's wall time is not known: a version-0
    checkpoint's rows may lack it)."""
    if not isinstance(data, dict) or not isinstance(data.get("config"), dict):
        raise ValueError(f"expected an object with the run's \"config\", got {type(data).__name__}")
    out = dict(data, config=upgrade(data["config"]))
    out["history"] = [dict({"elapsed_s": None}, **row) for row in data.get("history", [])]
    return out
