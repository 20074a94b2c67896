#!/usr/bin/python3
"""Plots of one reemvs run, from DIR/trace.csv, DIR/metrics.json and
DIR/scenario.resolved.yaml, into DIR/plots/.

  tools/plot_run.py DIR [--out PLOTS_DIR]   (default PLOTS_DIR: DIR/plots)

hand_error.png   hand error components (translation m, rotation rad, apart) and
                 their norms against time (paper Fig. 7, 9a), with the
                 convergence thresholds and the converged time, and a band per
                 marker: fresh, held, remembered or lost
gaze_error.png   gaze error in pixels (paper Fig. 9b, 9c), the same bands
joints.png       joint positions normalised to their ranges; the JLA zones
                 (hand.jla.rho of the scenario) on the joints JLA acts on; the
                 cycles where JLA acts shaded grey
velocities.png   commanded joint velocities with their bounds

A quantity a cycle did not measure (the hand error when the controller did
not run its hand task: a marker lost, still acquiring; the gaze error when
the gaze task did not run) is an empty field in trace.csv (`reemvs columns`);
it is drawn as a gap, never as convergence.  One colour per joint, the same
in every plot.
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import yaml  # noqa: E402

# Marker status -> band colour (under the error plots).
STATUS_COLOURS = {"fresh": "#2ca02c", "held": "#dbdb8d", "remembered": "#1f77b4", "lost": "#d62728"}


def save(fig, path):
    """Write a figure whole or not at all: to PATH.part, then renamed."""
    fig.savefig(path + ".part", dpi=110, format="png")
    os.replace(path + ".part", path)


def joint_colours(joints):
    """One distinct colour per joint, by its index in the robot's joint order (tab20 has 20)."""
    cmap = plt.get_cmap("tab20")
    return {j: cmap(i % 20) for i, j in enumerate(joints)}


def scenario_of(run_dir):
    """The resolved scenario (what ran), or {} when it cannot be read."""
    try:
        with open(os.path.join(run_dir, "scenario.resolved.yaml")) as f:
            return yaml.safe_load(f) or {}
    except (OSError, yaml.YAMLError):
        return {}


def jla_zones(scenario):
    """(rho, the joints JLA acts on) from the scenario: hand.jla.rho over hand.joints
    (reemvs's defaults, 0.1 and the torso and right arm, where it does not say)."""
    hand = scenario.get("hand", {}) or {}
    rho = float((hand.get("jla", {}) or {}).get("rho", 0.1))
    joints = hand.get("joints") or ["torso_1", "torso_2"] + [f"arm_right_{i}" for i in range(1, 8)]
    return rho, list(joints) if hand.get("enabled", True) else []


def value(field):
    """A trace.csv field as a number: NaN for an empty one (not measured that cycle)."""
    return float(field) if field != "" else math.nan


def measured(rows):
    """Per cycle: whether the hand error was measured (e_norm not empty)."""
    return [r["e_norm"] != "" for r in rows]


def spans(t, values):
    """(start, end, value) of each run of equal consecutive values, a cycle lasting to
    the next one's time (the last as long as the one before it): one patch per run,
    not per cycle, so that a long run's plot stays cheap."""
    out = []
    for i, v in enumerate(values):
        end = t[i + 1] if i + 1 < len(t) else t[i] + (t[i] - t[i - 1] if i else 0.04)
        if out and out[-1][2] == v:
            out[-1][1] = end
        else:
            out.append([t[i], end, v])
    return out


def status_bands(ax, t, rows):
    """Two bands under an error plot: the hand and the object marker's status per cycle."""
    for y, key in ((1, "hand_marker"), (0, "object_marker")):
        for t0, t1, status in spans(t, [r[key] for r in rows]):
            ax.axvspan(t0, t1, ymin=y / 2 + 0.05, ymax=y / 2 + 0.45, color=STATUS_COLOURS.get(status, "k"), lw=0)
    ax.set_yticks([0.25, 0.75])
    ax.set_yticklabels(["object", "hand"], fontsize=8)
    ax.set_ylim(0, 1)
    handles = [plt.Rectangle((0, 0), 1, 1, color=c) for c in STATUS_COLOURS.values()]
    ax.legend(handles, list(STATUS_COLOURS), ncol=4, fontsize=7, loc="upper right", bbox_to_anchor=(1, 1.9))


