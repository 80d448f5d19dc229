"""``tailwalker fmu export`` (tailwalker.studies.fmu_cli)."""
import json

import pytest
from fmpy import read_model_description

from tailwalker.studies.cli import main


def test_export_with_genome(tmp_path, capsys):
    genome = tmp_path / "g.json"
    genome.write_text(json.dumps({"genes": [0.25] * 24, "fitness": 1.0}))
    out = tmp_path / "c.fmu"
    assert main(["fmu", "export", "--fmi-version", "3", "--genome", str(genome), "--integrator", "euler",
                 "-o", str(out)]) == 0
    assert "wrote" in capsys.readouterr().out
    md = read_model_description(str(out))
    starts = {v.name: v.start for v in md.modelVariables}
    assert md.fmiVersion == "3.0" and float(starts["gene[24]"]) == 0.25 and int(starts["integrator"]) == 0


def test_export_of_a_run_genome_keeps_its_settings(tmp_path, capsys):
    """A genome file with its run's config (best.json) exports an FMU whose start values are the
    settings the genome was evolved with: here the slope reader's theta0 range up to 0.20 rad and its
    slope in degrees; an option overrides its part only."""
    from pathlib import Path

    genome = Path(__file__).resolve().parents[1] / "studies" / "configs" / "slope-reader.json"
    out = tmp_path / "reader.fmu"
    assert main(["fmu", "export", "--genome", str(genome), "--internal-step", "0.002", "-o", str(out)]) == 0
    assert "the genome file's run config" in capsys.readouterr().out
    starts = {v.name: v.start for v in read_model_description(str(out)).modelVariables}
    assert float(starts["theta0_max"]) == 0.2 and float(starts["slope_scale"]) == pytest.approx(57.29577951308232)
    assert float(starts["internal_step"]) == 0.002 and int(starts["integrator"]) == 1
    plain = tmp_path / "g.json"
    plain.write_text(json.dumps({"genes": [0.25] * 24}))
    assert main(["fmu", "export", "--genome", str(plain), "-o", str(tmp_path / "p.fmu")]) == 0
    starts = {v.name: v.start for v in read_model_description(str(tmp_path / "p.fmu")).modelVariables}
    assert float(starts["theta0_max"]) == 0.12 and float(starts["slope_scale"]) == 1.0


@pytest.mark.parametrize("args, message", [
    (["--genome", "{tmp}/missing.json"], "does not exist"),
    (["--genome", "{tmp}/bad.json"], "gene 1"),
    (["-o", "{tmp}/x.zip"], "must end in .fmu"),
])
def test_user_errors_exit_2_with_one_line(tmp_path, capsys, args, message):
    (tmp_path / "bad.json").write_text(json.dumps({"genes": [2] + [0.5] * 23}))
    argv = ["fmu", "export", "-o", str(tmp_path / "c.fmu")] + [a.format(tmp=tmp_path) for a in args]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1


def test_bad_option_values_exit_2():
    for argv in (["fmu", "export", "--fmi-version", "4", "-o", "x.fmu"],
                 ["fmu", "export", "--internal-step", "-1", "-o", "x.fmu"]):
        with pytest.raises(SystemExit) as info:
            main(argv)
        assert info.value.code == 2


def test_export_of_a_log_tau_run_keeps_its_map(tmp_path):
    """A run evolved with [trial] tau_map = "log" exports an FMU that starts with tau_map = 1, so run
    by another tool on its start values alone (fmpy's simulate_fmu, no parameter set) it decodes the
    genes as the run did: its outputs are the log-map reference's, not the linear one's."""
    import numpy as np
    from fmpy import simulate_fmu

    from tailwalker.controller import ControllerSettings, ReferenceController

    genes = [0.25] * 24
    genome = tmp_path / "best.json"
    genome.write_text(json.dumps({"genes": genes, "config": {"trial": {"tau_map": "log"}}}))
    out = tmp_path / "log.fmu"
    assert main(["fmu", "export", "--genome", str(genome), "-o", str(out)]) == 0
    starts = {v.name: v.start for v in read_model_description(str(out)).modelVariables}
    assert int(starts["tau_map"]) == 1 and int(starts["integrator"]) == 1
    result = simulate_fmu(str(out), stop_time=3.0, step_size=0.01, output_interval=0.01, output=["theta0"])
    theta0 = {}
    for tau_map in ("log", "linear"):
        ref = ReferenceController(ControllerSettings(tau_map=tau_map))
        ref.reset(genes)
        theta0[tau_map] = [ref.outputs.theta0] + [ref.step(0.0, 0.01).theta0 for _ in range(300)]
    assert np.abs(result["theta0"] - theta0["log"]).max() <= 1e-12
    assert np.abs(result["theta0"] - theta0["linear"]).max() > 1e-4


def test_export_plant_of_a_run_genome_starts_at_its_controller_outputs(tmp_path, capsys):
    """From the slope reader's file: its run's model (minimal variant) and scenario, and the inputs'
    start values its controller's outputs at t = 0 with its run's settings (theta0 range, degrees)."""
    import zipfile
    from pathlib import Path

    from tailwalker.controller import ReferenceController
    from tailwalker.evolve.records import config_of_genome_file

    genome = Path(__file__).resolve().parents[1] / "studies" / "configs" / "slope-reader.json"
    out = tmp_path / "biped.fmu"
    assert main(["fmu", "export-plant", "--genome", str(genome), "-o", str(out)]) == 0
    assert "minimal variant" in capsys.readouterr().out
    starts = {v.name: v.start for v in read_model_description(str(out)).modelVariables}
    settings = config_of_genome_file(genome).settings.controller_settings
    expected = ReferenceController(settings).reset(json.loads(genome.read_text())["genes"])
    assert [float(starts[n]) for n in ("f", "K", "theta0", "b")] == list(expected)
    with zipfile.ZipFile(out) as zf:
        assert json.loads(zf.read("resources/plant.json"))["model"]["solver"]["variant"] == "minimal"
    profile = tmp_path / "ramp.csv"
    profile.write_text("time_s,slope_deg\n0,0\n2,3\n")
    assert main(["fmu", "export-plant", "--scenario", str(profile), "--variant", "minimal", "--slope-source", "input",
                 "-o", str(out)]) == 0
    starts = {v.name: v.start for v in read_model_description(str(out)).modelVariables}
    assert json.loads(starts["scenario"])["slopes_deg"] == [0.0, 3.0] and int(starts["slope_source"]) == 1
    assert float(starts["K"]) == 9.5  # no genome: the paper's flat-ground gait


@pytest.mark.parametrize("args, message", [
    (["--genome", "{tmp}/missing.json"], "does not exist"),
    (["--scenario", "nowhere"], "unknown scenario 'nowhere'"),
    (["--config", "{tmp}/missing.toml"], "does not exist"),
    (["-o", "{tmp}/x.zip"], "must end in .fmu"),
])
def test_export_plant_user_errors_exit_2_with_one_line(tmp_path, capsys, args, message):
    argv = ["fmu", "export-plant", "-o", str(tmp_path / "p.fmu")] + [a.format(tmp=tmp_path) for a in args]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1
