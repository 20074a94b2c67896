#!/usr/bin/env python3
"""An independent metrics checker: every metric the regression suite asserts,
recomputed from a run directory's trace.csv and scenario.resolved.yaml alone,
with code of its own (not the C++ MetricsAccumulator's), and compared with the
run's metrics.json.

  check_metrics.py RUN_DIR [RUN_DIR ...]
  check_metrics.py --run REEMVS SCENARIO_DIR [--aruco NAME ...]

With --run, each shipped scenario (SCENARIO_DIR/*.yaml) is run with ideal
perception, and those named by --aruco with ArUco too, into a temporary
directory, and each is checked.  Exit 1 on any disagreement, naming the run,
the metric and both values.  The regression suite (tests/regression) asserts
on computeMetrics, the same accumulator that writes metrics.json: this check
is what keeps those numbers honest (a metric that always returned 0 would
pass "<= 5 %" there and fail here)."""
import csv
import json
import math
import os
import subprocess
import sys
import tempfile

import yaml

# Relative agreement asked of a recomputed metric (trace.csv holds 9 significant
# digits: anything computed from it agrees to ~1e-8; a metric computed another
# way, or not at all, is off by far more).
REL_TOL = 1e-6
ABS_TOL = 1e-9
# What the C++ code calls a rise beyond noise and the decay fit's floor
# (src/run/outputs.cpp, kNormRiseRelative / kNormRiseAbsolute / kDecayFitFloor):
# restated here as the metrics' definitions, not imported.
NORM_RISE_RELATIVE, NORM_RISE_ABSOLUTE, DECAY_FLOOR = 0.01, 5e-4, 2e-3


def val(s):
    return math.nan if s == "" else float(s)


def fit_rate(points):
    """-slope of the least-squares line of log(y) on t over the points above the floor; 0 with fewer than 3."""
    pts = [(t, math.log(y)) for t, y in points if y > DECAY_FLOOR]
    n = len(pts)
    if n < 3:
        return 0.0
    mt = sum(p[0] for p in pts) / n
    my = sum(p[1] for p in pts) / n
    sxx = sum((p[0] - mt) ** 2 for p in pts)
    if sxx < 1e-12:
        return 0.0
    return -sum((p[0] - mt) * (p[1] - my) for p in pts) / sxx


def judged_errors(t, hand, e, stop):
    """Per cycle, the error the stop rule judges, or None."""
    if stop.get("filter", "none") == "none":
        return [ei if h else None for h, ei in zip(hand, e)]
    w0, wmax = stop["filter_window_s"], stop["filter_max_window_s"]
    thr = (stop["converged_translation_m"], stop["converged_rotation_rad"])
    out, kept, start = [], [], None
    for ti, h, ei in zip(t, hand, e):
        if not h:
            kept, start = [], None
            out.append(None)
            continue
        if start is None:
            start = ti
        kept = [(tk, ek) for tk, ek in kept if tk > ti - wmax] + [(ti, ei)]
        w, found = w0, None
        while ti - start >= w:
            window = [ek for tk, ek in kept if tk > ti - w]
            n = len(window)
            mean = [sum(x[c] for x in window) / n for c in range(6)]
            var = [sum((x[c] - mean[c]) ** 2 for x in window) / max(n - 1, 1) / n for c in range(6)]
            if math.sqrt(sum(var[:3])) < thr[0] and math.sqrt(sum(var[3:])) < thr[1]:
                found = mean
                break
            if w >= wmax:
                break
            w = min(2 * w, wmax)
        out.append(found)
    return out


