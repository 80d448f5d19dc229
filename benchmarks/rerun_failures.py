"""Re-run every trial of a finished GA run that ended ``solver-failed``, with the current code.

Run: python benchmarks/rerun_failures.py RUN [RUN ...]

For each run folder (``tailwalker evolve`` output) it reads ``failures.jsonl`` and ``config.json``,
runs each solver-failed genome on the run's first scenario with the run's own settings, and prints
how the trial ends now, the fitness before and after, and the contact retries it needed
(docs/performance.md, "Refused steps: the contact retry", records an output). Not a test: it needs a run folder.
"""
from __future__ import annotations

import argparse
import collections
import json
from pathlib import Path

from tailwalker.evolve.records import config_of_record
from tailwalker.trial.trial import run_trial


def rerun(run: Path) -> collections.Counter:
    cfg = config_of_record(json.loads((run / "config.json").read_text()))
    settings, scenario = cfg.settings, cfg.scenario()
    rows = [json.loads(line) for line in (run / "failures.jsonl").read_text().splitlines() if line.strip()]
    count: collections.Counter = collections.Counter()
    for row in rows:
        if row["status"] != "solver-failed":
            continue
        trial = run_trial(row["genes"], scenario, settings, keep_series=False)
        count[trial.status] += 1
        print(f"{run.name} generation {row['generation']:2d}: {row['fitness']:.3f} m -> {trial.status} "
              f"{trial.fitness:.3f} m at {trial.summary['simulated_time_s']:.2f} s, "
              f"{trial.summary['solver']['contact_retries']} retries", flush=True)
    return count


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("runs", nargs="+", type=Path)
    for run in p.parse_args().runs:
        count = rerun(run)
        print(f"# {run.name}: {sum(count.values())} solver failures -> {dict(count)}")


if __name__ == "__main__":
    main()
