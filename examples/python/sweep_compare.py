#!/usr/bin/env python3
"""A 12-draw campaign run twice, with the built-in controller and with the
Python plain PBVS of plain_pbvs.py, and a figure of the two: the final true
hand error per draw against the goal's turn about the can.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/sweep_compare.py [OUT_DIR]
"""
import csv
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import reemvs

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plain_pbvs import PlainPbvs  # noqa: E402

CAMPAIGN = """name: compare_controllers
base: {base}
seed: 5
draws: 12
set:
  perception.mode: ideal
  stop.duration_s: 30
factors:
  goal_turn_deg: {{uniform: [-20, 20]}}
"""


def finals(out):
    """(goal turn, final true error in mm) of every finished draw, from summary.csv."""
    with open(os.path.join(out, "summary.csv")) as f:
        rows = [r for r in csv.DictReader(f) if r["final_true_error_t_m"]]
    return sorted((float(r["goal_turn_deg"]), 1e3 * float(r["final_true_error_t_m"])) for r in rows)


if __name__ == "__main__":
    out = sys.argv[1] if len(sys.argv) > 1 else "campaigns/compare_controllers"
    os.makedirs(out, exist_ok=True)
    campaign = os.path.join(out, "campaign.yaml")
    with open(campaign, "w") as f:
        f.write(CAMPAIGN.format(base=reemvs.data_path("scenarios/pregrasp.yaml")))
    results = {}
    for name, controller in (("built-in", None), ("python plain PBVS", PlainPbvs())):
        d = os.path.join(out, name.replace(" ", "_"))
        counts = reemvs.sweep(campaign, d, jobs=2, controller=controller)
        summary = reemvs.report(d)
        results[name] = finals(d)
        print(f"{name}: {counts['runs']} draws, {summary['successes']} successes")
    fig, ax = plt.subplots(figsize=(6, 3.5))
    for name, pts in results.items():
        ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", label=name)
    ax.set_xlabel("goal turned about the can (deg)")
    ax.set_ylabel("final true hand error (mm)")
    ax.set_yscale("log")
    ax.set_title("12 draws, 30 s each, ideal perception")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "compare.png"), dpi=100)
    print(f"figure: {os.path.join(out, 'compare.png')}")
    sys.exit(0 if all(len(p) == 12 for p in results.values()) else 1)
