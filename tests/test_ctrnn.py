"""CTRNN dynamics, integrators, output scaling and the reference controller (tailwalker.controller)."""
import math

import numpy as np
import pytest
from scipy.optimize import fsolve

from tailwalker.controller import (
    Controller, ControllerInputError, ControllerSettings, CtrnnDynamics, Integrator, OutputRanges,
    ReferenceController, decode, random_genome, sigmoid,
)
from tailwalker.controller.genome import GENE_INDEX
from tailwalker.controller.network import substeps


def genome(**named):
    """Mid-range genome (all weights, biases and gain 0) with some genes set by name."""
    genes = [0.5] * 24
    for name, value in named.items():
        genes[GENE_INDEX[name]] = value
    return genes


def tau_gene(tau):
    return (tau - 0.1) / 99.9


def test_sigmoid_is_logistic_and_never_overflows():
    for x in (-30.0, -1.0, 0.0, 2.5, 800.0):
        assert sigmoid(x) == pytest.approx(1 / (1 + math.exp(-x)), rel=1e-15)
    assert sigmoid(-800.0) == 0.0 and sigmoid(0.0) == 0.5


def test_zero_weights_decay_exponentially():
    tau = 2.0
    ctrl = ReferenceController(ControllerSettings(Integrator.RK4, 1e-3))
    ctrl.reset(genome(tau_1=tau_gene(tau), tau_2=tau_gene(tau)), y0=(1.5, -0.7))
    for _ in range(100):
        ctrl.step(0.1, 0.01)
    t = ctrl.time
    assert ctrl.y[0] == pytest.approx(1.5 * math.exp(-t / tau), rel=1e-12)
    assert ctrl.y[1] == pytest.approx(-0.7 * math.exp(-t / tau), rel=1e-12)
    assert ctrl.delta == (0.0, 0.0)


def test_steady_state_solves_fixed_point_equation():
    """With a constant slope, y converges to y = W sigma(y + theta) + I (checked with fsolve)."""
    rng = np.random.default_rng(5)
    genes = list(random_genome(rng))
    genes[GENE_INDEX["tau_1"]] = genes[GENE_INDEX["tau_2"]] = tau_gene(0.5)
    for name in ("w_h1_h1", "w_h1_h2", "w_h2_h1", "w_h2_h2"):  # weak coupling: a unique stable point
        genes[GENE_INDEX[name]] = 0.5 + 0.05 * (genes[GENE_INDEX[name]] - 0.5)
    slope = math.radians(4)
    net = decode(genes)
    current = net.w_in * (1 / (1 + np.exp(-(net.gain * slope + net.theta_in))))

    def residual(y):
        return -y + net.w_hh @ (1 / (1 + np.exp(-(y + net.theta_h)))) + current

    expected = fsolve(residual, np.zeros(2), xtol=1e-14)
    ctrl = ReferenceController()
    ctrl.reset(genes)
    for _ in range(200):
        ctrl.step(slope, 0.05)
    assert np.allclose(ctrl.y, expected, atol=1e-9)
    assert np.allclose(ctrl.delta, ctrl.y, atol=1e-9)  # at rest: tau dy/dt = -y + Delta = 0


@pytest.mark.parametrize("integrator, order", [(Integrator.EULER, 1), (Integrator.RK4, 4)])
def test_convergence_order(integrator, order):
    genes = random_genome(np.random.default_rng(11))
    genes = list(genes)
    genes[GENE_INDEX["tau_1"]] = tau_gene(0.3)
    genes[GENE_INDEX["tau_2"]] = tau_gene(0.8)

    def final_y(h):
        ctrl = ReferenceController(ControllerSettings(integrator, h))
        ctrl.reset(genes, y0=(1.0, -1.0))
        ctrl.step(math.radians(6), 1.0)
        return np.array(ctrl.y)

    exact = final_y(1e-4 if integrator == Integrator.RK4 else 1e-6)
    e1 = np.abs(final_y(0.02) - exact).max()
    e2 = np.abs(final_y(0.01) - exact).max()
    assert e1 / e2 == pytest.approx(2 ** order, rel=0.15)


def test_substeps_split_communication_step_evenly():
    assert substeps(0.01, 0.001) == 10
    assert substeps(0.001, 0.001) == 1
    assert substeps(0.0105, 0.001) == 11
    assert substeps(1e-4, 1e-3) == 1


def hand_outputs(genes, y):
    """Eqs. 11-12 from the state alone, by hand on the decoded arrays: o_k = sum_j w_(hj->ok)
    sigma(y_j + theta_hj), out_k = sigma(o_k + theta_ok), then Table 2's ranges. No slope in it."""
    net = decode(genes)
    hidden = [1 / (1 + math.exp(-(y[j] + net.theta_h[j]))) for j in (0, 1)]
    out = [1 / (1 + math.exp(-(net.w_ho[k, 0] * hidden[0] + net.w_ho[k, 1] * hidden[1] + net.theta_o[k])))
           for k in range(4)]
    return out, OutputRanges().scale(out)


