"""[trial] network_settle: the network runs on the starting slope, the robot held, before t = 0, and
the trial starts from the state it reached. Checked against the network's own fixed point, against a
trial started by hand from that state, and through the config, the record and both controllers."""
import json
import math
from pathlib import Path

import numpy as np
import pytest

from tailwalker.controller.genome import load_genome
from tailwalker.controller.reference import ReferenceController
from tailwalker.evolve.checkpoint import differences
from tailwalker.evolve.config import RECORD_VERSION, VERSION_KEY, EvolutionConfig, from_mapping, load_config
from tailwalker.evolve.records import upgrade
from tailwalker.model.parameters import ModelParameters
from tailwalker.model.scenarios import get_scenario
from tailwalker.model.slope import SlopeProfile
from tailwalker.trial.loop import check_settle, cosimulate, settled_state
from tailwalker.trial.trial import TrialSettings, run_trial

MODEL = ModelParameters().replace(solver={"variant": "minimal"})
#: an evolved slope reader (time constants 0.326 and 0.276 s) with the settings it was evolved with
WALKER = "docs/figures/results/calibrated-foot/every-claim-validated-seed3/best.json"
SETTINGS = load_config("studies/configs/every-claim-validated.toml").settings


def _walker() -> tuple[tuple[float, ...], ReferenceController]:
    return load_genome(WALKER), ReferenceController(SETTINGS.controller_settings)


@pytest.mark.parametrize("deg", [-2.0, 0.0, 8.0, 12.0])
def test_the_settled_state_is_the_networks_fixed_point_on_that_slope(deg):
    """After 5 s (15 of the slower time constant) on a constant slope, y solves y = Delta(y) (eq. 9
    at rest) to 1e-6, and its outputs are the command the network holds there: they differ from the
    outputs of y = 0, the start a network without settling gives the robot on every slope."""
    genes, ctl = _walker()
    first = ctl.reset(genes)
    y = settled_state(ctl, math.radians(deg), 5.0)
    (y1, y2), (d1, d2), _ = ctl.network_state()
    assert (y1, y2) == y and abs(d1 - y1) < 1e-6 and abs(d2 - y2) < 1e-6
    held = ctl.step(math.radians(deg), 1.0)
    settled = ReferenceController(SETTINGS.controller_settings).reset(genes, y)
    assert settled.theta0 == pytest.approx(held.theta0, abs=1e-7) and settled.f == pytest.approx(held.f, abs=1e-7)
    assert abs(settled.theta0 - first.theta0) > 1e-3


def test_a_settled_trial_is_the_trial_started_by_hand_from_the_settled_state():
    """cosimulate with ``settle`` equals, to the bit, resetting the controller at the settled state
    and running the trial from there: the robot starts at rest at the lean of the settled command."""
    genes, ctl = _walker()
    slope = get_scenario("paper").with_duration(1.0)
    auto = cosimulate(ctl, genes, MODEL, slope.slope, 1.0, settle=5.0)
    ctl.reset(genes)
    y = settled_state(ctl, slope.slope(0.0), 5.0)

    class Started(ReferenceController):
        def reset(self, genes, y0=None):
            return super().reset(genes, y if y0 is None else y0)

    hand = cosimulate(Started(SETTINGS.controller_settings), genes, MODEL, slope.slope, 1.0)
    assert auto.series["y1"][0] == y[0] and auto.series["y2"][0] == y[1]
    for key in ("torso_x", "theta0", "f", "y1"):
        np.testing.assert_array_equal(auto.series[key], hand.series[key])
    plain = cosimulate(ctl, genes, MODEL, slope.slope, 1.0)
    assert plain.series["y1"][0] == 0.0 and plain.series["theta0"][0] != auto.series["theta0"][0]


def test_the_network_settles_on_the_starting_slope_not_on_level_ground():
    """A trial that starts on 8 degrees settles there: its first command is the one the network
    holds on 8 degrees."""
    genes, ctl = _walker()
    on8 = SlopeProfile((0.0,), (math.radians(8.0),))
    co = cosimulate(ctl, genes, MODEL, on8, 0.05, settle=5.0)
    ref = ReferenceController(SETTINGS.controller_settings)
    ref.reset(genes)
    assert (co.series["y1"][0], co.series["y2"][0]) == settled_state(ref, math.radians(8.0), 5.0)
    ref.reset(genes)
    assert (co.series["y1"][0], co.series["y2"][0]) != settled_state(ref, 0.0, 5.0)


