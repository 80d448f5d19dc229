"""Evolution runs: one seed, one result (serial, pool, Dask, resumed, killed and resumed); bad
trials and dead workers do not stop a run; a changed config or Exudyn module is refused on resume."""
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from tailwalker.evolve import evaluate as ev
from tailwalker.evolve.config import load_config, with_overrides
from tailwalker.evolve.evaluate import PoolEvaluator, SerialEvaluator
from tailwalker.evolve.evolution import evolve
from tailwalker.model.scenarios import get_scenario

import evolve_helpers


def tiny(generations=3, seed=5):
    """A few short trials: population 4 (1 elite), 0.3 s each."""
    return with_overrides(load_config(None), generations=generations, population=4, seed=seed, duration=0.3)


def outcome(run):
    cp = json.loads((run / "checkpoint.json").read_text())
    return cp["population"], cp["fitness"], [h["best"] for h in cp["history"]]


@pytest.fixture(scope="module")
def serial_run(tmp_path_factory):
    run = tmp_path_factory.mktemp("serial")
    evolve(tiny(), run, SerialEvaluator(), progress=lambda s: None)
    return run


def test_run_folder_contents(serial_run):
    for name in ("checkpoint.json", "generations.csv", "fitness.png", "best.json", "best.fmu", "config.json"):
        assert (serial_run / name).stat().st_size > 0
    best = json.loads((serial_run / "best.json").read_text())
    assert len(best["genes"]) == 24 and "network" in best and best["fitness_m"] >= 0
    rows = (serial_run / "generations.csv").read_text().splitlines()
    assert len(rows) == 1 + 3 and rows[0].startswith("generation,best_m,mean_m,worst_m")
    # elites are kept, so the best fitness never drops
    best_per_gen = [float(r.split(",")[1]) for r in rows[1:]]
    assert best_per_gen == sorted(best_per_gen)


def test_trial_replays_best_json_as_scored(serial_run, tmp_path, capsys):
    """best.json keeps its run's config, so ``tailwalker trial --genome RUN/best.json`` scores the
    genome as the GA did (the run's scenario and duration, the minimal variant, its ranges): the
    same fitness to the last bit. With the defaults (redundant variant, 25 s) it would differ."""
    from tailwalker.studies.cli import main

    best = json.loads((serial_run / "best.json").read_text())
    assert best["config"]["model"]["solver"]["variant"] == "minimal"
    assert main(["trial", "--genome", str(serial_run / "best.json"), "--out", str(tmp_path / "t")]) == 0
    summary = json.loads((tmp_path / "t" / "summary.json").read_text())
    assert summary["fitness_m"] == best["fitness_m"] and summary["simulated_time_s"] <= 0.3 + 1e-9
    assert summary["variant"] == "minimal" and summary["settings_from"] == "the genome file's run config"
    assert main(["trial", "--genome", str(serial_run / "best.json"), "--variant", "redundant",
                 "--out", str(tmp_path / "r")]) == 0  # an option overrides its part only
    summary = json.loads((tmp_path / "r" / "summary.json").read_text())
    assert summary["variant"] == "redundant" and summary["scenario"]["duration_s"] == 0.3


def test_process_pool_equals_serial(serial_run, tmp_path):
    pool = PoolEvaluator(2)
    try:
        evolve(tiny(), tmp_path, pool, progress=lambda s: None, export_best=False)
    finally:
        pool.close()
    assert outcome(tmp_path) == outcome(serial_run)


def test_dask_equals_serial(serial_run, tmp_path):
    import dask.distributed  # noqa: F401  (the test extra installs Dask: missing, this fails, not skips)

    dask = ev.DaskEvaluator(local=2)
    try:
        evolve(tiny(), tmp_path, dask, progress=lambda s: None, export_best=False)
    finally:
        dask.close()
    assert outcome(tmp_path) == outcome(serial_run)


def test_resumed_equals_uninterrupted(serial_run, tmp_path):
    evolve(tiny(generations=2), tmp_path, SerialEvaluator(), progress=lambda s: None, export_best=False)
    # the generation count is not part of the result: resume the same run for one more
    with pytest.raises(ValueError, match="generations"):
        evolve(tiny(generations=3), tmp_path, SerialEvaluator(), resume=True, progress=lambda s: None)
    evolve(tiny(generations=3), tmp_path, SerialEvaluator(), resume=True, force=True, progress=lambda s: None,
           export_best=False)
    assert outcome(tmp_path) == outcome(serial_run)


