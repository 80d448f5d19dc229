"""The plant FMU (tailwalker.fmu.plant_*): its description, and fmpy and libcosim against the Python plant."""
import json
import math
import subprocess
import sys
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest
from fmi_helpers import started_slave
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from tailwalker.fmu.libcosim_run import run_fmu
from tailwalker.fmu.plant_export import export_plant_fmu
from tailwalker.fmu.plant_setup import FLAT_GROUND_COMMAND, PlantSetup, communication_time, scenario_text
from tailwalker.fmu.plant_variables import PLANT_VARIABLES, SLOPE_FROM_INPUT
from tailwalker.model.parameters import ModelParameters
from tailwalker.model.run import run
from tailwalker.model.command import GaitCommand
from tailwalker.model.slope import SlopeProfile

MINIMAL = ModelParameters().replace(solver={"variant": "minimal"})
STATE = ["torso_x", "torso_y", "torso_z", "roll", "tail_energy"]
#: slope table: 0, then 3 degrees from 0.3 s (a step inside the first second)
STEP_TABLE = {"name": "step", "duration": 1.0, "times": [0.0, 0.3], "slopes_deg": [0.0, 3.0]}


@pytest.fixture(scope="module")
def plant(tmp_path_factory):
    """The default plant FMU: redundant variant, paper scenario, the paper's flat-ground inputs."""
    return export_plant_fmu(tmp_path_factory.mktemp("plant") / "biped.fmu")


def test_fmpy_validation_finds_no_problem_and_the_description_is_complete(plant):
    assert validate_fmu(str(plant)) == []
    md = read_model_description(str(plant))
    by_name = {v.name: v for v in md.modelVariables}
    assert list(by_name) == [v.name for v in PLANT_VARIABLES]
    assert by_name["status"].type == "Integer" and by_name["status"].variability == "discrete"
    assert [float(by_name[n].start) for n in ("f", "K", "theta0", "b")] == [0.6, 9.5, 0.06, 0.5]
    assert by_name["scenario"].start == "paper" and int(by_name["slope_source"].start) == 0
    assert by_name["torso_x"].unit == "m" and by_name["f"].unit == "Hz"
    assert md.generationDateAndTime and md.generationTool.startswith("tailwalker.fmu.plant_export")
    with zipfile.ZipFile(plant) as zf:
        root = ET.fromstring(zf.read("modelDescription.xml"))
        assert json.loads(zf.read("resources/plant.json"))["model"]["solver"]["variant"] == "redundant"
    outputs = [v.name for v in PLANT_VARIABLES if v.causality == "output"]
    initial = root.findall("ModelStructure/InitialUnknowns/Unknown")
    assert [md.modelVariables[int(u.get("index")) - 1].name for u in initial] == outputs


def test_each_setup_has_its_own_guid_and_start_values_to_the_bit(tmp_path, plant):
    command = GaitCommand(0.6123456789012345, 9.1, 0.1 + 0.2, 0.45)
    other = export_plant_fmu(tmp_path / "other.fmu", PlantSetup(model=MINIMAL, command=command,
                                                                scenario=scenario_text(STEP_TABLE)))
    md = read_model_description(str(other))
    assert md.guid != read_model_description(str(plant)).guid
    starts = {v.name: v.start for v in md.modelVariables}
    assert float(starts["f"]) == command.f and float(starts["theta0"]) == 0.1 + 0.2


def test_fmpy_runs_it_as_the_python_plant(plant):
    """fmpy steps by differences of its time grid (0.01, 0.009999999999999998, ...): the plant
    still takes tailwalker's steps and gives the Python plant's trajectory to the bit."""
    ref = run(ModelParameters(), FLAT_GROUND_COMMAND, SlopeProfile.staircase([0, 2, 4, 6, 8], 5.0), 1.0)
    result = simulate_fmu(str(plant), stop_time=1.0, step_size=0.01, output_interval=0.01, output=STATE)
    assert len(result) == len(ref.series["t"]) == 101
    for name in STATE:
        assert np.abs(result[name] - ref.series[name]).max() <= 1e-9, name


