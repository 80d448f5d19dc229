"""pyplot with the non-interactive Agg backend, and what every figure of the package shares.

The one module that chooses matplotlib's backend (Agg, so figures are written on machines without a
screen; tests/test_layout.py keeps it the only one): figure modules take ``plt`` from here. Also the
helpers every figure uses: the title wrapped to the figure's width, the legend outside the plot, the
slope axis, the axis of a slowly varying signal (never magnified into a large change, never with offset
tick labels), and writing the file.
"""
from __future__ import annotations

import textwrap
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

# no offset notation ("1e-5+6.998e-1" above the ticks): every tick label reads its own value
matplotlib.rcParams["axes.formatter.useoffset"] = False

__all__ = ["plt", "save", "finish", "slope_axis", "span_axis", "wrapped_title", "wrapped_ylabel", "legend_outside"]

DPI = 110  #: resolution of every figure file [dots per inch]


def save(fig, path: Path) -> None:
    """Write the figure to ``path`` and close it (pyplot keeps every open figure in memory)."""
    fig.savefig(path, dpi=DPI)
    plt.close(fig)


def finish(fig, path: Path, title: str, source: str = "") -> None:
    """Title (wrapped, with its ``source`` such as ``paper Fig. 14``), tight layout, and :func:`save`."""
    wrapped_title(fig, title, source=source)
    fig.tight_layout()
    save(fig, path)


def slope_axis(ax, slopes_deg: np.ndarray, margin: float = 1.0) -> None:
    """A slope axis [deg]: the profile's range plus ``margin`` on each side with whole-degree ticks,
    so a constant slope is a line inside the plot, not an axis autoscaled around one value."""
    lo, hi = (float(np.min(slopes_deg)), float(np.max(slopes_deg))) if np.size(slopes_deg) else (0.0, 0.0)
    ax.set_ylim(lo - margin, hi + margin)
    ax.yaxis.get_major_locator().set_params(integer=True)
    ax.set_ylabel("slope [deg]")


def span_axis(ax, values, span: tuple[float, float] | None = None, least: float | None = None,
              pad: float = 0.05) -> None:
    """The y axis of a slowly varying signal over a span a reader can judge, so a nearly constant
    signal reads as nearly constant instead of filling its panel like a large change: at least
    ``span`` (lo, hi), e.g. the signal's range in the paper's Table 2, and at least ``least`` wide
    (centred on the data), widened to include the data; ``pad`` of the width on either side. Tick
    labels are plain numbers (no offset)."""
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    lo, hi = (float(v.min()), float(v.max())) if v.size else (span or (0.0, 0.0))
    if span is not None:
        lo, hi = min(lo, span[0]), max(hi, span[1])
    if least is not None and hi - lo < least:
        mid = 0.5 * (lo + hi)
        lo, hi = mid - 0.5 * least, mid + 0.5 * least
    margin = pad * (hi - lo) if hi > lo else 1.0
    ax.set_ylim(lo - margin, hi + margin)
    ax.ticklabel_format(axis="y", useOffset=False, style="plain")


def _chars_across(inches: float, fontsize: float) -> int:
    """How many characters of text at ``fontsize`` fit across ``inches`` (about 0.55 em each)."""
    return max(20, int(inches * 72 / (0.55 * fontsize)))


def wrapped_title(fig, title: str, fontsize: float = 10, source: str = "") -> None:
    """The figure's title, wrapped to the figure's width so a long one is not cut off at the edges;
    ``source`` (e.g. ``paper Fig. 14``) follows in brackets, on a line of its own when it does not fit."""
    chars = _chars_across(fig.get_figwidth(), fontsize)
    text = textwrap.fill(title, chars)
    if source:
        last = text.rsplit("\n", 1)[-1]
        text += ("\n" if len(last) + len(source) + 3 > chars else " ") + f"({source})"
    fig.suptitle(text, fontsize=fontsize)


def wrapped_ylabel(ax, label: str, fontsize: float = 10) -> None:
    """The axis' y label, wrapped to the figure's height so a long one (a fitness over several
    profiles) is not cut off at the top and bottom."""
    chars = _chars_across(0.8 * ax.figure.get_figheight(), fontsize)  # the axis spans about 80 % of it
    ax.set_ylabel(textwrap.fill(label, chars), fontsize=fontsize)


def legend_outside(ax, *twins) -> None:
    """One legend for an axis and its twins, outside the plot so it hides no curve: on the right,
    or above the axis when a twin's axis takes the right side."""
    lines = [ln for a in (ax, *twins) for ln in a.get_lines() if not ln.get_label().startswith("_")]
    where = (dict(loc="lower left", bbox_to_anchor=(0.0, 1.01), ncol=len(lines)) if twins else
             dict(loc="upper left", bbox_to_anchor=(1.01, 1.0)))
    ax.legend(lines, [ln.get_label() for ln in lines], fontsize=7, borderaxespad=0.0, **where)