def test_a_run_stopped_early_keeps_its_result_under_the_shorter_config(serial_run, tmp_path):
    """A run of 5 generations stopped after 3, then resumed with --force and 3 generations, ends at
    once as a 3-generation run would have; its checkpoint then holds the shorter config, so it
    resumes without --force."""
    class Stop(Exception):
        pass

    def stop_after_three(line):
        if line.startswith("generation 2 "):  # generations 0, 1, 2 are done
            raise Stop

    with pytest.raises(Stop):
        evolve(tiny(generations=5), tmp_path, SerialEvaluator(), progress=stop_after_three, export_best=False)
    result = evolve(tiny(generations=3), tmp_path, SerialEvaluator(), resume=True, force=True,
                    progress=lambda s: None, export_best=False)
    assert outcome(tmp_path) == outcome(serial_run)
    cp = json.loads((tmp_path / "checkpoint.json").read_text())
    assert cp["config"]["evolution"]["generations"] == 3 and cp["generation"] == 2
    assert result.best_fitness == max(cp["fitness"]) and (tmp_path / "best.json").is_file()
    evolve(tiny(generations=3), tmp_path, SerialEvaluator(), resume=True, progress=lambda s: None, export_best=False)


def test_changed_config_is_refused(serial_run, tmp_path):
    with pytest.raises(ValueError, match="seed"):
        evolve(tiny(seed=6), serial_run, SerialEvaluator(), resume=True, progress=lambda s: None)


def test_a_run_made_under_another_exudyn_module_is_refused_on_resume(tmp_path):
    """The two compiled Exudyn modules round differently, so a run continues bit for bit only under
    the one it began with: another one is refused (naming both), --force continues and says so."""
    evolve(tiny(generations=2), tmp_path, SerialEvaluator(), progress=lambda s: None, export_best=False)
    path = tmp_path / "checkpoint.json"
    cp = json.loads(path.read_text())
    assert cp["code_version"]["exudyn_module"] in ("exudynCPP", "exudynCPPfast")
    here = cp["code_version"]["exudyn_module"]
    cp["code_version"]["exudyn_module"] = "exudynCPPother"
    path.write_text(json.dumps(cp))
    with pytest.raises(ValueError, match=f"exudyn_module: 'exudynCPPother' -> '{here}'"):
        evolve(tiny(generations=2), tmp_path, SerialEvaluator(), resume=True, progress=lambda s: None)
    said = []  # the same config: only the engine differs
    evolve(tiny(generations=2), tmp_path, SerialEvaluator(), resume=True, force=True, progress=said.append, export_best=False)
    assert any("another Exudyn" in line for line in said)


#: the child of test_killed_and_resumed_equals_uninterrupted: the run the CLI starts (its config, one
#: worker, no FMU export), with a progress callback that kills its own process with SIGKILL on the
#: line of generation KILL_AFTER, which evolve() prints after that generation's checkpoint is saved
KILLED_RUN = """
import os, signal, sys
from pathlib import Path

from tailwalker.evolve.config import load_config
from tailwalker.evolve.evaluate import make_evaluator
from tailwalker.evolve.evolution import evolve

config, out, after = Path(sys.argv[1]), Path(sys.argv[2]), int(sys.argv[3])

def progress(line):
    if line.startswith(f"generation {after} "):
        os.kill(os.getpid(), signal.SIGKILL)

evolve(load_config(config), out, make_evaluator(1), progress=progress, export_best=False)
"""
KILL_AFTER = 1


@pytest.mark.parametrize("algorithm", ["ga", "cmaes"])
def test_killed_and_resumed_equals_uninterrupted(tmp_path, algorithm):
    """kill -9 in the middle of a run (right after generation 1 of 0-4 is checkpointed), then
    --resume: the same result as a run never stopped, for either optimizer (CMA-ES continues from
    its pickled strategy and generator)."""
    cfg = tmp_path / "c.toml"
    cfg.write_text(f'[evolution]\nalgorithm = "{algorithm}"\npopulation = 4\nelites = 1\ngenerations = 5\n'
                   f'seed = 8\n[trial]\nduration = 0.3\n')
    cli = [sys.executable, "-m", "tailwalker.studies.cli", "evolve"]
    whole, cut = tmp_path / "whole", tmp_path / "cut"
    subprocess.run(cli + ["--config", str(cfg), "--workers", "1", "--no-fmu-export", "--out", str(whole)],
                   check=True, capture_output=True)
    script = tmp_path / "killed_run.py"
    script.write_text(KILLED_RUN)
    killed = subprocess.run([sys.executable, str(script), str(cfg), str(cut), str(KILL_AFTER)],
                            capture_output=True, text=True, timeout=600)
    assert killed.returncode == -signal.SIGKILL, killed.stderr
    cp = json.loads((cut / "checkpoint.json").read_text())
    assert cp["generation"] == KILL_AFTER and len(cp["history"]) == KILL_AFTER + 1
    assert not (cut / "best.json").exists()  # it did not get to the end
    subprocess.run(cli + ["--resume", str(cut), "--workers", "1", "--no-fmu-export"], check=True, capture_output=True)
    assert outcome(cut) == outcome(whole)


