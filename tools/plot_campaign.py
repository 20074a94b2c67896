#!/usr/bin/env python3
"""tools/plot_campaign.py DIR: the plots of a campaign report (reemvs report DIR).

Reads DIR/summary.csv, DIR/summary.json and each run's scenario.yaml (the can's
position), writes DIR/plots/:
  can_position.png     outcome of each run over the can's position on the table
  true_error.png       histogram of the true final error (finished runs)
  time_to_converge.png distribution of the time to converge (converged runs)
  per_factor.png       success rate per bin of each factor, with 95 % Wilson intervals
"""
import csv
import json
import math
import pathlib
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLOURS = {"success": "tab:green", "timeout": "tab:orange", "lost": "tab:red", "fault": "black",
           "joint_limit": "tab:purple", "velocity_bound": "tab:brown", "inaccurate": "tab:olive",
           "crash": "tab:gray", "hung": "tab:pink", "missing": "lightgray", "infeasible": "tab:cyan"}


def save(fig, path, dpi):
    """Write a figure whole or not at all: to PATH.part, then renamed."""
    part = path.with_name(path.name + ".part")
    fig.savefig(part, dpi=dpi, format="png")
    part.replace(path)


def num(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return math.nan


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: plot_campaign.py DIR")
    d = pathlib.Path(sys.argv[1])
    rows = list(csv.DictReader(open(d / "summary.csv")))
    summary = json.load(open(d / "summary.json"))
    out = d / "plots"
    out.mkdir(exist_ok=True)
    name = summary.get("campaign", d.name)

    # The can's position, from each run's complete scenario.
    pos = {}
    for r in rows:
        text = (d / "runs" / r["id"] / "scenario.yaml").read_text() if (d / "runs" / r["id"] / "scenario.yaml").exists() else ""
        m = re.search(r"object:\s*\n\s+position:\s*\[([^\]]+)\]", text)
        if m:
            pos[r["id"]] = [float(x) for x in m.group(1).split(",")[:2]]
    fig, ax = plt.subplots(figsize=(6, 5))
    for outcome in COLOURS:
        pts = [pos[r["id"]] for r in rows if r["outcome"] == outcome and r["id"] in pos]
        if pts:
            ax.scatter([p[0] for p in pts], [p[1] for p in pts], c=COLOURS[outcome], label=f"{outcome} ({len(pts)})",
                       s=24, edgecolors="none")
    ax.set_xlabel("can x (m, forward)")
    ax.set_ylabel("can y (m, left)")
    ax.set_title(f"{name}: outcome over the can's position")
    ax.axis("equal")
    ax.legend(fontsize=8)
    fig.tight_layout()
    save(fig, out / "can_position.png", 110)
    plt.close(fig)

    err = [1e3 * num(r["final_true_error_t_m"]) for r in rows if not math.isnan(num(r["final_true_error_t_m"]))]
    fig, ax = plt.subplots(figsize=(6, 4))
    if err:
        ax.hist(err, bins=min(40, max(5, len(err) // 3)), color="tab:blue")
    ax.axvline(1e3 * float(re.search(r"<= ([0-9.e-]+) m", summary["success_definition"]).group(1)), color="tab:red",
               ls="--", label="success threshold")
    ax.set_xlabel("true final hand error (mm)")
    ax.set_ylabel("runs")
    ax.set_title(f"{name}: true final error ({len(err)} finished runs)")
    ax.legend()
    fig.tight_layout()
    save(fig, out / "true_error.png", 110)
    plt.close(fig)

    ttc = sorted(num(r["time_to_converge_s"]) for r in rows if not math.isnan(num(r["time_to_converge_s"])))
    fig, ax = plt.subplots(figsize=(6, 4))
    if ttc:
        ax.plot(ttc, [(i + 1) / len(rows) for i in range(len(ttc))], drawstyle="steps-post")
    ax.set_xlabel("time to converge (s)")
    ax.set_ylabel("share of all runs converged by then")
    ax.set_ylim(0, 1)
    ax.set_title(f"{name}: time to converge ({len(ttc)} converged)")
    fig.tight_layout()
    save(fig, out / "time_to_converge.png", 110)
    plt.close(fig)

    per_factor(summary, name, out / "per_factor.png")


# A bin with fewer finished runs than this is greyed: its 95 % Wilson interval
# is wider than +-0.3 whatever its rate (at n = 10 and a rate of 0.5 it spans
# 0.24-0.76), too wide to compare bins by.
MIN_RUNS_PER_BIN = 10

# Units of the campaign's factors, by suffix (the scenario's and the derived
# factors' naming: scenarios/campaigns/README.md).
UNITS = (("_deg", "deg"), ("_rad", "rad"), ("_m", "m"), ("_s", "s"), ("_hz", "Hz"), ("_dn", "DN"), ("_px", "px"))


def factor_label(key):
    for suffix, unit in UNITS:
        if key.endswith(suffix):
            return f"{key} ({unit})"
    return key


def per_factor(summary, name, path):
    """Success rate per factor bin: each bar labelled successes / runs; an empty
    bin drawn as such (hatched, 0/0), never as a rate of 0; bins with fewer than
    MIN_RUNS_PER_BIN runs greyed.  Returns what was drawn, for tests."""
    factors = summary.get("per_factor", {})
    n = max(1, len(factors))
    cols = min(3, n)
    rows_ = math.ceil(n / cols)
    fig, axes = plt.subplots(rows_, cols, figsize=(max(7.5, 4.2 * cols), 3.2 * rows_ + 1.0), squeeze=False)
    drawn = {}
    for ax, (k, bins) in zip(axes.flat, factors.items()):
        labels = [str(b["value"]) if "value" in b else f"{b['lo']:.3g}..{b['hi']:.3g}" for b in bins]
        kinds = []
        for i, b in enumerate(bins):
            runs = b.get("runs", 0)
            if runs == 0:
                ax.bar(i, 1.0, color="none", edgecolor="0.6", hatch="//", lw=0.8)
                ax.text(i, 0.5, "no runs", ha="center", va="center", fontsize=7, color="0.4", rotation=90)
                kinds.append("empty")
                continue
            few = runs < MIN_RUNS_PER_BIN
            lo = max(0.0, b["rate"] - b["wilson95"][0])
            hi = max(0.0, b["wilson95"][1] - b["rate"])
            ax.bar(i, b["rate"], yerr=[[lo], [hi]], color="0.75" if few else "tab:green", capsize=3)
            ax.text(i, min(1.0, b["wilson95"][1]) + 0.02, f"{b['successes']}/{runs}", ha="center", fontsize=7)
            kinds.append("few" if few else "ok")
        ax.set_xticks(range(len(bins)))
        ax.set_xticklabels(labels, rotation=30, fontsize=7)
        ax.set_ylim(0, 1.12)
        ax.set_ylabel("success rate", fontsize=8)
        ax.set_xlabel(factor_label(k), fontsize=8)
        drawn[k] = kinds
    for ax in list(axes.flat)[len(factors):]:
        ax.axis("off")
    finished = summary.get("finished", 0)
    note = (f"{finished} finished runs; grey: fewer than {MIN_RUNS_PER_BIN} runs in the bin\n"
            f"(an interval too wide to compare bins by); hatched: no runs")
    fig.suptitle(f"{name}: success rate per factor bin (95 % Wilson intervals)\n{note}", fontsize=9)
    fig.tight_layout(rect=(0, 0, 1, 0.86))
    save(fig, path, 100)
    plt.close(fig)
    return drawn


if __name__ == "__main__":
    main()
