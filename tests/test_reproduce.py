"""The whole pipeline end to end on the smallest preset: evolution, every study, the report."""
import json

import pytest

from tailwalker.studies.cli import main


@pytest.fixture(scope="module")
def smoke_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduce") / "run"
    assert main(["reproduce", "--preset", "smoke", "--out", str(out), "--workers", "2", "--seed", "3"]) == 0
    return out


def test_everything_is_written(smoke_run):
    for name in ("checkpoint.json", "generations.csv", "best.json", "best.fmu", "fitness.png", "report.md",
                 "report.html"):
        assert (smoke_run / name).is_file(), name
    st = smoke_run / "studies"
    for name in ("paper-trial/outputs.png", "paper-trial/segments.csv", "paper-trial/limit_cycles.png",
                 "slope-range/slope-range.csv", "slope-range/slope-range.png",
                 "initial-conditions/initial-conditions.csv", "scenarios/scenarios.csv", "scenarios/scenario-a.png",
                 "scenarios/scenario-a_segments.csv",
                 "parameter-ranges/walking_ranges.csv", "parameter-ranges/heatmap.png", "animation/walk.gif"):
        assert (st / name).stat().st_size > 0, name
    assert "mean_theta0" in (st / "scenarios" / "scenario-a_segments.csv").read_text().splitlines()[0]
    report = (smoke_run / "report.md").read_text()
    assert "| best fitness" in report and "## Provenance" in report and "exudyn" in report
    # the command that made the report, though the log records it only once it has ended
    assert f"tailwalker reproduce --preset smoke --out {smoke_run} --workers 2 --seed 3 (running: it wrote this report)" in report
    html = (smoke_run / "report.html").read_text()
    assert html.count("data:image/png;base64,") >= 10


def test_rerun_continues_without_redoing(smoke_run, capsys):
    before = json.loads((smoke_run / "checkpoint.json").read_text())
    assert main(["reproduce", "--preset", "smoke", "--out", str(smoke_run), "--workers", "1", "--seed", "3"]) == 0
    assert json.loads((smoke_run / "checkpoint.json").read_text()) == before
    assert "already in" in capsys.readouterr().err


def test_another_config_in_the_same_folder_is_refused(smoke_run, capsys):
    assert main(["reproduce", "--preset", "smoke", "--out", str(smoke_run), "--seed", "4"]) == 2
    assert "another config" in capsys.readouterr().err


def test_generations_override_reaches_the_config(smoke_run, capsys):
    """``--generations`` replaces the preset's number: the smoke preset's own 2 continues the run,
    3 is another config for the same folder, 0 is named as out of range."""
    assert main(["reproduce", "--preset", "smoke", "--out", str(smoke_run), "--seed", "3", "--workers", "1",
                 "--generations", "2"]) == 0
    assert main(["reproduce", "--preset", "smoke", "--out", str(smoke_run), "--seed", "3", "--generations", "3"]) == 2
    assert "another config" in capsys.readouterr().err
    assert main(["reproduce", "--preset", "smoke", "--out", str(smoke_run), "--seed", "3", "--generations", "0"]) == 2
    assert "evolution.generations" in capsys.readouterr().err


def test_dask_runs_the_evolution_on_the_scheduler_it_names(monkeypatch, tmp_path):
    """``reproduce --dask ADDRESS`` hands the address to the evolution's evaluator (a Dask run equals a
    local one to the bit: tests/test_evolution.py); without it the trials run on local processes."""
    from tailwalker.studies import reproduce

    made = []

    class Stop(Exception):
        pass

    def evaluator(workers, dask=None):
        made.append((workers, dask))
        return type("E", (), {"close": lambda self: None})()

    def evolve(*args, **kwargs):
        raise Stop

    monkeypatch.setattr(reproduce, "make_evaluator", evaluator)
    monkeypatch.setattr(reproduce, "evolve", evolve)
    for extra in (["--dask", "tcp://scheduler:8786"], []):
        with pytest.raises(Stop):
            main(["reproduce", "--preset", "smoke", "--out", str(tmp_path / "run"), "--workers", "2", *extra])
    assert made == [(2, "tcp://scheduler:8786"), (2, None)]
