"""Run records of every form read in today's: the upgrade of each recorded shape, every committed
record, resuming a committed run, and the committed runs' replays."""
import csv
import json
import shutil
from pathlib import Path

import pytest

from tailwalker.evolve.config import RECORD_VERSION, VERSION_KEY, load_config
from tailwalker.evolve.records import V0_LEFT_OUT, config_of_record, upgrade

RESULTS = Path(__file__).resolve().parents[1] / "docs" / "figures" / "results"
#: the committed best.json files that record their run's config (the oldest ones record none)
RECORDED = [p for p in sorted(RESULTS.glob("**/best.json")) if "config" in json.loads(p.read_text())]


def recorded_config(path: Path) -> dict | None:
    """The run config a committed JSON file holds: a config.json itself, else its ``config``."""
    data = json.loads(path.read_text())
    config = data if path.name == "config.json" else data.get("config") if isinstance(data, dict) else None
    return config if isinstance(config, dict) else None


#: every committed file that holds a run's config: checkpoint.json, config.json, best.json, a
#: study's genome.json and fast-neurons.json
RECORDS = [p for p in sorted(RESULTS.glob("**/*.json")) if recorded_config(p) is not None]


def shape(config: dict) -> tuple[str, ...]:
    """Which of the keys version 0 left out a record lacks."""
    return tuple(sorted(f"{t}.{k}" for t, keys in V0_LEFT_OUT.items() for k in keys
                        if (k not in config.get(t, {}) if t != "model" else
                            any(n not in config["model"].get(k, {}) for n in keys[k]))))


#: one committed record of each version-0 shape (which left-out keys it lacks)
SHAPES = {shape(c): p for p, c in ((p, recorded_config(p)) for p in reversed(RECORDS)) if VERSION_KEY not in c}


def test_every_version_has_its_documented_step():
    from tailwalker.evolve.records import UPGRADES

    assert len(UPGRADES) == RECORD_VERSION and all(len(step.__doc__ or "") > 200 for step in UPGRADES)


def test_every_kind_of_record_and_several_shapes_are_committed():
    kinds = {p.name for p in RECORDS}
    assert {"checkpoint.json", "config.json", "best.json", "genome.json", "fast-neurons.json"} <= kinds
    assert len(SHAPES) >= 8 and len(RECORDS) >= 70


@pytest.mark.parametrize("path", sorted(SHAPES.values()), ids=lambda p: f"{p.parent.name}/{p.name}")
def test_a_version_0_record_of_each_shape_is_upgraded(path):
    """A record without record_version gets back every key it left out, at the value it was made
    with, keeps every key it holds, and is then in today's form: what a new config records."""
    old = recorded_config(path)
    assert VERSION_KEY not in old
    new = upgrade(old)
    assert new[VERSION_KEY] == RECORD_VERSION and old == recorded_config(path)  # the record is not changed
    for table, keys in V0_LEFT_OUT.items():
        for key, value in keys.items():
            if table == "model":
                for name, v in value.items():
                    assert new["model"][key][name] == old["model"][key].get(name, v)
            else:
                assert new[table][key] == old[table].get(key, value)
    for table in ("evolution", "trial", "ranges"):
        assert {k: new[table][k] for k in old[table]} == json.loads(json.dumps(old[table]))
    full = load_config(None).to_dict()
    assert set(new) == set(full) and all(set(new[t]) == set(full[t]) for t in ("evolution", "trial", "ranges", "model"))
    assert all(set(new["model"][g]) == set(full["model"][g]) for g in full["model"])
    assert upgrade(new) == new  # today's form is upgraded to itself


@pytest.mark.parametrize("path", RECORDS, ids=lambda p: str(p.relative_to(RESULTS)))
def test_every_committed_record_upgrades_and_loads(path):
    """Every committed record loads, and records back as its upgrade: so its digest is that of the
    config it was made with, read in today's form. Its robot is the one it was evolved with."""
    cfg = config_of_record(recorded_config(path))
    assert cfg.to_dict() == json.loads(json.dumps(upgrade(recorded_config(path))))
    a, robot = cfg.model.actuator, cfg.model.robot
    expected = {"calibrated-foot": ("foot", 0.08, True), "calibrated-gravity": ("gravity", 0.0, True)}
    robot_of = next((v for k, v in expected.items() if k in path.parts), ("foot", 0.0, False))  # else: before it
    assert (a.ankle_reference, a.ankle_zero, robot.torso_to_h_t) == robot_of