def test_fitness_over_several_scenarios_is_the_mean(tmp_path):
    """Scored on two scenarios, a genome's fitness is the mean of its two single-scenario scores; a
    trial that is not ok gives the pair its status, with the scenario's name in the message."""
    cfg = tiny()
    settings = cfg.settings
    genes = np.random.default_rng(3).random(24)
    flat, fall = (with_overrides(load_config(None), duration=1.0).scenario(),
                  get_scenario("constant:45").with_duration(1.0))
    one, other = ev.score(genes, flat, settings), ev.score(genes, fall, settings)
    assert (one.status, other.status) == ("ok", "fell")
    both = ev.score(genes, (flat, fall), settings)
    assert both.fitness == (one.fitness + other.fitness) / 2
    assert both.status == "fell" and both.message.startswith("constant:45: ")
    assert ev.score(genes, (flat,), settings) == one


def test_a_failing_trial_scores_zero_and_is_logged(tmp_path, monkeypatch):
    calls = {"n": 0}
    real = ev.run_trial

    def flaky(genes, scenario, settings, keep_series=True):
        calls["n"] += 1
        if calls["n"] == 2:
            raise RuntimeError("simulated crash in a trial")
        return real(genes, scenario, settings, keep_series)

    monkeypatch.setattr(ev, "run_trial", flaky)
    evolve(tiny(generations=1), tmp_path, SerialEvaluator(), progress=lambda s: None, export_best=False)
    cp = json.loads((tmp_path / "checkpoint.json").read_text())
    assert cp["fitness"][1] == 0.0 and cp["status"][1] == "error"
    failure = json.loads((tmp_path / "failures.jsonl").read_text().splitlines()[0])
    assert "simulated crash" in failure["message"] and len(failure["genes"]) == 24


def test_a_dead_worker_has_its_trials_run_again(tmp_path, monkeypatch, serial_run):
    monkeypatch.setenv(evolve_helpers.MARKER_ENV, str(tmp_path / "marker"))
    pool = PoolEvaluator(2, function=evolve_helpers.die_once)
    try:
        evolve(tiny(), tmp_path / "run", pool, progress=lambda s: None, export_best=False)
    finally:
        pool.close()
    assert (tmp_path / "marker").exists()
    assert outcome(tmp_path / "run") == outcome(serial_run)


@pytest.mark.parametrize("make", [SerialEvaluator, lambda: PoolEvaluator(2)])
def test_map_returns_in_the_tasks_order_and_tells_each_task_once(make):
    evaluator, told = make(), []
    try:
        assert evaluator.map(pow, [(2, 3), (3, 2), (5, 1)], lambda i, r: told.append((i, r))) == [8, 9, 5]
    finally:
        evaluator.close()
    assert sorted(told) == [(0, 8), (1, 9), (2, 5)]


def test_a_task_whose_worker_always_dies_is_an_error_or_what_lost_says():
    pool = PoolEvaluator(2, max_restarts=1)
    try:
        with pytest.raises(RuntimeError, match="task 0 of 1: its worker died 2 times"):
            pool.map(evolve_helpers.die, [(1,)])
        assert pool.map(evolve_helpers.die, [(1,), (2,)], lost=lambda i: -i) == [0, -1]
    finally:
        pool.close()