def test_libcosim_runs_it_as_the_python_plant_with_the_slope_from_its_input(tmp_path):
    """The minimal variant with slope_source = 1: libcosim sets slope_in (a staircase) before each step."""
    path = export_plant_fmu(tmp_path / "p.fmu", PlantSetup(model=MINIMAL, slope_source=SLOPE_FROM_INPUT))
    slope = SlopeProfile.staircase([0, 2, 5], 0.35)
    got = run_fmu(path, 0.01, 1.0, STATE + ["slope", "status"], inputs=lambda t: {"slope_in": slope(t)})
    ref = run(MINIMAL, FLAT_GROUND_COMMAND, slope, 1.0)
    for name in STATE:
        assert np.abs(got.values[name] - ref.series[name][1:]).max() <= 1e-9, name
    assert got.values["slope"][-1] == pytest.approx(math.radians(5)) and set(got.values["status"]) == {0}


def test_a_fall_sets_status_and_the_plant_stays(tmp_path):
    """Legs 0.5 rad from their feet topple the robot at 0.98 s: status 1 from then on, plant_time
    and the distance stay, every step still returns OK."""
    path = export_plant_fmu(tmp_path / "p.fmu", PlantSetup(model=MINIMAL))
    result = simulate_fmu(str(path), stop_time=1.5, step_size=0.01, output_interval=0.01,
                          start_values={"theta0": 0.5 - MINIMAL.actuator.ankle_zero},
                          output=["status", "plant_time", "distance"])
    fell = np.flatnonzero(result["status"] == 1)
    assert fell.size and set(result["status"][:fell[0]]) == {0} and set(result["status"][fell[0]:]) == {1}
    assert 0.8 < result["plant_time"][fell[0]] < 1.2
    assert len(set(result["plant_time"][fell[0]:])) == 1 and len(set(result["distance"][fell[0]:])) == 1


def test_communication_points_snap_to_the_step_grid():
    t = 0.0
    for _ in range(500):
        t += 0.01
    assert t != 5.0 and communication_time(t, 0.01) == 500 * 0.01 == 5.0
    assert communication_time(0.015, 0.01) == 0.015  # off the grid: as it is
    assert communication_time(3 * 0.1 + 1e-12, 0.1) == 3 * 0.1


def test_a_master_that_sums_its_steps_sees_the_slope_change_on_time(tmp_path):
    """30 steps of 0.01 s summed in floating point end at 0.29999999999999993 s: the slope of the
    table that changes at 0.3 s is still in force from the 31st step on."""
    path = export_plant_fmu(tmp_path / "p.fmu", PlantSetup(model=MINIMAL, scenario=scenario_text(STEP_TABLE)))
    fmu, vr = started_slave(path)
    t, slopes = 0.0, []
    for _ in range(31):
        fmu.doStep(t, 0.01)
        t += 0.01
        slopes.append(fmu.getReal([vr["slope"]])[0])
    fmu.terminate()
    fmu.freeInstance()
    assert slopes[28] == 0.0 and slopes[29] == slopes[30] == pytest.approx(math.radians(3))