@pytest.mark.parametrize("run", ["calibrated-foot/paper-seed1", "calibrated-foot/every-claim-seed1",
                                 "calibrated-gravity/paper-seed1"])
def test_a_committed_run_resumes_with_its_own_config(run, tmp_path):
    """Resuming a committed run (a GA and a CMA-ES checkpoint of version 0) with the config it records
    is accepted, and its checkpoint is then written in today's form with the same config."""
    from tailwalker.evolve.evolution import _resume, config_of_run

    folder = tmp_path / "run"
    folder.mkdir()
    shutil.copy(RESULTS / run / "checkpoint.json", folder / "checkpoint.json")
    cfg = config_of_run(folder)
    lines = []
    state = _resume(cfg, folder, False, lines.append)
    assert lines == [f"resuming {folder}: generations 0-{state.generation} are done"]
    written = json.loads((folder / "checkpoint.json").read_text())
    assert written["config"][VERSION_KEY] == RECORD_VERSION and written["config_digest"] == cfg.digest()
    assert config_of_run(folder) == cfg


@pytest.mark.parametrize("change, word", [
    (lambda c: c.update(record_version=RECORD_VERSION + 1), f"record_version = {RECORD_VERSION + 1}"),
    (lambda c: c.update(record_version="1"), "record_version = '1'"),
    (lambda c: c.update(record_version=True), "record_version = True"),
    (lambda c: c["evolution"].pop("sigma0"), "lacks evolution.sigma0"),
    (lambda c: c["model"]["robot"].pop("h_t"), "lacks model.robot.h_t"),
    (lambda c: c.update(trial=[1]), r"\[trial\] = \[1\]: expected a table"),
    (lambda c: c.update(extra={}), "unknown config table"),
])
def test_a_malformed_record_is_named(change, word):
    config = load_config(None).to_dict()
    change(config)
    with pytest.raises(ValueError, match=word):
        config_of_record(config)
    with pytest.raises(ValueError, match="expected an object of tables"):
        config_of_record([config])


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
                                                 ("every-claim-f65-seed3", 3.45741645456559, 3.3612890434042604),
                                                 ("every-claim-select-seed1", 3.2779555054946, 3.3597924530565657),
                                                 ("every-claim-select-seed2", 3.360395432291627, 3.384871111423035),
                                                 ("every-claim-select-seed3", 3.312992225452552, 3.2355027457497467),
                                                 ("every-claim-jitter-seed1", 3.36872137204044, 3.5845188996693804),
                                                 ("every-claim-jitter-seed2", 3.3792237537734042, 3.5761127104714707),
                                                 ("every-claim-jitter-seed3", 3.377482267075349, 3.521938343878243),
                                                 ("every-claim-validated-seed1", 3.36872137204044, 3.5845188996693804),
                                                 ("every-claim-validated-seed2", 3.445729847341073, 3.480739121426477),
                                                 ("every-claim-validated-seed3", 3.303103089923455, 3.4999353168708174),
                                                 ("every-claim-validated-seed4", 3.279512702869124, 3.3611962085752887),
                                                 ("every-claim-validated-seed5", 3.244427561754501, 3.4357197033523894),
                                                 ("every-claim-validated-seed6", 3.444894432223603, 3.578208945103823),
                                                 ("levers/validated-seed2-g100", 3.5026603658626514, 3.706982106877317),
                                                 ("every-claim-draws-seed1", 3.5517556655073648, 3.6170512645808675),
                                                 ("every-claim-draws-seed2", 3.4930142269329667, 3.5706303727449678),
                                                 ("every-claim-dense-seed1", 3.4662819263121434, 3.5862304995477627),
                                                 ("every-claim-dense-seed2", 3.4930142269329667, 3.5706303727449678),
                                                 ("every-claim-phase-seed1", 3.4466667041599024, 3.646626065962393),
                                                 ("every-claim-phase-seed2", 3.259264711147088, 3.416099747026196),
                                                 ("every-claim-phase-seed3", 3.370403913559959, 3.4357809238167074),
                                                 ("levers/updown-seed1", 3.3148548279878853, 3.355500467597904),
                                                 ("levers/updown-seed2", 3.4556496222876794, 3.5151351358823293),
                                                 ("levers/updown-seed1-g100", 3.3496562162252737, 3.387352607868367),
                                                 ("levers/updown-seed3", 3.3133535674358, 3.5293987630722192),
                                                 ("every-claim-updown-f70-seed1", 3.4084686822097865, 3.5058065464496164),
                                                 ("every-claim-updown-f70-seed2", 3.3664587783912316, 3.3958331522305487),
                                                 ("every-claim-updown-f70-seed3", 3.428286102825174, 3.5819200872495314),
                                                 ("levers/updown-f70-best3-seed1", 3.3920108622201988, 3.5194784689542775),
                                                 ("levers/updown-f70-best3-seed2", 3.4058080573741023, 3.4488432471114234),
                                                 ("levers/updown-f70-best3-seed3", 3.399668844191937, 3.4663536888369),
                                                 ("levers/updown-f70-best3-g120-seed3", 2.5170919717649234, 3.4477943271348472),
                                                 ("levers/restarts3-seed1", 3.4084686822097865, 3.5058065464496164),
                                                 ("levers/restarts3-seed2", 3.442866993125715, 3.6473496627071227),
                                                 ("levers/restarts3-seed3", 3.5698249289141932, 3.652399147730815),
                                                 ("levers/updown-f62-seed1", 3.4076411393822634, 3.476687424934601),
                                                 ("levers/updown-ground-seed1", 3.44703384325255, 3.5087965202899767),
                                                 ("levers/updown-ground-seed2", 3.6221469703393447, 3.6626923854320235),
                                                 ("levers/updown-f70-pop30-seed1", 3.307966033370977, 3.382922098614104),
                                                 ("levers/updown-f70-capped-seed1", 3.27328891671954, 3.307299658942768),
                                                 ("levers/margin-seed1", 3.4084686822097865, 3.5058065464496164),
                                                 ("levers/margin-seed2", 3.442866993125715, 3.6473496627071227),
                                                 ("levers/margin-seed3", 3.4733868995473283, 3.637938622746823),
                                                 ("levers/margin-g120-seed2", 3.4424181503891527, 3.4691201243641707),
                                                 ("levers/draws4-seed1", 3.5727068156147515, 3.651017032536122),
                                                 ("levers/draws4-seed2", 3.5193066841746345, 3.5928969876292016),
                                                 ("levers/theta25-seed1", 3.513828666103266, 3.7415734271882553),
                                                 ("levers/theta25-seed2", 3.5659450153674133, 3.6437865524249053),
                                                 ("levers/theta25-seed3", 3.450361073614996, 3.6537245878535587),
                                                 ("levers/steep125-seed1", 3.365107621936303, 3.432470563770364),
                                                 ("levers/steep125-seed2", 3.3992589366777146, 3.4647725606551507),
                                                 ("levers/steep125-seed3", 3.6748989767342364, 3.842067962189499),
                                                 ("levers/steep3-seed1", 3.464642803675511, 3.4425589406409185),
                                                 ("levers/steep3-seed2", 3.4713318898501804, 3.709475759167024),
                                                 ("levers/settled-seed1", 3.497064036117765, 3.6569411740301336),
                                                 ("levers/settled-seed2", 3.305083025955815, 3.369118068599229),
                                                 ("levers/settled-seed3", 3.5468795181593444, 3.5649437872917487)])