def test_fmu_and_reference_settle_alike():
    genes = load_genome(WALKER)
    scenario = get_scenario("paper").with_duration(1.0)
    runs = [run_trial(genes, scenario, TrialSettings(model=MODEL, controller=kind, network_settle=5.0,
                                                     controller_settings=SETTINGS.controller_settings))
            for kind in ("fmu", "reference")]
    assert runs[0].series["y1"][0] == pytest.approx(runs[1].series["y1"][0], abs=1e-9)
    assert runs[0].fitness == pytest.approx(runs[1].fitness, abs=1e-6)


def test_no_settling_is_the_trial_as_before():
    genes = load_genome(WALKER)
    scenario = get_scenario("paper").with_duration(0.5)
    plain = run_trial(genes, scenario, TrialSettings(model=MODEL))
    zero = run_trial(genes, scenario, TrialSettings(model=MODEL, network_settle=0.0))
    np.testing.assert_array_equal(plain.series["torso_x"], zero.series["torso_x"])
    assert plain.series["y1"][0] == 0.0


@pytest.mark.parametrize("value", [-1.0, float("nan"), float("inf"), 61.0, True, "5"])
def test_a_bad_settling_time_is_named(value):
    with pytest.raises(ValueError, match=r"network_settle = .*expected a time from 0 to 60 s"):
        check_settle(value)
    with pytest.raises(ValueError, match=r"network_settle"):
        from_mapping({"trial": {"network_settle": value}})


def test_a_version_11_record_started_its_network_at_zero():
    record = EvolutionConfig().to_dict()
    del record["trial"]["network_settle"]
    record[VERSION_KEY] = 11
    new = upgrade(record)
    assert new["trial"]["network_settle"] == 0.0 and new[VERSION_KEY] == RECORD_VERSION


def test_the_settled_config_is_steep125_with_a_settled_network():
    steep125 = load_config("studies/configs/every-claim-updown-f70-steep125.toml")
    settled = load_config("studies/configs/every-claim-updown-f70-steep125-settled.toml")
    assert settled.settings.network_settle == 5.0
    assert sorted(differences(steep125.to_dict(), settled.to_dict())) == ["trial.network_settle: 0.0 -> 5.0"]


def test_the_fmu_of_a_settled_run_starts_at_the_settled_state(tmp_path, capsys):
    """`fmu export` of a genome whose run settles its network writes the state it settles on at
    --start-slope as y's start values: fmpy, setting nothing, starts the FMU at that state and its
    command. A slope that is not a number is named."""
    from fmpy import read_model_description, simulate_fmu

    from tailwalker.studies.cli import main

    genome = tmp_path / "settled.json"
    record = json.loads(Path(WALKER).read_text())
    record["config"]["trial"]["network_settle"] = 5.0
    genome.write_text(json.dumps(record))
    out = tmp_path / "c.fmu"
    assert main(["fmu", "export", "--fmi-version", "2", "--genome", str(genome), "--start-slope", "8", "-o", str(out)]) == 0
    genes, ctl = _walker()
    ctl.reset(genes)
    y = settled_state(ctl, math.radians(8.0), 5.0)
    starts = {v.name: v.start for v in read_model_description(str(out)).modelVariables}
    assert (float(starts["y[1]"]), float(starts["y[2]"])) == y
    run = simulate_fmu(str(out), stop_time=0.01, output_interval=0.01, step_size=0.01, output=["y[1]", "y[2]", "theta0"])
    command = ReferenceController(SETTINGS.controller_settings).reset(genes, y)
    assert (run["y[1]"][0], run["y[2]"][0]) == y and run["theta0"][0] == pytest.approx(command.theta0, abs=1e-12)
    assert main(["fmu", "export", "--genome", str(genome), "--start-slope", "nan", "-o", str(tmp_path / "d.fmu")]) == 2
    assert "--start-slope nan: expected a finite slope in degrees" in capsys.readouterr().err
