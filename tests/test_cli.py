"""The command line: outputs written, bad input answered with one line and exit code 2."""
import json

import numpy as np
import pytest

from tailwalker.controller.genome import random_genome, save_genome
from tailwalker.studies.cli import main


def test_simulate_writes_its_outputs(tmp_path):
    out = tmp_path / "walk"
    assert main(["simulate", "--duration", "1.5", "--variant", "minimal", "--slopes", "0,2",
                 "--slope-period", "1", "--theta0", "0.06,0.07", "--out", str(out)]) == 0
    summary = json.loads((out / "summary.json").read_text())
    for key in ("distance_m", "mean_speed_mps", "steady_speed_mps", "step_length_m", "status", "realtime_factor",
                "variant", "inputs"):
        assert key in summary
    assert summary["variant"] == "minimal" and summary["inputs"]["theta0_rad"] == [0.06, 0.07]
    assert summary["exudyn_module"] in ("exudynCPP", "exudynCPPfast") and summary["exudyn"]  # the round-off's source
    for name in ("series.csv", "steps.csv", "gait.png"):
        assert (out / name).stat().st_size > 0
    header = (out / "series.csv").read_text().splitlines()[0].split(",")
    assert {"t", "torso_x", "ankle_left_q", "tail_energy", "theta0"} <= set(header)


@pytest.mark.parametrize("argv, word", [
    (["simulate", "--K", "abc"], "--K"),
    (["simulate", "--duration", "-1"], "--duration"),
    (["simulate", "--variant", "floppy"], "--variant"),
    (["simulate", "--K", "1.0", "--duration", "1"], "cannot hold"),
    (["simulate", "--config", "missing.toml"], "missing.toml"),
    (["trial", "--genome", "missing.json"], "missing.json"),
    (["trial", "--genome", "GENOME", "--scenario", "cliff"], "cliff"),
    (["nonsense"], "nonsense"),
    (["study", "nonsense"], "nonsense"),
    (["study", "scenarios", "--genome", "GENOME", "--profile", "missing.toml"], "missing.toml"),
    (["study", "slope-range", "--genome", "GENOME", "--from", "5", "--to", "1"], "--from"),
    (["study", "paper-trial", "--run", "no-such-run"], "no-such-run"),
    (["evolve", "--generations", "0"], "generations"),
    (["simulate", "--slopes", "0,2", "--theta0", "0.06,0.06,0.07"], "--theta0 0.06,0.06,0.07: 3 values for 2 slopes"),
    (["simulate", "--slopes", "0,2,4", "--f", "0.6,0.7"], "--f 0.6,0.7: 2 values for 3 slopes"),

])
def test_bad_input_exits_2_with_one_line(argv, word, tmp_path, capsys):
    genome = tmp_path / "g.json"
    save_genome(genome, random_genome(np.random.default_rng(0)))
    argv = [str(genome) if a == "GENOME" else a for a in argv] + ["--out", str(tmp_path / "o")]
    with pytest.raises(SystemExit) as exc:
        code = main(argv)
        raise SystemExit(code)
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert any(word in line for line in err)
    assert not any("Traceback" in line for line in err)


@pytest.mark.parametrize("argv", [["evolve", "--resume", "no-such-run"], ["report", "no-such-run"],
                                  ["evolve", "--out", "a", "--resume", "b"]])
def test_bad_run_folders(argv, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and ("no-such-run" in err[0] or "either" in err[0])


def test_bad_config_value(tmp_path, capsys):
    cfg = tmp_path / "c.toml"
    cfg.write_text("[robot]\nm_tail = -2.0\n")
    assert main(["simulate", "--config", str(cfg), "--out", str(tmp_path / "o")]) == 2
    assert "robot.m_tail" in capsys.readouterr().err


@pytest.mark.parametrize("config, expected", [(5, "must be an object"), ({"trial": {"duration": -1}}, "config: ")])
def test_trial_bad_config_in_genome_file(tmp_path, capsys, config, expected):
    genome = tmp_path / "g.json"
    genome.write_text(json.dumps({"genes": list(random_genome(np.random.default_rng(5))), "config": config}))
    assert main(["trial", "--genome", str(genome), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "g.json" in err[0] and expected in err[0]
    assert not (tmp_path / "o").exists()  # refused before any simulation


def test_trial_writes_its_outputs(tmp_path):
    genome = tmp_path / "g.json"
    save_genome(genome, random_genome(np.random.default_rng(5)))
    out = tmp_path / "trial"
    assert main(["trial", "--genome", str(genome), "--scenario", "paper", "--duration", "1",
                 "--variant", "minimal", "--out", str(out)]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert {"fitness_m", "status", "realtime_factor", "scenario", "genes", "exudyn", "exudyn_module"} <= set(summary)
    for name in ("series.csv", "outputs.png", "hidden.png", "ankles.png"):
        assert (out / name).stat().st_size > 0


def test_an_unknown_option_names_its_command_and_shows_its_usage(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["study", "slope-range", "--genome", "g.json", "--out", "o", "--slopes", "0,2"])
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[0].startswith("usage: tailwalker study slope-range")
    assert err[-1] == "tailwalker study slope-range: error: unrecognized arguments: --slopes 0,2"


def help_of(argv, capsys):
    with pytest.raises(SystemExit):
        main([*argv, "--help"])
    return capsys.readouterr().out


@pytest.mark.parametrize("argv", [["simulate"], ["trial"], ["evolve"], ["reproduce"], ["report"],
                                  *[["study", name] for name in ("geometry", "parameter-ranges", "slope-range",
                                                                 "initial-conditions", "scenarios", "paper-trial",
                                                                 "animation", "seeds")]])
def test_help_has_no_markup_and_shows_defaults(argv, capsys):
    text = help_of(argv, capsys)
    assert "`" not in text and " issue" not in text and ".py" not in text
    assert "\n\n" in text.split("options:")[0]  # a description, beyond the usage
    for line in text.splitlines():
        assert len(line) <= 100, line
    flat = " ".join(text.split())
    if argv == ["simulate"]:
        text = flat
        assert "(default: 25.0)" in text and "(default: 0.06)" in text and "(default: constant)" in text


def test_each_study_describes_itself_and_only_parallel_ones_take_workers(capsys):
    ranges, starts = help_of(["study", "slope-range"], capsys), help_of(["study", "initial-conditions"], capsys)
    assert ranges.split("options:")[0].split("\n\n", 1)[1] != starts.split("options:")[0].split("\n\n", 1)[1]
    assert "--workers" in ranges and "--workers" not in help_of(["study", "seeds"], capsys)
    assert "--workers" not in help_of(["study", "paper-trial"], capsys)


def test_ctrl_c_in_evolve_says_how_to_resume(tmp_path, monkeypatch, capsys):
    """Interrupted once the run's checkpoint exists, evolve names the resume command."""
    from tailwalker.evolve import evolution

    def interrupted(cfg, run, *a, **k):
        run.mkdir(parents=True)
        (run / "checkpoint.json").write_text("{}")
        raise KeyboardInterrupt

    monkeypatch.setattr(evolution, "evolve", interrupted)
    run = tmp_path / "run"
    assert main(["evolve", "--out", str(run), "--workers", "1"]) == 130
    assert capsys.readouterr().err.strip() == f"tailwalker evolve: interrupted; continue with: tailwalker evolve --resume {run}"
    assert json.loads((run / "commands.jsonl").read_text())["ended"] == "interrupted"
