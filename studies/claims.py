"""The paper's claims beside a run's results: one :class:`Claim` per claim, read from the files the
evolution and the studies wrote (nothing is simulated here).

Each row says what was measured, over which part of which trial (slope and time), the paper's
number with where it is stated (evolve/paper_numbers.py), this run's number, and whether the
claim holds. A speed, step length or fitness is a one-sided claim (:data:`FLOOR_RULE`): it holds
from the paper's value less :data:`~tailwalker.evolve.paper_numbers.TOLERANCE` up, and its row's
paper column names that floor (``0.08 m/s (section 6, Fig. 14a); holds from 0.064``). A trial that fell shows as a fall, with the time and slope it fell on; a number
measured on a slope the trial never reached is not measured; a run that went backwards does not walk.
"""
from __future__ import annotations

import csv
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from tailwalker.evolve import paper_numbers as paper
from tailwalker.evolve.evaluate import aggregate_words
from tailwalker.evolve.model_jitter import describe as describe_model_jitter
from tailwalker.model.scenarios import UNSEEN, get_scenario, spec_name
from tailwalker.trial.walking import contiguous_limits
from tailwalker.model.status import OK

from . import run_folder
from .run_folder import RunFolder

STUDIES = run_folder.STUDIES


@dataclass(frozen=True)
class Verdict:
    """Whether a claim holds: ``yes``, ``no``, ``not measured`` or ``not comparable`` (with the
    paper), and why in a few words; as text, e.g. ``no (fell at 3.3 s on 10 deg)``."""

    label: str
    why: str = ""

    def __post_init__(self) -> None:
        if self.label not in VERDICTS:
            raise ValueError(f"verdict {self.label!r}: expected one of {', '.join(VERDICTS)}")

    def __str__(self) -> str:
        return f"{self.label} ({self.why})" if self.why else self.label

    @property
    def held(self) -> bool | None:
        """True for yes, False for no, None where nothing was measured against the paper."""
        return {"yes": True, "no": False}.get(self.label)

    @property
    def grid(self) -> str:
        """The verdict as the claims grid shows it: ``yes``, ``no`` or ``other``."""
        return self.label if self.held is not None else "other"


VERDICTS = ("yes", "no", "not measured", "not comparable")


def yes(why: str = "") -> Verdict:
    return Verdict("yes", why)


def no(why: str = "") -> Verdict:
    return Verdict("no", why)


def not_measured(why: str) -> Verdict:
    return Verdict("not measured", why)


def holds_if(condition: bool) -> Verdict:
    """yes or no, as ``condition`` says."""
    return yes() if condition else no()


@dataclass(frozen=True)
class Claim:
    """One row of the report's comparison: what was measured, the paper's number, this run's, and whether
    it holds."""

    what: str       #: what was measured, on which slope and part of the trial
    paper: str      #: the paper's number and where it is stated
    ours: str       #: this run's number
    holds: Verdict  #: whether it holds, and why not


def read_json(path: Path) -> dict[str, Any] | None:
    """A JSON file's content, or None when a study did not write it (the report then leaves the claim out)."""
    return json.loads(path.read_text()) if path.is_file() else None


def read_csv(path: Path) -> list[dict[str, str]]:
    """A CSV table's rows, or none when a study did not write it."""
    if not path.is_file():
        return []
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def fmt(x: Any, digits: int = 3) -> str:
    """A number for the report with ``digits`` decimals; ``n/a`` for a missing or non-finite one."""
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "n/a"
    return f"{x:.{digits}f}" if isinstance(x, float) else str(x)


def cited(number: paper.PaperNumber, text: str | None = None) -> str:
    """The paper's number as the table shows it: ``0.17 m/s (section 6, Fig. 14a)``."""
    return f"{text or number.text()} ({number.where})"


def floor(number: paper.PaperNumber) -> float:
    """The least value that holds a one-sided claim on ``number`` (:func:`~tailwalker.evolve.paper_numbers.within`):
    the paper's value less :data:`~tailwalker.evolve.paper_numbers.TOLERANCE`, e.g. 0.064 for 0.08 m/s."""
    return round(number.value * (1 - paper.TOLERANCE), 9)