def test_the_every_claim_controllers_replay_to_the_bit(run, mujoco, exudyn, tmp_path):
    """The every-claim-f65, -select, -jitter, -validated, -draws, -dense, -phase, -updown and -updown-f70 runs and -updown-f70-best3's,
    -restarts3's, -updown-f62's, -updown-ground's, -updown-f70-pop30's, -updown-f70-capped's, -updown-f70-margin's, -updown-f70-draws4's, -updown-f70-theta25's, -updown-f70-steep125's, -updown-f70-steep3's and -updown-f70-steep125-settled's (docs/results.md leads with them and its levers table), screened in MuJoCo: each best.json replays on the paper trial in MuJoCo, the engine it records, to the bit; its
    paper-trial study, run in Exudyn, holds the distance an Exudyn replay gives (the slow test replays
    it)."""
    from tailwalker.studies.cli import main

    folder = RESULTS / "calibrated-foot" / run
    assert main(["trial", "--genome", str(folder / "best.json"), "--out", str(tmp_path)]) == 0
    assert json.loads((tmp_path / "summary.json").read_text())["fitness_m"] == mujoco
    assert json.loads((folder / "studies" / "paper-trial" / "summary.json").read_text())["fitness_m"] == exudyn


@pytest.mark.slow
@pytest.mark.parametrize("run, exudyn", [("every-claim-f65-seed1", 3.345102574293566),
                                         ("every-claim-f65-seed2", 2.5419319886744924),
                                         ("every-claim-f65-seed3", 3.3612890434042604),
                                         ("every-claim-select-seed1", 3.3597924530565657),
                                         ("every-claim-select-seed2", 3.384871111423035),
                                         ("every-claim-select-seed3", 3.2355027457497467),
                                         ("every-claim-jitter-seed2", 3.5761127104714707),
                                         ("every-claim-jitter-seed3", 3.521938343878243),
                                         ("every-claim-validated-seed1", 3.5845188996693804),
                                         ("every-claim-validated-seed2", 3.480739121426477),
                                         ("every-claim-validated-seed3", 3.4999353168708174),
                                         ("every-claim-validated-seed4", 3.3611962085752887),
                                         ("every-claim-validated-seed5", 3.4357197033523894),
                                         ("every-claim-validated-seed6", 3.578208945103823),
                                         ("every-claim-draws-seed1", 3.6170512645808675),
                                         ("every-claim-draws-seed2", 3.5706303727449678),
                                         ("every-claim-dense-seed1", 3.5862304995477627),
                                         ("every-claim-dense-seed2", 3.5706303727449678),
                                         ("every-claim-phase-seed1", 3.646626065962393),
                                         ("every-claim-phase-seed2", 3.416099747026196),
                                         ("every-claim-phase-seed3", 3.4357809238167074),
                                         ("levers/updown-seed1", 3.355500467597904),
                                         ("levers/updown-seed2", 3.5151351358823293),
                                         ("levers/updown-seed1-g100", 3.387352607868367),
                                         ("levers/updown-seed3", 3.5293987630722192),
                                         ("every-claim-updown-f70-seed1", 3.5058065464496164),
                                         ("every-claim-updown-f70-seed2", 3.3958331522305487),
                                         ("every-claim-updown-f70-seed3", 3.5819200872495314),
                                         ("levers/updown-f70-best3-seed1", 3.5194784689542775),
                                         ("levers/updown-f70-best3-seed2", 3.4488432471114234),
                                         ("levers/updown-f70-best3-seed3", 3.4663536888369),
                                         ("levers/updown-f70-best3-g120-seed3", 3.4477943271348472),
                                         ("levers/restarts3-seed1", 3.5058065464496164),
                                         ("levers/restarts3-seed2", 3.6473496627071227),
                                         ("levers/restarts3-seed3", 3.652399147730815),
                                         ("levers/updown-f62-seed1", 3.476687424934601),
                                         ("levers/updown-ground-seed1", 3.5087965202899767),
                                         ("levers/updown-ground-seed2", 3.6626923854320235),
                                         ("levers/updown-f70-pop30-seed1", 3.382922098614104),
                                         ("levers/updown-f70-capped-seed1", 3.307299658942768),
                                         ("levers/margin-seed1", 3.5058065464496164),
                                         ("levers/margin-seed2", 3.6473496627071227),
                                         ("levers/margin-seed3", 3.637938622746823),
                                         ("levers/margin-g120-seed2", 3.4691201243641707),
                                         ("levers/draws4-seed1", 3.651017032536122),
                                         ("levers/draws4-seed2", 3.5928969876292016),
                                         ("levers/theta25-seed1", 3.7415734271882553),
                                         ("levers/theta25-seed2", 3.6437865524249053),
                                         ("levers/theta25-seed3", 3.6537245878535587),
                                         ("levers/steep125-seed1", 3.432470563770364),
                                         ("levers/steep125-seed2", 3.4647725606551507),
                                         ("levers/steep125-seed3", 3.842067962189499),
                                         ("levers/steep3-seed1", 3.4425589406409185),
                                         ("levers/steep3-seed2", 3.709475759167024),
                                         ("levers/settled-seed1", 3.6569411740301336),
                                         ("levers/settled-seed2", 3.369118068599229),
                                         ("levers/settled-seed3", 3.5649437872917487)])
