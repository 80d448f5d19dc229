"""Runs recorded before a default changed keep their robot: records, digests and the committed runs."""
import json
from pathlib import Path

import pytest

from tailwalker.evolve.config import from_mapping
from tailwalker.model.parameters import LEGACY, ModelParameters, from_record, recorded_dict, to_dict

RESULTS = Path(__file__).resolve().parents[1] / "docs" / "figures" / "results"
#: the committed best.json files that record their run's config (the oldest ones record none)
RECORDED = [p for p in sorted(RESULTS.glob("**/best.json")) if "config" in json.loads(p.read_text())]


def test_a_record_without_the_new_keys_gets_their_old_values():
    old = recorded_dict(ModelParameters())
    for group, keys in LEGACY.items():
        for key in keys:
            old[group].pop(key, None)
    params = from_record(old)
    for group, keys in LEGACY.items():
        for key, value in keys.items():
            assert getattr(getattr(params, group), key) == value


def test_a_new_value_is_recorded_and_read_back():
    params = ModelParameters().replace(actuator={"ankle_reference": "gravity"}, robot={"torso_to_h_t": True})
    data = recorded_dict(params)
    assert data["actuator"]["ankle_reference"] == "gravity" and data["robot"]["torso_to_h_t"] is True
    assert from_record(json.loads(json.dumps(data))) == params
    legacy = ModelParameters().replace(**LEGACY)
    assert not any(k in recorded_dict(legacy)[g] for g, keys in LEGACY.items() for k in keys)
    assert to_dict(from_record(recorded_dict(legacy))) == to_dict(legacy)


@pytest.mark.parametrize("path", RECORDED, ids=lambda p: p.parent.name)
def test_committed_runs_read_back_as_recorded(path):
    """Every committed best.json reads back to the config it records, key for key, so its digest
    and its robot are the ones it was evolved with (the keys added since take their old values)."""
    recorded = json.loads(path.read_text())["config"]
    cfg = from_mapping(recorded, recorded=True)
    assert cfg.to_dict() == json.loads(json.dumps(recorded))
    a, robot = cfg.model.actuator, cfg.model.robot
    expected = {"calibrated-foot": ("foot", 0.08, True), "calibrated-gravity": ("gravity", 0.0, True)}
    robot_of = next((v for k, v in expected.items() if k in path.parts), ("foot", 0.0, False))  # else: before it
    assert (a.ankle_reference, a.ankle_zero, robot.torso_to_h_t) == robot_of


def test_several_committed_runs_record_a_config():
    assert len(RECORDED) >= 7


@pytest.mark.slow
@pytest.mark.parametrize("run, fitness", [("three-profiles-deg-fast", 2.5195375744072375),
                                          ("four-profiles-deg-fast", 2.388152524569476)])
def test_committed_runs_replay_to_the_bit(run, fitness, tmp_path):
    """Two committed controllers, evolved on the robot before its calibration, replay on flat-steep
    with today's code exactly as docs/results.md reports (their best.json records that robot)."""
    from tailwalker.studies.cli import main

    root = RESULTS.parents[2]
    assert main(["trial", "--genome", str(RESULTS / run / "best.json"), "--scenario",
                 str(root / "studies" / "configs" / "flat-steep.toml"), "--out", str(tmp_path)]) == 0
    assert json.loads((tmp_path / "summary.json").read_text())["fitness_m"] == fitness


@pytest.mark.parametrize("seed, fitness, exudyn", [("seed1", 3.3752137992633595, "fell"), ("seed2", 3.406091334372343, "fell"),
                                                  ("seed3", 3.427242056481346, "fell"),
                                                  ("cmaes-seed1", 3.533426518051669, "fell"),
                                                  ("cmaes-seed2", 3.374110135566523, "fell"),
                                                  ("cmaes-seed3", 3.515191412976287, "fell")])
def test_the_paper_study_screened_in_mujoco_replays_to_the_bit(seed, fitness, exudyn, tmp_path):
    """The paper's GA and CMA-ES evolved in MuJoCo (docs/evolution.md): each best.json replays in the engine it
    records to the fitness it was scored with, and its confirm.json holds that genome's Exudyn
    trial, which fell."""
    from tailwalker.studies.cli import main

    run = RESULTS / "calibrated-foot" / "mujoco-paper" / seed
    assert main(["trial", "--genome", str(run / "best.json"), "--out", str(tmp_path)]) == 0
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["engine"] == "mujoco" and summary["fitness_m"] == fitness
    best = json.loads((run / "confirm.json").read_text())["rows"][0]
    assert best["fitness_m"] == fitness and best["exudyn_status"] == exudyn


@pytest.mark.parametrize("run, mujoco, exudyn", [("every-claim-f65-seed1", 3.3221785304291274, 3.345102574293566),
                                                 ("every-claim-f65-seed2", 3.4977462192394846, 2.5419319886744924),
                                                 ("every-claim-f65-seed3", 3.45741645456559, 3.3612890434042604)])
