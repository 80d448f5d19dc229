"""modelDescription.xml of both FMI versions, from the one variable table (tailwalker.fmu.model_description)."""
import xml.etree.ElementTree as ET
import zipfile

import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu

from tailwalker.controller.genome import GENES
from tailwalker.fmu.cache import cached_fmu
from tailwalker.fmu.variables import UNITS, model_variables

VERSIONS = (2, 3)


@pytest.fixture(scope="module", params=VERSIONS, ids=lambda v: f"fmi{v}")
def fmu(request):
    return request.param, cached_fmu(request.param)


def test_fmpy_validation_finds_no_problem(fmu):
    _, path = fmu
    assert validate_fmu(str(path)) == []


def test_every_variable_has_description_and_unit(fmu):
    version, path = fmu
    md = read_model_description(str(path))
    # FMI 2 leaves the independent variable out (the FMI Library rejects it without a start value)
    table = {v.name: v for v in model_variables() if version == 3 or v.causality != "independent"}
    assert {v.name for v in md.modelVariables} == set(table)
    for v in md.modelVariables:
        assert v.description, v.name
        assert v.valueReference == table[v.name].vr
        if v.type in ("Real", "Float64"):
            assert v.unit in UNITS, v.name
    assert {u.name for u in md.unitDefinitions} == set(UNITS)
    by_name = {v.name: v for v in md.modelVariables}
    assert by_name["slope"].causality == "input" and by_name["slope"].unit == "rad"
    assert [by_name[n].unit for n in ("f", "K", "theta0", "b")] == ["Hz", "N.m/rad", "rad", "N.m.s/rad"]
    assert by_name["gene[1]"].variability == "tunable" and by_name["internal_step"].variability == "fixed"
    assert by_name["integrator"].type in ("Integer", "Int32")
    assert all(by_name[f"gene[{i + 1}]"].description.startswith(f"gene {i + 1} ({g.name}")
               for i, g in enumerate(GENES))


def test_outputs_have_no_direct_feedthrough(fmu):
    version, path = fmu
    with zipfile.ZipFile(path) as zf:
        root = ET.fromstring(zf.read("modelDescription.xml"))
    structure = root.find("ModelStructure")
    unknowns = structure.findall("Outputs/Unknown") if version == 2 else structure.findall("Output")
    assert len(unknowns) == 4
    assert all(u.get("dependencies") == "" for u in unknowns)


def test_sources_are_described_for_rebuilding(fmu):
    version, path = fmu
    md = read_model_description(str(path))
    (config,) = md.buildConfigurations
    sources = [s for fs in config.sourceFileSets for s in fs.sourceFiles]
    assert f"fmi{version}_wrapper.c" in sources and "ctrnn_core.c" in sources
    with zipfile.ZipFile(path) as zf:
        names = set(zf.namelist())
    assert {f"sources/{s}" for s in sources} <= names and "sources/ctrnn_model.h" in names