def test_the_every_claim_controllers_replay_in_exudyn_to_the_bit(run, exudyn, tmp_path):
    from tailwalker.studies.cli import main

    folder = RESULTS / "calibrated-foot" / run
    assert main(["trial", "--genome", str(folder / "best.json"), "--engine", "exudyn", "--out", str(tmp_path)]) == 0
    assert json.loads((tmp_path / "summary.json").read_text())["fitness_m"] == exudyn


TIE_FORWARD = [("every-claim-draws-seed1", "draws-seed1-tie-forward", 3.646626065962393),
               ("every-claim-validated-seed3", "validated-seed3-tie-forward", 3.139151270145702),
               ("every-claim-validated-seed6", "validated-seed6-tie-forward", 3.4567018571013604)]


@pytest.mark.parametrize("run, name, exudyn", TIE_FORWARD)
def test_the_forward_ties_walker_is_the_one_it_chooses_from_the_runs_record(run, name, exudyn):
    """levers/tie-forward/NAME/genome.json is, from RUN's committed record alone, the walker
    ``validation_tie = "forward"`` chooses (validation_forward_m summed from RUN's validation.json,
    as a resumed run validates), not RUN's own choice; its paper-trial study holds the distance the
    slow test replays in Exudyn."""
    from tailwalker.evolve.validation import select_validated

    folder = RESULTS / "calibrated-foot" / run
    trials = json.loads((folder / "validation.json").read_text())["results"]
    rows = [{**r, "validation_forward_m": sum(t["forward_m"] for t in trials[json.dumps(r["genes"])].values())}
            if "validation_walked" in r else r for r in json.loads((folder / "confirm.json").read_text())["rows"]]
    genome = json.loads((RESULTS / "calibrated-foot" / "levers" / "tie-forward" / name / "genome.json").read_text())
    chosen = select_validated(rows, "forward")
    assert genome["genes"] == chosen["genes"] and genome["source"] == chosen["source"]
    assert chosen["genes"] != json.loads((folder / "best.json").read_text())["genes"]
    summary = RESULTS / "calibrated-foot" / "levers" / "tie-forward" / name / "studies" / "paper-trial" / "summary.json"
    assert json.loads(summary.read_text())["fitness_m"] == exudyn


