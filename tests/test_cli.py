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
    for key in ("distance_m", "forward_m", "mean_speed_mps", "steady_speed_mps", "step_length_m", "status",
                "realtime_factor", "variant", "inputs"):
        assert key in summary
    keys = list(summary)
    assert keys[keys.index("distance_m") + 1] == "forward_m"  # beside eq. 15's distance
    x = np.loadtxt(out / "series.csv", delimiter=",", skiprows=1,
                   usecols=(out / "series.csv").read_text().split("\n", 1)[0].split(",").index("torso_x"))
    assert summary["forward_m"] == pytest.approx(x[-1] - x[0], abs=1e-5)  # signed: the torso's x, end less start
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
    (["study", "step-timing", "--genome", "GENOME", "--from", "6", "--to", "5"], "--from <= --to"),
    (["study", "step-timing", "--genome", "GENOME", "--to", "30"], "--to < --duration"),
    (["study", "step-timing", "--genome", "GENOME", "--profile", "shuffled-staircase", "--change", "9"], "--change 9"),
    (["study", "step-timing", "--genome", "GENOME", "--profile", "cliff"], "cliff"),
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
    assert {"fitness_m", "forward_m", "status", "realtime_factor", "scenario", "genes", "exudyn", "exudyn_module"} <= set(summary)
    keys = list(summary)
    assert keys[keys.index("distance_m") + 1] == "forward_m"
    header = (out / "series.csv").read_text().split("\n", 1)[0].split(",")
    x = np.loadtxt(out / "series.csv", delimiter=",", skiprows=1, usecols=header.index("torso_x"))
    assert summary["forward_m"] == pytest.approx(x[-1] - x[0], abs=1e-5)
    for name in ("series.csv", "outputs.png", "hidden.png", "ankles.png"):
        assert (out / name).stat().st_size > 0


def test_an_unknown_option_names_its_command_and_shows_its_usage(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["study", "slope-range", "--genome", "g.json", "--out", "o", "--slopes", "0,2"])
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[0].startswith("usage: tailwalker study slope-range")
    assert err[-1] == "tailwalker study slope-range: error: unrecognized arguments: --slopes 0,2"


def _commands(parser, path=()):
    """Every command of the command line that runs something (the leaves), as its argv prefix."""
    import argparse

    subs = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    if not subs:
        return [list(path)]
    return [c for a in subs for name, sub in a.choices.items() for c in _commands(sub, (*path, name))]


def _every_command():
    from tailwalker.studies.cli import build_parser

    return _commands(build_parser())


def test_the_command_list_has_every_command():
    found = {" ".join(c) for c in _every_command()}
    assert {"simulate", "trial", "evolve", "report", "reproduce", "fmu export", "study slope-range"} <= found


@pytest.mark.parametrize("command", _every_command(), ids=" ".join)
def test_an_unknown_option_is_named_even_when_required_ones_are_missing(command, capsys):
    """argparse checks the required options first: ``trial --bogus`` must still name --bogus."""
    with pytest.raises(SystemExit) as exc:
        main([*command, "--bogus"])
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[0].startswith(f"usage: tailwalker {' '.join(command)}")
    assert err[-1].startswith(f"tailwalker {' '.join(command)}: error: unrecognized arguments: --bogus")


def test_an_unknown_option_and_the_missing_required_ones_are_named_together(capsys):
    with pytest.raises(SystemExit):
        main(["trial", "--bogus"])
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert "unrecognized arguments: --bogus" in err and "--genome" in err and "--out" in err
    with pytest.raises(SystemExit):
        main(["study", "--bogus"])
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert err.startswith("tailwalker study: error: unrecognized arguments: --bogus") and "NAME" in err


def test_help_and_usage_still_show_what_is_required(capsys):
    """The first pass that looks for unknown arguments has nothing required: help and the usage of
    another error come from the real pass."""
    text = help_of(["study", "slope-range"], capsys)
    assert "--out OUT" in text and "[--out OUT]" not in text and "(--run RUN | --genome GENOME)" in text
    with pytest.raises(SystemExit):
        main(["trial", "--genome", "g.json"])
    err = capsys.readouterr().err
    assert "--genome GENOME" in err and "[--genome GENOME]" not in err and "required: --out" in err


def test_missing_required_options_alone_are_still_reported(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["trial"])
    assert exc.value.code == 2
    assert capsys.readouterr().err.strip().splitlines()[-1] == (
        "tailwalker trial: error: the following arguments are required: --genome, --out/-o")


class _Stream:
    def __init__(self, tty):
        self.text, self.tty = "", tty

    def write(self, s):
        self.text += s

    def flush(self):
        pass

    def isatty(self):
        return self.tty


def test_simulate_progress_is_plain_lines_in_a_log_and_a_bar_on_a_terminal():
    from tailwalker.model.cli import Progress

    log, term = _Stream(False), _Stream(True)
    for stream in (log, term):
        p = Progress(12.0, stream)
        for k in range(1, 1201):
            p(k * 0.01)
        p.close()
    assert "\r" not in log.text
    assert log.text.splitlines() == ["simulate: 0.0 / 12.0 s", "simulate: 5.0 / 12.0 s", "simulate: 10.0 / 12.0 s"]
    assert term.text.count("\r") == 13 and term.text.endswith("simulate:  12.0 / 12.0 s\n")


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
