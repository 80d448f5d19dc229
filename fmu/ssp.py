"""The closed loop (paper Fig. 9) as an SSP 1.0 package: the controller FMU, the plant FMU, their wiring.

``loop.ssp`` is a zip with ``SystemStructure.ssd`` and both FMUs under ``resources/``. The SSD holds
the five connections (slope plant -> controller; f, K, theta0, b controller -> plant), the genome as
inline parameter values of the controller's gene parameters (the controller FMU also starts with
them, for importers that skip parameter bindings), and a DefaultExperiment whose stop time is the
trial's duration; the communication step goes in the annotation libcosim reads
(``com.opensimulationplatform``: ``osp:FixedStepAlgorithm baseStepSize``).
"""
from __future__ import annotations

import tempfile
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

from tailwalker.controller.genome import check_genome
from tailwalker.controller.interface import COMMUNICATION_STEP, ControllerSettings
from tailwalker.controller.outputs import OUTPUT_SPECS

from .export import export_fmu
from .model_description import generation_time, xml_text
from .packaging import check_output_path, write_zip
from .plant_export import export_plant_fmu
from .plant_setup import PlantSetup
from .plant_variables import COMMAND_INPUTS, PLANT_VARIABLES

SSD_NAME = "SystemStructure.ssd"
CONTROLLER, PLANT = "controller", "plant"
NAMESPACES = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
    "osp": "https://opensimulationplatform.com/xsd/OspAnnotations",
}
GENERATION_TOOL = "tailwalker.fmu.ssp"


@dataclass(frozen=True)
class Loop:
    """What the package runs: a genome with its controller settings on a plant, for a duration."""

    genes: tuple[float, ...]
    controller_settings: ControllerSettings
    plant: PlantSetup
    duration: float = 25.0          #: s
    communication_step: float = COMMUNICATION_STEP  #: s
    #: the network's state at t = 0, the controller FMU's start values of y[1], y[2]: 0, or the
    #: state a run that settles its network reaches on the starting slope
    y0: tuple[float, float] = (0.0, 0.0)

    def __post_init__(self) -> None:
        object.__setattr__(self, "genes", check_genome(self.genes))
        for name in ("duration", "communication_step"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and value > 0 and value != float("inf")):
                raise ValueError(f"{name} {value!r}: expected a positive number of seconds")


def connections() -> list[tuple[str, str, str, str]]:
    """(start element, start connector, end element, end connector) of the loop's five connections."""
    return [(PLANT, "slope", CONTROLLER, "slope")] + [(CONTROLLER, o.name, PLANT, o.name) for o in OUTPUT_SPECS]


def _tag(prefix: str, name: str) -> str:
    return f"{{{NAMESPACES[prefix]}}}{name}"


def _connector(parent: ET.Element, name: str, kind: str, type_: str = "Real") -> None:
    connector = ET.SubElement(parent, _tag("ssd", "Connector"), name=name, kind=kind)
    ET.SubElement(connector, _tag("ssc", type_))


def _component(elements: ET.Element, name: str, source: str,
               connectors: Sequence[tuple[str, str, str]]) -> ET.Element:
    component = ET.SubElement(elements, _tag("ssd", "Component"), name=name,
                              type="application/x-fmu-sharedlibrary", source=source)
    parent = ET.SubElement(component, _tag("ssd", "Connectors"))
    for connector in connectors:
        _connector(parent, *connector)
    return component


def _genome_binding(component: ET.Element, genes: Sequence[float]) -> None:
    bindings = ET.SubElement(component, _tag("ssd", "ParameterBindings"))
    values = ET.SubElement(ET.SubElement(bindings, _tag("ssd", "ParameterBinding")), _tag("ssd", "ParameterValues"))
    pset = ET.SubElement(values, _tag("ssv", "ParameterSet"), version="1.0", name="genome")
    params = ET.SubElement(pset, _tag("ssv", "Parameters"))
    for i, g in enumerate(genes, start=1):
        p = ET.SubElement(params, _tag("ssv", "Parameter"), name=f"gene[{i}]")
        ET.SubElement(p, _tag("ssv", "Real"), value=repr(float(g)))


def system_structure(loop: Loop, controller_source: str, plant_source: str) -> str:
    """The SystemStructure.ssd of the loop."""
    for prefix, uri in NAMESPACES.items():
        ET.register_namespace(prefix, uri)
    root = ET.Element(_tag("ssd", "SystemStructureDescription"), name="tailwalker_loop", version="1.0",
                      generationTool=GENERATION_TOOL, generationDateAndTime=generation_time())
    system = ET.SubElement(root, _tag("ssd", "System"), name="loop",
                           description="CTRNN controller and Exudyn biped in closed loop (paper Fig. 9)")
    elements = ET.SubElement(system, _tag("ssd", "Elements"))
    controller = _component(elements, CONTROLLER, controller_source,
                            [("slope", "input")] + [(o.name, "output") for o in OUTPUT_SPECS]
                            + [(f"gene[{i}]", "parameter") for i in range(1, len(loop.genes) + 1)])
    _genome_binding(controller, loop.genes)
    # the plant's connected inputs and all its outputs; slope_in and the parameters keep their start values
    # (a master that sets every declared input at every step, as fmpy's simulate_ssp does, would set them)
    _component(elements, PLANT, plant_source,
               [(v.name, v.causality, v.type) for v in PLANT_VARIABLES
                if v.causality == "output" or v.name in COMMAND_INPUTS])
    wires = ET.SubElement(system, _tag("ssd", "Connections"))
    for a, ac, b, bc in connections():
        ET.SubElement(wires, _tag("ssd", "Connection"), startElement=a, startConnector=ac, endElement=b, endConnector=bc)
    experiment = ET.SubElement(root, _tag("ssd", "DefaultExperiment"), startTime="0", stopTime=repr(float(loop.duration)))
    annotation = ET.SubElement(ET.SubElement(experiment, _tag("ssd", "Annotations")), _tag("ssc", "Annotation"),
                               type="com.opensimulationplatform")
    algorithm = ET.SubElement(annotation, _tag("osp", "Algorithm"))
    ET.SubElement(algorithm, _tag("osp", "FixedStepAlgorithm"), baseStepSize=repr(float(loop.communication_step)))
    return xml_text(root)


def export_loop_ssp(path: str | Path, loop: Loop) -> Path:
    """Build both FMUs (controller FMI 2.0) and write the SSP package to ``path``; returns the path."""
    path = check_output_path(path, ".ssp", "SSP")
    sources = {CONTROLLER: f"resources/{CONTROLLER}.fmu", PLANT: f"resources/{PLANT}.fmu"}
    with tempfile.TemporaryDirectory(prefix="tailwalker-ssp-") as tmp:
        folder = Path(tmp)
        export_fmu(folder / f"{CONTROLLER}.fmu", 2, loop.genes, loop.controller_settings, loop.y0)
        export_plant_fmu(folder / f"{PLANT}.fmu", loop.plant)
        members = {source: (folder / Path(source).name).read_bytes() for source in sources.values()}
    members[SSD_NAME] = system_structure(loop, sources[CONTROLLER], sources[PLANT]).encode("utf-8")
    return write_zip(path, members)