#: levers/validation-groups/: the run, the walker folder of its group-mean choice, and its paper trial in Exudyn
GROUP_CHOICES = [("every-claim-updown-f70-seed1", "every-claim-updown-f70-seed1-generation-49-best", 3.2832540481080987),
                 ("levers/margin-seed3", "margin-seed3-search-1-generation-78-10", 3.6775326488452773),
                 ("levers/restarts3-seed3", "restarts3-seed3-search-2-generation-68-best", 3.646982521300491),
                 ("levers/draws4-seed2", "draws4-seed2-generation-67-5", 3.5086942651291895),
                 ("every-claim-draws-seed1", "every-claim-draws-seed1-generation-77-best", 3.5129427297057085)]
#: levers/validation-groups/: a walker neither rule chooses, measured for its claims
UNCHOSEN = [("every-claim-phase-seed2", "phase-seed2-generation-65-4", 3.441960271246148)]


@pytest.mark.parametrize("run, name, exudyn", GROUP_CHOICES + UNCHOSEN)
def test_the_group_means_walkers_are_their_runs_confirmed_walkers(run, name, exudyn):
    """levers/validation-groups/NAME/best.json is the walker validation_groups.json names as RUN's
    group-mean choice, not RUN's own (an unchosen walker: neither), with the genes RUN confirmed for
    it; its paper-trial study holds the distance the slow test replays in Exudyn."""
    folder = RESULTS / "calibrated-foot" / run
    here = RESULTS / "calibrated-foot" / "levers" / "validation-groups"
    genome = json.loads((here / name / "best.json").read_text())
    choice = json.loads((here / "validation_groups.json").read_text())[folder.name]
    if (run, name, exudyn) in UNCHOSEN:
        assert genome["source"] not in (choice["group_choice"], choice["run_choice"])
    else:
        assert choice["changes"] and genome["source"] == choice["group_choice"] != choice["run_choice"]
    confirmed = [r["genes"] for r in json.loads((folder / "confirm.json").read_text())["rows"]]
    assert genome["genes"] in confirmed and genome["genes"] != json.loads((folder / "best.json").read_text())["genes"]
    fitness = json.loads((here / name / "studies" / "paper-trial" / "summary.json").read_text())["fitness_m"]
    assert fitness == exudyn


