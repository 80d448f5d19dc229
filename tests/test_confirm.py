"""Confirmation in the reference during a fast engine's run (``evolution.confirm = "each-generation"``):
which genomes are scored in Exudyn, which one the run reports, and that the search itself, the
checkpoint and a resumed run are unchanged by it."""
import json

import numpy as np
import pytest

from tailwalker.evolve.confirm import generation_candidates, select
from tailwalker.evolve.config import from_mapping, with_overrides
from tailwalker.evolve.evaluate import SerialEvaluator
from tailwalker.evolve.evolution import evolve
from tailwalker.trial.trial import run_trial


def test_a_generations_candidates_are_its_walkers_and_its_best_each_once():
    population = np.array([[0.1] * 24, [0.2] * 24, [0.3] * 24, [0.4] * 24])
    fitness = np.array([1.0, 3.0, 2.0, 0.5])
    status = ["ok", "fell", "ok", "ok"]
    seen = {tuple([0.4] * 24)}  # confirmed in an earlier generation
    rows = generation_candidates(7, population, fitness, status, scored=[0, 1, 2, 3], seen=seen)
    assert [r["source"] for r in rows] == ["generation 7 #0", "generation 7 #2", "generation 7 best"]
    assert rows[2]["genes"] == [0.2] * 24 and rows[2]["status"] == "fell" and rows[2]["fitness_m"] == 3.0
    assert all(r["generation"] == 7 for r in rows)
    again = generation_candidates(8, population, fitness, status, scored=[0, 1, 2, 3], seen=seen)
    assert again == []  # every one is confirmed now


def test_only_the_newly_scored_walkers_are_candidates():
    population = np.array([[0.1] * 24, [0.2] * 24])
    rows = generation_candidates(1, population, np.array([2.0, 1.0]), ["ok", "ok"], scored=[1], seen=set())
    assert [r["source"] for r in rows] == ["generation 1 #1", "generation 1 best"]


def test_a_generations_best_few_are_confirmed_best_first_after_its_walkers():
    population = np.array([[0.1] * 24, [0.2] * 24, [0.3] * 24, [0.4] * 24, [0.5] * 24])
    fitness = np.array([1.0, 3.0, 2.0, 0.5, 2.5])
    status = ["ok", "fell", "ok", "fell", "fell"]
    rows = generation_candidates(7, population, fitness, status, scored=range(5), seen=set(), best_count=3)
    # #2 walked in the fast engine and is its third best: confirmed once, in the walkers' place
    assert [r["source"] for r in rows] == ["generation 7 #0", "generation 7 rank 3", "generation 7 best",
                                           "generation 7 rank 2"]
    assert [r["fitness_m"] for r in rows] == [1.0, 2.0, 3.0, 2.5]
    one = generation_candidates(7, population, fitness, status, scored=range(5), seen=set())
    assert [r["source"] for r in one] == ["generation 7 #0", "generation 7 #2", "generation 7 best"]


@pytest.mark.parametrize("value", [0, 16, 1.5, True, "3"])
def test_a_bad_confirm_best_is_named(value):
    with pytest.raises(ValueError, match=rf"evolution.confirm_best = {value!r}: expected a whole number"):
        from_mapping({"evolution": {"population": 15, "elites": 5, "confirm_best": value}})


def test_the_reported_genome_is_the_reference_best_among_those_that_walk_in_it():
    rows = [{"source": "a", "exudyn_fitness_m": 3.5, "exudyn_status": "fell"},
            {"source": "b", "exudyn_fitness_m": 3.1, "exudyn_status": "ok"},
            {"source": "c", "exudyn_fitness_m": 3.3, "exudyn_status": "ok"},
            {"source": "d", "exudyn_fitness_m": 3.3, "exudyn_status": "ok"}]
    assert select(rows)["source"] == "c"  # the faller scores more, but falls; c before its equal d
    fallers = [{"source": "a", "exudyn_fitness_m": 1.0, "exudyn_status": "fell"},
               {"source": "b", "exudyn_fitness_m": 2.0, "exudyn_status": "solver-failed"}]
    assert select(fallers)["source"] == "b"
    with pytest.raises(ValueError, match="nothing to select"):
        select([])