def cited_floor(number: paper.PaperNumber, text: str | None = None) -> str:
    """A one-sided claim's paper column: the cited number and the floor it holds from, e.g.
    ``0.08 m/s (section 6, Fig. 14a); holds from 0.064``."""
    return f"{cited(number, text)}; holds from {floor(number):g}"


#: the rule of the one-sided claims, as the report and the claims grid state it
FLOOR_RULE = (f"Speeds, step lengths and the fitness are one-sided claims: each holds from "
              f"{1 - paper.TOLERANCE:g} times the paper's value up, a floor and not a band, so a number above "
              f"the paper's holds too (a speed of {paper.SPEED_LAST_SLOPE.value * 1.5:g} {paper.SPEED_LAST_SLOPE.unit} "
              f"on {paper.TRIAL_LAST_SLOPE.value:g} deg holds against the paper's {paper.SPEED_LAST_SLOPE.text()}, "
              f"any fitness from {floor(paper.PLATEAU):g} {paper.PLATEAU.unit} holds the paper's "
              f"{paper.PLATEAU.text(1)}); each such row's paper column says where it holds from.")


def walks(row: dict[str, str]) -> bool:
    """A slope or scenario study's CSV row's ``walks`` column as the bool the study wrote; anything
    else is an error naming the value."""
    flags = {"True": True, "False": False}
    if row.get("walks") not in flags:
        raise ValueError(f"a study's row: walks = {row.get('walks')!r}, expected True or False")
    return flags[row["walks"]]


def limits(rows: list[dict[str, str]]) -> tuple[float | None, float | None]:
    """Steepest up and down slope walked without a gap from 0 (from a slope study's CSV)."""
    return contiguous_limits({float(r["slope_deg"]): walks(r) for r in rows})


def walked_ranges(rows: list[dict[str, str]]) -> str:
    """The walked slopes as contiguous ranges, e.g. "2 to 3 deg, 5 deg", or "none"."""
    ok = sorted(float(r["slope_deg"]) for r in rows if walks(r))
    tested = sorted(float(r["slope_deg"]) for r in rows)
    runs: list[list[float]] = []
    for s in ok:
        if runs and tested.index(s) == tested.index(runs[-1][-1]) + 1:
            runs[-1].append(s)
        else:
            runs.append([s])
    return ", ".join(f"{r[0]:g} to {r[-1]:g} deg" if len(r) > 1 else f"{r[0]:g} deg" for r in runs) or "none"


