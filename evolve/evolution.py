"""An evolution run: the GA loop with evaluation, checkpoints, progress and the run folder's files.

Run folder contents (README: output files): ``checkpoint.json`` (after every generation),
``generations.csv`` (best, mean and worst fitness and the best genome per generation),
``fitness.png`` (paper Fig. 10), ``failures.jsonl`` (trials that did not end ``ok``, with genome),
``config.json``; at the end ``best.json`` (genome, decoded network, fitness, and the run's config, so
that ``tailwalker trial --genome RUN/best.json`` replays it as it was scored) and ``best.fmu``
(the controller exported for the best genome); a run refined from a first stage
(``evolution.first_stage``) holds that run's folder as ``first-stage/``.

Generation 0 is the random initial population; ``generations`` counts every evaluated population,
so the paper's 70 generations are 0..69, and the log, ``generations.csv``, ``fitness.png``, the
checkpoint and the report all number them so. Generation 0 is checkpointed as soon as it is drawn
(``generation`` -1 in the checkpoint: drawn, not yet evaluated), so a run interrupted at any point
after it started can be resumed. Elites are not re-evaluated: a trial is a pure function of its
genome, so their fitness is already known.
"""
from __future__ import annotations

import csv
import dataclasses
import json
import time
from pathlib import Path
from typing import Callable

import numpy as np

from tailwalker.controller.genome import GENES, decode
from tailwalker.model.status import OK

from . import checkpoint as ckpt
from .confirm import (REFERENCE, candidates, confirm, generation_candidates, reference_estimate, score_in_reference,
                      select, write_confirmed)
from .config import EvolutionConfig
from .records import config_of_record
from .evaluate import Evaluator, Score, aggregate_words
from .model_jitter import describe as describe_model_jitter
from . import paper_numbers

from .figures import fitness_figure
from .validation import RULES, select_validated, validate, write_validation
from .validation_set import milliseconds
from .ga import ranking
from .optimizers import Optimizer, fresh, restored
from .progress import minutes

#: the folder, inside a run, of its first stage (``evolution.first_stage``)
FIRST_STAGE = "first-stage"
#: what a run with restarts (``evolution.restarts``, evolve/restarts.py) holds in place of a checkpoint
RESTARTS_JSON = "restarts.json"


@dataclasses.dataclass(frozen=True)
class EvolutionResult:
    """What a finished run gives back: its best genome and fitness, the history, the folder."""

    best_genes: list[float]
    best_fitness: float
    history: list[dict]
    run: Path


def _stats(generation: int, population: np.ndarray, fitness: np.ndarray, status: list[str], trials: int,
           elapsed: float | None) -> dict:
    order = ranking(fitness)
    b = int(order[0])
    return {"generation": generation, "best": float(fitness[b]), "mean": float(np.mean(fitness)),
            "worst": float(np.min(fitness)), "ok": sum(s == OK for s in status), "trials": trials,
            "elapsed_s": elapsed, "best_genes": [float(x) for x in population[b]]}


def fitness_label(cfg: EvolutionConfig) -> str:
    """The fitness axis' label, from the run's own trials, e.g. ``eq. 15 distance in 10 s [m]``."""
    scenarios = cfg.scenarios()
    durations = sorted({s.duration for s in scenarios})
    length = " or ".join(f"{d:g}" for d in durations) + " s"
    draws = cfg.trial.timing_draws
    if len(scenarios) == 1 and draws == 1:
        return f"fitness: eq. 15 distance in {length} [m]"
    how = aggregate_words(cfg.trial.aggregate, cfg.trial.speed_cap)
    over = f"{len(scenarios)} profiles" + (f" x {draws} draws" if draws > 1 else "")
    return f"fitness: {how} eq. 15 distance over {over}, {length} each [m]"


def paper_plateau(cfg: EvolutionConfig) -> float | None:
    """The paper's plateau (Fig. 10) for a run on the paper's trial, else None: other trials give
    other distances, and the paper's line would mislead."""
    return paper_numbers.PLATEAU.value if paper_numbers.is_paper_trial(cfg.to_dict()["trial"]) else None


