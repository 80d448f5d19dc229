"""An evolution's progress on the console: whole lines (the header, one per generation) and, within
a generation, how many of its trials are done and how long the rest will take.

On a terminal the trials show as a bar redrawn in place; in a log (the stream is not a terminal)
as plain lines, one each time another quarter of the generation is done, so a log stays short
and readable with ``tail``.
"""
from __future__ import annotations

import math
import sys
import time
from dataclasses import dataclass, field
from typing import TextIO

BAR_WIDTH = 24
QUARTERS = (0.25, 0.5, 0.75)


def minutes(seconds: float) -> str:
    """``about 2.5 min left``, ``about 40 s left`` (under 1.5 min), or ``time left not known yet``."""
    if not math.isfinite(seconds):
        return "time left not known yet"
    return f"about {seconds:.0f} s left" if seconds < 90 else f"about {seconds / 60:.1f} min left"


@dataclass
class ConsoleProgress:
    """Progress of one evolution on ``stream`` (standard error by default)."""

    stream: TextIO = field(default_factory=lambda: sys.stderr)
    bar: bool | None = None          #: redraw a bar in place; None: when the stream is a terminal
    _started: float = 0.0
    _shown: int = 0                  #: in a log: the quarters of this generation already reported
    _open: bool = False              #: a bar is on the current line

    def __post_init__(self) -> None:
        if self.bar is None:
            self.bar = bool(getattr(self.stream, "isatty", lambda: False)())

    def line(self, text: str) -> None:
        """A whole line (it replaces the bar, if one is drawn)."""
        if self._open:
            self.stream.write("\r\033[K")
            self._open = False
        self.stream.write(text + "\n")
        self.stream.flush()

    def trials(self, generation: int, done: int, total: int) -> None:
        """``done`` of the generation's ``total`` trials are finished (0 when it starts)."""
        now = time.perf_counter()
        if done == 0:
            self._started, self._shown = now, 0
            if self.bar:
                self._draw(generation, 0, total, math.nan)
            return
        elapsed = now - self._started
        left = elapsed / done * (total - done)
        if self.bar:
            self._draw(generation, done, total, left)
        elif done < total:
            quarter = sum(done >= q * total for q in QUARTERS)
            if quarter > self._shown:
                self._shown = quarter
                self.line(f"  generation {generation}: {done}/{total} trials done, {minutes(left)} in this generation")

    def _draw(self, generation: int, done: int, total: int, left: float) -> None:
        filled = int(BAR_WIDTH * done / total) if total else BAR_WIDTH
        bar = "#" * filled + "-" * (BAR_WIDTH - filled)
        self.stream.write(f"\r\033[K  generation {generation} [{bar}] {done}/{total} trials, {minutes(left)}")
        self.stream.flush()
        self._open = True
