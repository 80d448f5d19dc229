"""Running a study's many independent simulations: in parallel, with progress, resumable.

A :class:`Job` is a key and a call of a top-level (picklable) function. :func:`run_jobs` runs the
jobs whose key is not yet in ``DIR/results.jsonl`` on a process pool (or serially for 1 worker),
appends each result as it arrives, and returns all results in job order. Each result records a
digest of its job's call (``inputs``: the function and its arguments, the genes and trial settings
among them), and a held result counts only for a job with the same digest. Rerunning a study on an
existing folder therefore redoes nothing that finished, and a folder whose controller or settings
changed (a run that reports another genome) runs again; an interrupted study loses only the jobs
that were running. The digest leaves out the function's code: a job function that starts returning a
new measure says so with :func:`measures`, so the rows held before run again.
"""
from __future__ import annotations

import argparse
import concurrent.futures as cf
import hashlib
import json
import sys
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

from tailwalker.model.status import ERROR
from tailwalker.trial.processes import worker_pool

RESULTS = "results.jsonl"


def rerun_hint(args: argparse.Namespace) -> str:
    """For commands that continue where they stopped when run again (``reproduce``, ``study``)."""
    return f"to continue, run the same command again ({args.command_line}): finished work is not redone"


@dataclass(frozen=True)
class Job:
    """One independent simulation of a study: its results key and the top-level function call that runs it."""

    key: str
    function: Callable[..., dict[str, Any]]
    kwargs: dict[str, Any] = field(default_factory=dict)


def measures(version: int) -> Callable[[Callable[..., dict[str, Any]]], Callable[..., dict[str, Any]]]:
    """Mark a job function with the version of what it returns, raised each time it starts returning
    a new measure: the version enters :func:`inputs`, so results held from an earlier version run
    again instead of lacking the new column. A function never marked keeps the digest it always had,
    so the study folders made with it stay current."""
    if not isinstance(version, int) or isinstance(version, bool) or version < 1:
        raise ValueError(f"measures version must be an integer from 1, got {version!r}")

    def mark(function: Callable[..., dict[str, Any]]) -> Callable[..., dict[str, Any]]:
        function.measures_version = version  # type: ignore[attr-defined]
        return function
    return mark


def inputs(job: Job) -> str:
    """A digest of the job's call: its function's name, its :func:`measures` version when it has one,
    and its arguments' reprs (dataclasses and floats repr exactly), so equal digests mean the same
    simulation measured the same way."""
    version = getattr(job.function, "measures_version", None)
    name = f"{job.function.__module__}.{job.function.__qualname__}" + (f"@{version}" if version else "")
    call = f"{name}({sorted(job.kwargs.items())!r})"
    return hashlib.sha256(call.encode()).hexdigest()[:16]


def _call(job: Job) -> dict[str, Any]:
    try:
        return {"key": job.key, "inputs": inputs(job), **job.function(**job.kwargs)}
    except Exception as exc:  # one broken job is a recorded result, not a crashed study
        return {"key": job.key, "inputs": inputs(job), "status": ERROR,
                "message": traceback.format_exception_only(type(exc), exc)[-1].strip()}


def load_results(out: Path) -> dict[str, dict[str, Any]]:
    """The results finished so far in ``out``, by key; a line cut short by an interruption is skipped, so
    its job runs again."""
    path = Path(out) / RESULTS
    done: dict[str, dict[str, Any]] = {}
    if path.is_file():
        for line in path.read_text().splitlines():
            if line.strip():
                try:
                    row = json.loads(line)
                except json.JSONDecodeError:
                    continue  # a line cut short by an interruption: that job runs again
                done[row["key"]] = row
    return done


def run_jobs(jobs: list[Job], out: Path, workers: int = 1, label: str = "study",
             progress: Callable[[str], None] | None = None,
             executor: cf.Executor | None = None) -> list[dict[str, Any]]:
    """Results of ``jobs`` in order, running only those not already in ``out/results.jsonl``; on
    ``executor`` when given (a Dask client's, say), else on a process pool of ``workers``."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    say = progress or (lambda s: print(s, file=sys.stderr, flush=True))
    held = load_results(out)
    done = {j.key: held[j.key] for j in jobs if j.key in held and held[j.key].get("inputs") == inputs(j)}
    todo = [j for j in jobs if j.key not in done]
    if len(jobs) - len(todo):
        say(f"{label}: {len(jobs) - len(todo)} of {len(jobs)} results already in {out / RESULTS}")
    start = time.perf_counter()
    with open(out / RESULTS, "a") as fh:
        def record(row: dict[str, Any], n: int) -> None:
            done[row["key"]] = row
            fh.write(json.dumps(row) + "\n")
            fh.flush()
            rate = n / (time.perf_counter() - start)
            say(f"{label}: {n}/{len(todo)} done ({row['key']}: {row.get('status', '?')}), "
                f"about {(len(todo) - n) / rate / 60:.1f} min left")

        def collect(pool: cf.Executor) -> None:
            futures = [pool.submit(_call, job) for job in todo]
            for n, fut in enumerate(cf.as_completed(futures), 1):
                record(fut.result(), n)

        if executor is not None and todo:
            collect(executor)
        elif workers <= 1 or len(todo) <= 1:
            for n, job in enumerate(todo, 1):
                record(_call(job), n)
        else:
            with worker_pool(workers) as pool:
                collect(pool)
    return [{k: v for k, v in done[j.key].items() if k != "inputs"} for j in jobs]  # the digest stays in the file
