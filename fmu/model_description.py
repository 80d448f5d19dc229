"""modelDescription.xml (FMI 2.0 and 3.0) and buildDescription.xml, generated from the variable table."""
from __future__ import annotations

import datetime
import xml.etree.ElementTree as ET
from typing import Sequence

from tailwalker.controller.interface import COMMUNICATION_STEP

from .variables import MODEL_IDENTIFIER, UNITS, Variable

DESCRIPTION = (
    "CTRNN controller of the tailwalker biped (2 hidden neurons, paper section 4.3): "
    "input ground slope, outputs tail frequency and ankle spring parameters"
)
#: Default experiment: the paper's 25 s trial at a 10 ms communication step.
DEFAULT_EXPERIMENT = {"startTime": "0", "stopTime": "25", "stepSize": repr(COMMUNICATION_STEP)}
FMI3_TYPES = {"Real": "Float64", "Integer": "Int32"}


def _number(value: float | int) -> str:
    return repr(value) if isinstance(value, float) else str(value)


def unit_definitions(units: dict[str, dict[str, int]] = UNITS) -> ET.Element:
    """The UnitDefinitions element of ``units`` (name -> SI base-unit exponents)."""
    element = ET.Element("UnitDefinitions")
    for name, exponents in units.items():
        unit = ET.SubElement(element, "Unit", name=name)
        ET.SubElement(unit, "BaseUnit", {k: str(v) for k, v in exponents.items()})
    return element


def _attributes(v: Variable) -> dict[str, str]:
    """Type attributes shared by both versions: unit, start, min, max."""
    attrs = {}
    if v.unit is not None:
        attrs["unit"] = v.unit
    for key in ("start", "min", "max"):
        value = getattr(v, key)
        if value is not None:
            attrs[key] = _number(value)
    return attrs


def _variable_attributes(v: Variable) -> dict[str, str]:
    attrs = {"name": v.name, "valueReference": str(v.vr), "description": v.description,
             "causality": v.causality, "variability": v.variability}
    if v.initial is not None:
        attrs["initial"] = v.initial
    return attrs


def generation_time() -> str:
    """Now in UTC as the generationDateAndTime attribute wants it (xs:dateTime, to the second)."""
    return datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")


def _root(fmi_version: int, token: str, generation_tool: str, generated: str | None) -> ET.Element:
    token_key = "guid" if fmi_version == 2 else "instantiationToken"
    return ET.Element("fmiModelDescription", {
        "fmiVersion": "2.0" if fmi_version == 2 else "3.0",
        "modelName": MODEL_IDENTIFIER,
        token_key: token,
        "description": DESCRIPTION,
        "generationTool": generation_tool,
        **({"generationDateAndTime": generated} if generated else {}),
        "variableNamingConvention": "structured",
        **({"numberOfEventIndicators": "0"} if fmi_version == 2 else {}),
    })


def xml_text(root: ET.Element) -> str:
    """The document's text, indented, with its XML declaration."""
    ET.indent(root, space="  ")
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def _outputs(variables: Sequence[Variable]) -> list[Variable]:
    return [v for v in variables if v.causality == "output"]


def model_description_fmi2(variables: Sequence[Variable], token: str, sources: Sequence[str],
                           generation_tool: str, generated: str | None = None) -> str:
    """FMI 2.0 co-simulation modelDescription.xml (sources listed for rebuilding).

    The independent variable ``time`` is left out: FMI 2 makes it optional, and the FMI Library
    (libcosim's importer) rejects an independent variable without a start value, which FMI 2 in turn
    forbids it to have. The other variables keep their value references."""
    root = _root(2, token, generation_tool, generated)
    cs = ET.SubElement(root, "CoSimulation", modelIdentifier=MODEL_IDENTIFIER,
                       canHandleVariableCommunicationStepSize="true",
                       canNotUseMemoryManagementFunctions="true")
    files = ET.SubElement(cs, "SourceFiles")
    for name in sources:
        ET.SubElement(files, "File", name=name)
    root.append(unit_definitions())
    ET.SubElement(root, "DefaultExperiment", DEFAULT_EXPERIMENT)
    mv = ET.SubElement(root, "ModelVariables")
    index = {}
    for i, v in enumerate((v for v in variables if v.causality != "independent"), start=1):
        index[v.vr] = i
        sv = ET.SubElement(mv, "ScalarVariable", _variable_attributes(v))
        ET.SubElement(sv, v.type, _attributes(v))
    ms = ET.SubElement(root, "ModelStructure")
    outputs = ET.SubElement(ms, "Outputs")
    initial = ET.SubElement(ms, "InitialUnknowns")
    for v in _outputs(variables):
        # No direct feed-through: outputs depend on the (undeclared) network state only.
        ET.SubElement(outputs, "Unknown", index=str(index[v.vr]), dependencies="")
        ET.SubElement(initial, "Unknown", index=str(index[v.vr]))
    return xml_text(root)


def model_description_fmi3(variables: Sequence[Variable], token: str, generation_tool: str,
                           generated: str | None = None) -> str:
    """FMI 3.0 co-simulation modelDescription.xml (sources are in sources/buildDescription.xml)."""
    root = _root(3, token, generation_tool, generated)
    ET.SubElement(root, "CoSimulation", modelIdentifier=MODEL_IDENTIFIER,
                  canHandleVariableCommunicationStepSize="true", canGetAndSetFMUState="false",
                  canSerializeFMUState="false", hasEventMode="false")
    root.append(unit_definitions())
    ET.SubElement(root, "DefaultExperiment", DEFAULT_EXPERIMENT)
    mv = ET.SubElement(root, "ModelVariables")
    for v in variables:
        ET.SubElement(mv, FMI3_TYPES[v.type], {**_variable_attributes(v), **_attributes(v)})
    ms = ET.SubElement(root, "ModelStructure")
    for v in _outputs(variables):
        ET.SubElement(ms, "Output", valueReference=str(v.vr), dependencies="")
    for v in _outputs(variables):
        ET.SubElement(ms, "InitialUnknown", valueReference=str(v.vr))
    return xml_text(root)


def build_description(sources: Sequence[str]) -> str:
    """sources/buildDescription.xml (FMI 3.0 format), read by fmpy to rebuild the binary."""
    root = ET.Element("fmiBuildDescription", fmiVersion="3.0")
    config = ET.SubElement(root, "BuildConfiguration", modelIdentifier=MODEL_IDENTIFIER)
    files = ET.SubElement(config, "SourceFileSet", language="C99")
    for name in sources:
        ET.SubElement(files, "SourceFile", name=name)
    return xml_text(root)