def _write_tables(run: Path, history: list[dict], cfg: EvolutionConfig) -> None:
    with open(run / "generations.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["generation", "best_m", "mean_m", "worst_m", "ok_trials", "evaluated_trials", "elapsed_s"]
                   + [f"best_{g.name}" for g in GENES])
        for h in history:
            elapsed = h["elapsed_s"]  # None: not known (records.checkpoint_record)
            w.writerow([h["generation"], f"{h['best']:.6f}", f"{h['mean']:.6f}", f"{h['worst']:.6f}", h["ok"],
                        h["trials"], "" if elapsed is None else f"{elapsed:.1f}"]
                       + [f"{x:.9f}" for x in h["best_genes"]])
    fitness_figure([h["generation"] for h in history], [h["best"] for h in history],
                   [h["mean"] for h in history], run / "fitness.png", fitness_label(cfg), paper_plateau(cfg),
                   total=cfg.ga.generations)


def _log_failures(run: Path, generation: int, genomes: np.ndarray, scores: list[Score]) -> None:
    bad = [(g, s) for g, s in zip(genomes, scores) if s.status != OK]
    if bad:
        with open(run / "failures.jsonl", "a") as fh:
            for g, s in bad:
                fh.write(json.dumps({"generation": generation, "status": s.status, "message": s.message,
                                     "fitness": s.fitness, "genes": [float(x) for x in g]}) + "\n")


def _checkpoint(run: Path, state: "RunState", cfg: EvolutionConfig, version: dict) -> None:
    ckpt.save(run, ckpt.Checkpoint(generation=state.generation, population=state.population.tolist(),
                                   fitness=state.fitness.tolist(), status=state.status, config=cfg.to_dict(),
                                   config_digest=cfg.digest(), history=state.history, code_version=version,
                                   confirmed=state.confirmed, **state.optimizer.state()))


@dataclasses.dataclass
class RunState:
    """Where a run stands: the last generation (-1: generation 0 drawn, not yet scored), its
    population, fitness and status, the per-generation history and the optimizer."""

    optimizer: Optimizer
    generation: int
    population: np.ndarray
    fitness: np.ndarray
    status: list[str]
    history: list[dict]
    #: the genomes scored in the reference so far (``evolution.confirm = "each-generation"``)
    confirmed: list[dict] = dataclasses.field(default_factory=list)

    def elapsed(self) -> float | None:
        """The run's wall time so far [s]: that of its last generation (0 before the first; None when
        its checkpoint does not know it, :func:`~.records.checkpoint_record`)."""
        return self.history[-1]["elapsed_s"] if self.history else 0.0


def header(cfg: EvolutionConfig, run: Path, evaluator: Evaluator, generation: int) -> str:
    """What the run does: the optimizer, generations, population, the trials each genome gets, how
    many trials are left, where they run."""
    scenarios, ga = cfg.scenarios(), cfg.ga
    per_genome = ", ".join(f"{s.name} ({s.duration:g} s)" for s in scenarios)
    left = ga.trials_after(generation) * cfg.trials_per_genome()
    where = getattr(evaluator, "description", type(evaluator).__name__)
    start = "from generation 0" if generation < 0 else f"continuing with generation {generation + 1}"
    if ga.algorithm == "cmaes":
        who = f"CMA-ES, {ga.population} genomes per generation, sigma0 {ga.sigma0:g}" + (
            f" around the genome of the first stage ({run / FIRST_STAGE})" if ga.first_stage else "")
    else:
        who = f"{ga.population} genomes ({ga.elites} elite{'' if ga.elites == 1 else 's'} kept, not scored again)"
    jitter = cfg.trial.timing_jitter
    draws = cfg.trial.timing_draws
    robots = cfg.trial.model_jitter
    drawn = ([f"their slope changes moved by up to {jitter:g} s"] if jitter > 0 else []) + (
        [f"the robot's {describe_model_jitter(robots)} drawn"] if robots else [])
    moved = (f" (each generation {' and '.join(drawn)}" + (f", in {draws} draws" if draws > 1 else "") + ")"
             if drawn else "")
    vs = ga.validation_set()
    steps = f" at {len(vs.step_sizes_s)} solver step(s) ({milliseconds(vs.step_sizes_s)} ms)" if vs.step_sizes_s else ""
    validated = (f"; at the end its Exudyn walkers run {len(vs.profiles())} validation profiles each{steps}"
                 if len(vs) else "")
    told = "; CMA-ES is told the lower of each confirmed genome's two engines' scores" if ga.tell == "lower" else ""
    return (f"evolve {run}: generations 0-{ga.generations - 1} of {who}, each genome "
            f"scored on {per_genome}{moved}{told}{validated}; {start}: {left} trials to run on {where}")


