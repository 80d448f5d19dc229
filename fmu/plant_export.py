"""Export the Exudyn biped as an FMI 2.0 co-simulation FMU built with pythonfmu.

pythonfmu packs the slave (:mod:`tailwalker.fmu.plant_slave`), its own Python part and its binary;
the setup goes in as ``resources/plant.json``. Its modelDescription.xml is then completed so that it
passes ``fmpy validate`` and says what the variables are: units, a ModelStructure with
InitialUnknowns and output dependencies, discrete variability for the Integer output, a
DefaultExperiment, and a GUID derived from everything the FMU holds (two FMUs of different setups
never share one).

The FMU embeds no interpreter: pythonfmu's binary runs the slave inside the host's Python, which
needs tailwalker and Exudyn installed (docs/fmu.md).
"""
from __future__ import annotations

import contextlib
import hashlib
import shutil
import sys
import tempfile
import uuid
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path
from typing import Iterator

from tailwalker.controller.interface import COMMUNICATION_STEP

from .model_description import unit_definitions, xml_text
from .packaging import check_output_path, write_zip
from .plant_setup import RESOURCE_NAME, PlantSetup, parse_scenario
from .plant_variables import PLANT_IDENTIFIER, PLANT_UNITS, PLANT_VARIABLES

GENERATION_TOOL = "tailwalker.fmu.plant_export"
SLAVE_SOURCE = Path(__file__).resolve().parent / "plant_slave.py"
#: The plant FMU's default experiment step [s]: tailwalker's communication step.
DEFAULT_STEP = COMMUNICATION_STEP
DESCRIPTION = ("Exudyn biped with a tail (Zappa): inputs tail frequency and ankle spring parameters, "
               "outputs torso position, distance (paper eq. 15), tail power and status")


def plant_guid(setup: PlantSetup) -> str:
    """A GUID that changes with the setup, the slave's code and the pythonfmu version."""
    import pythonfmu

    h = hashlib.sha256(setup.to_json().encode())
    h.update(SLAVE_SOURCE.read_bytes())
    h.update(pythonfmu.__version__.encode())
    return "{" + str(uuid.UUID(bytes=h.digest()[:16])) + "}"


@contextlib.contextmanager
def _restored_imports() -> Iterator[None]:
    """pythonfmu's builder imports the slave as a top-level module from its folder: undo both after."""
    path, modules = list(sys.path), set(sys.modules)
    try:
        yield
    finally:
        sys.path[:] = path
        for name in set(sys.modules) - modules:
            if name == SLAVE_SOURCE.stem:
                del sys.modules[name]


def complete_description(text: bytes, setup: PlantSetup, guid: str) -> str:
    """pythonfmu's modelDescription.xml made whole (see the module docstring)."""
    import pythonfmu

    root = ET.fromstring(text)
    root.set("guid", guid)
    root.set("generationTool", f"{GENERATION_TOOL} (pythonfmu {pythonfmu.__version__})")
    root.set("description", DESCRIPTION)
    children = list(root)
    cs = root.find("CoSimulation")
    root.insert(children.index(cs) + 1, unit_definitions(PLANT_UNITS))
    for old in root.findall("DefaultExperiment"):
        root.remove(old)
    duration = parse_scenario(setup.scenario).duration
    experiment = ET.Element("DefaultExperiment", startTime="0", stopTime=repr(float(duration)),
                            stepSize=repr(DEFAULT_STEP))
    variables = root.find("ModelVariables")
    root.insert(list(root).index(variables), experiment)
    table = {v.name: v for v in PLANT_VARIABLES}
    c = setup.command  # pythonfmu writes 16 digits; 17 (repr) give the start values to the bit
    starts = {**c._asdict(), "slope_in": 0.0}
    index: dict[str, int] = {}
    for i, sv in enumerate(variables.findall("ScalarVariable"), start=1):
        v = table[sv.get("name")]
        index[v.name] = i
        sv.set("variability", v.variability)
        if v.unit is not None:
            sv.find(v.type).set("unit", v.unit)
        if v.name in starts:
            sv.find(v.type).set("start", repr(float(starts[v.name])))
    root.remove(root.find("ModelStructure"))
    ms = ET.SubElement(root, "ModelStructure")
    outputs, initial = ET.SubElement(ms, "Outputs"), ET.SubElement(ms, "InitialUnknowns")
    for v in PLANT_VARIABLES:
        if v.causality != "output":
            continue
        # the state outputs do not depend on this instant's inputs (they act over the next step); the
        # slope output is the slope_in input itself when slope_source = 1
        depends = str(index["slope_in"]) if v.name == "slope" else ""
        ET.SubElement(outputs, "Unknown", index=str(index[v.name]), dependencies=depends)
        ET.SubElement(initial, "Unknown", index=str(index[v.name]))  # at t0 they depend on the inputs
    return xml_text(root)


def export_plant_fmu(path: str | Path, setup: PlantSetup | None = None) -> Path:
    """Build the plant FMU for ``setup`` (default: the redundant variant, the paper scenario, the
    paper's flat-ground inputs) and write it to ``path``; returns the path."""
    from pythonfmu import FmuBuilder

    path = check_output_path(path, ".fmu", "FMU")
    setup = setup or PlantSetup()
    with tempfile.TemporaryDirectory(prefix="tailwalker-plant-") as tmp:
        folder = Path(tmp)
        script = folder / "script" / SLAVE_SOURCE.name
        script.parent.mkdir()
        shutil.copy2(SLAVE_SOURCE, script)
        resource = folder / RESOURCE_NAME
        resource.write_text(setup.to_json(), encoding="utf-8")
        with _restored_imports():
            built = FmuBuilder.build_FMU(script, dest=folder / f"{PLANT_IDENTIFIER}.fmu", project_files=[resource])
        with zipfile.ZipFile(built) as zf:
            members = {name: zf.read(name) for name in zf.namelist()}
    members["modelDescription.xml"] = complete_description(
        members["modelDescription.xml"], setup, plant_guid(setup)).encode("utf-8")
    return write_zip(path, members)
