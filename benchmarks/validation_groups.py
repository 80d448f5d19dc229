"""Which walker would a validated run choose if each group of validation profiles weighed the same?

Run: python benchmarks/validation_groups.py RUN [RUN ...] --out DIR

A validated run (evolve/validation.py) reports the walker that walks the most validation trials.
Its trials come in groups of unequal size: a step to one slope at ten times and two solver steps is
20 trials, a start on one slope 2, a scenario 2 (or 10-20 with its change moved to ten times). The
claims count kinds, not trials: the slope range after level ground is one claim, each scenario
another. This reads each RUN's ``validation.csv`` and scores every walker both ways: the count of
trials walked (the run's rule), and the mean over its groups (a step or a start to one slope, a
scenario by name, each at all its times and solver steps) of the fraction walked, ties going to the
count and then the Exudyn fitness. Where the two choose different walkers, the claims of both
(``tailwalker study claims``) say which rule is the better guide.

Writes ``validation_groups.csv`` (one row per run and walker: the count, the group mean, its worst
group, and which rule chooses it), ``validation_groups.json`` (per run, the two choices) and
``validation_groups.png`` (each walker's count against its group mean, the two choices marked).
Not a test: it reads run folders and simulates nothing.
"""
from __future__ import annotations

import argparse
import csv
import json
import re
from collections import defaultdict
from pathlib import Path


def group(row: dict[str, str]) -> str:
    """The validation group a trial belongs to: a step or start to one slope, or a scenario by name,
    its time and solver step (``-at-14.1s``, ``@0.5ms``) left out: one group holds every time and step."""
    if row["kind"] in ("step", "start"):
        return f"{row['kind']} {row['slope_deg']} deg"
    return re.sub(r"-at-[\d.]+s$", "", re.sub(r"@.*$", "", row["profile"]))


def score_walkers(rows: list[dict[str, str]]) -> list[dict]:
    """One entry per walker of a run's validation.csv rows: trials walked and of, the group mean of
    the fraction walked, the worst group, its Exudyn fitness and whether the run chose it."""
    tallies: dict[str, dict[str, list[int]]] = defaultdict(lambda: defaultdict(lambda: [0, 0]))
    facts: dict[str, dict] = {}
    for r in rows:
        tally = tallies[r["source"]][group(r)]
        tally[0] += r["walks"] == "true"
        tally[1] += 1
        facts[r["source"]] = {"selected": r["selected"] == "true", "exudyn_fitness_m": float(r["exudyn_fitness_m"])}
    out = []
    for walker, groups in tallies.items():
        fractions = {g: walked / of for g, (walked, of) in groups.items()}
        worst = min(fractions, key=fractions.get)
        out.append({"walker": walker, **facts[walker],
                    "walked": sum(w for w, _ in groups.values()), "of": sum(n for _, n in groups.values()),
                    "groups": len(groups), "group_mean": sum(fractions.values()) / len(fractions),
                    "worst_group": worst, "worst_fraction": fractions[worst]})
    return out


def group_choice(walkers: list[dict]) -> dict:
    """The walker with the highest group mean (ties: more trials walked, then the Exudyn fitness, then
    the earlier row)."""
    return max(walkers, key=lambda w: (w["group_mean"], w["walked"], w["exudyn_fitness_m"]))


def figure(runs: dict[str, list[dict]], path: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 5))
    for walkers in runs.values():
        chosen = group_choice(walkers)
        ax.scatter([w["walked"] / w["of"] for w in walkers], [w["group_mean"] for w in walkers], s=12, color="0.6")
        run_pick = next(w for w in walkers if w["selected"])
        ax.scatter(run_pick["walked"] / run_pick["of"], run_pick["group_mean"], s=40, marker="o",
                   facecolors="none", edgecolors="tab:blue")
        ax.scatter(chosen["walked"] / chosen["of"], chosen["group_mean"], s=40, marker="x", color="tab:red")
        if chosen is not run_pick:
            ax.annotate("", (chosen["walked"] / chosen["of"], chosen["group_mean"]),
                        (run_pick["walked"] / run_pick["of"], run_pick["group_mean"]),
                        arrowprops={"arrowstyle": "->", "color": "tab:red", "lw": 0.6})
    ax.scatter([], [], s=40, facecolors="none", edgecolors="tab:blue", label="the run's choice (most trials)")
    ax.scatter([], [], s=40, marker="x", color="tab:red", label="the group mean's choice")
    ax.set_xlabel("validation trials walked (fraction)")
    ax.set_ylabel("mean over groups of the fraction walked")
    ax.set_title(f"Validated walkers of {len(runs)} runs: trials walked against groups walked")
    ax.legend(loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("runs", nargs="+", type=Path, help="validated run folders (each with validation.csv)")
    p.add_argument("--out", type=Path, required=True, help="folder for the CSV, JSON and PNG")
    args = p.parse_args(argv)
    missing = [str(r) for r in args.runs if not (r / "validation.csv").is_file()]
    if missing:
        p.error(f"no validation.csv in {', '.join(missing)}: expected validated run folders")
    names = [r.name for r in args.runs]
    runs: dict[str, list[dict]] = {}
    for run, name in zip(args.runs, names):
        with open(run / "validation.csv", newline="", encoding="utf-8") as fh:
            runs[name if names.count(name) == 1 else str(run)] = score_walkers(list(csv.DictReader(fh)))
    args.out.mkdir(parents=True, exist_ok=True)
    choices = {}
    with open(args.out / "validation_groups.csv", "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(["run", "walker", "walked", "of", "groups", "group_mean", "worst_group", "worst_fraction",
                    "exudyn_fitness_m", "run_choice", "group_choice"])
        for run, walkers in runs.items():
            chosen = group_choice(walkers)
            own = next(x for x in walkers if x["selected"])
            choices[run] = {"run_choice": own["walker"], "group_choice": chosen["walker"],
                            "changes": chosen is not own}
            for x in walkers:
                w.writerow([run, x["walker"], x["walked"], x["of"], x["groups"], f"{x['group_mean']:.4f}",
                            x["worst_group"], f"{x['worst_fraction']:.4f}", f"{x['exudyn_fitness_m']:.6f}",
                            str(x["selected"]).lower(), str(x is chosen).lower()])
    (args.out / "validation_groups.json").write_text(json.dumps(choices, indent=1) + "\n")
    figure(runs, args.out / "validation_groups.png")
    changed = [r for r, c in choices.items() if c["changes"]]
    print(f"{len(changed)} of {len(runs)} runs choose another walker by the group mean:")
    for r in changed:
        print(f"  {r}: {choices[r]['run_choice']} -> {choices[r]['group_choice']}")
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
