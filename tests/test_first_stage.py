"""A run refined from a first stage (``evolution.first_stage``, ``cma_start = "first-stage"``): the
first stage's config is recorded whole, CMA-ES starts at the genome it reports, the two stages
chain in one run folder and resume to the bit, and a run confirmed at its end can be validated."""
import json
from pathlib import Path

import numpy as np
import pytest

from evolve_helpers import evolved

from tailwalker.evolve.cmaes import CMAES
from tailwalker.evolve.config import from_mapping, load_config, with_overrides
from tailwalker.evolve.evaluate import SerialEvaluator
from tailwalker.evolve.evolution import FIRST_STAGE, evolve
from tailwalker.evolve.parameters import GAParameters

ROOT = Path(__file__).resolve().parents[1]
#: a first stage: CMA-ES, 4 genomes, 2 generations of 1 s trials
FIRST = {"evolution": {"algorithm": "cmaes", "population": 4, "elites": 1, "generations": 2, "seed": 1},
         "trial": {"duration": 1.0}}
SHORT = {"steps_deg": [3.0], "step_times_s": [0.6], "starts_deg": [2.0], "duration_s": 1.5}


def refine(generations=2, validation=SHORT, seed=3):
    """A refinement of :data:`FIRST`, in MuJoCo, validated at its end."""
    evo = {"algorithm": "cmaes", "population": 4, "elites": 1, "generations": generations, "sigma0": 0.02,
           "cma_start": "first-stage", "first_stage": from_mapping(FIRST).to_dict(), "confirm": "end",
           "validation": validation}
    return with_overrides(from_mapping({"evolution": evo, "trial": {"duration": 1.0}}), engine="mujoco", seed=seed)


def test_a_first_stage_file_is_recorded_whole_and_changes_the_digest(tmp_path):
    (tmp_path / "first.toml").write_text('[evolution]\nalgorithm = "cmaes"\npopulation = 4\nelites = 1\n')
    (tmp_path / "refine.toml").write_text('[evolution]\nalgorithm = "cmaes"\ncma_start = "first-stage"\n'
                                          'first_stage = "first.toml"\n')
    a = load_config(tmp_path / "refine.toml")
    assert a.ga.first_stage == load_config(tmp_path / "first.toml").to_dict()
    assert a.first_stage().ga.population == 4
    (tmp_path / "first.toml").write_text('[evolution]\nalgorithm = "cmaes"\npopulation = 5\nelites = 1\n')
    assert load_config(tmp_path / "refine.toml").digest() != a.digest()
    seeded = with_overrides(a, seed=7, engine="mujoco").first_stage()
    assert seeded.ga.seed == 7 and seeded.model.solver.engine == "mujoco"


@pytest.mark.parametrize("evolution, message", [
    ({"algorithm": "cmaes", "cma_start": "first-stage"}, r"expected it with cma_start = \"first-stage\""),
    ({"algorithm": "cmaes", "first_stage": {"evolution": {}}}, r"not cma_start = 'draw' and first_stage"),
    ({"cma_start": "first-stage", "first_stage": {"evolution": {}}}, r"only CMA-ES starts at a genome"),
    ({"algorithm": "cmaes", "cma_start": "first-stage", "first_stage": "missing.toml"},
     r"first_stage = 'missing.toml': expected an evolution config file, found none at"),
    ({"algorithm": "cmaes", "cma_start": "first-stage", "first_stage": {"evolution": {"population": 0}}},
     r"evolution.first_stage: .*evolution.population = 0"),
])
def test_a_bad_first_stage_is_named(evolution, message, tmp_path):
    with pytest.raises(ValueError, match=message):
        from_mapping({"evolution": evolution}, base=tmp_path)


def test_cma_es_starts_at_the_first_stages_genome():
    start = list(np.linspace(0.2, 0.8, 24))
    params = GAParameters(algorithm="cmaes", population=6, sigma0=0.01, cma_start="first-stage",
                          first_stage={"evolution": {}})
    es = CMAES(params, start=start)
    assert np.allclose(es.es.mean, start)
    assert np.max(np.abs(es.first() - start)) < 0.1
    with pytest.raises(ValueError, match="needs one"):
        CMAES(params)
    with pytest.raises(ValueError, match="expected 24 genes in"):
        CMAES(params, start=start[:3])


@pytest.fixture(scope="module")
def refined(tmp_path_factory):
    return evolved(tmp_path_factory, "refined", refine())


