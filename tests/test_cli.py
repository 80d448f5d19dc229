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