def test_a_run_on_a_profile_file_records_it(serial_run, tmp_path):
    """A run scored on a profile file keeps the profile in its checkpoint and best.json: it resumes
    (to the same result as a run never stopped) after the file is gone, and a config whose file was
    edited meanwhile is a changed config."""
    def cfg(generations, folder):
        return with_overrides(load_config(folder / "run.toml"), generations=generations, population=4, seed=5,
                              duration=0.3)

    profile = tmp_path / "p"
    profile.mkdir()
    (profile / "run.toml").write_text('[trial]\nextra_scenarios = ["hill.toml"]\n')
    (profile / "hill.toml").write_text("duration = 25\ntimes = [0, 0.1]\nslopes_deg = [0, 6]\n")
    full, cut = tmp_path / "full", tmp_path / "cut"
    evolve(cfg(2, profile), full, SerialEvaluator(), progress=lambda s: None, export_best=False)
    evolve(cfg(1, profile), cut, SerialEvaluator(), progress=lambda s: None, export_best=False)
    best = json.loads((full / "best.json").read_text())
    assert best["config"]["trial"]["extra_scenarios"][0]["slopes_deg"] == [0.0, 6.0]
    wanted = cfg(2, profile)
    (profile / "hill.toml").write_text("duration = 25\ntimes = [0, 0.1]\nslopes_deg = [0, 5]\n")
    with pytest.raises(ValueError, match="extra_scenarios"):
        evolve(cfg(2, profile), cut, SerialEvaluator(), resume=True, progress=lambda s: None)
    (profile / "hill.toml").unlink()
    evolve(wanted, cut, SerialEvaluator(), resume=True, force=True, progress=lambda s: None, export_best=False)
    assert outcome(cut) == outcome(full)
    assert outcome(full) != outcome(serial_run)  # the second profile counts


def test_a_log_tau_run_records_its_map(tmp_path):
    """[trial] tau_map = "log": best.json's network holds the log-decoded time constants, its config
    the map, and replaying it with ``tailwalker trial`` gives the GA's fitness to the last bit."""
    from tailwalker.controller.genome import decode
    from tailwalker.evolve.config import from_mapping
    from tailwalker.studies.cli import main

    cfg = with_overrides(from_mapping({"trial": {"tau_map": "log"}}), generations=1, population=4, seed=5, duration=0.3)
    evolve(cfg, tmp_path / "run", SerialEvaluator(), progress=lambda s: None)
    best = json.loads((tmp_path / "run" / "best.json").read_text())
    assert best["config"]["trial"]["tau_map"] == "log"
    assert best["network"]["tau"] == decode(best["genes"], "log").tau.tolist() != decode(best["genes"]).tau.tolist()
    assert main(["trial", "--genome", str(tmp_path / "run" / "best.json"), "--out", str(tmp_path / "t")]) == 0
    assert json.loads((tmp_path / "t" / "summary.json").read_text())["fitness_m"] == best["fitness_m"]


def test_generations_are_numbered_from_0_everywhere(serial_run, tmp_path, monkeypatch):
    """Generation 0 is the random initial population: the log, the trials' progress, the table, the
    figure and the checkpoint count from it, and a resumed run says which generations are done."""
    from tailwalker.evolve import evolution

    drawn = []
    monkeypatch.setattr(evolution, "fitness_figure", lambda generations, *a, **k: drawn.append(list(generations)))
    lines, trials = [], []
    evolve(tiny(generations=2), tmp_path, SerialEvaluator(), progress=lines.append,
           trials=lambda *a: trials.append(a), export_best=False)
    assert lines[0].startswith(f"evolve {tmp_path}: generations 0-1 of 4 genomes (1 elite kept")
    assert "7 trials to run on 1 process (serial)" in lines[0]        # 4, then 3 besides the elite
    assert [ln.split(":")[0] for ln in lines[1:]] == ["generation 0 (of 0-1)", "generation 1 (of 0-1)"]
    assert trials == [(0, 0, 4), (0, 1, 4), (0, 2, 4), (0, 3, 4), (0, 4, 4), (1, 0, 3), (1, 1, 3), (1, 2, 3), (1, 3, 3)]
    rows = (tmp_path / "generations.csv").read_text().splitlines()[1:]
    assert [r.split(",")[0] for r in rows] == ["0", "1"] and drawn[-1] == [0, 1]
    assert json.loads((tmp_path / "checkpoint.json").read_text())["generation"] == 1
    said = []
    evolve(tiny(generations=3), tmp_path, SerialEvaluator(), resume=True, force=True, progress=said.append,
           export_best=False)
    assert f"resuming {tmp_path}: generations 0-1 are done" in said
    assert any(s.startswith("generation 2 (of 0-2)") for s in said)
    assert outcome(tmp_path) == outcome(serial_run)


def test_a_run_interrupted_in_generation_0_resumes_bit_identically(serial_run, tmp_path):
    """Generation 0 is checkpointed when drawn, before its trials: Ctrl-C in its first trials
    leaves a run that resumes to the result of one never stopped."""
    class Interrupting(SerialEvaluator):
        def evaluate(self, genomes, scenario, settings, done=None):
            def count(n):
                if n == 2:
                    raise KeyboardInterrupt
            return super().evaluate(genomes, scenario, settings, count)

    with pytest.raises(KeyboardInterrupt):
        evolve(tiny(), tmp_path, Interrupting(), progress=lambda s: None, export_best=False)
    cp = json.loads((tmp_path / "checkpoint.json").read_text())
    assert cp["generation"] == -1 and cp["history"] == [] and len(cp["population"]) == 4
    said = []
    evolve(tiny(), tmp_path, SerialEvaluator(), resume=True, progress=said.append, export_best=False)
    assert any("generation 0 was drawn but not evaluated" in s for s in said)
    assert outcome(tmp_path) == outcome(serial_run)