def test_bad_inputs_and_parameters_are_errors_with_a_message(tmp_path):
    """A negative stiffness set between steps makes the step fail (Discard) with the value in the
    log; a scenario that names none fails the initialisation with its name in the log; the process
    goes on (fmpy's default logger prints the FMU's messages, which pythonfmu passes on only with
    logging on; the statuses come either way)."""
    path = export_plant_fmu(tmp_path / "p.fmu", PlantSetup(model=MINIMAL))
    script = f"""
import fmpy
from fmpy.fmi2 import FMU2Slave
md = fmpy.read_model_description({str(path)!r})
vr = {{v.name: v.valueReference for v in md.modelVariables}}
for case in ("stiffness", "scenario"):
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=fmpy.extract({str(path)!r}), modelIdentifier="tailwalker_plant",
                    instanceName=case)
    fmu.instantiate(loggingOn=True)  # pythonfmu passes messages on only with logging on
    try:
        fmu.setupExperiment(startTime=0.0)
        if case == "scenario":
            fmu.setString([vr["scenario"]], ["nowhere"])
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        fmu.doStep(0.0, 0.01)
        fmu.setReal([vr["K"]], [-1.0])
        fmu.doStep(0.01, 0.01)
    except Exception as exc:
        print("raised:", exc)
print("alive")
"""
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    text = out.stdout + out.stderr
    assert out.returncode == 0 and "alive" in text and text.count("raised:") == 2
    assert "K = -1.0" in text and "status 2" in text  # fmi2Discard
    assert "unknown scenario 'nowhere'" in text


def test_a_host_without_tailwalker_gets_a_message_not_a_crash(plant):
    """Instantiation fails (NULL, with the reason passed to the host's logger) and the host goes on."""
    script = f"""
import sys
sys.modules["tailwalker"] = None  # as in a Python without tailwalker
import fmpy
from fmpy.fmi2 import FMU2Slave
md = fmpy.read_model_description({str(plant)!r})
fmu = FMU2Slave(guid=md.guid, unzipDirectory=fmpy.extract({str(plant)!r}), modelIdentifier="tailwalker_plant",
                instanceName="p")
try:
    fmu.instantiate(loggingOn=True)
except Exception as exc:
    print("raised:", exc)
print("alive")
"""
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    text = out.stdout + out.stderr
    assert out.returncode == 0 and "raised: Failed to instantiate model" in text and "alive" in text
    assert "needs tailwalker and Exudyn installed" in text


def test_bad_setup_is_refused_at_export(tmp_path):
    with pytest.raises(ValueError, match="unknown scenario 'nowhere'"):
        PlantSetup(scenario="nowhere")
    with pytest.raises(ValueError, match="slope_source 3"):
        PlantSetup(slope_source=3)
    with pytest.raises(ValueError, match="must end in .fmu"):
        export_plant_fmu(tmp_path / "p.zip")


def test_docs_list_every_plant_variable():
    from pathlib import Path

    text = (Path(__file__).resolve().parents[1] / "docs" / "fmu.md").read_text()
    section = text[text.index("### The plant FMU"):text.index("### The loop as SSP 1.0")]
    for v in PLANT_VARIABLES:
        assert f"`{v.name}`" in section, v.name


def test_a_solver_failure_sets_status_2_and_keeps_the_last_solved_outputs(tmp_path, monkeypatch):
    """The slave itself (as pythonfmu runs it) with Exudyn's solve made to fail from 0.2 s on."""
    from tailwalker.fmu.plant_setup import RESOURCE_NAME
    from tailwalker.fmu.plant_slave import TailwalkerPlant
    from tailwalker.model.simulation import BipedSimulation

    (tmp_path / RESOURCE_NAME).write_text(PlantSetup(model=MINIMAL).to_json())
    slave = TailwalkerPlant(instance_name="p", resources=str(tmp_path))
    slave.setup_experiment(0.0)
    slave.enter_initialization_mode()
    slave.exit_initialization_mode()
    solve = BipedSimulation._solve
    monkeypatch.setattr(BipedSimulation, "_solve", lambda sim: None if sim.time >= 0.2 - 1e-12 else solve(sim))
    rows = []
    for k in range(30):
        assert slave.do_step(k * 0.01, 0.01) is True
        rows.append((slave.status, slave.plant_time, slave.torso_x, slave.distance))
    assert [r[0] for r in rows[:20]] == [0] * 20 and {r[0] for r in rows[20:]} == {2}
    assert {r[1:] for r in rows[19:]} == {rows[19][1:]} and rows[19][1] == pytest.approx(0.2)
