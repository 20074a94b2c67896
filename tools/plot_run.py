#!/usr/bin/python3
"""Plots of one reemvs run, from DIR/trace.csv, into DIR/plots/.

  tools/plot_run.py DIR

hand_error.png   hand error components and their norm against time (paper Fig. 7, 9a)
gaze_error.png   gaze error in pixels (paper Fig. 9b, 9c)
joints.png       joint positions normalised to their ranges, JLA zones and activity shaded
velocities.png   commanded joint velocities with their bounds
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def save(fig, path):
    """Write a figure whole or not at all: to PATH.part, then renamed."""
    fig.savefig(path + ".part", dpi=110, format="png")
    os.replace(path + ".part", path)


def main(run_dir):
    with open(os.path.join(run_dir, "trace.csv")) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        print("plot_run: empty trace", file=sys.stderr)
        return 1
    t = [float(r["time"]) for r in rows]
    col = lambda k: [float(r[k]) for r in rows]  # noqa: E731
    out = os.path.join(run_dir, "plots")
    os.makedirs(out, exist_ok=True)
    metrics = {}
    try:
        with open(os.path.join(run_dir, "metrics.json")) as f:
            metrics = json.load(f)
    except OSError:
        pass
    title = metrics.get("scenario", os.path.basename(os.path.abspath(run_dir)))

    fig, (a, b) = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    labels = ["t_x (m)", "t_y (m)", "t_z (m)", "θu_x (rad)", "θu_y (rad)", "θu_z (rad)"]
    for i in range(6):
        a.plot(t, col(f"e_{i}"), label=labels[i])
    a.set_ylabel("hand error e")
    a.set_title(f"{title}: hand PBVS error components (paper Fig. 7a / 9a)")
    a.legend(ncol=3, fontsize=8)
    a.grid(True, alpha=0.3)
    b.plot(t, col("e_norm"), "k", label="||e|| (vision)")
    b.plot(t, col("true_err_t"), "g--", label="true translation error (m)")
    b.plot(t, col("true_err_r"), "r--", label="true rotation error (rad)")
    b.set_yscale("log")
    b.set_xlabel("time (s)")
    b.set_ylabel("norm")
    b.set_title("error norm (paper Fig. 7b), log scale")
    b.legend(fontsize=8)
    b.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    save(fig, os.path.join(out, "hand_error.png"))
    plt.close(fig)

    fig, a = plt.subplots(figsize=(9, 4))
    a.plot(t, col("gaze_px_x"), label="x error (px)")
    a.plot(t, col("gaze_px_y"), label="y error (px)")
    a.set_xlabel("time (s)")
    a.set_ylabel("gaze error (px)")
    a.set_title(f"{title}: gaze IBVS error of the marker midpoint (paper Fig. 9b)")
    a.legend()
    a.grid(True, alpha=0.3)
    fig.tight_layout()
    save(fig, os.path.join(out, "gaze_error.png"))
    plt.close(fig)

    joints = [k[len("q_true_"):] for k in rows[0] if k.startswith("q_true_")]
    moving = [j for j in joints if any(abs(float(r[f"qdot_cmd_{j}"])) > 0 for r in rows)]
    limits = metrics.get("joint_limits", {})
    fig, a = plt.subplots(figsize=(10, 5))
    for j in moving:
        q = col(f"q_true_{j}")
        lo, hi = limits.get(j, [min(q), max(q)])
        rng = (hi - lo) or 1.0
        a.plot(t, [(x - lo) / rng for x in q], label=j)
    a.axhspan(0.0, 0.1, color="orange", alpha=0.15, label="JLA zone (rho = 0.1)")
    a.axhspan(0.9, 1.0, color="orange", alpha=0.15)
    active = [max(float(r[f"jla_{j}"]) for j in joints) > 0 for r in rows]
    for i in range(len(t) - 1):
        if active[i]:
            a.axvspan(t[i], t[i + 1], color="red", alpha=0.05, lw=0)
    a.set_ylim(-0.02, 1.02)
    a.set_xlabel("time (s)")
    a.set_ylabel("(q - q_min) / (q_max - q_min)")
    a.set_title(f"{title}: joint positions in their ranges; red: JLA active")
    a.legend(ncol=4, fontsize=7)
    a.grid(True, alpha=0.3)
    fig.tight_layout()
    save(fig, os.path.join(out, "joints.png"))
    plt.close(fig)

    fig, a = plt.subplots(figsize=(10, 5))
    for j in moving:
        a.plot(t, col(f"qdot_cmd_{j}"), label=j)
    bound = metrics.get("velocity_bound_rad_s")
    if bound:
        a.axhline(bound, color="k", ls="--", lw=1, label=f"bound ±{bound} rad/s")
        a.axhline(-bound, color="k", ls="--", lw=1)
    a.set_xlabel("time (s)")
    a.set_ylabel("commanded velocity (rad/s)")
    a.set_title(f"{title}: commanded joint velocities (after scaling)")
    a.legend(ncol=4, fontsize=7)
    a.grid(True, alpha=0.3)
    fig.tight_layout()
    save(fig, os.path.join(out, "velocities.png"))
    plt.close(fig)
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1]))