def test_a_bad_confirm_mode_is_named():
    with pytest.raises(ValueError, match=r"evolution.confirm = 'always': expected one of end, each-generation"):
        from_mapping({"evolution": {"confirm": "always"}})


def small(confirm, generations=3, **evolution):
    """CMA-ES, 4 genomes, 1 s trials in MuJoCo (``evolution``: more [evolution] keys)."""
    cfg = from_mapping({"evolution": {"algorithm": "cmaes", "population": 4, "elites": 1, "generations": generations, "seed": 4,
                                      "confirm": confirm, **evolution}, "trial": {"duration": 1.0}})
    return with_overrides(cfg, engine="mujoco")


@pytest.fixture(scope="module")
def each_generation(tmp_path_factory):
    run = tmp_path_factory.mktemp("each")
    evolve(small("each-generation"), run, SerialEvaluator(), progress=lambda s: None, export_best=False)
    return run


def test_confirming_each_generation_leaves_the_search_as_it_is(each_generation, tmp_path):
    """The same seed with the end-of-run confirmation evolves the same generations; only the
    reported genome and the confirmation rows differ."""
    evolve(small("end"), tmp_path, SerialEvaluator(), progress=lambda s: None, export_best=False)
    a = json.loads((each_generation / "checkpoint.json").read_text())
    b = json.loads((tmp_path / "checkpoint.json").read_text())
    assert a["population"] == b["population"] and a["fitness"] == b["fitness"]
    assert [h["best_genes"] for h in a["history"]] == [h["best_genes"] for h in b["history"]]
    assert b["confirmed"] == [] and len(a["confirmed"]) >= 3  # at least each generation's best


def test_confirming_more_of_each_generation_leaves_the_search_as_it_is_and_adds_rows(tmp_path):
    """``confirm_best = 3`` evolves the same generations as the best alone, and its confirmed rows
    are the best-alone run's and more: a generation's next best that fell in the fast engine (4 s
    trials, where some fall)."""
    runs = {}
    for k in (1, 3):
        cfg = with_overrides(small("each-generation", confirm_best=k), duration=4.0)
        evolve(cfg, tmp_path / str(k), SerialEvaluator(), progress=lambda s: None, export_best=False)
        runs[k] = json.loads((tmp_path / str(k) / "checkpoint.json").read_text())
    assert runs[1]["population"] == runs[3]["population"] and runs[1]["fitness"] == runs[3]["fitness"]
    one = {tuple(r["genes"]): r for r in runs[1]["confirmed"]}
    three = {tuple(r["genes"]): r for r in runs[3]["confirmed"]}
    assert set(one) < set(three)
    assert all(three[g]["exudyn_fitness_m"] == r["exudyn_fitness_m"] for g, r in one.items())
    added = [three[g] for g in set(three) - set(one)]
    assert all(" rank " in r["source"] and r["status"] != "ok" for r in added)


def test_the_run_reports_the_genome_exudyn_scores_highest_and_it_replays_in_both_engines(each_generation):
    best = json.loads((each_generation / "best.json").read_text())
    rows = json.loads((each_generation / "confirm.json").read_text())["rows"]
    chosen = select(rows)
    assert [r["selected"] for r in rows].count(True) == 1 and chosen["selected"]
    assert best["genes"] == chosen["genes"] and best["selected"]["exudyn_fitness_m"] == chosen["exudyn_fitness_m"]
    assert best["generation"] == chosen["generation"]
    mj = small("each-generation")
    assert run_trial(best["genes"], mj.scenario(), mj.settings).fitness == best["fitness_m"]
    ex = with_overrides(mj, engine="exudyn")
    assert run_trial(best["genes"], ex.scenario(), ex.settings).fitness == best["selected"]["exudyn_fitness_m"]
    csv_head = (each_generation / "confirm.csv").read_text().splitlines()[0]
    assert csv_head == "source,mujoco_fitness_m,mujoco_status,exudyn_fitness_m,exudyn_status,selected"


