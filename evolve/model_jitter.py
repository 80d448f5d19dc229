"""The robot's assumed parameters drawn anew for each draw of each generation (``[trial] model_jitter``).

A genome the search finds walks its training profiles on the robot it was scored on; at the gait's
limit on steep profiles whether it walks or falls turns on details of that robot the model only
assumes: the ground contact's stiffness, damping and friction (docs/model.md marks them assumed).
A controller that walks a range of them has a margin, and one tuned to the nominal values may fall
on another engine's contact or on a real board. With ``model_jitter`` every draw of a generation
(``[trial] timing_draws``) scores its profiles on a robot whose named parameters are the nominal
values times factors drawn log-uniformly from their spans, e.g.
``model_jitter = {contact = {stiffness = [0.5, 2.0], friction = [0.75, 1.25]}}``. All the genomes of
a generation meet the same robots (their ranking is fair); the draw is a function of the run's seed,
the generation and the draw alone, so a run gives the same result serial or parallel, fresh or
resumed. The draws of the slope changes (evolve/jitter.py) and of the robot are independent streams.

No table (the default) scores every draw on the nominal robot. The confirmation and the validation
in the reference engine (evolve/confirm.py, evolve/validation.py) score on the nominal robot.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Any, Mapping

import numpy as np

from tailwalker.model.parameters import ModelParameters

#: mixed into the seed, so the robot's draws are independent of the optimizer's and the timing's
STREAM = 0x6D0D
#: the parameter groups whose numbers may be drawn: the robot's body, its contact and its tail servo
#: (the solver's settings and the fall criteria are how it is simulated and judged, not the robot)
GROUPS: tuple[str, ...] = ("robot", "contact", "actuator")

#: one draw's parameters: {group: {name: value}}, as ``ModelParameters.replace`` takes them
ModelTable = dict[str, dict[str, float]]


def check_model_jitter(table: Any, model: ModelParameters | None = None) -> None:
    """A table that is not ``{group: {name: [low, high]}}`` of :data:`GROUPS`' number fields, with
    factors ``0 < low <= high``, is an error naming the key and what was expected; with ``model``,
    so is a span whose ends take a parameter out of its admissible range."""
    if not isinstance(table, Mapping):
        raise ValueError(f"trial.model_jitter = {table!r}: expected a table of parameter groups "
                         f"({', '.join(GROUPS)}), e.g. {{contact = {{stiffness = [0.5, 2.0]}}}}")
    base = model or ModelParameters()
    for group, fields in table.items():
        if group not in GROUPS:
            raise ValueError(f"trial.model_jitter.{group}: expected one of the groups {', '.join(GROUPS)}")
        if not isinstance(fields, Mapping) or not fields:
            raise ValueError(f"trial.model_jitter.{group} = {fields!r}: expected a table of parameters, "
                             f"each a span of factors [low, high]")
        numbers = {f.name for f in dataclasses.fields(getattr(base, group))
                   if isinstance(getattr(getattr(base, group), f.name), float)}
        for name, span in fields.items():
            key = f"trial.model_jitter.{group}.{name}"
            if name not in numbers:
                raise ValueError(f"{key}: expected one of the number parameters of [{group}]: "
                                 f"{', '.join(sorted(numbers))}")
            if (not isinstance(span, (list, tuple)) or len(span) != 2
                    or any(isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) for v in span)
                    or not 0 < span[0] <= span[1]):
                raise ValueError(f"{key} = {span!r}: expected a span of factors [low, high] with 0 < low <= high")
    if model is not None:
        for end in (0, 1):  # each end of every span at once: a value out of its range is named by the model
            try:
                model.replace(**_scaled(table, model, lambda span: span[end]))
            except ValueError as exc:
                raise ValueError(f"trial.model_jitter: {exc}") from None


def _scaled(table: Mapping[str, Mapping[str, Any]], model: ModelParameters, factor) -> ModelTable:
    """The nominal value of each parameter ``table`` names, times ``factor(span)``."""
    return {group: {name: float(getattr(getattr(model, group), name)) * float(factor(span))
                    for name, span in sorted(fields.items())}
            for group, fields in sorted(table.items())}


def drawn_models(table: Mapping[str, Mapping[str, Any]], model: ModelParameters, seed: int, generation: int,
                 draws: int = 1) -> tuple[ModelTable, ...]:
    """The robots generation ``generation`` of the run with seed ``seed`` scores its ``draws`` draws
    on: for each draw the parameters ``table`` names, each the nominal value of ``model`` times a
    factor drawn log-uniformly from its span (every parameter in the order group, name); an empty
    table gives no robot to change (``()``)."""
    if not table:
        return ()
    out: list[ModelTable] = []
    for k in range(draws):
        rng = np.random.default_rng([STREAM, int(seed), int(generation), int(k)])
        out.append(_scaled(table, model, lambda span: math.exp(rng.uniform(math.log(span[0]), math.log(span[1])))))
    return tuple(out)


def describe(table: Mapping[str, Mapping[str, Any]]) -> str:
    """The spans in words, for a run's header: "contact.stiffness x0.5-2, contact.friction x0.75-1.25"."""
    return ", ".join(f"{group}.{name} x{span[0]:g}-{span[1]:g}"
                     for group, fields in sorted(table.items()) for name, span in sorted(fields.items()))