def fitness_claims(run: Path) -> list[Claim]:
    """The best fitness and when it was reached (Fig. 10), compared only for the paper's trial."""
    folder = RunFolder(run)
    best, gens = read_json(folder.best), read_csv(folder.generations)
    if not (best and gens):
        return []
    # generations.csv holds 6 decimals; generation 0 is the random initial population
    reached = next((int(g["generation"]) for g in gens if float(g["best_m"]) >= float(best["fitness_m"]) - 1e-6), None)
    last = int(gens[-1]["generation"])
    trial = (read_json(folder.config) or {}).get("trial", {})
    names = [spec_name(x) for x in (trial.get("scenario", "paper"), *trial.get("extra_scenarios", []))]
    duration = trial.get("duration") or get_scenario(trial.get("scenario", "paper")).duration
    if len(names) > 1:
        jitter = trial.get("timing_jitter", 0.0)
        draws = trial.get("timing_draws", 1)
        robots = trial.get("model_jitter") or {}
        moved = (f", their slope changes moved by up to {jitter:g} s each generation"
                 + (f" in {draws} draws" if draws > 1 else "")) if jitter else ""
        moved += f", each draw on a robot with {describe_model_jitter(robots)} drawn" if robots else ""
        what = (f"best fitness: {aggregate_words(trial.get('aggregate', 'mean'), trial.get('speed_cap', 0.0))} eq. 15 distance over {len(names)} "
                f"profiles ({', '.join(names)}), {duration:g} s each{moved}")
        verdict = Verdict("not comparable", "the paper scores one profile")
    else:
        what = f"best fitness: eq. 15 distance in {duration:g} s on {names[0]}"
        if not paper.is_paper_trial(trial):
            verdict = not_measured(f"{duration:g} s trials, not the paper's {paper.TRIAL_DURATION.text()}")
        elif len(gens) < paper.GENERATIONS.value:
            verdict = not_measured(f"{len(gens)} generations, not the paper's {paper.GENERATIONS.value:g}")
        else:
            verdict = holds_if(paper.within(best["fitness_m"], paper.PLATEAU))
    chosen = best.get("selected")
    ours = (f"{best['fitness_m']:.3f} m, first reached in generation {reached} (generations 0-{last})" if not chosen else
            f"{best['fitness_m']:.3f} m screened, {chosen['exudyn_fitness_m']:.3f} m in Exudyn: of the genomes "
            f"confirmed, {_chosen_by(chosen)} ({chosen['source']}; generations 0-{last})")
    return [Claim(what, cited_floor(paper.PLATEAU, f"about {paper.PLATEAU.text(1)} in {paper.TRIAL_DURATION.text()}, "
                                              f"plateau after generation {paper.PLATEAU_GENERATION.value:g} "
                                              f"of {paper.GENERATIONS.value:g}"), ours, verdict)]


def _segment(summary: dict[str, Any], slope_deg: float, which: int = 0) -> dict[str, Any] | None:
    """The paper trial's segment on this slope (``which``: 0 the first such segment, -1 the last)."""
    found = [r for r in summary.get("segments", []) if abs(r["slope_deg"] - slope_deg) < 1e-6]
    return found[which] if found else None


def _fall(summary: dict[str, Any]) -> str:
    """``fell at 13.2 s on 6 deg``, or "" for a trial that ended ok."""
    if summary.get("status", OK) == OK:
        return ""
    end, slope = summary.get("end_time_s"), summary.get("end_slope_deg")
    if end is None and summary.get("segments"):
        end, slope = summary["segments"][-1]["t_end_s"], summary["segments"][-1]["slope_deg"]
    where = f" at {end:.1f} s on {slope:.3g} deg" if end is not None else ""
    return f"{summary['status']}{where}"


def _on_segment(summary: dict[str, Any], slope_deg: float, key: str, number: paper.PaperNumber, label: str,
                which: int = 0) -> Claim:
    """A claim measured on one slope of the paper trial: a fall in that segment, or before it, is a fall."""
    seg = _segment(summary, slope_deg, which)
    fall = _fall(summary)
    what = f"{label} on the {slope_deg:g} deg step"
    if seg is None:
        return Claim(what, cited_floor(number), f"never on {slope_deg:g} deg ({fall or 'trial ended before it'})",
                     no(fall) if fall else not_measured("trial ended before it"))
    what += f", {seg['t_start_s']:.1f}-{seg['t_end_s']:.1f} s"
    value = seg.get(key)
    unit = number.unit
    fell_here = bool(fall) and seg is summary["segments"][-1]
    ours = f"{fmt(value)} {unit}" + (f" until it {fall}" if fell_here else "")
    if fell_here:
        return Claim(what, cited_floor(number), ours, no(fall))
    return Claim(what, cited_floor(number), ours, holds_if(paper.within(value, number)))