#: the walkers another choice rule picks from a committed run (levers/tie-forward/, levers/validation-groups/):
#: each genome file and its paper trial in Exudyn
OTHER_CHOICES = ([(f"levers/tie-forward/{name}/genome.json", exudyn) for _, name, exudyn in TIE_FORWARD]
                 + [(f"levers/validation-groups/{name}/best.json", exudyn) for _, name, exudyn in GROUP_CHOICES + UNCHOSEN])


@pytest.mark.slow
@pytest.mark.parametrize("genome, exudyn", OTHER_CHOICES)
def test_the_other_rules_walkers_replay_in_exudyn_to_the_bit(genome, exudyn, tmp_path):
    from tailwalker.studies.cli import main

    path = RESULTS / "calibrated-foot" / genome
    assert main(["trial", "--genome", str(path), "--engine", "exudyn", "--out", str(tmp_path)]) == 0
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
@pytest.mark.parametrize("folder, config, options, fitness", [
    ("slope-reader", "every-claim.toml", [], 3.4191840243320355),
    ("slope-reader-f655", "every-claim-select.toml", ["--f", "0.655"], 3.2687046754025313),
    ("slope-reader-f655-level06", "every-claim-select.toml", ["--f", "0.655", "--level", "0.06"], 3.2689513070894036)])
def test_the_committed_slope_reader_is_what_its_command_makes_and_replays(folder, config, options, fitness, tmp_path):
    """docs/figures/results/calibrated-foot/slope-reader/genome.json is, gene for gene, what
    ``tailwalker study slope-reader --config studies/configs/every-claim.toml`` writes (and the reader
    at the evolved runs' tail frequency what the same command with that config and ``--f 0.655``
    writes), and walks the paper trial to the bit as docs/results.md reports."""
    from tailwalker.studies.cli import main

    root = RESULTS.parents[2]
    committed = RESULTS / "calibrated-foot" / folder / "genome.json"
    assert main(["study", "slope-reader", "--config", str(root / "studies" / "configs" / config), *options,
                 "--out", str(tmp_path / "made")]) == 0
    made = json.loads((tmp_path / "made" / "genome.json").read_text())
    assert made["genes"] == json.loads(committed.read_text())["genes"]
    assert main(["trial", "--genome", str(committed), "--scenario", "paper", "--out", str(tmp_path / "t")]) == 0
    assert json.loads((tmp_path / "t" / "summary.json").read_text())["fitness_m"] == fitness


