"""Figures that tell the truth at a glance: a nearly constant signal is drawn over a span a reader
can judge (its Table 2 range, or from zero), never magnified to fill its panel, and no tick label
uses offset notation ("1e-5+6.998e-1")."""
import numpy as np
import pytest

from tailwalker.evolve.paper_numbers import TABLE_2
from tailwalker.model import plotting


@pytest.fixture
def drawn(monkeypatch):
    """The figures drawn instead of written: their axes, after a draw (so tick labels exist)."""
    figs = []

    def keep(fig, path):
        fig.canvas.draw()
        figs.append(fig)

    monkeypatch.setattr(plotting, "save", keep)
    from tailwalker.model import figures as model_figures

    monkeypatch.setattr(model_figures, "save", keep)
    yield figs
    for fig in figs:
        plotting.plt.close(fig)


def nearly_constant_trial(n=2501):
    """A 25 s closed-loop series whose outputs barely move, like an evolved controller's."""
    t = np.linspace(0.0, 25.0, n)
    settle = 1 - np.exp(-t)
    zeros = np.zeros_like(t)
    s = {"t": t, "slope": np.radians(2.0 * np.minimum(t // 5, 4)),
         "f": 0.6998 + 1e-5 * settle, "K": 9.0 + 4e-5 * settle, "b": 0.4005 + 1e-4 * settle,
         "theta0": 0.0535 + 0.002 * settle, "torso_x": 0.13 * t, "torso_z": 1e-4 * np.sin(t),
         "torso_vx": zeros + 0.13, "com_x": 0.13 * t, "com_vx": zeros + 0.13,
         "tail_q": np.sin(t), "tail_q_ref": np.sin(t), "roll": zeros}
    for side in ("left", "right"):
        s[f"ankle_{side}_q"] = 0.1 * np.sin(4 * t)
        s[f"foot_{side}_height"] = zeros
        s[f"foot_{side}_contact"] = zeros + 1
        s[f"foot_{side}_x"] = zeros
        s[f"foot_{side}_z"] = zeros + (0.05 if side == "right" else -0.05)
    return s


def no_offset(ax):
    assert ax.yaxis.get_major_formatter().get_offset() == "", ax.get_ylabel()


def test_the_outputs_figure_spans_table_2(drawn, tmp_path):
    from tailwalker.evolve.figures import outputs_figure

    outputs_figure(nearly_constant_trial(), tmp_path / "outputs.png", "t")
    (fig,) = drawn
    spans = {"f": TABLE_2["f"], "K": TABLE_2["K"], "theta0": (0.05, 0.12), "b": TABLE_2["b"]}
    for ax, key in zip(fig.axes, ("f", "K", "theta0", "b")):
        lo, hi = ax.get_ylim()
        assert lo <= spans[key][0] and hi >= spans[key][1], key
        assert hi - lo < 2 * (spans[key][1] - spans[key][0]), key  # not a range so wide it flattens a real change
        no_offset(ax)


def test_an_output_beyond_table_2_widens_its_axis(drawn, tmp_path):
    from tailwalker.evolve.figures import outputs_figure

    s = nearly_constant_trial()
    s["theta0"] = np.linspace(0.02, 0.2, s["t"].size)
    outputs_figure(s, tmp_path / "outputs.png")
    lo, hi = drawn[0].axes[2].get_ylim()
    assert lo <= 0.02 and hi >= 0.2


def test_the_scenario_figure_draws_theta0_over_its_table_2_range(drawn, tmp_path):
    from tailwalker.studies.paper_figures import slope_trial_figure

    slope_trial_figure(nearly_constant_trial(), tmp_path / "s.png", "t", "beyond the paper: hills")
    (fig,) = drawn
    theta0 = next(ax for ax in fig.axes if "theta0" in ax.get_ylabel())
    lo, hi = theta0.get_ylim()
    assert lo <= 0.05 and hi >= 0.12
    for ax in fig.axes:
        no_offset(ax)
    assert fig._suptitle.get_text().endswith("(beyond the paper: hills)")


def test_the_gait_figure_shows_a_tiny_lateral_drift_as_tiny(drawn, tmp_path):
    from tailwalker.model.figures import gait_figure

    gait_figure(nearly_constant_trial(), tmp_path / "gait.png", "t")
    (fig,) = drawn
    torso = next(ax for ax in fig.axes if ax.get_ylabel().startswith("torso"))
    lo, hi = torso.get_ylim()
    assert hi - lo > 3.0  # the drift of 0.1 mm on the scale of the 3.25 m walked, not a panel of its own
    assert not any(ax.get_ylabel() == "torso z [m]" for ax in fig.axes)
    for ax in fig.axes:
        no_offset(ax)


def test_span_axis_keeps_a_least_width_and_includes_the_data():
    fig, ax = plotting.plt.subplots()
    plotting.span_axis(ax, [1.0, 1.0001], least=0.2, pad=0.0)
    assert ax.get_ylim() == pytest.approx((0.90005, 1.10005))
    plotting.span_axis(ax, [0.3, 0.9], (0.4, 0.6), pad=0.0)
    assert ax.get_ylim() == pytest.approx((0.3, 0.9))
    plotting.plt.close(fig)


def test_the_robot_drawing_has_a_legend_of_its_colours(drawn, tmp_path):
    from tailwalker.model.figures import ROBOT_KEY, robot_drawing
    from tailwalker.model.parameters import RobotParameters

    robot_drawing(RobotParameters(), tmp_path / "robot.png")
    (fig,) = drawn
    (legend,) = fig.legends
    labels = [t.get_text() for t in legend.get_texts()]
    assert labels == [k[-1] for k in ROBOT_KEY]
    assert any("tail" in x for x in labels) and any("feet" in x for x in labels)
