"""Does MuJoCo tell which of a search's MuJoCo walkers also walk in Exudyn?

Run: python benchmarks/engine_agreement.py RUN [RUN ...] --out DIR [--fallers 24] [--seed 1]

The runs are confirmed each generation (``confirm.json``): every genome that walked all its
generation's (moved) training profiles in MuJoCo was scored in Exudyn on the profiles as given.
Those that walk there too are the Exudyn walkers; a sample of those that fall there the Exudyn
fallers. Each genome runs the two profiles most of them fall on in Exudyn (``paper`` and
``down-up``), in MuJoCo on the profiles as given, with the model as the run has it and with one
uncertain parameter moved at a time (contact friction, stiffness and damping, the roll stop's
damping, a roll damping, the tail servo's gain). A parameter whose change makes the fallers fall
and leaves the walkers walking would be the engines' difference, and training over its range would
carry MuJoCo's walkers to Exudyn. Writes ``agreement.csv`` (per change and group: how many walk
both profiles), ``agreement.json`` (per genome and trial) and ``agreement.png`` (``--replot``
draws it again from the csv). Not a test: it reads
run folders and takes about 15 min of one core for 44 genomes.
"""
from __future__ import annotations

import argparse
import csv
import dataclasses
import json
import random
from pathlib import Path

from tailwalker.evolve.evaluate import score
from tailwalker.evolve.records import config_of_record

#: each change: a label and the model tables it sets (SI units)
CHANGES: dict[str, dict] = {
    "as the run has it": {},
    "contact.friction 0.6": {"contact": {"friction": 0.6}},
    "contact.friction 1.0": {"contact": {"friction": 1.0}},
    "contact.stiffness 15000": {"contact": {"stiffness": 15000.0}},
    "contact.stiffness 60000": {"contact": {"stiffness": 60000.0}},
    "contact.damping 50": {"contact": {"damping": 50.0}},
    "contact.damping 200": {"contact": {"damping": 200.0}},
    "robot.roll_stop_damping 0.5": {"robot": {"roll_stop_damping": 0.5}},
    "robot.roll_stop_damping 1.2": {"robot": {"roll_stop_damping": 1.2}},
    "robot.roll_damping 0.02": {"robot": {"roll_damping": 0.02}},
    "actuator.tail_kp 15": {"actuator": {"tail_kp": 15.0}},
}
PROFILES = ("paper", "down-up")


def groups(runs: list[Path], fallers: int, seed: int) -> tuple[list[dict], list[dict]]:
    """The runs' Exudyn walkers (each genome once) and a seeded sample of their Exudyn fallers, among
    the genomes that walked their generation's profiles in MuJoCo."""
    walkers, falling, seen = [], [], set()
    for run in runs:
        for r in json.loads((run / "confirm.json").read_text())["rows"]:
            if r["status"] != "ok" or tuple(r["genes"]) in seen:
                continue
            seen.add(tuple(r["genes"]))
            (walkers if r["exudyn_status"] == "ok" else falling).append({"run": run.name, **r})
    return walkers, random.Random(seed).sample(falling, min(fallers, len(falling)))


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("runs", nargs="+", type=Path)
    p.add_argument("--out", type=Path, required=True)
    p.add_argument("--fallers", type=int, default=24, help="how many Exudyn fallers to sample (default 24)")
    p.add_argument("--seed", type=int, default=1, help="the sample's seed (default 1)")
    p.add_argument("--replot", action="store_true", help="draw agreement.png again from DIR's agreement.csv")
    a = p.parse_args()
    if a.replot:
        with open(a.out / "agreement.csv", newline="") as fh:
            figure(list(csv.DictReader(fh)), a.out / "agreement.png")
        return
    cfg = config_of_record(json.loads((a.runs[0] / "config.json").read_text()))
    scenarios = {s.name: s for s in cfg.scenarios()}
    missing = [n for n in PROFILES if n not in scenarios]
    if missing:
        raise SystemExit(f"{a.runs[0]}: its training profiles lack {', '.join(missing)}; expected {', '.join(PROFILES)}")
    walkers, fallers = groups(a.runs, a.fallers, a.seed)
    a.out.mkdir(parents=True, exist_ok=True)
    table, trials = [], []
    for label, tables in CHANGES.items():
        settings = dataclasses.replace(cfg.settings, model=cfg.model.replace(**tables))
        walked = {}
        for group, rows in (("exudyn walkers", walkers), ("exudyn fallers", fallers)):
            statuses = [[score(r["genes"], scenarios[n], settings).status for n in PROFILES] for r in rows]
            trials += [{"change": label, "group": group, "run": r["run"], "source": r["source"], "genes": r["genes"],
                        **dict(zip(PROFILES, st))} for r, st in zip(rows, statuses)]
            walked[group] = sum(all(s == "ok" for s in st) for st in statuses)
            table.append({"change": label, "group": group, "genomes": len(rows), "walk_both": walked[group]})
        print(f"{label:30s} Exudyn walkers walk {walked['exudyn walkers']}/{len(walkers)}, "
              f"Exudyn fallers {walked['exudyn fallers']}/{len(fallers)}", flush=True)
    with open(a.out / "agreement.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(table[0]))
        w.writeheader()
        w.writerows(table)
    (a.out / "agreement.json").write_text(json.dumps({"runs": [r.name for r in a.runs], "profiles": PROFILES,
                                                      "trials": trials}, indent=1) + "\n")
    figure(table, a.out / "agreement.png")


def figure(table: list[dict], path: Path) -> None:
    """Per change, the share of each group that walks both profiles."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 5), constrained_layout=True)
    labels = list(dict.fromkeys(t["change"] for t in table))
    for k, (group, colour) in enumerate((("exudyn walkers", "tab:green"), ("exudyn fallers", "tab:red"))):
        rows = [next(t for t in table if t["change"] == c and t["group"] == group) for c in labels]
        ax.barh([i + 0.4 * k for i in range(len(labels))], [int(t["walk_both"]) / int(t["genomes"]) for t in rows],
                height=0.4, color=colour, label=f"{'walk' if k == 0 else 'fall'} in Exudyn: {rows[0]['genomes']} genomes")
    ax.set_yticks([i + 0.2 for i in range(len(labels))], labels)
    ax.invert_yaxis()
    ax.set_xlim(0, 1)
    ax.set_xlabel(f"share that walks {' and '.join(PROFILES)} in MuJoCo")
    ax.set_title("A search's MuJoCo walkers, in MuJoCo with one parameter changed")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=2, frameon=False)
    fig.savefig(path, dpi=100)

if __name__ == "__main__":
    main()
