"""The run folder's command log, ``commands.jsonl``: one line per command that worked on the run
(when it started, the command line, how long it ran and how it ended), for the report's provenance.

Kept apart from the checkpoint, so it changes nothing the run's results or its resume depend on.
"""
from __future__ import annotations

import json
import time
from contextlib import contextmanager
from datetime import datetime, timezone
from pathlib import Path
from typing import Any, Iterator

LOG = "commands.jsonl"
STARTED = "%Y-%m-%d %H:%M:%S UTC"  #: how an entry's start time is written


def read_log(run: Path) -> list[dict[str, Any]]:
    """Every entry of ``run/commands.jsonl`` (none when there is no log; a damaged line is skipped)."""
    path = Path(run) / LOG
    entries = []
    if path.is_file():
        for line in path.read_text().splitlines():
            try:
                entries.append(json.loads(line))
            except json.JSONDecodeError:
                continue
    return entries


@contextmanager
def logged(run: Path, command: str) -> Iterator[dict[str, str]]:
    """Run the body and append its entry to the log: ``finished``, ``interrupted`` or ``failed``.
    Bad input (ValueError, FileNotFoundError: refused before any work) leaves no entry.

    The entry is written when the command ends, so what the body writes meanwhile (the report of
    ``reproduce``) cannot read it from the log: the body gets the entry so far, ``started`` and
    ``command``, to pass on."""
    started, t0 = datetime.now(timezone.utc), time.perf_counter()
    ended: str | None = "failed"
    try:
        yield {"started": started.strftime(STARTED), "command": command}
        ended = "finished"
    except KeyboardInterrupt:
        ended = "interrupted"
        raise
    except (ValueError, FileNotFoundError):
        ended = None
        raise
    finally:
        if ended is not None and Path(run).is_dir():
            entry = {"started": started.strftime(STARTED), "command": command,
                     "seconds": round(time.perf_counter() - t0, 1), "ended": ended}
            with open(Path(run) / LOG, "a") as fh:
                fh.write(json.dumps(entry) + "\n")