@pytest.mark.parametrize("run", ["every-claim-validated-seed1", "every-claim-validated-seed2",
                                 "every-claim-validated-seed3", "every-claim-validated-seed6",
                                 "levers/validated-seed2-g100", "every-claim-draws-seed1",
                                 "every-claim-draws-seed2", "every-claim-dense-seed1",
                                 "every-claim-dense-seed2", "every-claim-phase-seed1",
                                 "every-claim-phase-seed2", "every-claim-phase-seed3", "levers/drops-seed1",
                                 "levers/drops-seed2", "levers/phase-down-seed1", "levers/phase-down-seed2",
                                 "levers/phase-down-seed3", "levers/updown-seed2",
                                 "levers/updown-seed1-g100", "levers/updown-seed3",
                                 "every-claim-updown-f70-seed1", "every-claim-updown-f70-seed2",
                                 "levers/updown-f70-best3-seed1", "levers/updown-f70-best3-seed2",
                                 "levers/updown-f70-best3-g120-seed3", "levers/restarts3-seed1", "levers/restarts3-seed3",
                                 "levers/updown-f70-capped-seed1", "levers/margin-seed1",
                                 "levers/margin-seed3", "levers/margin-g120-seed2", "levers/draws4-seed1",
                                 "levers/draws4-seed2", "levers/draws4-best3-seed1",
                                 "levers/theta25-seed1", "levers/theta25-seed2",
                                 "levers/theta25-seed3", "levers/steep125-seed1",
                                 "levers/steep125-seed2", "levers/steep3-seed1", "levers/settled-seed1",
                                 "levers/settled-seed2", "levers/settled-seed3"])
def test_a_validated_run_reports_the_walker_its_validation_chooses(run):
    """Each committed validated run's best.json (every-claim-validated, -draws, -dense, -phase, -drops, -phase-down,
    -updown, -updown-f70, -updown-f70-best3, -updown-f70-restarts3, -updown-f70-capped, -updown-f70-margin, -updown-f70-draws4 and its -best3, -updown-f70-theta25, -updown-f70-steep125, -updown-f70-steep3, -updown-f70-steep125-settled) is, from its own record and with no
    simulation, the walker that walks the most validation profiles (then its config's tie-break):
    its confirm.json rows, validation.json trials and validation.csv agree."""
    from tailwalker.evolve.validation import select_validated

    folder = RESULTS / "calibrated-foot" / run
    best = json.loads((folder / "best.json").read_text())
    rows = json.loads((folder / "confirm.json").read_text())["rows"]
    chosen = select_validated(rows, best["config"]["evolution"].get("validation_tie", "exudyn-fitness"))
    assert chosen["genes"] == best["genes"] and chosen["selected"] and best["selected"]["source"] == chosen["source"]
    trials = json.loads((folder / "validation.json").read_text())["results"]
    for r in rows:
        if "validation_walked" in r:
            held = trials[json.dumps(r["genes"])]
            assert r["validation_walked"] == sum(t["walks"] for t in held.values()) and r["validation_of"] == len(held)
    with open(folder / "validation.csv", newline="") as fh:
        walked = [row for row in csv.DictReader(fh) if row["source"] == chosen["source"] and row["walks"] == "true"]
    assert len(walked) == best["selected"]["validation_walked"]


@pytest.mark.parametrize("run", ["updown-ground-seed1", "updown-ground-seed2"])
def test_the_ground_runs_record_the_robots_their_generation_draws(run):
    """A run scored on drawn grounds (``model_jitter``) records its best genome's generation's robots;
    today's code draws the same ones from the recorded config, so the run's scores are reproducible."""
    from tailwalker.evolve.records import config_of_record

    best = json.loads((RESULTS / "calibrated-foot" / "levers" / run / "best.json").read_text())
    cfg = config_of_record(best["config"])
    assert cfg.trial.model_jitter and best["scored_on_robots"] == list(cfg.scoring(best["generation"]).models)
