"""What a plant FMU is built from, kept as its resource file, and the time rule its steps follow.

:class:`PlantSetup` holds the model parameters, the start values of the inputs and parameters and
is written into the FMU as ``resources/plant.json``; the slave reads it back at instantiation, so an
exported FMU runs the robot it was exported with whatever the installed defaults are.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import Any, Mapping

from tailwalker.model.scenarios import Scenario, get_scenario, normalized_table
from tailwalker.model.parameters import ModelParameters, from_dict, to_dict
from tailwalker.model.command import FLAT_GAIT, GaitCommand

from .plant_variables import SLOPE_FROM_INPUT, SLOPE_FROM_SCENARIO
from .variables import TIME_TOLERANCE

#: The resource file's name inside the FMU's resources folder.
RESOURCE_NAME = "plant.json"
#: The paper's flat-ground gait (f 0.6 Hz, K 9.5 N m/rad, theta0 0.06 rad, b 0.5 N m s/rad): the
#: inputs' start values when no controller gives them.
FLAT_GROUND_COMMAND = FLAT_GAIT


def scenario_text(spec: str | Mapping[str, Any]) -> str:
    """The ``scenario`` parameter's text for a scenario spec: a built-in name as it is, a table as JSON."""
    if isinstance(spec, Mapping):
        return json.dumps(normalized_table(spec, f"scenario table {spec.get('name', '?')!r}"), sort_keys=True)
    return str(spec)


def parse_scenario(text: str) -> Scenario:
    """The scenario a ``scenario`` parameter names (ValueError naming the text if it names none).

    Profile files are not read here (an FMU must not depend on files beside it): a file's content
    comes as its JSON table, as a run's config records it."""
    text = text.strip()
    if text.startswith("{"):
        try:
            table = json.loads(text)
        except json.JSONDecodeError as exc:
            raise ValueError(f"scenario {text!r}: not a JSON table ({exc})") from None
        return get_scenario(table)
    if text.endswith((".toml", ".csv")):
        raise ValueError(f"scenario {text!r}: give a built-in name or a JSON table, not a file")
    return get_scenario(text)


def communication_time(t: float, step: float) -> float:
    """``t`` as the nearest multiple k * ``step`` when it lies within :data:`TIME_TOLERANCE` of one,
    else ``t`` itself.

    A master that adds its step up in floating point reaches 5 s as 4.999999999999938 after 500 steps
    of 0.01 s; taken as it is, a slope that changes at 5 s would change one step late. The multiple
    is formed as tailwalker's own master forms it (k * step), so both see the same times to the bit."""
    if not step > 0:
        return t
    k = round(t / step)
    snapped = k * step
    return snapped if abs(snapped - t) <= TIME_TOLERANCE else t


@dataclass(frozen=True)
class PlantSetup:
    """The robot, where its slope comes from, and the inputs' start values."""

    model: ModelParameters = field(default_factory=ModelParameters)
    #: the inputs' start values: what the plant applies when a master sets none before initialisation
    command: GaitCommand = FLAT_GROUND_COMMAND
    #: the scenario parameter's start value (:func:`scenario_text`)
    scenario: str = "paper"
    slope_source: int = SLOPE_FROM_SCENARIO

    def __post_init__(self) -> None:
        if self.slope_source not in (SLOPE_FROM_SCENARIO, SLOPE_FROM_INPUT):
            raise ValueError(f"slope_source {self.slope_source!r}: expected {SLOPE_FROM_SCENARIO} (scenario) "
                             f"or {SLOPE_FROM_INPUT} (slope_in input)")
        parse_scenario(self.scenario)  # a bad scenario fails at export, naming it

    def to_json(self) -> str:
        c = self.command
        return json.dumps({"model": to_dict(self.model), "scenario": self.scenario, "slope_source": self.slope_source,
                           "command": c._asdict()},
                          indent=1, sort_keys=True)

    @classmethod
    def from_json(cls, text: str) -> "PlantSetup":
        data = json.loads(text)
        c = data["command"]
        return cls(model=from_dict(data["model"]), command=GaitCommand(c["f"], c["K"], c["theta0"], c["b"]),
                   scenario=data["scenario"], slope_source=int(data["slope_source"]))

