"""Scores another run already holds: a run takes them instead of simulating those trials again.

A genome's score is a pure function of the genome and of the run's ``[trial]``, ``[ranges]`` and
``[model]`` tables (one seed, one result: serial, parallel or resumed, tests/test_evolution.py), so
the score a run recorded for a genome is, to the bit, what a new trial of it would give. A run
records every genome that did not walk all of its scenarios, with its score, in ``failures.jsonl``.
A run with the same trials (``--reuse-scores RUN``; its ``[evolution]`` table may differ) takes
those scores from it and simulates only the genomes the record lacks. Each recorded score is
kept with the profiles it was scored on: those of its generation, which a run with a
``timing_jitter`` moves by a draw of its seed and generation (evolve/jitter.py). A score is taken only
for a genome scored on those same profiles, with the same settings. Repeating a finished run's
search (the same seed) with another ``evolution.confirm`` or ``confirm_best``, which change which
genome is reported and never the search, then gives its generations to the bit
(tests/test_reuse.py; jittered, tests/test_jitter.py) at the cost of its walkers alone. Scoring in another engine
or on other scenarios (the confirmation in Exudyn, another seed's draws) is never taken from the
record.
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any, Callable, Sequence

from tailwalker.model.scenarios import Scenario

from .checkpoint import differences
from .config import EvolutionConfig
from .records import config_of_record
from .evaluate import Done, Each, Evaluator, Lost, Score, Scoring

FAILURES = "failures.jsonl"
#: the config tables a genome's score depends on (the ``[evolution]`` table only chooses the genomes)
SCORE_TABLES = ("trial", "ranges", "model")


def scoring_config(cfg: EvolutionConfig) -> dict[str, Any]:
    """The tables of the run's recorded config that a genome's score depends on."""
    data = cfg.to_dict()
    return {table: data[table] for table in SCORE_TABLES}


#: a recorded score's key: the genome's genes and the profiles and aggregate it was scored on
Key = tuple[tuple[float, ...], str]


def recorded_scores(run: Path, cfg: EvolutionConfig) -> dict[Key, Score]:
    """(genes, profiles) -> score of every genome ``run`` recorded (its failures.jsonl), each with the
    profiles of its generation in that run (:func:`scoring_key`), after checking that its trials are
    ``cfg``'s; a run folder without a record, or with other trials, is an error naming what differs."""
    run = Path(run)
    config, record = run / "config.json", run / FAILURES
    for path in (config, record):
        if not path.is_file():
            raise FileNotFoundError(f"--reuse-scores {run}: no {path.name} there (is it an evolution run folder?)")
    theirs = config_of_record(json.loads(config.read_text()))
    changed = differences(scoring_config(theirs), scoring_config(cfg))
    if changed:
        raise ValueError(f"--reuse-scores {run}: that run's trials differ from this one's "
                         f"({'; '.join(changed[:6])}), so its scores are not this run's")
    profiles: dict[int | None, str] = {}
    known: dict[Key, Score] = {}
    for n, line in enumerate(record.read_text().splitlines(), 1):
        if not line.strip():
            continue
        try:
            row = json.loads(line)
            generation = row.get("generation")
            if generation is not None and (isinstance(generation, bool) or not isinstance(generation, int)):
                raise ValueError(f"generation {generation!r} is not a whole number")
            if generation not in profiles:
                profiles[generation] = scoring_key(theirs.scoring(generation))
            genes = tuple(float(g) for g in row["genes"])
            known[(genes, profiles[generation])] = Score(float(row["fitness"]), str(row["status"]),
                                                         str(row.get("message", "")))
        except (json.JSONDecodeError, KeyError, TypeError, ValueError) as exc:
            raise ValueError(f"{record} line {n}: not a recorded score ({exc})") from None
    return known


class ReusingEvaluator:
    """Scores ``cfg``'s genomes from a record where it holds them scored on the same profiles with
    ``cfg``'s settings, and by ``inner`` otherwise; any other scoring (another engine, other
    scenarios) goes to ``inner`` whole."""

    def __init__(self, inner: Evaluator, known: dict[Key, Score], cfg: EvolutionConfig) -> None:
        self.inner, self.known = inner, known
        self.settings = cfg.settings
        self.reused = 0
        self.description = f"{inner.description}, with {len(known)} recorded scores to reuse"

    def evaluate(self, genomes: Sequence[Sequence[float]], scenario: Scenario | Sequence[Scenario] | Scoring,
                 settings: Any, done: Done | None = None) -> list[Score]:
        """The recorded score of each genome the record holds on these profiles; the rest scored by
        ``inner``."""
        if not isinstance(scenario, Scoring) or settings != self.settings:
            return self.inner.evaluate(genomes, scenario, settings, done)
        profiles = scoring_key(scenario)
        keys = [(tuple(float(g) for g in genes), profiles) for genes in genomes]
        todo = [i for i, k in enumerate(keys) if k not in self.known]
        found = {i: self.known[k] for i, k in enumerate(keys) if k in self.known}
        self.reused += len(found)
        step = (lambda n: done(len(found) + n)) if done is not None else None
        fresh = self.inner.evaluate([genomes[i] for i in todo], scenario, settings, step) if todo else []
        found.update(zip(todo, fresh))
        if done is not None and not todo:
            done(len(found))
        return [found[i] for i in range(len(genomes))]

    def map(self, function: Callable[..., Any], tasks: Sequence[tuple], each: Each | None = None,
            lost: Lost | None = None) -> list[Any]:
        """Any other work: ``inner``'s (there is no record of it)."""
        return self.inner.map(function, tasks, each, lost)

    def close(self) -> None:
        """Release ``inner``'s workers."""
        self.inner.close()


def scoring_key(scoring: Scoring) -> str:
    """The profiles (each as it describes itself, moved or not), the robots they ran on if drawn, and
    the aggregate (with its speed cap, if one is set) a score is for."""
    robots = {"robots": list(scoring.models)} if scoring.models else {}
    cap = {"speed_cap": scoring.speed_cap} if scoring.speed_cap > 0 else {}
    return json.dumps({"aggregate": scoring.aggregate, "profiles": [s.describe() for s in scoring.scenarios],
                       **robots, **cap}, sort_keys=True, default=str)


def add_reuse_option(p: argparse.ArgumentParser) -> None:
    """``--reuse-scores RUN``, for the commands that evolve."""
    p.add_argument("--reuse-scores", type=Path, metavar="RUN",
                   help="a run with the same trials (the same [trial], [ranges] and [model] tables): the "
                        "scores it recorded (failures.jsonl) are taken instead of simulating those genomes "
                        "again; repeating its search, only its walkers are simulated, with the same "
                        "generations to the bit")


def reusing(evaluator: Evaluator, run: Path | None, cfg: EvolutionConfig) -> Evaluator:
    """``evaluator``, or with ``run`` given, one that first takes the scores ``run`` recorded."""
    if run is None:
        return evaluator
    return ReusingEvaluator(evaluator, recorded_scores(run, cfg), cfg)