def recompute(run_dir):
    with open(os.path.join(run_dir, "trace.csv")) as f:
        rows = list(csv.DictReader(f))
    with open(os.path.join(run_dir, "scenario.resolved.yaml")) as f:
        scen = yaml.safe_load(f)
    with open(os.path.join(run_dir, "metrics.json")) as f:
        limits = json.load(f)["joint_limits"]  # the model's, which the trace does not hold
    t = [val(r["time"]) for r in rows]
    joints = [k[len("q_true_"):] for k in rows[0] if k.startswith("q_true_")]
    hand = [r["e_norm"] != "" for r in rows]
    e = [[val(r[f"e_{i}"]) for i in range(6)] for r in rows]
    out = {}
    # Convergence: the controller's translation and rotation norms below the
    # stop thresholds, continuously for the hold time; the time they became so.
    # The error judged: each cycle's (stop.filter none) or the moving mean
    # over the shortest resolved window (moving_mean: README, "When a run
    # counts as converged").
    stop = scen["stop"]
    judged = judged_errors(t, hand, e, stop)
    since, ttc = None, None
    for ti, ei in zip(t, judged):
        small = ei is not None and math.hypot(*ei[:3]) < stop["converged_translation_m"] and \
            math.hypot(*ei[3:]) < stop["converged_rotation_rad"]
        if not small:
            since = None
            continue
        since = ti if since is None else since
        if ti - since >= stop["converged_hold_s"]:
            ttc = since
            break
    out["time_to_converge_s"] = ttc
    last = [ei for h, ei in zip(hand, e) if h]
    out["final_vision_error_t_m"] = math.hypot(*last[-1][:3]) if last else 0.0
    out["final_vision_error_r_rad"] = math.hypot(*last[-1][3:]) if last else 0.0
    out["final_true_error_t_m"] = val(rows[-1]["true_err_t"])
    out["final_true_error_r_rad"] = val(rows[-1]["true_err_r"])
    # ||e|| rises beyond noise between consecutive cycles with a hand error.
    norms = [(ti, math.sqrt(sum(x * x for x in ei))) for ti, h, ei in zip(t, hand, e) if h]
    pairs = list(zip(norms, norms[1:]))
    rises = sum(1 for (_, a), (_, b) in pairs if b - a > max(NORM_RISE_ABSOLUTE, NORM_RISE_RELATIVE * a))
    out["norm_rise_fraction"] = rises / len(pairs) if pairs else 0.0
    out["decay_rate_norm"] = fit_rate(norms)
    out["decay_rate_components"] = [fit_rate([(ti, abs(ei[c])) for ti, h, ei in zip(t, hand, e) if h]) for c in range(6)]
    out["markers_visible_fraction"] = sum(r["both_visible"] == "1" for r in rows) / len(rows)
    margin = min(2 * min(val(r[f"q_true_{j}"]) - limits[j][0], limits[j][1] - val(r[f"q_true_{j}"])) /
                 (limits[j][1] - limits[j][0]) for r in rows for j in joints)
    out["min_joint_limit_margin"] = min(1.0, margin)
    bounds = {}
    if scen["hand"]["enabled"]:
        bounds.update({j: scen["hand"]["max_velocity"] for j in scen["hand"]["joints"]})
    if scen["gaze"]["enabled"]:
        bounds.update({j: scen["gaze"]["max_velocity"] for j in ("head_1", "head_2")})
    out["peak_velocity_ratio"] = max((abs(val(r[f"qdot_cmd_{j}"])) / b for r in rows for j, b in bounds.items()), default=0.0)
    gaze = [math.hypot(val(r["gaze_px_x"]), val(r["gaze_px_y"])) for r in rows if r["gaze_px_x"] != ""]
    out["gaze_peak_error_px"] = max(gaze, default=0.0)
    out["gaze_final_error_px"] = gaze[-1] if gaze else 0.0
    out["jla_active_time_s"] = sum(t[i + 1] - t[i] for i in range(len(rows) - 1)
                                   if max(val(rows[i][f"jla_{j}"]) for j in joints) > 0)
    out["initial_belief_offset_m"] = val(rows[0]["belief_offset_t"])
    for k in ("hand", "object"):
        lost = [r[f"{k}_marker"] == "lost" for r in rows]
        starts = [i for i in range(len(lost)) if lost[i] and (i == 0 or not lost[i - 1])]
        out[f"marker_events.{k}.lost_count"] = len(starts)
        out[f"marker_events.{k}.lost_s"] = sum(t[i] - t[i - 1] for i in range(1, len(rows)) if lost[i - 1])
    return out


def get(m, key):
    for part in key.split("."):
        m = m[part]
    return m


def close(a, b):
    if a is None or b is None:
        return a is None and b is None
    if isinstance(a, list):
        return len(a) == len(b) and all(close(x, y) for x, y in zip(a, b))
    return abs(a - b) <= max(ABS_TOL, REL_TOL * max(abs(a), abs(b)))


def check(run_dir):
    with open(os.path.join(run_dir, "metrics.json")) as f:
        m = json.load(f)
    bad = []
    for k, v in recompute(run_dir).items():
        if not close(v, get(m, k)):
            bad.append(f"{run_dir}: {k}: metrics.json {get(m, k)}, recomputed from trace.csv {v}")
    if m["status"] == "converged" and m["time_to_converge_s"] is None:
        bad.append(f"{run_dir}: converged without a time to converge")
    return bad


def main(argv):
    if argv[:1] == ["--run"]:
        reemvs, scen_dir = argv[1], argv[2]
        aruco = [argv[i + 1] for i in range(3, len(argv) - 1) if argv[i] == "--aruco"]
        bad, n = [], 0
        with tempfile.TemporaryDirectory() as tmp:
            for f in sorted(os.listdir(scen_dir)):
                if not f.endswith(".yaml") or f == "reference.yaml":
                    continue
                name = f[:-5]
                for mode in ["ideal"] + (["aruco"] if name in aruco else []):
                    d = os.path.join(tmp, f"{name}-{mode}")
                    rc = subprocess.run([reemvs, "run", os.path.join(scen_dir, f), "--perception", mode, "--out", d,
                                         "--quiet", "--no-plots"], check=False).returncode
                    if rc not in (0, 1):  # converged or not: a result; anything else is not a run to check
                        bad.append(f"{name} ({mode}): reemvs run exited {rc}")
                        continue
                    bad += check(d)
                    n += 1
        if n == 0:
            bad.append(f"no scenario found in {scen_dir}")
        for b in bad:
            print(b)
        print(f"{n} runs: {'every metric recomputed from trace.csv agrees' if not bad else str(len(bad)) + ' disagreements'}")
        return 1 if bad else 0
    bad = [b for d in argv for b in check(d)]
    for b in bad:
        print(b)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