def _resume(cfg: EvolutionConfig, run: Path, force: bool, progress: Callable[[str], None]) -> RunState:
    """The state a run's checkpoint holds, after checking that it continues as it began (the same
    config and Exudyn, unless ``force``)."""
    cp = ckpt.load(run)
    # the config it was started with, in today's form (ckpt.load upgraded it); a profile file it names is read again
    started = config_of_record(cp.config)
    if started.digest() != cfg.digest():
        changed = ckpt.differences(started.to_dict(), cfg.to_dict())
        if not force:
            raise ValueError(f"{run} was started with another config ({'; '.join(changed[:6])}); "
                             f"use --force to continue anyway")
        progress(f"resuming with a changed config: {'; '.join(changed)}")
    engine_changed = ckpt.engine_differences(cp.code_version)
    if engine_changed:
        if not force:
            raise ValueError(f"{run} was run with another Exudyn ({'; '.join(engine_changed)}), so it would not "
                             f"continue as it began (EXUDYN_MODULE=fast loads exudynCPPfast, unset it for "
                             f"exudynCPP); use --force to continue anyway")
        progress(f"resuming with another Exudyn: {'; '.join(engine_changed)}")
    if started.ga.algorithm != cfg.ga.algorithm:
        raise ValueError(f"{run} was run with evolution.algorithm = {started.ga.algorithm!r}, not "
                         f"{cfg.ga.algorithm!r}: an optimizer cannot continue another's run")
    try:
        optimizer = restored(cfg.ga, cfg.tau_map, cp.rng_state, cp.optimizer)
    except ValueError as exc:
        raise ValueError(f"checkpoint {run / ckpt.CHECKPOINT}: {exc}") from None
    state = RunState(optimizer, cp.generation, np.array(cp.population), np.array(cp.fitness), list(cp.status),
                     cp.history, list(cp.confirmed))
    if cp.config_digest != cfg.digest():  # forced: from now on the run is the new config's, even
        # if nothing is left to run (e.g. fewer generations: stop a run early and keep its result);
        # or a record of an earlier form, or a profile file named by path: from now on today's form
        ckpt.save(run, dataclasses.replace(cp, config=cfg.to_dict(), config_digest=cfg.digest()))
    progress(f"resuming {run}: generation 0 was drawn but not evaluated, it starts again" if cp.generation < 0 else
             f"resuming {run}: generations 0-{cp.generation} are done")
    return state


def _check_new(run: Path, force: bool) -> None:
    """A new run may start in ``run``: it holds none, or ``force`` overwrites it."""
    if (run / ckpt.CHECKPOINT).exists() and not force:
        raise ValueError(f"{run} already holds a run: use --resume {run}, or another --out")


def _start(cfg: EvolutionConfig, run: Path, start: list[float] | None = None) -> RunState:
    """A new run in ``run`` (:func:`_check_new` passed): generation 0 drawn from the seed (around
    ``start``, the first stage's genome, if the run has one), nothing scored."""
    run.mkdir(parents=True, exist_ok=True)
    (run / "failures.jsonl").unlink(missing_ok=True)
    optimizer = fresh(cfg.ga, cfg.tau_map, start)
    population = optimizer.first()
    return RunState(optimizer, -1, population, np.zeros(len(population)), [""] * len(population), [])


def _next_generation(state: RunState) -> np.ndarray:
    """Advance ``state`` to its next generation; the indices of the genomes to score."""
    if state.generation < 0:  # generation 0 was drawn by the start
        origin = np.full(len(state.population), -1)
    else:
        population, origin = state.optimizer.next(state.population, state.fitness)
        state.fitness = np.array([state.fitness[o] if o >= 0 else 0.0 for o in origin])
        state.status = [state.status[o] if o >= 0 else "" for o in origin]
        state.population = population
    state.generation += 1
    if state.generation == 0:
        state.fitness, state.status = np.zeros(len(state.population)), [""] * len(state.population)
    return np.flatnonzero(origin < 0)