def test_the_every_claim_controllers_replay_to_the_bit(run, mujoco, exudyn, tmp_path):
    """The every-claim-f65 runs (docs/results.md leads with them), screened in MuJoCo: each best.json
    replays on the paper trial in MuJoCo, the engine it records, to the bit; its paper-trial study,
    run in Exudyn, holds the distance an Exudyn replay gives (the slow test replays it)."""
    from tailwalker.studies.cli import main

    folder = RESULTS / "calibrated-foot" / run
    assert main(["trial", "--genome", str(folder / "best.json"), "--out", str(tmp_path)]) == 0
    assert json.loads((tmp_path / "summary.json").read_text())["fitness_m"] == mujoco
    assert json.loads((folder / "studies" / "paper-trial" / "summary.json").read_text())["fitness_m"] == exudyn


@pytest.mark.slow
@pytest.mark.parametrize("run, exudyn", [("every-claim-f65-seed1", 3.345102574293566),
                                         ("every-claim-f65-seed2", 2.5419319886744924),
                                         ("every-claim-f65-seed3", 3.3612890434042604)])
def test_the_every_claim_controllers_replay_in_exudyn_to_the_bit(run, exudyn, tmp_path):
    from tailwalker.studies.cli import main

    folder = RESULTS / "calibrated-foot" / run
    assert main(["trial", "--genome", str(folder / "best.json"), "--engine", "exudyn", "--out", str(tmp_path)]) == 0
    assert json.loads((tmp_path / "summary.json").read_text())["fitness_m"] == exudyn


@pytest.mark.slow
@pytest.mark.parametrize("run, fitness", [("paper-seed1", 3.3741924387736155), ("paper-seed2", 3.487540549180116),
                                          ("paper-seed3", 3.413063516830337),
                                          ("cmaes-seed1", 3.5247051158488403), ("cmaes-seed2", 3.571606714387517),
                                          ("cmaes-seed3", 3.5899983514759723),
                                          ("every-claim-centre-seed1", 3.0819795046384204),
                                          ("every-claim-centre-seed2", 2.734918392456995),
                                          ("every-claim-centre-seed3", 2.8577555366422853)])
def test_the_paper_study_on_the_default_robot_replays_to_the_bit(run, fitness, tmp_path):
    """Seeds of the paper's GA and of CMA-ES, and the every-claim-centre runs, on the default robot
    (theta0 from the foot, q's zero 0.08 rad): each best.json, on the paper trial with its run's
    settings, gives the fitness docs/results.md reports."""
    from tailwalker.studies.cli import main

    assert main(["trial", "--genome", str(RESULTS / "calibrated-foot" / run / "best.json"),
                 "--out", str(tmp_path)]) == 0
    assert json.loads((tmp_path / "summary.json").read_text())["fitness_m"] == fitness


@pytest.mark.slow
def test_a_failed_genome_replays_to_the_bit_from_its_log_and_not_from_nine_decimals():
    """failures.jsonl holds a failed genome's genes exactly: every-claim-centre seed 2's best of
    generation 16 scores what the run scored (falls on down-up). generations.csv's 9 decimals of the
    same genome score another outcome (falls on steep-hold), as the README warns."""
    from tailwalker.evolve.config import load_config
    from tailwalker.evolve.evaluate import score

    run = RESULTS / "calibrated-foot" / "every-claim-centre-seed2"
    logged = [json.loads(line) for line in (run / "failures.jsonl").read_text().splitlines()]
    best = max((d for d in logged if d["generation"] == 16), key=lambda d: d["fitness"])
    cfg = load_config(RESULTS.parents[2] / "studies" / "configs" / "every-claim-centre.toml")
    exact = score(best["genes"], cfg.scenarios(), cfg.settings)
    assert (exact.fitness, exact.status, exact.message) == (best["fitness"], best["status"], best["message"])
    assert exact.message.startswith("down-up")
    rounded = score([round(g, 9) for g in best["genes"]], cfg.scenarios(), cfg.settings)
    assert rounded.message.startswith("steep-hold") and rounded.fitness != exact.fitness


@pytest.mark.slow
def test_the_committed_slope_reader_is_what_its_command_makes_and_replays(tmp_path):
    """docs/figures/results/calibrated-foot/slope-reader/genome.json is, gene for gene, what
    ``tailwalker study slope-reader --config studies/configs/every-claim.toml`` writes, and walks the
    paper trial to the bit as docs/results.md reports."""
    from tailwalker.studies.cli import main

    root = RESULTS.parents[2]
    committed = RESULTS / "calibrated-foot" / "slope-reader" / "genome.json"
    assert main(["study", "slope-reader", "--config", str(root / "studies" / "configs" / "every-claim.toml"),
                 "--out", str(tmp_path / "made")]) == 0
    made = json.loads((tmp_path / "made" / "genome.json").read_text())
    assert made["genes"] == json.loads(committed.read_text())["genes"]
    assert main(["trial", "--genome", str(committed), "--scenario", "paper", "--out", str(tmp_path / "t")]) == 0
    assert json.loads((tmp_path / "t" / "summary.json").read_text())["fitness_m"] == 3.4191840243320355
