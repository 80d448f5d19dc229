"""The generated C header agrees with the Python genome and variable tables (tailwalker.fmu.codegen)."""
import re

from tailwalker.controller.genome import GENES
from tailwalker.fmu.codegen import generate_header
from tailwalker.fmu.sources import C_DIR
from tailwalker.fmu.variables import model_variables


def defines(text):
    return dict(re.findall(r"#define (\w+) (.+)", text))


def test_gene_indices_and_ranges_follow_the_genome_table():
    d = defines(generate_header(model_variables(), "{t}"))
    for i, gene in enumerate(GENES):
        assert d[f"TW_GENE_{gene.name.upper()}"] == str(i)
    low = [float(x) for x in d["TW_GENE_LOW_INIT"].strip("{} ").split(",")]
    high = [float(x) for x in d["TW_GENE_HIGH_INIT"].strip("{} ").split(",")]
    assert low == [g.low for g in GENES] and high == [g.high for g in GENES]


def test_core_uses_every_gene_define_exactly_once():
    """ctrnn_core.c reads each gene through its generated name, none twice, none hard-coded."""
    core = (C_DIR / "ctrnn_core.c").read_text()
    for gene in GENES:
        assert core.count(f"p[TW_GENE_{gene.name.upper()}]") == 1, gene.name
    assert not re.search(r"p\[\d+\]", core)


def test_variable_groups_and_metadata():
    variables = model_variables(genes=[0.25] * 24)
    text = generate_header(variables, "{t}")
    d = defines(text)
    assert d["TW_NUM_VARIABLES"] == str(len(variables))
    by_group = {}
    for v in variables:
        by_group.setdefault(v.group, v.vr)
    for group, first in by_group.items():
        assert d[f"TW_VR_{group.upper()}"] == str(first)
    rows = re.findall(r"\{ (\".*?\".*?) \}, \\", text)
    assert len(rows) == len(variables)
    gene_row = next(r for r in rows if r.startswith('"gene[1]"'))
    assert gene_row == '"gene[1]", 0, 7, 0.25, 0.0, 1.0'