def paper_trial_claims(run: Path) -> list[Claim]:
    """The paper trial's claims (Figs. 14a, 14b): walked through; speeds and step lengths on level
    ground and on the last step, each measured on its own slope."""
    pt = read_json(RunFolder(run).paper_trial)
    if not pt:
        return []
    fall = _fall(pt)
    level, last = paper.TRIAL_FIRST_SLOPE.value, paper.TRIAL_LAST_SLOPE.value
    moved = (f", forward {pt['forward_m']:+.2f} m, lateral {pt['lateral_m']:+.2f} m"
             if pt.get("forward_m") is not None else "")
    through = Claim(f"paper trial: {paper.TRIAL_DURATION.text()} on {level:g}-{last:g} deg, "
                    f"{paper.TRIAL_SLOPE_STEP.text()} more every 5 s",
                    "walks it through (section 6, Figs. 11-17)",
                    f"{fall or OK}{moved} (eq. 15 distance {pt['fitness_m']:.2f} m)",
                    yes() if not fall and (pt.get("forward_m") is None or pt["forward_m"] > 0) else no(fall or "went backwards"))
    start = pt.get("step_length_start_m")
    first_steps = Claim(f"step length: the first 3 steps, on {level:g} deg", cited_floor(paper.STEP_START),
                        f"{fmt(start)} m", holds_if(paper.within(start, paper.STEP_START)))
    return [through,
            _on_segment(pt, level, "mean_velocity_mps", paper.SPEED_LEVEL, "mean speed"),
            _on_segment(pt, last, "mean_velocity_mps", paper.SPEED_LAST_SLOPE, "mean speed", -1),
            first_steps,
            _on_segment(pt, last, "step_length_m", paper.STEP_END, "mean step length", -1)]


def _chosen_by(chosen: dict) -> str:
    """How a run confirmed each generation chose its genome (best.json's ``selected``)."""
    if "validation_walked" in chosen:
        return (f"the one that walks the most validation profiles among those that walk in Exudyn, "
                f"{chosen['validation_walked']} of {chosen['validation_of']}")
    return "the one Exudyn scores highest"


#: the two constant-slope studies: (study, what it measures, the paper's steepest up and down slope)
SLOPE_STUDIES = (("slope-range", "constant slopes walked onto after level ground", paper.SLOPE_UP, paper.SLOPE_DOWN),
                 ("initial-conditions", "constant slopes started on at rest", paper.START_UP, paper.START_DOWN))


def slope_claims(run: Path) -> list[Claim]:
    """The paper's slope-range claims against the slope-range and initial-conditions studies of ``run``."""
    out = []
    for name, what, up_ok, down_ok in SLOPE_STUDIES:
        rows = read_csv(RunFolder(run).table(name))
        if not rows:
            continue
        up, down = limits(rows)
        tested = [float(r["slope_deg"]) for r in rows]
        if up is not None and down is not None and up >= up_ok.value and down <= down_ok.value:
            verdict = yes()
        elif max(tested) < up_ok.value and up == max(tested) or min(tested) > down_ok.value and down == min(tested):
            verdict = not_measured(f"slopes {min(tested):g} to {max(tested):g} deg tested")
        else:
            verdict = no()
        durations = {r.get("duration_s") for r in rows} - {None, ""}
        length = f", {float(durations.pop()):g} s trials" if len(durations) == 1 else ""
        out.append(Claim(f"{what} ({min(tested):g} to {max(tested):g} deg tested{length})",
                         f"up to {up_ok.text()}, down to {down_ok.text()} ({up_ok.where})",
                         f"walks on {walked_ranges(rows)}", verdict))
    return out


#: the post-evaluation scenarios of Fig. 18
SCENARIOS = {"scenario-a": paper.SCENARIO_A_DURATION, "scenario-b": paper.SCENARIO_B_DURATION}

#: beyond the paper: what each profile no evolution here trains on is (:data:`~tailwalker.model.scenarios.UNSEEN`)
UNSEEN_WHAT = {"level-60": "level ground", "ramp": "0 to 12 deg at 0.25 deg/s",
          "shuffled-staircase": "the paper's steps as 4, 0, 8, 2, 6 deg, 5 s each",
          "hills": "ramps through 0, 6, -2, 10, 0, 12, 4, -2, 0 deg, 5 s apart"}


#: what the other built-in profiles the report shows are, beyond the paper
BEYOND_WHAT = {**UNSEEN_WHAT, "paper-reversed": "the paper's staircase backwards, 8 down to 0 deg"}

