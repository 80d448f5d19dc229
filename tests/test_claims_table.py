"""studies/claims_table.py: which claims hold, per run, read from the runs' studies (no simulation)."""
import csv

import pytest

from tailwalker.studies import claims_table
from tailwalker.studies.claims import Verdict
from tailwalker.studies.claims_table import column_label, study

from test_report import paper_trial, scenarios_csv, segment, slope_csv


def runs(tmp_path):
    a, b = tmp_path / "seed1", tmp_path / "seed2"
    slope_csv(a / "studies" / "slope-range" / "slope-range.csv", {s: True for s in range(-2, 13)})
    slope_csv(b / "studies" / "slope-range" / "slope-range.csv", {s: s < 10 for s in range(-2, 13)})
    scenarios_csv(a, ["scenario-a,True,ok,4.8,4.8,0.1,35,35,-2,0.14,0.11", "level-60,True,ok,9.9,9.9,0.1,60,60,0,0.16,0.12"])
    scenarios_csv(b, ["scenario-a,False,fell,1.1,1.0,0.1,35,12.5,6,0.1,0.08"])
    return [a, b]


def test_one_row_per_claim_and_a_column_pair_per_run(tmp_path):
    rows = study(runs(tmp_path), tmp_path / "out")
    by_what = {r["what"].split(" (")[0].split(":")[0]: r for r in rows}
    slopes = by_what["constant slopes walked onto after level ground"]["runs"]
    assert [c["holds"].grid for c in slopes] == ["yes", "no"]
    scen = by_what["scenario-a"]["runs"]
    assert scen[0]["holds"] == Verdict("yes") and str(scen[1]["holds"]).startswith("no (fell at 12.5 s")
    level = by_what["level-60"]["runs"]
    assert level[0]["holds"].held is True and level[1] == {"run": "seed2", "ours": None, "holds": None}  # not run there
    with open(tmp_path / "out" / "claims.csv", newline="") as fh:
        table = list(csv.reader(fh))
    assert table[0] == ["claim", "paper", "held by", "seed1: ours", "seed1: holds", "seed2: ours", "seed2: holds"]
    assert len(table) == 1 + len(rows)
    held = {r[0].split(" (")[0].split(":")[0]: r[2] for r in table[1:]}
    assert held["constant slopes walked onto after level ground"] == "1 of 2"
    assert held["level-60"] == "1 of 1"  # seed2 did not run it: not counted
    assert by_what["scenario-a"]["held_by"] == (1, 2)
    for name in ("claims.csv", "claims.json", "claims.png"):
        assert (tmp_path / "out" / name).stat().st_size > 0


def test_a_missing_run_folder_is_named(tmp_path):
    with pytest.raises(FileNotFoundError, match="nowhere"):
        study([tmp_path / "nowhere"], tmp_path / "out")


@pytest.mark.parametrize("holds, text, expected", [
    (Verdict("yes"), "yes", "yes"), (Verdict("yes", "follows the slope"), "yes (follows the slope)", "yes"),
    (Verdict("no"), "no", "no"), (Verdict("no", "fell at 3.4 s on 10 deg"), "no (fell at 3.4 s on 10 deg)", "no"),
    (Verdict("not measured", "paper-reversed fell at 2.6 s"), "not measured (paper-reversed fell at 2.6 s)", "other"),
    (Verdict("not comparable", "the paper scores one profile"), "not comparable (the paper scores one profile)", "other")])
def test_not_measured_is_neither_held_nor_failed(holds, text, expected):
    """A claim the run could not measure, or one with no paper counterpart (a fitness over several
    profiles), shows as "-" in the grid, not as "no"; the verdict's text is what the tables print."""
    assert holds.grid == expected and str(holds) == text


def test_a_verdict_is_one_of_four():
    with pytest.raises(ValueError, match="verdict 'maybe'"):
        Verdict("maybe")


def test_long_run_names_wrap_at_their_hyphens():
    assert column_label("every-claim-centre-seed1") == "every-claim-\ncentre-seed1"
    assert column_label("paper-seed1") == "paper-seed1"


def test_row_labels_cut_at_the_end_unless_two_would_read_the_same():
    """A long claim is cut at its end; two claims that differ only past the cut (the fitness rows of
    runs trained on differently described profiles) keep their ends, so the grid tells them apart."""
    base = "best fitness: mean eq. 15 distance over 6 profiles (paper, paper-reversed, down-up), 25 s each"
    whats = ["short claim", base + ", in 2 draws", base + ", on drawn grounds", "x" * 70]
    labels = claims_table.row_labels(whats)
    assert labels[0] == "short claim" and labels[3] == "x" * 58 + "..."
    assert labels[1] != labels[2] and labels[1].endswith("in 2 draws") and labels[2].endswith("drawn grounds")
    assert all(len(label) <= 61 for label in labels)  # 58 characters and "..."


def test_the_grid_states_the_one_sided_rule_and_each_row_its_floor(tmp_path, monkeypatch):
    """A speed of 0.122 m/s on 8 deg holds the paper's 0.08 m/s: the grid's title says the rule is a
    floor at 0.8 times the paper's value, and the row's paper column says "holds from 0.064"."""
    run = tmp_path / "seed1"
    paper_trial(run, "ok", [segment(0, 0, 4.99, 0.14, 0.11), segment(8, 20, 24.99, 0.122, 0.09)], 25.0, 8.0)
    titles = []
    monkeypatch.setattr(claims_table, "wrapped_title", lambda fig, title, **kw: titles.append(title))
    rows = study([run], tmp_path / "out")
    assert titles and "holds from 0.8 times the paper's value up (a floor" in titles[0]
    with open(tmp_path / "out" / "claims.csv", newline="") as fh:
        table = {r["claim"]: r for r in csv.DictReader(fh)}
    row = table["mean speed on the 8 deg step, 20.0-25.0 s"]
    assert row["paper"] == "0.08 m/s (section 6, Fig. 14a); holds from 0.064"
    assert row["seed1: ours"] == "0.122 m/s" and row["seed1: holds"] == "yes"
    assert len(rows) == len(table)


def test_a_study_rows_walks_column_reads_as_the_bool_it_wrote():
    from tailwalker.studies.claims import limits, walks

    assert walks({"walks": "True"}) is True and walks({"walks": "False"}) is False
    rows = [{"slope_deg": str(s), "walks": str(s <= 4)} for s in (-2, 0, 2, 4, 6)]
    assert limits(rows) == (4.0, -2.0)
    with pytest.raises(ValueError, match="walks = 'yes', expected True or False"):
        walks({"walks": "yes"})


def test_the_command_names_the_claims_fewest_runs_hold(tmp_path, capsys):
    import argparse

    claims_table.main(argparse.Namespace(runs=runs(tmp_path), out=tmp_path / "out"))
    said = [line for line in capsys.readouterr().out.splitlines() if line.startswith("held by")]
    assert said and all(line.startswith("held by 1 of 2 runs: ") for line in said)
    assert any("constant slopes walked onto after level ground" in line for line in said)
