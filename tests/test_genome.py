"""Genome layout, decoding, errors and file I/O (tailwalker.controller.genome)."""
import json
import math
import re
from pathlib import Path

import numpy as np
import pytest

from tailwalker.controller.genome import (
    GENE_COUNT, GENES, GenomeError, check_genome, decode, decode_values, load_genome, random_genome,
    save_genome,
)

DOCS = Path(__file__).resolve().parents[1] / "docs" / "controller.md"


def test_table_has_the_paper_layout():
    names = [g.name for g in GENES]
    assert GENE_COUNT == 24 and len(set(names)) == 24
    assert names[:2] == ["w_I_h1", "w_I_h2"]
    assert names[2:6] == ["w_h1_h1", "w_h1_h2", "w_h2_h1", "w_h2_h2"]
    assert names[6:14] == [f"w_h{j}_o{k}" for j in (1, 2) for k in (1, 2, 3, 4)]
    assert names[14:16] == ["tau_1", "tau_2"]
    assert names[16:23] == ["theta_I", "theta_h1", "theta_h2", "theta_o1", "theta_o2", "theta_o3", "theta_o4"]
    assert names[23] == "g"
    kinds = [g.kind for g in GENES]
    assert kinds.count("weight") == 14 and kinds.count("bias") == 7
    assert kinds.count("time_constant") == 2 and kinds.count("gain") == 1


@pytest.mark.parametrize("end", [0.0, 1.0])
def test_ranges_at_both_ends(end):
    net = decode([end] * GENE_COUNT)
    w, b, g, t = (-6.0, -4.0, -5.0, 0.1) if end == 0.0 else (6.0, 4.0, 5.0, 100.0)
    assert np.all(net.w_in == w) and np.all(net.w_hh == w) and np.all(net.w_ho == w)
    assert np.all(net.tau == t)
    assert net.theta_in == b and np.all(net.theta_h == b) and np.all(net.theta_o == b)
    assert net.gain == g


def test_logarithmic_time_constants():
    """tau_map = "log" maps the two time-constant genes onto [0.1, 100] s as 0.1 * 1000**gene (so 0.5
    gives the geometric mean, sqrt(10) s), encode inverts it, and every other gene maps linearly."""
    genes = [0.5] * GENE_COUNT
    log, linear = decode(genes, "log"), decode(genes)
    assert log.tau == pytest.approx([math.sqrt(10.0)] * 2, rel=1e-14) and linear.tau == pytest.approx([50.05] * 2, rel=1e-14)
    assert np.array_equal(decode([0.0] * GENE_COUNT, "log").tau, [0.1, 0.1])
    assert decode([1.0] * GENE_COUNT, "log").tau == pytest.approx([100.0, 100.0], rel=1e-14)
    for name in ("w_in", "w_hh", "w_ho", "theta_h", "theta_o"):
        assert np.array_equal(getattr(log, name), getattr(linear, name))
    assert log.theta_in == linear.theta_in and log.gain == linear.gain
    tau = GENES[14]
    for value in (0.1, 0.7, 2.0, 33.0, 100.0):
        assert tau.decode(tau.encode(value, "log"), "log") == pytest.approx(value, rel=1e-13)
        assert tau.decode(tau.encode(value)) == pytest.approx(value, rel=1e-13)
    assert GENES[0].encode(3.0, "log") == GENES[0].encode(3.0) == 0.75
    with pytest.raises(ValueError, match="tau_map = 'exp'"):
        decode(genes, "exp")


def test_each_gene_lands_in_its_place():
    """Give every gene a distinct value and find it where the equations read it."""
    genes = [(i + 1) / 100 for i in range(GENE_COUNT)]
    p = decode_values(genes)
    net = decode(genes)
    assert list(net.w_in) == [p[0], p[1]]
    # w_hh[to, from]: gene 4 is h1->h2, i.e. row 2 (h2), column 1 (h1)
    assert net.w_hh[0, 0] == p[2] and net.w_hh[1, 0] == p[3]
    assert net.w_hh[0, 1] == p[4] and net.w_hh[1, 1] == p[5]
    assert [net.w_ho[k, 0] for k in range(4)] == list(p[6:10])
    assert [net.w_ho[k, 1] for k in range(4)] == list(p[10:14])
    assert list(net.tau) == list(p[14:16])
    assert net.theta_in == p[16] and list(net.theta_h) == list(p[17:19])
    assert list(net.theta_o) == list(p[19:23]) and net.gain == p[23]
    assert p[0] == pytest.approx(-6 + 12 * 0.01) and p[14] == pytest.approx(0.1 + 99.9 * 0.15)


@pytest.mark.parametrize("genes, pattern", [
    ([0.5] * 23, "23 genes, expected 24"),
    ([0.5] * 25, "25 genes, expected 24"),
    ([0.5] * 4 + [1.01] + [0.5] * 19, r"gene 5 \(w_h2_h1\) = 1.01 is outside \[0, 1\]"),
    ([0.5] * 23 + [-0.1], r"gene 24 \(g\) = -0.1"),
    ([math.nan] + [0.5] * 23, "gene 1 .* = nan"),
    (["x"] * 24, "sequence of 24 numbers"),
])
def test_bad_genomes_name_the_gene(genes, pattern):
    with pytest.raises(GenomeError, match=pattern):
        decode(genes)
    assert issubclass(GenomeError, ValueError)


def test_random_genome_is_uniform_in_unit_cube():
    genes = random_genome(np.random.default_rng(0))
    assert len(genes) == 24 and all(0 <= g <= 1 for g in genes)
    assert check_genome(genes) == genes


def test_file_round_trip_and_errors(tmp_path):
    genes = random_genome(np.random.default_rng(1))
    path = tmp_path / "best.json"
    save_genome(path, genes, fitness=3.0)
    assert load_genome(path) == genes
    assert json.loads(path.read_text())["fitness"] == 3.0
    with pytest.raises(FileNotFoundError, match="does not exist"):
        load_genome(tmp_path / "missing.json")
    cases = {"bad.json": "{not json", "list.json": "[1, 2]", "nogenes.json": '{"g": []}',
             "strings.json": '{"genes": ["a"]}', "short.json": '{"genes": [0.5]}',
             "range.json": json.dumps({"genes": [0.5] * 23 + [2]})}
    for name, text in cases.items():
        (tmp_path / name).write_text(text)
        with pytest.raises(GenomeError, match=re.escape(name)):
            load_genome(tmp_path / name)


def test_docs_gene_table_matches():
    """docs/controller.md lists every gene, in order, with its range (so the docs cannot drift)."""
    rows = [line for line in DOCS.read_text().splitlines() if re.match(r"\|\s*\d+\s*\|", line)]
    assert len(rows) == GENE_COUNT
    for i, (row, gene) in enumerate(zip(rows, GENES)):
        cells = [c.strip() for c in row.strip("|").split("|")]
        assert cells[0] == str(i + 1) and cells[1] == f"`{gene.name}`"
        assert cells[3] == f"[{gene.low:g}, {gene.high:g}]"
