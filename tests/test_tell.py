"""What a run confirmed each generation tells CMA-ES (``evolution.tell``): the fast engine's fitness,
or the lower of that and the genome's Exudyn estimate; checked on a scripted evaluator (the
estimate's arithmetic) and on short runs in both engines (the tell, the record, a resume)."""
import json

import pytest

from evolve_helpers import evolved

from tailwalker.evolve.config import from_mapping, with_overrides
from tailwalker.evolve.confirm import reference_estimate, score_in_reference
from tailwalker.evolve.evaluate import Score, SerialEvaluator
from tailwalker.evolve.evolution import evolve

from test_confirm import Scripted, small


def test_a_tell_needs_cma_es_confirmed_each_generation():
    with pytest.raises(ValueError, match=r"evolution.tell = 'both': expected one of fast, lower"):
        from_mapping({"evolution": {"tell": "both"}})
    with pytest.raises(ValueError, match=r"expected algorithm = \"cmaes\" and confirm = \"each-generation\", "
                                         r"not 'ga' and 'each-generation'"):
        from_mapping({"evolution": {"tell": "lower", "confirm": "each-generation"}})
    with pytest.raises(ValueError, match=r"not 'cmaes' and 'end'"):
        from_mapping({"evolution": {"tell": "lower", "algorithm": "cmaes"}})


def test_the_estimate_is_exudyns_distances_to_its_fall_and_the_fast_engines_after():
    cfg = with_overrides(from_mapping({"trial": {"extra_scenarios": ["paper-reversed", "scenario-a"]}}),
                         engine="mujoco")
    exudyn = {0.25: {"paper": 3.0, "paper-reversed": -1.5, "scenario-a": 4.0},
              0.75: {"paper": 3.1, "paper-reversed": 3.2, "scenario-a": 4.4}}
    fast = {0.25: {"paper": 3.3, "paper-reversed": 3.4, "scenario-a": 4.2},
            0.75: {"paper": 3.0, "paper-reversed": 3.0, "scenario-a": 4.0}}
    ev = Scripted(exudyn, fast)
    faller, walker = score_in_reference(cfg, [{"source": "a", "genes": [0.25] * 24},
                                              {"source": "b", "genes": [0.75] * 24}], ev, until_a_fall=True)
    assert faller["exudyn_distances_m"] == [3.0, 1.5] and faller["exudyn_statuses"] == ["ok", "fell"]
    ev.asked.clear()
    # not 0 for scenario-a, which Exudyn did not run after the fall, but the fast engine's 4.2
    assert reference_estimate(cfg, faller, ev) == pytest.approx((3.0 + 1.5 + 4.2) / 3)
    assert ev.asked == [("scenario-a", [0.25], "mujoco")]
    assert faller["exudyn_fitness_m"] == pytest.approx((3.0 + 1.5) / 3)  # the lower bound the choice reads
    ev.asked.clear()
    assert reference_estimate(cfg, walker, ev) == pytest.approx((3.1 + 3.2 + 4.4) / 3) and ev.asked == []


def told(generations=3):
    """test_confirm's small run with ``tell = "lower"``."""
    return small("each-generation", generations, tell="lower")


@pytest.fixture(scope="module")
def told_run(tmp_path_factory):
    return evolved(tmp_path_factory, "told", told())


class Contrary(SerialEvaluator):
    """Exudyn ranking genomes the other way round (0.1 m less its distance there), each a fall."""

    def evaluate(self, genomes, scoring, settings, done=None):
        scores = super().evaluate(genomes, scoring, settings, done)
        if settings.model.solver.engine != "exudyn":
            return scores
        return [Score(0.1 - s.fitness, "fell", "contrary") for s in scores]


def test_cma_es_is_told_the_lower_of_the_two_engines(told_run, tmp_path):
    cfg = told()
    rows = json.loads((told_run / "checkpoint.json").read_text())["confirmed"]
    for r in rows:  # the real engines: each genome told the lower of its two scores
        assert r["told_m"] == min(r["fitness_m"], reference_estimate(cfg, r, SerialEvaluator()))
    # told the lower of MuJoCo's and a contrary Exudyn's, CMA-ES moves elsewhere; told the fast
    # engine's fitness, it does not
    runs = {}
    for mode, c in (("lower", cfg), ("fast", small("each-generation"))):
        evolve(c, tmp_path / mode, Contrary(), progress=lambda s: None, export_best=False)
        runs[mode] = json.loads((tmp_path / mode / "checkpoint.json").read_text())
    # one profile: the estimate is Exudyn's score
    told_rows = runs["lower"]["confirmed"]
    assert all(r["told_m"] == min(r["fitness_m"], r["exudyn_fitness_m"]) for r in told_rows)
    assert any(r["told_m"] < r["fitness_m"] for r in told_rows)
    a, b = runs["lower"]["history"], runs["fast"]["history"]
    assert a[0] == {**b[0], "elapsed_s": a[0]["elapsed_s"]}  # generation 0 and its fast-engine record
    assert a[-1]["best_genes"] != b[-1]["best_genes"]


def test_a_told_run_resumes_to_the_bit(told_run, tmp_path):
    evolve(told(generations=2), tmp_path, SerialEvaluator(), progress=lambda s: None, export_best=False)
    evolve(told(), tmp_path, SerialEvaluator(), resume=True, force=True, progress=lambda s: None, export_best=False)
    a = json.loads((told_run / "checkpoint.json").read_text())
    b = json.loads((tmp_path / "checkpoint.json").read_text())
    assert a["population"] == b["population"] and a["fitness"] == b["fitness"] and a["confirmed"] == b["confirmed"]
    assert json.loads((told_run / "best.json").read_text())["genes"] == json.loads((tmp_path / "best.json").read_text())["genes"]