def test_the_fitness_figure_is_labelled_with_the_runs_own_trial(monkeypatch, tmp_path):
    """A 0.3 s run's figure says 0.3 s and has no paper plateau; the paper's trial gets the plateau."""
    from tailwalker.evolve import evolution

    drawn = {}
    monkeypatch.setattr(evolution, "fitness_figure",
                        lambda g, b, m, path, ylabel, reference, **k: drawn.update(ylabel=ylabel, reference=reference))
    evolve(tiny(generations=1), tmp_path, SerialEvaluator(), progress=lambda s: None, export_best=False)
    assert drawn == {"ylabel": "fitness: eq. 15 distance in 0.3 s [m]", "reference": None}
    assert evolution.fitness_label(with_overrides(load_config(None), duration=10.0)) == \
        "fitness: eq. 15 distance in 10 s [m]"
    assert evolution.paper_plateau(with_overrides(load_config(None), duration=10.0)) is None
    assert evolution.fitness_label(load_config(None)) == "fitness: eq. 15 distance in 25 s [m]"
    assert evolution.paper_plateau(load_config(None)) == 3.0
    refine = load_config(Path(__file__).resolve().parents[1] / "studies" / "configs" / "every-claim-refine.toml")
    assert evolution.fitness_label(refine) == \
        "fitness: mean (a fall counted 0) eq. 15 distance over 5 profiles x 4 draws, 25 s each [m]"


def test_a_long_fitness_label_fits_in_the_figure(monkeypatch, tmp_path):
    """The label of a fitness over four profiles is wrapped, not cut off at the figure's edges."""
    from tailwalker.evolve import figures

    kept = []
    monkeypatch.setattr(figures, "save", lambda fig, path: kept.append(fig))
    figures.fitness_figure([0, 1, 2], [2.0, 2.5, 2.9], [1.2, 1.4, 1.8], tmp_path / "fitness.png",
                           "fitness: mean eq. 15 distance over 4 profiles, 25 s each [m]", total=40)
    fig = kept[0]
    fig.canvas.draw()
    label = fig.axes[0].yaxis.label.get_window_extent()
    frame = fig.bbox
    assert frame.y0 <= label.y0 and label.y1 <= frame.y1 and frame.x0 <= label.x0


def test_a_run_on_a_dask_cluster_started_with_dasks_own_commands(tmp_path, serial_run):
    """``dask scheduler`` and ``dask worker --nworkers 2`` (Dask's own commands, as on a cluster),
    then ``tailwalker evolve --dask ADDRESS``: the same run as a serial one, to the bit. The test
    extra installs Dask and its ``dask`` command: without them this fails, it does not skip."""
    import dask.distributed  # noqa: F401  (a missing Dask is a failure here, not a skip)

    bin_dir = os.path.dirname(sys.executable)
    dask = os.path.join(bin_dir, "dask")
    assert os.path.exists(dask), f"the dask command is not installed beside this Python ({dask})"
    address_file = tmp_path / "scheduler.json"
    scheduler = subprocess.Popen([dask, "scheduler", "--scheduler-file", str(address_file), "--port", "0",
                                  "--no-dashboard"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    worker = None
    try:
        deadline = time.time() + 60
        while not address_file.exists() and time.time() < deadline:
            time.sleep(0.2)
        address = json.loads(address_file.read_text())["address"]
        worker = subprocess.Popen([dask, "worker", address, "--nworkers", "2", "--nthreads", "1", "--no-dashboard"],
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        cfg = tmp_path / "c.toml"
        cfg.write_text('[evolution]\npopulation = 4\nelites = 1\ngenerations = 3\nseed = 5\n[trial]\nduration = 0.3\n')
        subprocess.run([sys.executable, "-m", "tailwalker.studies.cli", "evolve", "--config", str(cfg), "--dask", address,
                        "--no-fmu-export", "--out", str(tmp_path / "run")], check=True, capture_output=True, timeout=600)
        assert outcome(tmp_path / "run") == outcome(serial_run)
    finally:
        for proc in (worker, scheduler):
            if proc is not None:
                proc.terminate()
                proc.wait(timeout=30)