def _score(state: RunState, new: np.ndarray, cfg: EvolutionConfig, evaluator: Evaluator,
           trials: Callable[[int, int, int], None] | None) -> list[Score]:
    """Score the new genomes of the state's generation (telling ``trials`` how far it got)."""
    scoring, settings = cfg.scoring(state.generation), cfg.settings
    per_genome, generation = len(scoring.scenarios), state.generation
    if trials is not None:
        trials(generation, 0, len(new) * per_genome)
    scores = evaluator.evaluate([state.population[i] for i in new], scoring, settings,
                                done=None if trials is None else
                                lambda n: trials(generation, n * per_genome, len(new) * per_genome))
    for i, s in zip(new, scores):
        state.fitness[i], state.status[i] = s.fitness, s.status
    return scores


def write_best(run: Path, genes: list[float], fitness: float, status: str, generation: int, cfg: EvolutionConfig,
               version: dict, export_best: bool, selected: dict | None = None, restarts: dict | None = None) -> None:
    """``best.json`` (genome, network, fitness, scenarios, config; with ``selected``, the reference's
    scores of the genome the run reports, :func:`~.confirm.select`; with ``restarts``, which search
    of a run with restarts found it) and ``best.fmu``."""
    scenarios = cfg.scenarios()
    net = decode(genes, cfg.tau_map)
    network = {f.name: np.asarray(getattr(net, f.name)).tolist() for f in dataclasses.fields(net)}
    extra = {} if selected is None else {"selected": {
        "by": RULES[cfg.ga.validation_tie] if "validation_walked" in selected else "exudyn_fitness_m",
        "source": selected["source"],
        "exudyn_fitness_m": selected["exudyn_fitness_m"], "exudyn_status": selected["exudyn_status"],
        **{k: selected[k] for k in ("validation_walked", "validation_of", "validation_fails") if k in selected}}}
    if restarts is not None:
        extra["restarts"] = restarts
    if cfg.trial.timing_jitter > 0 or cfg.trial.model_jitter:  # fitness_m is its generation's score: name its trials
        scored = cfg.scoring(generation)
        extra["scored_on"] = [s.describe() for s in scored.scenarios]
        if scored.models:
            extra["scored_on_robots"] = list(scored.models)
    (run / "best.json").write_text(json.dumps({"genes": genes, "fitness_m": fitness,
                                               "status": status, "generation": generation,
                                               "network": network, "scenario": scenarios[0].describe(),
                                               **({"extra_scenarios": [s.describe() for s in scenarios[1:]]}
                                                  if len(scenarios) > 1 else {}),
                                               **extra, "seed": cfg.ga.seed, "code_version": version,
                                               "config": cfg.to_dict()}, indent=1) + "\n")
    if export_best:
        from tailwalker.fmu.export import export_fmu

        export_fmu(run / "best.fmu", cfg.settings.fmi_version, genes, cfg.settings.controller_settings)


def confirms_each_generation(cfg: EvolutionConfig) -> bool:
    """Whether the run scores its candidates in the reference after every generation: screened in a
    fast engine with ``evolution.confirm = "each-generation"``."""
    return cfg.model.solver.engine != REFERENCE and cfg.ga.confirm == "each-generation"


def _confirm_generation(state: RunState, new: np.ndarray, cfg: EvolutionConfig, evaluator: Evaluator,
                        progress: Callable[[str], None]) -> np.ndarray:
    """Score the generation's candidates (:func:`~.confirm.generation_candidates`) in the reference
    and add them to the state's confirmed rows; the fitness the optimizer is told (``evolution.tell``):
    the fast engine's, or (``"lower"``) for each genome confirmed now the lower of that and its
    Exudyn estimate (:func:`~.confirm.reference_estimate`, kept in its row as ``told_m``)."""
    seen = {tuple(r["genes"]) for r in state.confirmed}
    rows = generation_candidates(state.generation, state.population, state.fitness, state.status, new, seen,
                                 cfg.ga.confirm_best)
    scored = score_in_reference(cfg, rows, evaluator, until_a_fall=True)
    told = state.fitness.copy()
    if cfg.ga.tell == "lower":
        index = {tuple(float(g) for g in x): i for i, x in enumerate(state.population)}
        for r in scored:
            i = index[tuple(r["genes"])]
            r["told_m"] = min(float(state.fitness[i]), reference_estimate(cfg, r, evaluator))
            told[i] = r["told_m"]
    state.confirmed += scored
    walkers = [r for r in state.confirmed if r["exudyn_status"] == OK]
    top = f", the best {max(r['exudyn_fitness_m'] for r in walkers):.3f} m" if walkers else ""
    progress(f"confirm: {len(scored)} genome(s) of generation {state.generation} in Exudyn, "
             f"{sum(r['exudyn_status'] == OK for r in scored)} walk every scenario; {len(walkers)} of "
             f"{len(state.confirmed)} so far{top}")
    return told


