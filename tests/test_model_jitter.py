"""The robot's parameters drawn for each draw of each generation (``[trial] model_jitter``): the draw
is the run's seed, generation and draw alone and stays within its spans, it reaches the plant (a
drawn robot's trial is the trial of a config that sets those values), a run scores each generation
on its own robots and resumes to the bit, an older record scored on the nominal robot, and a bad
table is named."""
import json
import math

import numpy as np
import pytest

import evolve_helpers
from tailwalker.evolve import evaluate as ev
from tailwalker.evolve.config import RECORD_VERSION, VERSION_KEY, EvolutionConfig, from_mapping, with_overrides
from tailwalker.evolve.evaluate import SerialEvaluator
from tailwalker.evolve.evolution import evolve
from tailwalker.evolve.model_jitter import drawn_models
from tailwalker.evolve.records import upgrade
from tailwalker.model.parameters import ModelParameters
from tailwalker.model.scenarios import Scenario
from tailwalker.model.slope import SlopeProfile

SPANS = {"contact": {"stiffness": [0.5, 2.0], "friction": [0.75, 1.25]}, "robot": {"m_tail": [0.9, 1.1]}}


def test_the_draw_is_the_seeds_the_generations_and_the_draws_and_stays_within_the_spans():
    model = ModelParameters()
    one = drawn_models(SPANS, model, seed=3, generation=7, draws=2)
    assert one == drawn_models(SPANS, model, seed=3, generation=7, draws=2)
    assert one[:1] == drawn_models(SPANS, model, seed=3, generation=7, draws=1)  # more draws keep the first
    assert one != drawn_models(SPANS, model, seed=3, generation=8, draws=2) != drawn_models(SPANS, model, 4, 7, 2)
    assert one[0] != one[1]
    for robot in one:
        assert set(robot) == {"contact", "robot"} and set(robot["contact"]) == {"stiffness", "friction"}
        for group, fields in SPANS.items():
            for name, (lo, hi) in fields.items():
                factor = robot[group][name] / getattr(getattr(model, group), name)
                assert lo <= factor <= hi
    assert drawn_models({}, model, seed=3, generation=7, draws=2) == ()


def test_the_factors_are_log_uniform():
    """Over many draws a span [1/4, 4] puts as many factors below 1 as above, and a quarter of them
    in each factor-of-two band: the draw is even in the logarithm, not in the factor."""
    spans = {"contact": {"stiffness": [0.25, 4.0]}}
    k0 = ModelParameters().contact.stiffness
    logs = np.log2([r["contact"]["stiffness"] / k0 for g in range(400)
                    for r in drawn_models(spans, ModelParameters(), seed=1, generation=g, draws=5)])
    counts = np.histogram(logs, bins=[-2, -1, 0, 1, 2])[0]
    assert np.all(np.abs(counts - 500) < 4 * math.sqrt(500 * 0.75))  # 2000 draws, 4 sigma


def test_a_drawn_robot_is_what_the_trial_simulates():
    """A genome scored on a drawn robot goes as far as on a config whose [model.contact] sets the
    same values, and another robot takes it elsewhere."""
    genes = np.full(24, 0.5)
    step = Scenario("step", SlopeProfile((0.0, 0.2), (0.0, math.radians(20.0))), 0.6)
    cfg = with_overrides(from_mapping({}), engine="mujoco")
    soft = {"contact": {"stiffness": 1.2e4, "friction": 0.55}}
    drawn = ev.score(genes, ev.Scoring((step,), models=(soft,)), cfg.settings)
    configured = from_mapping({"model": {**soft, "solver": {"engine": "mujoco"}}})
    assert drawn == ev.score(genes, step, configured.settings)
    assert drawn.fitness != ev.score(genes, step, cfg.settings).fitness
    with pytest.raises(ValueError, match="2 robots for 1 scenarios: expected one per scenario"):
        ev.Scoring((step,), models=(soft, soft))


def Recording():
    """A serial evaluator that keeps the robots each call scored on."""
    return evolve_helpers.Recording(lambda scoring: scoring.models)


def grounds(generations=3, draws=2, jitter=0.0):
    cfg = from_mapping({"evolution": {"algorithm": "cmaes", "population": 4, "elites": 1, "seed": 2},
                        "trial": {"timing_jitter": jitter, "timing_draws": draws,
                                  "model_jitter": {"contact": {"stiffness": [0.5, 2.0]}}}})
    return with_overrides(cfg, generations=generations, duration=0.3, engine="mujoco")