#: the paper's figure of each of its post-evaluation scenarios
SCENARIO_FIGURES = {"scenario-a": "Fig. 18a", "scenario-b": "Fig. 18b"}


def scenario_source(name: str) -> str:
    """What a scenario's figure shows, for its caption: the paper's figure for scenarios A and B
    (``paper Fig. 18a``), the paper's trial for ``paper``, else ``beyond the paper:`` and what the
    profile is (and that no evolution here trains on it, for
    :data:`~tailwalker.model.scenarios.UNSEEN`)."""
    if name in SCENARIO_FIGURES:
        return f"paper {SCENARIO_FIGURES[name]}"
    if name == "paper":
        return "the paper's trial: section 6, Figs. 11-17"
    if name in BEYOND_WHAT:
        what = BEYOND_WHAT[name]
    elif name.startswith(("constant:", "constant-")):
        what = f"a constant slope of {name.split(':' if ':' in name else '-', 1)[1]} deg"
    else:
        what = "a profile given with --profile"
    return f"beyond the paper: {what}" + ("; never trained on" if name in UNSEEN else "")


def _scenario_claim(row: dict[str, str], what: str, expected: str, duration: float) -> Claim:
    """One scenario of the scenarios study: walked through (ended ok, went forward, ran its whole
    ``duration``), or how it fell."""
    ran, time_s = float(row["duration_s"]), float(row["time_s"])
    forward = float(row["forward_m"]) if row.get("forward_m") else None
    fell = row["status"] != OK
    end = (f" at {time_s:.1f} s on {float(row['end_slope_deg']):.3g} deg" if row.get("end_slope_deg") else
           f" at {time_s:.1f} s")
    ours = (f"{row['status']}{end if fell else ''}"
            + (f", forward {forward:+.2f} m, lateral {float(row['lateral_m']):+.2f} m" if forward is not None else "")
            + f" (eq. 15 distance {float(row['fitness_m']):.2f} m)" + ("" if fell else f" in {time_s:.1f} s"))
    if fell:
        verdict = no(f"{row['status']}{end}")
    elif "walks" in row and not walks(row):
        verdict = no("went backwards" if forward is not None and forward < 0 else "did not go forward")
    elif ran < duration - 1e-6:
        verdict = not_measured(f"shortened to {ran:g} s")
    else:
        verdict = yes()
    return Claim(what, expected, ours, verdict)


def scenario_claims(run: Path) -> list[Claim]:
    """Scenarios A and B of Fig. 18, walked through."""
    out = []
    for row in read_csv(RunFolder(run).scenarios):
        number = SCENARIOS.get(row["scenario"])
        if number is not None:
            out.append(_scenario_claim(row, f"{row['scenario']}: {number.text()}, {number.what.split(': ', 1)[1]}",
                                       f"walks it through ({number.where})", number.value))
    return out


def unseen_claims(run: Path) -> list[Claim]:
    """Beyond the paper: the profiles no evolution here trains on, walked through."""
    out = []
    for row in read_csv(RunFolder(run).scenarios):
        if row["scenario"] in UNSEEN:
            full = get_scenario(row["scenario"]).duration
            out.append(_scenario_claim(row, f"{row['scenario']}: {full:g} s, {UNSEEN_WHAT[row['scenario']]} "
                                            f"(beyond the paper: never trained on)", "not in the paper", full))
    return out


#: below this spread of theta0 over the slopes [rad] a controller holds one posture, neither reading
#: the slope nor keeping a clock (a tenth of Table 2's theta0 range of 0.05-0.12 rad)
ONE_POSTURE = 0.007