class Counting(SerialEvaluator):
    """Counts the genomes it scores in Exudyn."""

    def __init__(self) -> None:
        super().__init__()
        self.in_exudyn = 0

    def evaluate(self, genomes, scoring, settings, done=None):
        if settings.model.solver.engine == "exudyn":
            self.in_exudyn += len(genomes)
        return super().evaluate(genomes, scoring, settings, done)


def test_a_resumed_run_keeps_its_confirmations_and_scores_only_the_new_generations(each_generation, tmp_path):
    short = with_overrides(small("each-generation"), generations=2)
    evolve(short, tmp_path, SerialEvaluator(), progress=lambda s: None, export_best=False)
    before = json.loads((tmp_path / "checkpoint.json").read_text())["confirmed"]
    counting = Counting()
    evolve(small("each-generation"), tmp_path, counting, resume=True, force=True, progress=lambda s: None,
           export_best=False)
    whole = json.loads((each_generation / "checkpoint.json").read_text())["confirmed"]
    after = json.loads((tmp_path / "checkpoint.json").read_text())["confirmed"]
    assert after == whole and after[:len(before)] == before
    assert counting.in_exudyn == len(whole) - len(before)


class Scripted:
    """A stand-in evaluator: genome ``g`` walks scenario ``s`` ``distance[g][s]`` metres, or falls
    there when that is negative (then it scores the absolute value); in a fast engine the ``fast``
    table, if given; it records what it was asked."""

    description = "scripted"

    def __init__(self, distance, fast=None):
        self.distance, self.fast, self.asked = distance, fast, []

    def evaluate(self, genomes, scoring, settings, done=None):
        from tailwalker.evolve.evaluate import Score

        (scenario,) = scoring.scenarios
        engine = settings.model.solver.engine
        table = self.fast if self.fast is not None and engine != "exudyn" else self.distance
        self.asked.append((scenario.name, [g[0] for g in genomes], engine))
        return [Score(abs(d), "ok" if d >= 0 else "fell", "" if d >= 0 else f"fell at {abs(d)} s")
                for d in (table[g[0]][scenario.name] for g in genomes)]


def test_a_genome_is_confirmed_until_its_first_fall():
    """Each scenario runs only for the genomes that walked all before it; a faller's rest count 0."""
    from tailwalker.evolve.confirm import score_in_reference

    cfg = with_overrides(from_mapping({"trial": {"extra_scenarios": ["paper-reversed", "scenario-a"]}}),
                         engine="mujoco")
    distance = {0.25: {"paper": 3.0, "paper-reversed": 3.3, "scenario-a": 4.5},
                0.75: {"paper": 2.0, "paper-reversed": -1.5, "scenario-a": 4.0}}
    ev = Scripted(distance)
    rows = [{"source": "a", "genes": [0.25] * 24}, {"source": "b", "genes": [0.75] * 24}]
    a, b = score_in_reference(cfg, rows, ev, until_a_fall=True)
    assert ev.asked == [("paper", [0.25, 0.75], "exudyn"), ("paper-reversed", [0.25, 0.75], "exudyn"),
                        ("scenario-a", [0.25], "exudyn")]
    assert a["exudyn_fitness_m"] == pytest.approx((3.0 + 3.3 + 4.5) / 3) and a["exudyn_status"] == "ok"
    assert a["exudyn_scenarios_run"] == 3 and a["exudyn_message"] == ""
    assert b["exudyn_fitness_m"] == pytest.approx((2.0 + 1.5 + 0.0) / 3) and b["exudyn_status"] == "fell"
    assert b["exudyn_scenarios_run"] == 2 and b["exudyn_message"] == "paper-reversed: fell at 1.5 s"
    assert a["engine"] == "mujoco" and select([a, b]) is a


def test_a_version_6_record_confirmed_each_generations_best_alone():
    from tailwalker.evolve.config import RECORD_VERSION, VERSION_KEY, EvolutionConfig
    from tailwalker.evolve.records import upgrade

    record = EvolutionConfig().to_dict()
    del record["evolution"]["confirm_best"]
    record[VERSION_KEY] = 6
    new = upgrade(record)
    assert new["evolution"]["confirm_best"] == 1 and new[VERSION_KEY] == RECORD_VERSION
