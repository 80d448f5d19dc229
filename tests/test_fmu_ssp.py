"""The closed loop as an SSP package (tailwalker.fmu.ssp, fmu export-loop): its structure, and libcosim
running it as tailwalker's own master does."""
import json
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy.ssp.ssd import read_ssd

from tailwalker.evolve.records import config_of_genome_file
from tailwalker.model.scenarios import get_scenario
from tailwalker.fmu.libcosim_run import run_ssp
from tailwalker.trial.loop import cosimulate
from tailwalker.fmu.slave import FmuController
from tailwalker.fmu.ssp import NAMESPACES, SSD_NAME, connections
from tailwalker.studies.cli import main

READER = Path(__file__).resolve().parents[1] / "studies" / "configs" / "slope-reader.json"
DURATION = 1.0


@pytest.fixture(scope="module")
def package(tmp_path_factory):
    """The hand-made slope reader's loop (its run config: minimal variant, slope in degrees, theta0
    up to 0.20 rad), 1 s of the paper scenario."""
    out = tmp_path_factory.mktemp("ssp") / "loop.ssp"
    assert main(["fmu", "export-loop", "--genome", str(READER), "--duration", str(DURATION), "-o", str(out)]) == 0
    return out


def _ssd(package):
    with zipfile.ZipFile(package) as zf:
        return ET.fromstring(zf.read(SSD_NAME)), zf.namelist()


def test_fmpy_accepts_the_ssd_and_it_holds_the_loop(package):
    ssd = read_ssd(str(package), validate=True)
    assert {c.name for c in ssd.system.elements} == {"controller", "plant"}
    root, names = _ssd(package)
    assert sorted(names) == ["SystemStructure.ssd", "resources/controller.fmu", "resources/plant.fmu"]
    ns = {k: v for k, v in NAMESPACES.items()}
    wired = [(c.get("startElement"), c.get("startConnector"), c.get("endElement"), c.get("endConnector"))
             for c in root.findall("ssd:System/ssd:Connections/ssd:Connection", ns)]
    assert wired == connections() and len(wired) == 5
    genes = json.loads(READER.read_text())["genes"]
    bound = {p.get("name"): float(p.find("ssv:Real", ns).get("value"))
             for p in root.findall(".//ssd:ParameterBinding//ssv:Parameter", ns)}
    assert bound == {f"gene[{i + 1}]": g for i, g in enumerate(genes)}
    experiment = root.find("ssd:DefaultExperiment", ns)
    assert float(experiment.get("stopTime")) == DURATION
    assert float(experiment.find(".//osp:FixedStepAlgorithm", ns).get("baseStepSize")) == 0.01


def test_libcosim_runs_the_loop_as_tailwalker_does(package):
    """The same controller outputs and torso trajectory, to the bit, as trial/loop.py's cosimulate
    with the settings `tailwalker trial` takes from the genome file."""
    _runs_as_tailwalker(package, READER)


@pytest.fixture(scope="module")
def settled(tmp_path_factory):
    """The slope reader as a run that settles its network 5 s before t = 0 records it, and its loop."""
    folder = tmp_path_factory.mktemp("settled")
    genome = json.loads(READER.read_text())
    genome["config"]["trial"]["network_settle"] = 5.0
    path = folder / "settled.json"
    path.write_text(json.dumps(genome))
    out = folder / "loop.ssp"
    assert main(["fmu", "export-loop", "--genome", str(path), "--scenario", "scenario-a", "--duration",
                 str(DURATION), "-o", str(out)]) == 0
    return path, out


def test_a_settled_runs_loop_starts_its_network_where_tailwalker_does(settled):
    """A genome whose run settles its network gets a controller FMU whose y starts at the state the
    network settles on at the scenario's first slope (10 degrees, scenario A) and a plant that
    starts at rest at the lean of that command: libcosim then runs the trial tailwalker runs."""
    genome, package = settled
    own = _runs_as_tailwalker(package, genome, "scenario-a")
    assert own.series["y1"][0] != 0.0


def _runs_as_tailwalker(package, genome, scenario="paper"):
    cfg = config_of_genome_file(genome)
    settings = cfg.settings
    genes = json.loads(genome.read_text())["genes"]
    own = cosimulate(FmuController(settings=settings.controller_settings), genes, settings.model,
                     get_scenario(scenario).slope, DURATION, dt=settings.communication_step,
                     settle=settings.network_settle)
    names = [f"plant.{n}" for n in ("torso_x", "torso_y", "torso_z", "distance", "status")] + \
            [f"controller.{n}" for n in ("f", "K", "theta0", "b")]
    got = run_ssp(package, settings.communication_step, DURATION, names)
    n = len(got.time)
    assert n == 100 and own.series["t"].size == n + 1
    for k in ("torso_x", "torso_y", "torso_z"):
        assert np.abs(got.values[f"plant.{k}"] - own.series[k][1:]).max() <= 1e-9, k
    # the controller's outputs after step k are what the plant applies over step k + 1 (series row k + 2)
    for k in ("f", "K", "theta0", "b"):
        assert np.array_equal(got.values[f"controller.{k}"][:-1], own.series[k][2:]), k
    assert got.values["plant.distance"][-1] == pytest.approx(own.distance, abs=1e-12)
    assert set(got.values["plant.status"]) == {0}
    return own


def test_fmpy_simulate_ssp_runs_it_with_its_own_scheme(package):
    """fmpy's simulate_ssp sets every connector to 0 before the first step (the plant's first step
    runs with f = K = theta0 = b = 0) and ignores parameter bindings: it runs the package, but not
    as the fixed-step loop (docs/fmu.md gives the difference)."""
    from fmpy.ssp.simulation import simulate_ssp

    result = simulate_ssp(str(package), stop_time=DURATION, step_size=0.01)
    assert len(result) == 100 and set(result["plant.status"]) == {0}
    cfg = config_of_genome_file(READER)
    settings = cfg.settings
    genes = json.loads(READER.read_text())["genes"]
    own = cosimulate(FmuController(settings=settings.controller_settings), genes, settings.model,
                     get_scenario("paper").slope, DURATION, dt=0.01)
    assert np.abs(result["plant.torso_x"] - own.series["torso_x"][1:]).max() > 1e-3  # measured: 7.7 mm


@pytest.mark.parametrize("args, message", [
    (["--genome", "{tmp}/missing.json"], "does not exist"),
    (["--genome", str(READER), "--scenario", "nowhere"], "unknown scenario 'nowhere'"),
    (["--genome", str(READER), "-o", "{tmp}/loop.zip"], "must end in .ssp"),
])
def test_user_errors_exit_2_with_one_line(tmp_path, capsys, args, message):
    argv = ["fmu", "export-loop", "-o", str(tmp_path / "loop.ssp")] + [a.format(tmp=tmp_path) for a in args]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1
