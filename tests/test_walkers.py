"""study walkers: every Exudyn walker a run confirmed, as a genome file that replays as the run scored it
and on the paper trial measured as paper-trial measures it (two commands, one trial, to the bit)."""
import csv
import json
from pathlib import Path

import pytest

from tailwalker.evolve.loading import load
from tailwalker.studies.cli import main
from tailwalker.studies.walkers import claim_walkers, file_name

RESULTS = Path(__file__).resolve().parents[1] / "docs" / "figures" / "results" / "calibrated-foot"
RUN = RESULTS / "levers" / "updown-seed3"


def rows(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def test_each_walker_is_a_genome_file_that_trial_replays_as_the_study_scores_it(tmp_path):
    out = tmp_path / "w"
    common = ["--engine", "mujoco", "--duration", "1.5"]
    assert main(["study", "walkers", "--run", str(RUN), *common, "--workers", "1", "--out", str(out)]) == 0
    table = rows(out / "walkers.csv")
    confirmed = json.loads((RUN / "confirm.json").read_text())["rows"]
    assert [r["walker"] for r in table] == [r["source"] for r in confirmed if r["exudyn_status"] == "ok"]
    (chosen,) = [r for r in table if r["selected"] == "True"]
    best = load(RUN / "best.json")
    assert load(out / chosen["genome"]).genes == best.genes
    for r in table[:2] + [chosen]:
        genome = load(out / r["genome"])
        assert genome.config.digest() == best.config.digest()  # the run's settings, as best.json records them
        assert main(["trial", "--genome", str(out / r["genome"]), *common, "--out", str(tmp_path / "t")]) == 0
        summary = json.loads((tmp_path / "t" / "summary.json").read_text())
        assert (repr(summary["fitness_m"]), summary["status"]) == (r["fitness_m"], r["status"])
    assert len({r["speed_first_segment_mps"] for r in table}) == len(table)  # each its own walk
    held = (out / "results.jsonl").read_text()
    assert main(["study", "walkers", "--run", str(RUN), *common, "--workers", "1", "--out", str(out)]) == 0
    assert (out / "results.jsonl").read_text() == held  # finished trials are not redone
    assert (out / "walkers.png").stat().st_size > 0


def test_the_committed_walkers_measure_the_reported_one_as_its_paper_trial_study_does():
    """No simulation: the committed study's row of the reported walker is the committed paper-trial
    study of the run, run in Exudyn, to the bit."""
    for name, run in [("updown-seed2", RESULTS / "levers" / "updown-seed2"), ("updown-seed3", RUN),
                      ("phase-seed2", RESULTS / "every-claim-phase-seed2"),
                      ("steep3-seed1", RESULTS / "levers" / "steep3-seed1"),
                      ("settled-seed1", RESULTS / "levers" / "settled-seed1"),
                      ("settled-seed2", RESULTS / "levers" / "settled-seed2"),
                      ("settled-seed3", RESULTS / "levers" / "settled-seed3")]:
        (chosen,) = [r for r in rows(RESULTS / "walkers" / name / "walkers.csv") if r["selected"] == "True"]
        paper = json.loads((run / "studies" / "paper-trial" / "summary.json").read_text())
        for key in ("fitness_m", "speed_first_segment_mps", "speed_last_segment_mps", "step_length_start_m"):
            assert chosen[key] == repr(paper[key]), key
    twelve = RESULTS / "walkers" / "updown-seed3" / "slope-range-12" / "generation-62-best" / "slope-range.csv"
    (row,) = rows(twelve)  # its genome file on slope-range in Exudyn: the run's own slope-range row
    assert row in rows(RUN / "studies" / "slope-range" / "slope-range.csv")


def test_a_run_without_confirmed_walkers_is_an_error_naming_it(tmp_path, capsys):
    for run, said in [(tmp_path, "confirm.json does not exist: expected a run screened in a fast engine"),
                      (RESULTS / "levers" / "refine-seed1",
                       "none of its 6 confirmed genomes walks every training profile in Exudyn"),
                      (tmp_path / "nothing", "run folder")]:
        assert main(["study", "walkers", "--run", str(run), "--out", str(tmp_path / "w")]) != 0
        err = capsys.readouterr().err
        assert said in err and "Traceback" not in err and len(err.strip().splitlines()) == 1


def test_claims_measures_the_named_walkers_beside_the_run(tmp_path, capsys):
    """``--claims W``: W's claims' studies run on W's genome file in the study's engine (its
    paper-trial study is its walkers.csv trial, to the bit), and claims/ puts the run's own column
    (its committed studies) beside W's; a name that is no walker's is a one-line error naming them."""
    out = tmp_path / "w"
    common = ["study", "walkers", "--run", str(RUN), "--engine", "mujoco", "--workers", "2", "--out", str(out),
              "--claims-preset", "smoke"]
    assert main([*common[:-4], "--out", str(tmp_path / "e"), "--claims", "nothing-such"]) != 0
    err = capsys.readouterr().err
    assert "--claims nothing-such: no such walker; expected all or some of generation-" in err and "Traceback" not in err
    assert not (tmp_path / "e").exists()  # the names are checked before any trial
    confirmed = json.loads((RUN / "confirm.json").read_text())["rows"]
    source = next(r["source"] for r in confirmed if r["exudyn_status"] == "ok" and not r.get("selected"))
    name = Path(file_name(source)).stem
    assert main([*common, "--claims", name]) == 0
    assert load(out / name / "best.json").genes == load(out / "genomes" / f"{name}.json").genes
    trial = next(r for r in rows(out / "walkers.csv") if Path(r["genome"]).stem == name)
    paper = json.loads((out / name / "studies" / "paper-trial" / "summary.json").read_text())
    assert repr(paper["fitness_m"]) == trial["fitness_m"]
    table = rows(out / "claims" / "claims.csv")
    assert [c for c in table[0] if c.endswith(": ours")] == [f"{RUN.name}: ours", f"{name}: ours"]
    assert main(["study", "claims", "--runs", str(RUN), "--out", str(tmp_path / "c")]) == 0
    alone = {r["claim"]: r[f"{RUN.name}: ours"] for r in rows(tmp_path / "c" / "claims.csv")}
    assert {r["claim"]: r[f"{RUN.name}: ours"] for r in table if r["claim"] in alone} == alone
    slopes = rows(out / name / "studies" / "slope-range" / "slope-range.csv")
    assert [float(r["slope_deg"]) for r in slopes] == [0.0, 4.0]  # the smoke preset's slopes


def test_claims_all_is_every_walker_but_the_reported_one_and_stands_alone():
    """``--claims all`` names every walker of the run but the reported one, as genome file stems in
    confirm.json's order; ``all`` beside names is an error saying it stands alone."""
    confirmed = json.loads((RUN / "confirm.json").read_text())["rows"]
    others = [r["source"] for r in confirmed if r["exudyn_status"] == "ok" and not r.get("selected")]
    assert claim_walkers(["all"], RUN) == [Path(file_name(s)).stem for s in others]
    with pytest.raises(ValueError, match="--claims all generation-62-best: all stands alone"):
        claim_walkers(["all", "generation-62-best"], RUN)
