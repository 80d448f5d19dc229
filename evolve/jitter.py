"""When the training profiles' slopes change: moved at random each generation (``[trial] timing_jitter``).

Whether the biped walks through a step of the slope depends on where in its stride the step comes:
the hand-made slope reader walks ``level-steep`` (11.5 degrees from 6 s) in MuJoCo with the step at
15 of 21 times between 5.0 and 7.0 s, and falls at the other 6 (docs/results.md). A genome scored on
fixed profiles can walk them by meeting each step at a lucky phase, and then falls where the claims
meet a step at another. With ``timing_jitter = j`` every slope change of every training profile moves
by its own offset, drawn uniformly from [-j, j] s for each generation: all the genomes of a
generation meet the same profiles (their ranking is fair), and a genome is kept only if it walks
wherever in its stride the steps come. The draw is a function of the run's seed and the generation
alone, so a run gives the same result serial or parallel, fresh or resumed.

A jitter of 0 (the default) scores every generation on the profiles as given. The confirmation in the
reference engine (evolve/confirm.py) scores on the profiles as given.
"""
from __future__ import annotations

from typing import Sequence

import numpy as np

from tailwalker.model.scenarios import Scenario

#: mixed into the seed, so the jitter's draws are independent of the optimizer's
STREAM = 0x7A11


def largest_jitter(scenarios: Sequence[Scenario]) -> float:
    """The jitter below which no change can pass its neighbour or the start: half the shortest time
    between a profile's start and its first change or between two of its changes."""
    gaps = [b - a for s in scenarios for a, b in zip((0.0, *s.changes()), s.changes())]
    return min(gaps) / 2 if gaps else float("inf")


def check_jitter(jitter: float, scenarios: Sequence[Scenario]) -> None:
    """A jitter that is not a number from 0 up to :func:`largest_jitter` is an error naming both."""
    if isinstance(jitter, bool) or not isinstance(jitter, (int, float)) or not np.isfinite(jitter) or jitter < 0:
        raise ValueError(f"trial.timing_jitter = {jitter!r}: expected a number of seconds, 0 or more")
    top = largest_jitter(scenarios)
    if jitter >= top:
        raise ValueError(f"trial.timing_jitter = {jitter!r}: expected less than {top:g} s, half the shortest "
                         f"time between two slope changes of the training profiles")


def check_draws(draws: int, jitter: float, robots: bool = False) -> None:
    """A number of draws that is not a whole number from 1 up, or more than one that differ in
    nothing (no jitter and no ``robots`` drawn, ``[trial] model_jitter``: the same trials again), is
    an error naming it."""
    if isinstance(draws, bool) or not isinstance(draws, int) or not 1 <= draws <= 100:
        raise ValueError(f"trial.timing_draws = {draws!r}: expected a whole number of draws from 1 to 100")
    if draws > 1 and jitter == 0 and not robots:
        raise ValueError(f"trial.timing_draws = {draws}: more than one draw differs only with a "
                         f"trial.timing_jitter above 0 or a trial.model_jitter")


def jittered(scenarios: Sequence[Scenario], jitter: float, seed: int, generation: int,
             draws: int = 1) -> tuple[Scenario, ...]:
    """The profiles generation ``generation`` of the run with seed ``seed`` is scored on: each slope
    change moved by an offset drawn uniformly from [-jitter, jitter] s (the profiles as given for a
    jitter of 0); with ``draws`` above 1 the profiles once per draw, each draw moved by its own
    offsets (the first draw is the one a run of one draw meets); with a jitter of 0, the profiles
    as given once per draw (draws that differ in their robot alone, evolve/model_jitter.py)."""
    if jitter == 0:
        return tuple(scenarios) * draws
    out: list[Scenario] = []
    for k in range(draws):
        rng = np.random.default_rng([STREAM, int(seed), int(generation), *([k] if k else [])])
        out += [s.with_changes_moved(tuple(float(x) for x in rng.uniform(-jitter, jitter, len(s.changes()))))
                for s in scenarios]
    return tuple(out)