def test_the_refinement_starts_at_the_genome_its_first_stage_reports(refined):
    first = json.loads((refined / FIRST_STAGE / "best.json").read_text())
    assert first["seed"] == 3  # the run's seed, not the first stage config's
    history = json.loads((refined / "checkpoint.json").read_text())["history"]
    g0 = np.array(history[0]["best_genes"])
    assert np.max(np.abs(g0 - first["genes"])) < 0.1  # sigma0 0.02 around it


def test_a_refinement_confirmed_at_its_end_reports_its_validated_walker(refined):
    best = json.loads((refined / "best.json").read_text())
    rows = json.loads((refined / "confirm.json").read_text())["rows"]
    assert best["selected"]["by"] == "validation_walked, then exudyn_fitness_m"
    assert best["selected"]["validation_of"] == 2
    assert [r["source"] for r in rows if r["selected"]] == [best["selected"]["source"]]
    assert all(isinstance(r["generation"], int) for r in rows)
    assert (refined / "validation.csv").is_file() and (refined / "validation.png").stat().st_size > 0


def test_a_refinement_replays_fresh_and_resumed_to_the_bit(refined, tmp_path):
    evolve(refine(generations=1), tmp_path, SerialEvaluator(), progress=lambda s: None, export_best=False)
    evolve(refine(), tmp_path, SerialEvaluator(), resume=True, force=True, progress=lambda s: None,
           export_best=False)
    for name in ("best.json", "confirm.json", f"{FIRST_STAGE}/best.json"):
        assert json.loads((tmp_path / name).read_text()) == json.loads((refined / name).read_text()), name
    # the stopped run validated its own end's walkers too: its file keeps them beside the same trials
    held, whole = (json.loads((r / "validation.json").read_text())["results"] for r in (tmp_path, refined))
    assert {k: held[k] for k in whole} == whole


class Counting(SerialEvaluator):
    """Counts the genomes it scores."""

    def __init__(self) -> None:
        super().__init__()
        self.genomes = 0

    def evaluate(self, genomes, scoring, settings, done=None):
        self.genomes += len(genomes)
        return super().evaluate(genomes, scoring, settings, done)


def test_a_finished_first_stage_is_read_back_not_evolved_again(refined, tmp_path):
    cfg = refine(validation={})
    evolve(cfg.first_stage(), tmp_path / FIRST_STAGE, SerialEvaluator(), progress=lambda s: None, export_best=False)
    counting = Counting()
    evolve(cfg, tmp_path, counting, progress=lambda s: None, export_best=False)
    assert counting.genomes == 4 * 2 + len(json.loads((tmp_path / "confirm.json").read_text())["rows"])
    assert (json.loads((tmp_path / FIRST_STAGE / "best.json").read_text())
            == json.loads((refined / FIRST_STAGE / "best.json").read_text()))


def test_every_claim_refine_refines_every_claim_phases_run_on_its_profiles_and_validation():
    """every-claim-refine.toml's first stage is every-claim-phase.toml to the bit (so an
    every-claim-phase run of a seed is its first stage), and it trains and validates on phase's
    profiles, each on more draws."""
    configs = ROOT / "studies" / "configs"
    refine, phase = (load_config(configs / n) for n in ("every-claim-refine.toml", "every-claim-phase.toml"))
    assert refine.ga.first_stage == phase.to_dict()
    assert with_overrides(refine, seed=4, engine="mujoco").first_stage().digest() == \
        with_overrides(phase, seed=4, engine="mujoco").digest()
    assert refine.scenarios() == phase.scenarios() and refine.ga.validation == phase.ga.validation
    assert refine.trial.timing_draws > phase.trial.timing_draws and refine.ga.sigma0 < phase.ga.sigma0


def test_the_report_shows_the_first_stage_as_one_row_pointing_at_its_record():
    from tailwalker.studies.report import config_rows

    rows = dict(config_rows(refine().to_dict()))
    assert rows["evolution.first_stage"].startswith(f"the run in {FIRST_STAGE}/")
    assert not any(k.startswith("evolution.first_stage.") for k in rows)
    assert dict(config_rows(from_mapping({}).to_dict()))["evolution.first_stage"] == ""


def test_a_first_stage_folder_of_another_run_is_named_not_resumed(refined, tmp_path):
    import shutil

    shutil.copytree(refined / FIRST_STAGE, tmp_path / FIRST_STAGE)
    with pytest.raises(ValueError, match=r"first-stage holds a run of another config .* seed 5 and engine mujoco"):
        evolve(refine(seed=5), tmp_path, SerialEvaluator(), progress=lambda s: None, export_best=False)