def _choose(run: Path, cfg: EvolutionConfig, confirmed: list[dict], evaluator: Evaluator,
            progress: Callable[[str], None]) -> tuple[list[dict], dict]:
    """The confirmed rows (with their validation, if the run has a validation set and walkers to
    validate) and the one the run reports: :func:`~.validation.select_validated`'s choice (ties
    broken as ``validation_tie`` says), else :func:`~.confirm.select`'s."""
    if not len(cfg.ga.validation_set()) or not any(r["exudyn_status"] == OK for r in confirmed):
        return confirmed, select(confirmed)
    rows = validate(run, cfg, confirmed, progress, evaluator)
    chosen = select_validated(rows, cfg.ga.validation_tie)
    write_validation(run, cfg, rows, chosen)
    return rows, chosen


def _finish(run: Path, state: RunState, cfg: EvolutionConfig, evaluator: Evaluator, version: dict,
            export_best: bool, progress: Callable[[str], None]) -> tuple[list[float], float]:
    """best.json and best.fmu, and a fast engine's confirmation: the reference's choice among the
    confirmed rows (each generation's, or with ``confirm = "end"`` and a validation set the best
    genomes scored once now); with ``confirm = "end"`` and no validation, the best genomes are scored
    once now and best.json stays the fast engine's best."""
    genes, fitness, status = state.optimizer.best_of(state.population, state.fitness, state.status)
    validated_end = cfg.ga.confirm == "end" and len(cfg.ga.validation_set())
    if cfg.model.solver.engine == REFERENCE or not (state.confirmed or validated_end):
        write_best(run, genes, fitness, status, state.generation, cfg, version, export_best)
        if cfg.model.solver.engine != REFERENCE:  # screened in a fast engine: confirm in the reference
            confirm(run, cfg, candidates(genes, fitness, status, state.population, state.fitness, state.status),
                    evaluator, progress)
        return genes, fitness
    if confirms_each_generation(cfg):
        rows = state.confirmed
    else:
        ends = candidates(genes, fitness, status, state.population, state.fitness, state.status)
        best_in = next((h["generation"] for h in state.history if h["best_genes"] == genes), state.generation)
        rows = confirm(run, cfg, [{**r, "generation": best_in if r["source"] == "best" else state.generation}
                                  for r in ends], evaluator, progress)
    rows, chosen = _choose(run, cfg, rows, evaluator, progress)
    write_best(run, chosen["genes"], chosen["fitness_m"], chosen["status"], chosen["generation"], cfg,
                version, export_best, selected=chosen)
    write_confirmed(run, cfg, rows, chosen)
    validated = (f", walks {chosen['validation_walked']} of {chosen['validation_of']} validation profiles"
                 if "validation_walked" in chosen else "")
    progress(f"confirm: best.json is {chosen['source']}, {chosen['exudyn_fitness_m']:.3f} m in Exudyn "
             f"({chosen['exudyn_status']}){validated}, {chosen['fitness_m']:.3f} m in {cfg.model.solver.engine}; "
             f"the fast engine's best {max(h['best'] for h in state.history):.3f} m; wrote {run / 'confirm.csv'}")
    return chosen["genes"], chosen["fitness_m"]