def mark_convergence(ax, metrics):
    t = metrics.get("time_to_converge_s")
    if t is not None:
        ax.axvline(t, color="k", ls=":", lw=1.2, label=f"converged at {t:.2f} s")


def main(run_dir, out=None):
    with open(os.path.join(run_dir, "trace.csv")) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        print("plot_run: empty trace", file=sys.stderr)
        return 1
    t = [float(r["time"]) for r in rows]
    ok = measured(rows)
    col = lambda k: [value(r[k]) for r in rows]  # noqa: E731
    gapped = lambda k: [value(r[k]) if m else math.nan for r, m in zip(rows, ok)]  # noqa: E731
    out = out or os.path.join(run_dir, "plots")
    os.makedirs(out, exist_ok=True)
    metrics = {}
    try:
        with open(os.path.join(run_dir, "metrics.json")) as f:
            metrics = json.load(f)
    except (OSError, ValueError):
        pass
    scenario = scenario_of(run_dir)
    stop = scenario.get("stop", {}) or {}
    title = metrics.get("scenario", os.path.basename(os.path.abspath(run_dir)))
    joints = [k[len("q_true_"):] for k in rows[0] if k.startswith("q_true_")]
    colours = joint_colours(joints)
    drawn = {"joint_colours": colours, "unmeasured_cycles": ok.count(False)}

    # --- hand error
    fig, (a, b, c, bands) = plt.subplots(4, 1, figsize=(9, 9.5), sharex=True,
                                         gridspec_kw={"height_ratios": [3, 3, 3, 0.7]})
    for i, lab in enumerate(("x", "y", "z")):
        a.plot(t, gapped(f"e_{i}"), label=f"t_{lab}")
        b.plot(t, gapped(f"e_{i + 3}"), label=f"θu_{lab}")
    a.set_ylabel("translation error (m)")
    b.set_ylabel("rotation error θu (rad)")
    a.set_title(f"{title}: hand PBVS error components, vision (paper Fig. 7a / 9a); gaps: not measured", fontsize=10)
    for ax in (a, b):
        ax.legend(ncol=3, fontsize=8)
        ax.grid(True, alpha=0.3)
        mark_convergence(ax, metrics)
    et = [math.sqrt(sum(float(r[f"e_{i}"]) ** 2 for i in range(3))) if m else math.nan for r, m in zip(rows, ok)]
    er = [math.sqrt(sum(float(r[f"e_{i}"]) ** 2 for i in range(3, 6))) if m else math.nan for r, m in zip(rows, ok)]
    c.plot(t, et, "C0", label="|e_t| vision (m)")
    c.plot(t, er, "C1", label="|e_θu| vision (rad)")
    c.plot(t, col("true_err_t"), "C0--", label="true translation error (m)")
    c.plot(t, col("true_err_r"), "C1--", label="true rotation error (rad)")
    thr_t, thr_r = stop.get("converged_translation_m"), stop.get("converged_rotation_rad")
    if thr_t:
        c.axhline(float(thr_t), color="C0", ls=":", lw=1, label=f"threshold {1e3 * float(thr_t):g} mm")
    if thr_r:
        c.axhline(float(thr_r), color="C1", ls=":", lw=1, label=f"threshold {float(thr_r):g} rad")
    drawn["thresholds"] = (thr_t, thr_r)
    mark_convergence(c, metrics)
    c.set_yscale("log")
    c.set_ylabel("norm (m, rad), log")
    c.set_title("error norms (paper Fig. 7b)", fontsize=10)
    c.legend(fontsize=7, ncol=2)
    c.grid(True, which="both", alpha=0.3)
    status_bands(bands, t, rows)
    bands.set_xlabel("time (s)")
    fig.tight_layout()
    save(fig, os.path.join(out, "hand_error.png"))
    plt.close(fig)

    # --- gaze error
    fig, (a, bands) = plt.subplots(2, 1, figsize=(9, 4.8), sharex=True, gridspec_kw={"height_ratios": [4, 0.7]})
    a.plot(t, col("gaze_px_x"), label="x error (px)")
    a.plot(t, col("gaze_px_y"), label="y error (px)")
    a.set_ylabel("gaze error (px)")
    a.set_title(f"{title}: gaze IBVS error of the marker midpoint (paper Fig. 9b)", fontsize=10)
    a.legend(fontsize=8)
    a.grid(True, alpha=0.3)
    status_bands(bands, t, rows)
    bands.set_xlabel("time (s)")
    fig.tight_layout()
    save(fig, os.path.join(out, "gaze_error.png"))
    plt.close(fig)

    # --- joints in their ranges, the JLA zones where JLA acts
    moving = [j for j in joints if any(abs(float(r[f"qdot_cmd_{j}"])) > 0 for r in rows)]
    limits = metrics.get("joint_limits", {})
    rho, jla_joints = jla_zones(scenario)
    drawn["jla"] = {"rho": rho, "joints": [j for j in moving if j in jla_joints]}
    fig, (a, z) = plt.subplots(2, 1, figsize=(10, 7), sharex=True, gridspec_kw={"height_ratios": [3, 1.3]})
    for j in moving:
        q = col(f"q_true_{j}")
        lo, hi = limits.get(j, [min(q), max(q)])
        rng = (hi - lo) or 1.0
        (a if j in jla_joints else z).plot(t, [(x - lo) / rng for x in q], color=colours[j], label=j)
    a.axhspan(0.0, rho, color="orange", alpha=0.15, label=f"JLA zone (hand.jla.rho = {rho:g})")
    a.axhspan(1.0 - rho, 1.0, color="orange", alpha=0.15)
    active = [max(float(r[f"jla_{j}"]) for j in joints) > 0 for r in rows]
    for t0, t1, on in spans(t, active[:-1] + [False]):  # each cycle to the next; the last cycle not shaded
        if on:
            a.axvspan(t0, t1, color="0.5", alpha=0.12, lw=0)
    a.set_title(f"{title}: joint positions in their ranges (true); grey: JLA acting", fontsize=10)
    a.set_ylabel("(q - q_min) / (q_max - q_min)")
    z.set_title("joints JLA does not act on (the neck: its limit guard only)", fontsize=9)
    z.set_ylabel("(q - q_min) / range")
    z.set_xlabel("time (s)")
    for ax in (a, z):
        ax.set_ylim(-0.02, 1.02)
        ax.legend(ncol=5, fontsize=7)
        ax.grid(True, alpha=0.3)
    fig.tight_layout()
    save(fig, os.path.join(out, "joints.png"))
    plt.close(fig)

    # --- commanded velocities
    fig, a = plt.subplots(figsize=(10, 5))
    for j in moving:
        a.plot(t, col(f"qdot_cmd_{j}"), color=colours[j], label=j)
    bound = metrics.get("velocity_bound_rad_s")
    if bound:
        a.axhline(bound, color="k", ls="--", lw=1, label=f"bound ±{bound} rad/s")
        a.axhline(-bound, color="k", ls="--", lw=1)
    a.set_xlabel("time (s)")
    a.set_ylabel("commanded velocity (rad/s)")
    a.set_title(f"{title}: commanded joint velocities (after scaling)", fontsize=10)
    a.legend(ncol=4, fontsize=7)
    a.grid(True, alpha=0.3)
    fig.tight_layout()
    save(fig, os.path.join(out, "velocities.png"))
    plt.close(fig)
    main.drawn = drawn  # what was drawn, for tests (tests/run/check_plots.py)
    return 0


if __name__ == "__main__":
    args = sys.argv[1:]
    if len(args) == 3 and args[1] == "--out":
        sys.exit(main(args[0], args[2]))
    if len(args) != 1:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    sys.exit(main(args[0]))
