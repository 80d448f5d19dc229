"""Scoring genomes in parallel: any ``concurrent.futures``-style executor, or Dask.

:func:`score` is the unit of work sent to workers: a pure function of (genes, scenario or
scenarios, settings) that never raises; a trial that fails for any reason scores 0 with status
``error`` and its message.
:class:`PoolEvaluator` runs a list of genomes on a local process pool (spawned workers, each keeping
one FMU instance) and, should a worker die, starts a new pool and runs the lost trials again.
:class:`DaskEvaluator` does the same on a Dask cluster (``dask.distributed``, the ``dask`` extra),
with Dask's retries for lost workers. Results come back in input order, so the GA's outcome does not
depend on which worker ran what; ``done(n)``, if given, is told each time another genome is scored
(``n`` so far), for progress reports. Each evaluator's ``map`` runs any other picklable unit of work
the same way (the validation's trials, evolve/validation.py), telling ``each(i, result)`` as task
``i`` ends so that its caller can write results as they come.
"""
from __future__ import annotations

import concurrent.futures as cf
import itertools
import math
import traceback
from dataclasses import dataclass, replace
from typing import Any, Callable, Protocol, Sequence

from tailwalker.model.status import ERROR, OK

from tailwalker.model.scenarios import Scenario
from tailwalker.trial.trial import TrialSettings, run_trial
from tailwalker.trial.processes import worker_pool


@dataclass(frozen=True)
class Score:
    """A genome's score: the fitness the GA ranks by, how the trial ended and why."""

    fitness: float
    status: str        #: ok, fell, solver-failed, or error (the trial itself raised)
    message: str = ""


#: how the distances of several scenarios make one fitness, in the words figures and claims use: their
#: mean (each profile weighs the same); their minimum (the worst profile is the fitness, so a fall on
#: one profile, which cuts its distance, cannot be outweighed by speed on the others); the mean with
#: every profile that did not end ok counted as 0 ("ok-mean"); or the mean of the shorter half of the
#: distances ("lower-half", the ceil(n/2) smallest of n: a fall weighs twice what it does in the
#: mean and speed on the profiles walked best counts not at all, while a genome that walks longer
#: before its falls still scores higher, which the minimum and ok-mean give no credit for)
AGGREGATE_WORDS: dict[str, str] = {"mean": "mean", "min": "smallest", "ok-mean": "mean (a fall counted 0)",
                                   "lower-half": "lower-half mean"}
AGGREGATES: tuple[str, ...] = tuple(AGGREGATE_WORDS)


def check_speed_cap(cap: Any) -> None:
    """``[trial] speed_cap`` is a finite speed of 0 (no cap) or more [m/s]; else an error naming it."""
    if isinstance(cap, bool) or not isinstance(cap, (int, float)) or not math.isfinite(cap) or cap < 0:
        raise ValueError(f"trial.speed_cap = {cap!r}: expected a speed of 0 (no cap) or more [m/s]")


def aggregate_words(aggregate: str, speed_cap: float = 0.0) -> str:
    """How a fitness aggregates, in the words figures and claims use; with the speed cap if one is set."""
    words = AGGREGATE_WORDS[aggregate]
    return f"{words} (each distance up to {speed_cap:g} m/s x its duration)" if speed_cap > 0 else words


