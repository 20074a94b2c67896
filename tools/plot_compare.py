#!/usr/bin/python3
"""Overlays of two or more reemvs runs, or campaigns (reemvs compare).

  tools/plot_compare.py OUT_DIR COMPARISON_JSON DIR_A DIR_B [...]

COMPARISON_JSON is what reemvs compare wrote (its "kind": runs or campaigns).
Runs (each DIR holding trace.csv and metrics.json), into OUT_DIR:
  hand_error.png  the hand error norms, translation and rotation, vision
                  (solid) and truth (dashed), one colour per run; gaps where
                  a run did not measure its error; each run's converged time
  gaze_error.png  the gaze error in pixels, one colour per run
  joints.png      each joint's position in its range, one panel per joint,
                  one colour per run
Campaigns (their reports as comparison.json holds them, made by compare):
  per_factor.png  success rate per factor bin, one colour per campaign, with
                  the 95 % Wilson intervals
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

RUN_COLOURS = plt.get_cmap("tab10")


def save(fig, path):
    """Write a figure whole or not at all: to PATH.part, then renamed."""
    fig.savefig(path + ".part", dpi=100, format="png")
    os.replace(path + ".part", path)


def value(field):
    """A trace.csv field as a number: NaN for an empty one (not measured that cycle)."""
    return float(field) if field not in ("", None) else math.nan


def load_run(d):
    with open(os.path.join(d, "trace.csv")) as f:
        rows = list(csv.DictReader(f))
    with open(os.path.join(d, "metrics.json")) as f:
        metrics = json.load(f)
    return rows, metrics


def label(i, d, metrics):
    return f"{chr(65 + i)}: {os.path.basename(os.path.normpath(d))} ({metrics.get('status', '?')})"


def runs(out, dirs):
    data = [load_run(d) for d in dirs]
    fig, (a, b) = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    for i, (d, (rows, m)) in enumerate(zip(dirs, data)):
        colour = RUN_COLOURS(i % 10)
        t = [value(r["time"]) for r in rows]
        et = [math.sqrt(sum(value(r[f"e_{k}"]) ** 2 for k in range(3))) for r in rows]
        er = [math.sqrt(sum(value(r[f"e_{k}"]) ** 2 for k in range(3, 6))) for r in rows]
        a.plot(t, et, color=colour, label=label(i, d, m) + " vision")
        a.plot(t, [value(r["true_err_t"]) for r in rows], color=colour, ls="--", label="truth")
        b.plot(t, er, color=colour)
        b.plot(t, [value(r["true_err_r"]) for r in rows], color=colour, ls="--")
        ttc = m.get("time_to_converge_s")
        if ttc is not None:
            for ax in (a, b):
                ax.axvline(ttc, color=colour, ls=":", lw=1)
    a.set_yscale("log")
    b.set_yscale("log")
    a.set_ylabel("translation error (m), log")
    b.set_ylabel("rotation error (rad), log")
    b.set_xlabel("time (s)")
    a.set_title("hand error: vision (solid; gaps: not measured), truth (dashed); dotted: converged", fontsize=10)
    a.legend(fontsize=7, ncol=2)
    for ax in (a, b):
        ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    save(fig, os.path.join(out, "hand_error.png"))
    plt.close(fig)

    fig, a = plt.subplots(figsize=(9, 4))
    for i, (d, (rows, m)) in enumerate(zip(dirs, data)):
        t = [value(r["time"]) for r in rows]
        g = [math.hypot(value(r["gaze_px_x"]), value(r["gaze_px_y"])) for r in rows]
        a.plot(t, g, color=RUN_COLOURS(i % 10), label=label(i, d, m))
    a.set_xlabel("time (s)")
    a.set_ylabel("gaze error (px)")
    a.set_title("gaze error of the marker midpoint (gaps: gaze task not running)", fontsize=10)
    a.legend(fontsize=8)
    a.grid(True, alpha=0.3)
    fig.tight_layout()
    save(fig, os.path.join(out, "gaze_error.png"))
    plt.close(fig)

    limits = data[0][1].get("joint_limits", {})
    joints = [k[len("q_true_"):] for k in data[0][0][0] if k.startswith("q_true_")] if data[0][0] else []
    moving = [j for j in joints if j in limits and any(
        max(value(r[f"q_true_{j}"]) for r in rows) - min(value(r[f"q_true_{j}"]) for r in rows) > 1e-4
        for rows, _ in data if rows)]
    cols = 3
    nrows = max(1, math.ceil(len(moving) / cols))
    fig, axes = plt.subplots(nrows, cols, figsize=(11, 2.3 * nrows), sharex=True, squeeze=False)
    for ax, j in zip(axes.flat, moving):
        lo, hi = limits[j]
        for i, (d, (rows, m)) in enumerate(zip(dirs, data)):
            t = [value(r["time"]) for r in rows]
            ax.plot(t, [(value(r[f"q_true_{j}"]) - lo) / (hi - lo) for r in rows], color=RUN_COLOURS(i % 10))
        ax.set_ylim(-0.05, 1.05)
        ax.set_title(j, fontsize=9)
        ax.set_ylabel("in range (0-1)", fontsize=8)
        ax.grid(True, alpha=0.3)
    for ax in list(axes.flat)[len(moving):]:
        ax.axis("off")
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    fig.suptitle("true joint positions in their ranges (0: lower limit, 1: upper); " +
                 ", ".join(f"{chr(65 + i)} C{i}" for i in range(len(dirs))), fontsize=10)
    fig.tight_layout()
    save(fig, os.path.join(out, "joints.png"))
    plt.close(fig)
    return 0


def campaigns(out, dirs, comparison):
    summaries = comparison["campaigns"]
    factors = list(summaries[0].get("per_factor", {}))
    if not factors:
        print("plot_compare: the campaigns have no factors", file=sys.stderr)
        return 0
    fig, axes = plt.subplots(len(factors), 1, figsize=(9, 2.8 * len(factors)), squeeze=False)
    width = 0.8 / len(dirs)
    for ax, k in zip(axes[:, 0], factors):
        names = []
        for i, s in enumerate(summaries):
            bins = s.get("per_factor", {}).get(k, [])
            for b, entry in enumerate(bins):
                name = entry.get("value", f"[{entry.get('lo', 0):.3g}, {entry.get('hi', 0):.3g}]")
                if b >= len(names):
                    names.append(name)
                n = entry["runs"]
                x = b + (i - (len(dirs) - 1) / 2) * width
                if n == 0:
                    ax.bar(x, 0, width, color="none", edgecolor="grey", hatch="//")
                    continue
                lo, hi = entry["wilson95"]
                ax.bar(x, entry["rate"], width, color=RUN_COLOURS(i % 10),
                       label=f"{chr(65 + i)}: {os.path.basename(os.path.normpath(dirs[i]))}" if b == 0 else None)
                ax.errorbar(x, entry["rate"], yerr=[[max(0.0, entry["rate"] - lo)], [max(0.0, hi - entry["rate"])]], color="k", lw=1, capsize=2)
                ax.text(x, 1.02, f"{entry['successes']}/{n}", ha="center", fontsize=7)
        ax.set_xticks(range(len(names)))
        ax.set_xticklabels(names, fontsize=7)
        ax.set_ylim(0, 1.15)
        ax.set_ylabel("success rate")
        ax.set_title(k, fontsize=9)
        ax.legend(fontsize=7)
    fig.tight_layout()
    save(fig, os.path.join(out, "per_factor.png"))
    plt.close(fig)
    return 0


def main(argv):
    if len(argv) < 4:
        print(__doc__, file=sys.stderr)
        return 2
    out, dirs = argv[0], argv[2:]
    with open(argv[1]) as f:
        comparison = json.load(f)
    os.makedirs(out, exist_ok=True)
    if comparison.get("kind") == "campaigns":
        return campaigns(out, dirs, comparison)
    return runs(out, dirs)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
