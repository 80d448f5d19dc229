"""The FMU variable table (tailwalker.fmu.variables) and its copy in docs/fmu.md."""
import re
from pathlib import Path

from tailwalker.controller import ControllerSettings, Integrator, OutputRanges
from tailwalker.fmu.variables import (STATE_INITIALIZATION, STATE_INSTANTIATED, STATE_STEP, UNITS, groups,
                                      model_variables)

DOCS = Path(__file__).resolve().parents[1] / "docs" / "fmu.md"


def test_value_references_unique_and_groups_contiguous():
    variables = model_variables()
    assert [v.vr for v in variables] == list(range(len(variables)))
    g = groups(variables)
    assert g["gene"][1] == 24 and g["range"][1] == 8 and g["output"][1] == 4
    assert g["y"][1] == 2 and g["delta"][1] == 2 and g["out"][1] == 4


def test_every_variable_documented_with_unit():
    for v in model_variables():
        assert v.description
        assert (v.unit in UNITS) if v.type == "Real" else v.unit is None


def test_settable_rules_follow_fmi():
    by_name = {v.name: v for v in model_variables()}
    everywhere = STATE_INSTANTIATED | STATE_INITIALIZATION | STATE_STEP
    before_step = STATE_INSTANTIATED | STATE_INITIALIZATION
    assert by_name["slope"].settable_in == everywhere
    assert by_name["gene[7]"].settable_in == everywhere  # tunable
    assert by_name["internal_step"].settable_in == before_step  # fixed
    assert by_name["y[1]"].settable_in == before_step  # initial state (initial = exact)
    assert by_name["f"].settable_in == 0 and by_name["delta[2]"].settable_in == 0
    assert by_name["time"].settable_in == 0


def test_start_values_come_from_genes_and_settings():
    settings = ControllerSettings(Integrator.EULER, 5e-4, OutputRanges(b=(0.3, 0.7)))
    by_name = {v.name: v for v in model_variables([0.1] * 24, settings)}
    assert by_name["gene[24]"].start == 0.1 and by_name["integrator"].start == 0
    assert by_name["internal_step"].start == 5e-4
    assert (by_name["b_min"].start, by_name["b_max"].start) == (0.3, 0.7)


def test_docs_variable_table_matches():
    rows = {}
    text = DOCS.read_text()
    section = text[text.index("## Variables"):text.index("## Timing")]  # the plant FMU has a table of its own
    for line in section.splitlines():
        m = re.match(r"\| `([^`]+)` \| (\d+) \| (\w+) \| (\w+) \| ([^|]+) \|", line)
        if m:
            rows[m.group(1)] = (int(m.group(2)), m.group(3), m.group(4), m.group(5).strip())
    variables = model_variables()
    assert set(rows) == {v.name for v in variables}
    for v in variables:
        assert rows[v.name] == (v.vr, v.causality, v.variability, v.unit or "-")