def test_zero_order_hold_and_no_feedthrough():
    genes = list(random_genome(np.random.default_rng(2)))
    genes[GENE_INDEX["tau_1"]], genes[GENE_INDEX["tau_2"]] = tau_gene(0.3), tau_gene(0.5)  # y moves visibly
    genes[GENE_INDEX["w_I_h1"]] = genes[GENE_INDEX["w_I_h2"]] = genes[GENE_INDEX["g"]] = 0.95  # the slope matters
    # outputs are eqs. 11-12 of y alone: at reset, on a level walk, and right after the slope jumps
    ctrl = ReferenceController()
    out = ctrl.reset(genes, y0=(0.3, -0.4))
    assert ctrl.out == pytest.approx(hand_outputs(genes, (0.3, -0.4))[0], rel=1e-13)
    assert out == pytest.approx(hand_outputs(genes, (0.3, -0.4))[1], rel=1e-13)
    for _ in range(30):
        ctrl.step(0.0, 0.01)
    before_y, before = ctrl.y, ctrl.outputs
    assert before == pytest.approx(hand_outputs(genes, before_y)[1], rel=1e-13)
    # the slope jumps 0 -> 0.2 rad: over a vanishing step the outputs stay those of y before it (no
    # jump, as a feed-through term would give), and after a real step they are eqs. 11-12 of the new y
    tiny = ReferenceController()
    tiny.reset(genes, y0=before_y)
    assert tiny.step(0.2, 1e-9) == pytest.approx(hand_outputs(genes, before_y)[1], rel=1e-8)
    after = ctrl.step(0.2, 0.01)
    assert after == pytest.approx(hand_outputs(genes, ctrl.y)[1], rel=1e-13)
    assert ctrl.out == pytest.approx(hand_outputs(genes, ctrl.y)[0], rel=1e-13)
    # at the same y, a controller whose last slope was 0 (just reset there) gives the same outputs
    same = ReferenceController()
    assert same.reset(genes, y0=ctrl.y) == after and same.out == ctrl.out
    # the slope reaches the outputs through y only: held at 0 instead, another y and other outputs
    level = ReferenceController()
    level.reset(genes, y0=before_y)
    assert level.step(0.0, 0.01) != after and level.y != ctrl.y
    # one step of 10 ms with held input equals ten steps of 1 ms with the same input
    c, d = ReferenceController(), ReferenceController()
    c.reset(genes)
    d.reset(genes)
    c.step(0.1, 0.01)
    for _ in range(10):
        d.step(0.1, 0.001)
    assert c.y == pytest.approx(d.y, abs=1e-15)


def test_outputs_map_onto_ranges():
    ranges = OutputRanges()
    assert ranges.scale((0, 0, 0, 0)) == (0.5, 9.0, 0.05, 0.4)
    assert ranges.scale((1, 1, 1, 1)) == pytest.approx((0.7, 10.0, 0.12, 0.6))
    custom = OutputRanges(f=(0.4, 0.8))
    assert custom.scale((0.5, 0, 0, 0)).f == pytest.approx(0.6)
    assert custom.flat()[:2] == (0.4, 0.8)
    with pytest.raises(ValueError, match="output range K"):
        OutputRanges(K=(1.0, math.inf))
    # mid-range genome: all o_k = 0, out = sigma(0) = 0.5 -> middle of each range
    ctrl = ReferenceController()
    out = ctrl.reset(genome())
    assert ctrl.out == (0.5, 0.5, 0.5, 0.5) and out == pytest.approx((0.6, 9.5, 0.085, 0.5))


def test_reference_controller_protocol_and_errors():
    ctrl = ReferenceController()
    with pytest.raises(RuntimeError, match="reset"):
        ctrl.step(0.0, 0.01)
    ctrl.reset(genome())
    assert isinstance(ctrl, Controller)
    with pytest.raises(ControllerInputError, match="slope = nan"):
        ctrl.step(math.nan, 0.01)
    with pytest.raises(ControllerInputError, match="dt = -0.01"):
        ctrl.step(0.0, -0.01)
    with pytest.raises(ValueError, match="y0 has 3"):
        ctrl.reset(genome(), y0=(0, 0, 0))
    with pytest.raises(ControllerInputError, match="internal_step"):
        ControllerSettings(internal_step=0.0)


def test_dynamics_match_numpy_form():
    """The plain-float right-hand side equals eq. 9 written with the decoded numpy arrays."""
    genes = random_genome(np.random.default_rng(9))
    net = decode(genes)
    dyn = CtrnnDynamics(net)
    y, slope = np.array([0.3, -1.2]), 0.07
    sig = lambda v: 1 / (1 + np.exp(-v))  # noqa: E731
    current = net.w_in * sig(net.gain * slope + net.theta_in)
    dydt = (-y + net.w_hh @ sig(y + net.theta_h) + current) / net.tau
    out = sig(net.w_ho @ sig(y + net.theta_h) + net.theta_o)
    assert dyn.derivative(*y, *dyn.input_current(slope)) == pytest.approx(dydt, rel=1e-13)
    assert dyn.out(*y) == pytest.approx(out, rel=1e-13)