def _first_stage(cfg: EvolutionConfig, run: Path, evaluator: Evaluator, progress: Callable[[str], None],
                 trials: Callable[[int, int, int], None] | None) -> list[float]:
    """Evolve (or resume, or read back when done) the run's first stage in ``run/first-stage``, with
    the run's seed and engine, and return the genome it reports, which CMA-ES starts at."""
    folder = run / FIRST_STAGE
    said = lambda line: progress(f"first stage: {line}")  # noqa: E731
    first, held = cfg.first_stage(), (folder / ckpt.CHECKPOINT).is_file()
    if held and config_of_run(folder).digest() != first.digest():
        raise ValueError(f"{folder} holds a run of another config than this run's evolution.first_stage "
                         f"(with its seed {cfg.ga.seed} and engine {cfg.model.solver.engine}): move it away, or "
                         f"use another --out")
    result = evolve(first, folder, evaluator, resume=held, progress=said, export_best=False, trials=trials)
    said(f"the refinement starts at {folder / 'best.json'}, {result.best_fitness:.3f} m")
    return result.best_genes


def evolve(cfg: EvolutionConfig, run: Path, evaluator: Evaluator, resume: bool = False, force: bool = False,
           progress: Callable[[str], None] = print, export_best: bool = True,
           trials: Callable[[int, int, int], None] | None = None) -> EvolutionResult:
    """Run (or continue) an evolution in folder ``run``. ``progress`` gets whole lines (the header,
    one per generation); ``trials(generation, done, total)``, if given, the trials done within a
    generation (0 when it starts)."""
    run = Path(run)
    if cfg.ga.restarts > 1:
        from .restarts import evolve_restarts

        return evolve_restarts(cfg, run, evaluator, resume, force, progress, export_best, trials)
    if len(cfg.ga.validation_set()) and cfg.model.solver.engine == REFERENCE:
        raise ValueError("evolution.validation chooses among the genomes a fast engine screened and Exudyn "
                         f"confirmed: expected a run in mujoco (--engine mujoco), not in {cfg.model.solver.engine}")
    if resume:
        state = _resume(cfg, run, force, progress)
    else:
        _check_new(run, force)
        start = _first_stage(cfg, run, evaluator, progress, trials) if cfg.ga.first_stage else None
        state = _start(cfg, run, start)
    (run / "config.json").write_text(json.dumps(cfg.to_dict(), indent=1) + "\n")
    version = ckpt.code_version()
    if state.generation < 0:  # generation 0, drawn and not yet evaluated: resumable from the first trial on
        _checkpoint(run, state, cfg, version)
    total, per_genome = cfg.ga.generations, cfg.trials_per_genome()
    progress(header(cfg, run, evaluator, state.generation))
    session_genomes, t_start, before = 0, time.perf_counter(), state.elapsed()

    while state.generation + 1 < total:
        new = _next_generation(state)
        scores = _score(state, new, cfg, evaluator, trials)
        _log_failures(run, state.generation, state.population[new], scores)
        told = _confirm_generation(state, new, cfg, evaluator, progress) if confirms_each_generation(cfg) \
            else state.fitness
        state.optimizer.tell(state.population, told, state.status)
        session_genomes += len(new)
        elapsed = time.perf_counter() - t_start
        state.history.append(_stats(state.generation, state.population, state.fitness, state.status, len(new),
                                    None if before is None else before + elapsed))
        _checkpoint(run, state, cfg, version)
        _write_tables(run, state.history, cfg)
        rate = session_genomes / elapsed * 60 if elapsed > 0 else float("nan")  # genomes per minute
        left = cfg.ga.trials_after(state.generation) / rate if rate > 0 else float("nan")
        h = state.history[-1]
        progress(f"generation {state.generation} (of 0-{total - 1}): best {h['best']:.3f} m, mean {h['mean']:.3f} m, "
                 f"{h['ok']}/{len(state.population)} ok, {rate * per_genome:.1f} trials/min "
                 f"({per_genome} per genome), {minutes(left * 60)} in the run")

    genes, fitness = _finish(run, state, cfg, evaluator, version, export_best, progress)
    return EvolutionResult(genes, fitness, state.history, run)


def config_of_run(run: Path) -> EvolutionConfig:
    """The config a run was started with (from its checkpoint; a run with restarts, which has none,
    from its ``config.json``)."""
    run = Path(run)
    if not (run / ckpt.CHECKPOINT).is_file() and (run / RESTARTS_JSON).is_file():
        return config_of_record(json.loads((run / "config.json").read_text()))
    return config_of_record(ckpt.load(run).config)