def slope_or_clock(paper_rows: list[dict[str, Any]], reversed_rows: list[dict[str, Any]],
                   key: str = "mean_theta0") -> dict[str, Any] | None:
    """Does a command follow the slope or the time? The paper's staircase meets the slopes 0-8 deg
    in rising order, ``paper-reversed`` in falling order. A controller that reads the slope sets the
    same value on the same slope in both; a clock sets the same value at the same time, i.e. on the
    mirrored slope. The paper trial has to reach every slope; ``paper-reversed`` may fall, and is
    then compared on the slopes it reached (at least 2, else None). Returns the mean difference to
    each (``slope_error``, ``time_error``) over those slopes, the spread of the paper trial's values,
    the verdict and the slopes compared (``reached``)."""
    mean = {}
    for name, rows in (("paper", paper_rows), ("reversed", reversed_rows)):
        by_slope = {round(float(r["slope_deg"])): float(r[key]) for r in rows if r.get(key) not in (None, "")}
        mean[name] = by_slope
    slopes = sorted(mean["paper"])
    reached = [s for s in slopes if s in mean["reversed"]]
    if len(slopes) < 2 or len(reached) < 2 or len(reached) < len(mean["reversed"]):
        return None
    mirror = {s: slopes[-1 - i] for i, s in enumerate(slopes)}
    slope_error = float(np.mean([abs(mean["reversed"][s] - mean["paper"][s]) for s in reached]))
    time_error = float(np.mean([abs(mean["reversed"][s] - mean["paper"][mirror[s]]) for s in reached]))
    spread = max(mean["paper"].values()) - min(mean["paper"].values())
    verdict = ("one posture" if spread < ONE_POSTURE else
               "follows the slope" if slope_error < time_error else "follows the time (a clock)")
    return {"slope_error": slope_error, "time_error": time_error, "spread": spread, "verdict": verdict,
            "paper": [mean["paper"][s] for s in slopes], "reversed": [mean["reversed"][s] for s in reached],
            "slopes": slopes, "reached": reached}


def slope_reading_claims(run: Path) -> list[Claim]:
    """Beyond the paper's numbers: whether theta0 answers the slope (the paper's Fig. 12c shows it
    rising with the slope), from the paper trial and ``paper-reversed`` of the scenarios study."""
    folder = RunFolder(run)
    pt = read_json(folder.paper_trial)
    rev = read_csv(folder.segments("paper-reversed"))
    if not (pt and rev):
        return []
    found = slope_or_clock(pt.get("segments", []), rev)
    what = "theta0 on the same slopes of paper and paper-reversed (does it answer the slope or the time?)"
    row = next((r for r in read_csv(folder.scenarios) if r["scenario"] == "paper-reversed"), {})
    full = get_scenario("paper-reversed").duration
    # a trial that fell says so first: that it was also shortened does not explain the missing slopes
    fell_at = (f" on {float(row['end_slope_deg']):g} deg" if row and row.get("end_slope_deg") not in (None, "") else "")
    shortened = bool(row) and float(row["duration_s"]) < full - 1e-6
    why = (f"paper-reversed {row['status']} at {float(row['time_s']):.1f} s{fell_at}"
           + (f" of its {float(row['duration_s']):g} s" if shortened else "") if row and row["status"] != OK
           else f"paper-reversed shortened to {float(row['duration_s']):g} s" if shortened
           else "the paper trial ended before its last slope")
    if found is None:
        return [Claim(what, "rises with the slope (Fig. 12c)", f"not every slope reached: {why}", not_measured(why))]
    partial = f" on the {len(found['reached'])} slopes it reached ({why})" if len(found["reached"]) < len(found["slopes"]) else ""
    ours = (f"{', '.join(f'{v:.3f}' for v in found['paper'])} rad on {found['slopes'][0]:g}-{found['slopes'][-1]:g} deg "
            f"(paper); differs by {found['slope_error']:.4f} rad on the same slope, {found['time_error']:.4f} at the "
            f"same time of paper-reversed{partial}")
    return [Claim(what, "rises with the slope (Fig. 12c)", ours,
                  yes("follows the slope") if found["verdict"] == "follows the slope" else no(found["verdict"]))]


def claims(run: Path) -> list[Claim]:
    """Every claim this run's files allow, in the paper's order."""
    return fitness_claims(run) + paper_trial_claims(run) + slope_claims(run) + scenario_claims(run) + slope_reading_claims(run) + unseen_claims(run)