@dataclass(frozen=True)
class Scoring:
    """What a genome is scored on: the scenarios and how their distances aggregate (:data:`AGGREGATES`)."""

    scenarios: tuple[Scenario, ...]
    aggregate: str = "mean"
    #: the robot each scenario runs on, as changes of the trial settings' model (``{group: {name:
    #: value}}``, evolve/model_jitter.py), one per scenario; empty: every scenario on the settings' own
    models: tuple[dict, ...] = ()
    #: each scenario's distance counts up to this speed times its duration [m/s]; 0: no cap. A walker
    #: faster than the cap gains nothing by its speed, so a fall is not outweighed by speed elsewhere
    speed_cap: float = 0.0

    def __post_init__(self) -> None:
        if self.aggregate not in AGGREGATES:
            raise ValueError(f"trial.aggregate = {self.aggregate!r}: expected one of {', '.join(AGGREGATES)}")
        check_speed_cap(self.speed_cap)
        if self.models and len(self.models) != len(self.scenarios):
            raise ValueError(f"{len(self.models)} robots for {len(self.scenarios)} scenarios: expected one per scenario")

    def settings_for(self, i: int, settings: TrialSettings) -> TrialSettings:
        """How scenario ``i`` runs: ``settings``, on its robot if the scoring gives one."""
        if not self.models or not self.models[i]:
            return settings
        return replace(settings, model=settings.model.replace(**self.models[i]))

    def fitness(self, scores: Sequence[Score]) -> float:
        """The aggregate of the scenarios' scores (one per scenario, in order, when a speed cap is set)."""
        if self.speed_cap > 0:
            if len(scores) != len(self.scenarios):
                raise ValueError(f"{len(scores)} scores for {len(self.scenarios)} scenarios: a speed cap needs one per scenario")
            scores = [replace(sc, fitness=min(sc.fitness, self.speed_cap * s.duration))
                      for sc, s in zip(scores, self.scenarios)]
        if self.aggregate == "min":
            return min(sc.fitness for sc in scores)
        if self.aggregate == "ok-mean":
            return sum(sc.fitness if sc.status == OK else 0.0 for sc in scores) / len(scores)
        if self.aggregate == "lower-half":
            shorter = sorted(sc.fitness for sc in scores)[:(len(scores) + 1) // 2]
            return sum(shorter) / len(shorter)
        return sum(sc.fitness for sc in scores) / len(scores)


def score(genes: Sequence[float], scenario: Scenario | Sequence[Scenario] | Scoring, settings: TrialSettings) -> Score:
    """A genome's fitness on one scenario, or the aggregate over several (the mean, unless a
    :class:`Scoring` says otherwise); never raises.

    Over several scenarios the status is ``ok`` only if every trial was, else that of the first
    trial that was not (its message names the scenario)."""
    scoring = scenario if isinstance(scenario, Scoring) else Scoring(
        (scenario,) if isinstance(scenario, Scenario) else tuple(scenario))
    scenarios = scoring.scenarios
    scores = [_score_one(genes, s, scoring.settings_for(i, settings)) for i, s in enumerate(scenarios)]
    if len(scores) == 1:
        return scores[0]
    bad = [(s, sc) for s, sc in zip(scenarios, scores) if sc.status != OK]
    status, message = (bad[0][1].status, f"{bad[0][0].name}: {bad[0][1].message}") if bad else (OK, "")
    return Score(scoring.fitness(scores), status, message)


def _score_one(genes: Sequence[float], scenario: Scenario, settings: TrialSettings) -> Score:
    try:
        r = run_trial(genes, scenario, settings, keep_series=False)
        return Score(r.fitness, r.status, r.message)
    except Exception as exc:  # a failed trial is scored 0 and logged, the run goes on
        last = traceback.format_exception_only(type(exc), exc)[-1].strip()
        return Score(0.0, ERROR, last)


#: told the number of genomes scored so far, after each one
Done = Callable[[int], None]
#: told a task's index and its result as it ends (:meth:`Evaluator.map`)
Each = Callable[[int, Any], None]
#: a unit of work for :meth:`Evaluator.map`: a picklable module-level function, called as ``function(*task)``
Task = tuple
#: the result of task ``i`` when the workers that ran it died (:meth:`Evaluator.map`)
Lost = Callable[[int], Any]


def _ignore_each(i: int, result: Any) -> None:
    pass


def _counting(done: Done | None) -> Each:
    """An ``each`` that tells ``done`` how many tasks have ended so far."""
    if done is None:
        return _ignore_each
    count = itertools.count(1)
    return lambda i, result: done(next(count))


def _died(i: int) -> Score:
    return Score(0.0, ERROR, "worker died repeatedly while running this trial")


class Evaluator(Protocol):
    """What the evolution needs from a way of running trials: score genomes, say how, release the workers."""

    #: how the trials run, for the evolution's header, e.g. "2 worker processes"
    description: str

    def evaluate(self, genomes: Sequence[Sequence[float]], scenario: Scenario | Sequence[Scenario],
                 settings: TrialSettings, done: Done | None = None) -> list[Score]:
        """The scores of ``genomes`` in their order, calling ``done`` with the count scored after each."""

    def map(self, function: Callable[..., Any], tasks: Sequence[Task], each: Each | None = None,
            lost: Lost | None = None) -> list[Any]:
        """``function(*task)`` for each task, in the tasks' order, calling ``each(i, result)`` as task ``i``
        ends; ``function`` never raises (a failed trial is its result), but a worker can die: a task
        lost for good is ``lost(i)``, or without ``lost`` an error."""

    def close(self) -> None:
        """Release the workers."""


class SerialEvaluator:
    """In this process, one trial after another (1 worker)."""

    description = "1 process (serial)"

    def evaluate(self, genomes, scenario, settings, done: Done | None = None) -> list[Score]:
        """Score the genomes one after the other in this process."""
        return self.map(score, [(list(g), scenario, settings) for g in genomes], _counting(done))

    def map(self, function, tasks, each: Each | None = None, lost: Lost | None = None) -> list:
        """Run the tasks one after the other in this process (no worker to lose)."""
        each = each or _ignore_each
        results = []
        for i, task in enumerate(tasks):
            results.append(function(*task))
            each(i, results[-1])
        return results

    def close(self) -> None:
        """Nothing to release: no workers."""


class PoolEvaluator:
    """A local process pool with ``workers`` spawned processes."""

    def __init__(self, workers: int, max_restarts: int = 3, function=None) -> None:
        if workers < 1:
            raise ValueError(f"workers = {workers}: expected at least 1")
        self.workers = workers
        self.function = function or score  #: the unit of work (tests put a dying one here)
        self.max_restarts = max_restarts
        self._pool: cf.ProcessPoolExecutor | None = None

    @property
    def description(self) -> str:
        """How the trials run, for the evolution's header."""
        return f"{self.workers} worker processes"

    def _executor(self) -> cf.ProcessPoolExecutor:
        if self._pool is None:
            self._pool = worker_pool(self.workers)
        return self._pool

    def evaluate(self, genomes, scenario, settings, done: Done | None = None) -> list[Score]:
        """Score the genomes on the process pool; what a dead worker lost runs again on a new pool."""
        return self.map(self.function, [(list(g), scenario, settings) for g in genomes], _counting(done), _died)

    def map(self, function, tasks, each: Each | None = None, lost: Lost | None = None) -> list:
        """Run the tasks on the process pool; what a dead worker lost runs again on a new pool, up to
        ``max_restarts`` times, after which a task's result is ``lost(i)`` (by default an error)."""
        each = each or _ignore_each
        results: dict[int, Any] = {}
        for attempt in range(self.max_restarts + 1):
            pending = [i for i in range(len(tasks)) if i not in results]
            if not pending:
                break
            pool = self._executor()
            futures = {pool.submit(function, *tasks[i]): i for i in pending}
            try:
                for fut in cf.as_completed(futures):
                    i = futures[fut]
                    results[i] = fut.result()
                    each(i, results[i])
            except cf.process.BrokenProcessPool:
                # a worker died (killed, out of memory): new pool, rerun what was lost
                self._pool.shutdown(wait=False, cancel_futures=True)
                self._pool = None
        for i in range(len(tasks)):
            if i not in results:
                if lost is None:
                    raise RuntimeError(f"task {i} of {len(tasks)}: its worker died {self.max_restarts + 1} times")
                results[i] = lost(i)
        return [results[i] for i in range(len(tasks))]

    def close(self) -> None:
        """Shut the process pool down."""
        if self._pool is not None:
            self._pool.shutdown()
            self._pool = None


class DaskEvaluator:
    """Trials on a Dask cluster: ``address`` of a running scheduler, or a local cluster of ``local`` workers."""

    def __init__(self, address: str | None = None, local: int | None = None, retries: int = 3) -> None:
        try:
            from dask.distributed import Client, LocalCluster
        except ImportError:
            raise ValueError("Dask is not installed: pip install 'tailwalker[dask]'") from None
        self._cluster = None
        if address:
            self.client = Client(address)
            self.description = f"the Dask scheduler at {address}"
        else:
            self.description = f"a local Dask cluster of {local or 1} workers"
            # the scheduler's HTTP server on a free port: on its default one (8787) a second cluster
            # on the machine warns that the port is taken
            self._cluster = LocalCluster(n_workers=local or 1, threads_per_worker=1, processes=True,
                                         dashboard_address=":0")
            self.client = Client(self._cluster)
        self.retries = retries

    def evaluate(self, genomes, scenario, settings, done: Done | None = None) -> list[Score]:
        """Score the genomes on the Dask cluster (each retried on a lost worker)."""
        return self.map(score, [(list(g), scenario, settings) for g in genomes], _counting(done), _died)

    def map(self, function, tasks, each: Each | None = None, lost: Lost | None = None) -> list:
        """Run the tasks on the Dask cluster, each retried on a lost worker ``retries`` times."""
        from dask.distributed import as_completed

        each = each or _ignore_each
        futures = [self.client.submit(function, *task, pure=False, retries=self.retries) for task in tasks]
        index = {f.key: i for i, f in enumerate(futures)}
        results: dict[int, Any] = {}
        for fut in as_completed(futures):
            i = index[fut.key]
            try:
                results[i] = fut.result()
            except Exception as exc:  # the task's workers died (KilledWorker): ``function`` itself never raises
                if lost is None:
                    raise RuntimeError(f"task {i} of {len(tasks)}: {type(exc).__name__}: {exc}") from exc
                results[i] = lost(i)
            each(i, results[i])
        return [results[i] for i in range(len(tasks))]

    def close(self) -> None:
        """Close the client, and the local cluster if this evaluator started one."""
        self.client.close()
        if self._cluster is not None:
            self._cluster.close()


def make_evaluator(workers: int = 1, dask: str | None = None, dask_local: int | None = None) -> Evaluator:
    """Serial for 1 worker, a process pool for more, Dask when asked."""
    if dask or dask_local:
        return DaskEvaluator(address=dask, local=dask_local)
    return SerialEvaluator() if workers == 1 else PoolEvaluator(workers)