def test_each_generation_is_scored_on_its_own_robots_and_a_resumed_run_draws_the_same(tmp_path):
    cfg, seen, lines = grounds(), Recording(), []
    evolve(cfg, tmp_path / "whole", seen, progress=lines.append, export_best=False)
    assert "(each generation the robot's contact.stiffness x0.5-2 drawn, in 2 draws)" in lines[0]
    assert seen.seen[:3] == [cfg.scoring(g).models for g in range(3)]
    assert all(len(m) == 2 and m[0] != m[1] for m in seen.seen[:3]) and len(set(map(str, seen.seen[:3]))) == 3
    assert seen.seen[3:] == [()]  # the end's confirmation in Exudyn: the nominal robot
    # no timing jitter: each draw runs the profile as given, on its own robot
    assert cfg.scoring(0).scenarios == cfg.scenarios() * 2 and cfg.trials_per_genome() == 2
    best = json.loads((tmp_path / "whole" / "best.json").read_text())
    assert best["scored_on_robots"] == list(cfg.scoring(best["generation"]).models)
    evolve(grounds(2), tmp_path / "cut", SerialEvaluator(), progress=lambda s: None, export_best=False)
    evolve(cfg, tmp_path / "cut", SerialEvaluator(), resume=True, force=True, progress=lambda s: None,
           export_best=False)
    whole, cut = (json.loads((tmp_path / r / "checkpoint.json").read_text()) for r in ("whole", "cut"))
    assert (cut["population"], cut["fitness"]) == (whole["population"], whole["fitness"])


def test_the_robots_and_the_moved_profiles_pair_by_draw():
    cfg = grounds(jitter=0.05)
    scoring = cfg.scoring(1)
    assert len(scoring.scenarios) == len(scoring.models) == 2
    timing_alone = from_mapping({"trial": {"timing_jitter": 0.05, "timing_draws": 2, "duration": 0.3},
                                 "evolution": {"seed": 2}})
    assert scoring.scenarios == timing_alone.scoring(1).scenarios  # the timing's draws are the robot's own
    assert cfg.scoring().models == ()  # the confirmation's scoring: the nominal robot


def test_a_recorded_score_is_taken_only_for_the_robot_it_was_scored_on():
    from tailwalker.evolve.reuse import scoring_key

    cfg = grounds()
    assert scoring_key(cfg.scoring(0)) != scoring_key(cfg.scoring(1))
    assert scoring_key(cfg.scoring(0)) != scoring_key(ev.Scoring(cfg.scoring(0).scenarios, cfg.trial.aggregate))


def test_a_version_9_record_scored_on_the_nominal_robot():
    record = EvolutionConfig().to_dict()
    del record["trial"]["model_jitter"]
    record[VERSION_KEY] = 9
    new = upgrade(record)
    assert new["trial"]["model_jitter"] == {} and new[VERSION_KEY] == RECORD_VERSION


@pytest.mark.parametrize("table, words", [
    ([1, 2], r"model_jitter = \[1, 2\]: expected a table"),
    ({"solver": {"dt": [0.5, 2.0]}}, "model_jitter.solver: expected one of the groups robot, contact, actuator"),
    ({"contact": {"stiff": [0.5, 2.0]}}, r"model_jitter.contact.stiff: expected one of the number parameters of \[contact\]"),
    ({"actuator": {"tail_feedforward": [0.5, 2.0]}}, "model_jitter.actuator.tail_feedforward: expected one of"),
    ({"contact": {"stiffness": [2.0, 0.5]}}, r"stiffness = \[2.0, 0.5\]: expected a span of factors \[low, high\] with 0 < low <= high"),
    ({"contact": {"stiffness": [0.0, 2.0]}}, "0 < low <= high"),
    ({"contact": {"stiffness": [0.5, float("nan")]}}, "0 < low <= high"),
    ({"contact": {"stiffness": 2.0}}, "expected a span of factors"),
    ({"contact": {}}, r"model_jitter.contact = \{\}: expected a table of parameters"),
    ({"contact": {"friction": [0.5, 2.0]}, "actuator": {"tail_amplitude": [0.5, 3.0]}},
     r"model_jitter: actuator.tail_amplitude = 4.71.*: expected a value in \[0.0, 3.14"),
])
def test_a_bad_table_is_named(table, words):
    with pytest.raises(ValueError, match=words):
        from_mapping({"trial": {"model_jitter": table, "timing_draws": 2}})


def test_more_draws_without_a_jitter_or_a_robot_are_still_named():
    with pytest.raises(ValueError, match="more than one draw differs only with a trial.timing_jitter above 0 or a "
                                         "trial.model_jitter"):
        from_mapping({"trial": {"timing_draws": 2}})
