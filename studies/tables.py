"""The CSV tables the studies write beside their figures: one row per dict, columns in the rows' key order."""
from __future__ import annotations

import csv
from pathlib import Path
from typing import Any, Sequence


def write_rows(rows: Sequence[dict[str, Any]], path: Path) -> None:
    """Write ``rows`` with a header of the first row's keys (an empty table is only a file with no rows)."""
    with open(path, "w", newline="") as fh:
        if not rows:
            return
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
