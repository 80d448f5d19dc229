"""The hand-made slope reader (study slope-reader): its steady theta0 follows the schedule, the
steady-state formula it is fitted with agrees with the network's dynamics, and bad constants are
refused with the value named."""
from pathlib import Path

import numpy as np
import pytest

from tailwalker.controller.genome import check_genome
from tailwalker.evolve.config import load_config
from tailwalker.studies.slope_reader import design, settled_theta0, steady_theta0, FITTED

CONFIG = Path(__file__).resolve().parents[1] / "studies" / "configs" / "every-claim.toml"


@pytest.fixture(scope="module")
def made():
    cfg = load_config(CONFIG)
    return cfg, design(cfg, 0.05, 0.0125, 0.69, 9.5, 0.5, 0.1, (-6.0, 14.0), seed=0, starts=8)


def test_the_reader_follows_the_schedule_through_the_reference_controller(made):
    """From -2 to 12 degrees the settled theta0 of the reference controller (the network's own
    dynamics, 5 s on each slope) is within 0.02 rad of the schedule and rises with the slope."""
    cfg, m = made
    check_genome(m["genes"])
    cs = cfg.settings.controller_settings
    slopes = [-2.0, 0.0, 4.0, 8.0, 12.0]
    got = [settled_theta0(m["genes"], cs, d) for d in slopes]
    want = np.clip(0.05 + 0.0125 * np.array(slopes), *cfg.ranges.theta0)
    assert np.abs(np.array(got) - want).max() < 0.02
    assert np.all(np.diff(got) > 0.01)


def test_the_steady_state_formula_is_the_networks_fixed_point(made):
    """The closed-form steady theta0 the fit uses equals the dynamics' settled value (to 1e-6 rad):
    a wrong formula would fit a network that does something else."""
    cfg, m = made
    cs = cfg.settings.controller_settings
    p = [m["values"][name] for name in FITTED]
    for d in (-4.0, 3.0, 10.0):
        x = np.radians(d) * cs.slope_scale
        assert steady_theta0(p, np.array([x]), *cfg.ranges.theta0)[0] == pytest.approx(
            settled_theta0(m["genes"], cs, d), abs=1e-6)


def test_the_constants_are_held(made):
    """f, K and b are the asked constants on every slope."""
    from tailwalker.controller.reference import ReferenceController

    cfg, m = made
    c = ReferenceController(cfg.settings.controller_settings)
    c.reset(m["genes"])
    for slope in (0.0, 0.2):
        out = c.step(slope, 0.01)
        assert (out.f, out.K, out.b) == pytest.approx((0.69, 9.5, 0.5))


def test_a_constant_outside_its_range_is_named():
    cfg = load_config(CONFIG)
    with pytest.raises(ValueError, match=r"f = 0.8: expected .*\[0.5, 0.7\]"):
        design(cfg, 0.05, 0.0125, 0.8, 9.5, 0.5, 0.1, (-6.0, 14.0), starts=1)


@pytest.mark.parametrize("argv, word", [(["--level", "nan"], "--level nan: expected a finite number"),
                                        (["--from", "5", "--to", "1"], "lowest slope below the highest")])
def test_bad_options_are_named(tmp_path, argv, word):
    from tailwalker.studies.cli import main

    with pytest.raises(SystemExit, match=word):
        main(["study", "slope-reader", "--out", str(tmp_path), *argv])


@pytest.mark.parametrize("run", ["every-claim-centre-seed1", "every-claim-centre-seed3"])
def test_a_networks_settled_theta0_does_not_depend_on_its_time_constants(run):
    """docs/results.md runs the evolved readers with both time constants at 0.1 s to show that their
    fall after a steep step is theta0's lag: that genome (genes 14 and 15 at 0) settles on the
    same theta0 as the evolved one on every slope, since tau scales a CTRNN's speed, not its
    fixed point."""
    import json

    from tailwalker.evolve.records import config_of_record

    run = Path(__file__).resolve().parents[1] / "docs/figures/results/calibrated-foot" / run
    best = json.loads((run / "best.json").read_text())
    fast = json.loads((run / "fast-neurons" / "fast-neurons.json").read_text())
    assert fast["genes"][:14] == best["genes"][:14] and fast["genes"][16:] == best["genes"][16:]
    assert fast["genes"][14:16] == [0.0, 0.0]
    cs = config_of_record(best["config"]).settings.controller_settings
    for slope in (-4, 0, 4, 8, 12):
        assert settled_theta0(fast["genes"], cs, slope) == pytest.approx(settled_theta0(best["genes"], cs, slope),
                                                                          abs=1e-3)
