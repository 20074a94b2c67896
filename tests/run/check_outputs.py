#!/usr/bin/python3
"""What a run leaves behind, checked from the outside.

Runs `reemvs run` on a short pregrasp (ideal perception, with video and plots),
then checks the files as a user's script would read them: the trace.csv header
and rows, the metrics.json keys and types, that the metrics agree with the
trace (recomputed here independently), the video through ffprobe (codec,
size, frame count), the first/last frame PNGs and the plots.

usage: check_outputs.py REEMVS_BINARY SOURCE_DIR
"""
import csv
import json
import math
import os
import subprocess
import sys
import tempfile

JOINTS = ["torso_1", "torso_2", "head_1", "head_2"] + [f"arm_right_{i}" for i in range(1, 8)] + \
         [f"arm_left_{i}" for i in range(1, 8)]
REQUIRED_METRICS = {
    "status": str, "time_to_converge_s": (float, type(None)), "final_vision_error_t_m": float,
    "final_vision_error_r_rad": float, "final_true_error_t_m": float, "final_true_error_r_rad": float,
    "gaze_final_error_px": float, "gaze_peak_error_px": float, "markers_visible_fraction": float,
    "min_joint_limit_margin": float, "min_joint_limit_margin_joint": str, "jla_active_time_s": float,
    "peak_velocity_ratio": float, "decay_rate_norm": float, "norm_rise_fraction": float,
    "wall_time_s": float, "sim_time_s": float, "real_time_factor": float, "stage_time_s": dict,
}
STAGES = ["physics", "motors", "render", "readback", "detection", "control", "recording", "video",
          "video_external", "video_encode"]
# Values recomputed from the trace agree with metrics.json to the trace's
# printed precision (the CSV carries about 9 significant digits).
REL_TOL = 1e-6
DURATION_S = 2.0
HEAD_W, HEAD_H, EXT_W, EXT_H = 656, 492, 640, 480

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def close(a, b):
    return abs(a - b) <= REL_TOL * max(1.0, abs(a), abs(b))


def main():
    binary, source = sys.argv[1], sys.argv[2]
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "run")
        cmd = [binary, "run", os.path.join(source, "scenarios", "pregrasp.yaml"), "--out", out, "--video",
               "--perception", "ideal", "--duration", str(DURATION_S), "--quiet"]
        rc = subprocess.run(cmd).returncode
        check(rc == 1, f"a 2 s run does not converge: exit code 1 expected, got {rc}")
        check(not os.path.exists(os.path.join(out, "INCOMPLETE")), "INCOMPLETE marker left after a finished run")
        for f in os.listdir(out):
            check(not f.endswith(".part"), f"half-written file left: {f}")

        # --- trace.csv
        with open(os.path.join(out, "trace.csv")) as f:
            rows = list(csv.DictReader(f))
        header = list(rows[0].keys()) if rows else []
        expected = ["time"] + [f"e_{i}" for i in range(6)] + ["e_norm", "gaze_x", "gaze_y", "gaze_px_x", "gaze_px_y"]
        for j in JOINTS:
            expected += [f"q_true_{j}", f"q_meas_{j}", f"qdot_cmd_{j}"]
        expected += ["blend"] + [f"jla_{j}" for j in JOINTS]
        expected += ["hand_scale", "gaze_scale", "hand_marker", "object_marker", "true_err_t", "true_err_r",
                     "belief_offset_t", "hand_margin_px", "object_margin_px", "both_visible"]
        check(header == expected, f"trace.csv header differs: {sorted(set(header) ^ set(expected))}")
        frames_expected = int(round(DURATION_S * 25)) + 1
        check(len(rows) == frames_expected, f"{len(rows)} trace rows, expected one per image: {frames_expected}")
        times = [float(r["time"]) for r in rows]
        check(all(b > a for a, b in zip(times, times[1:])), "trace time not increasing")
        for r in rows:
            check(r["hand_marker"] in ("fresh", "held", "lost") and r["object_marker"] in ("fresh", "held", "lost"),
                  f"bad marker status at t={r['time']}")
            # A cycle without a hand error leaves e_* and e_norm all empty (not measured), never 0.
            empty = [r[f"e_{i}"] == "" for i in range(6)] + [r["e_norm"] == ""]
            check(all(empty) or not any(empty), f"e_* partly empty at t={r['time']}")
            if not any(empty):
                norm = math.sqrt(sum(float(r[f"e_{i}"]) ** 2 for i in range(6)))
                check(abs(norm - float(r["e_norm"])) <= 1e-6 * max(1, norm), f"e_norm inconsistent at t={r['time']}")
            for k in ("hand", "object"):  # a margin only for a marker detected in the last image
                if r[f"{k}_marker"] in ("fresh", "lost"):
                    check((r[f"{k}_margin_px"] == "") == (r[f"{k}_marker"] == "lost"),
                          f"{k}_margin_px empty iff the marker was not detected, at t={r['time']}")

        # --- metrics.json
        with open(os.path.join(out, "metrics.json")) as f:
            m = json.load(f)
        for k, t in REQUIRED_METRICS.items():
            check(k in m, f"metrics.json lacks {k}")
            if k in m:
                ok = isinstance(m[k], t) or (t is float and isinstance(m[k], int))
                check(ok, f"metrics.json {k} has type {type(m[k]).__name__}")
        check(m.get("status") in ("converged", "converged_remembered", "timeout", "lost", "fault"), f"status {m.get('status')}")
        check(set(STAGES) <= set(m.get("stage_time_s", {})), "stage_time_s lacks a stage")

        # --- metrics agree with the trace
        bound = m["velocity_bound_rad_s"]
        hand = set(["torso_1", "torso_2"] + [f"arm_right_{i}" for i in range(1, 8)])
        neck = {"head_1", "head_2"}
        peak = max(abs(float(r[f"qdot_cmd_{j}"])) / bound for r in rows for j in hand | neck)
        check(close(peak, m["peak_velocity_ratio"]), f"peak_velocity_ratio {m['peak_velocity_ratio']} vs trace {peak}")
        check(m["peak_velocity_ratio"] <= 1.0 + 1e-9, "peak velocity ratio above 1")
        for j in set(JOINTS) - hand - neck:  # joints no controller owns are commanded zero
            check(all(float(r[f"qdot_cmd_{j}"]) == 0.0 for r in rows), f"{j} commanded without an owner")
        visible = sum(int(r["both_visible"]) for r in rows) / len(rows)
        check(close(visible, m["markers_visible_fraction"]), "markers_visible_fraction disagrees with the trace")
        jla = sum(float(b["time"]) - float(a["time"]) for a, b in zip(rows, rows[1:])
                  if max(float(a[f"jla_{j}"]) for j in JOINTS) > 0)
        check(abs(jla - m["jla_active_time_s"]) <= 1e-6, f"jla_active_time_s {m['jla_active_time_s']} vs trace {jla}")
        limits = m["joint_limits"]
        margin = min(2 * min(float(r[f"q_true_{j}"]) - limits[j][0], limits[j][1] - float(r[f"q_true_{j}"])) /
                     (limits[j][1] - limits[j][0]) for r in rows for j in JOINTS)
        check(abs(margin - m["min_joint_limit_margin"]) <= 1e-6, "min_joint_limit_margin disagrees with the trace")
        gaze_peak = max((math.hypot(float(r["gaze_px_x"]), float(r["gaze_px_y"])) for r in rows if r["gaze_px_x"] != ""),
                        default=0.0)
        check(close(gaze_peak, m["gaze_peak_error_px"]), "gaze_peak_error_px disagrees with the trace")
        check(close(float(rows[-1]["true_err_t"]), m["final_true_error_t_m"]), "final_true_error_t_m disagrees")
        check(close(m["sim_time_s"] / m["wall_time_s"], m["real_time_factor"]), "real_time_factor != sim/wall")

        # --- video through ffprobe
        probe = subprocess.run(
            ["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
             "stream=codec_name,width,height,nb_read_frames", "-of", "json", os.path.join(out, "video.mp4")],
            capture_output=True, text=True)
        check(probe.returncode == 0, f"ffprobe failed: {probe.stderr.strip()}")
        if probe.returncode == 0:
            st = json.loads(probe.stdout)["streams"][0]
            check(st["codec_name"] == "h264", f"codec {st['codec_name']}")
            check(st["width"] == HEAD_W + EXT_W and st["height"] == max(HEAD_H, EXT_H),
                  f"video size {st['width']}x{st['height']}")
            check(int(st["nb_read_frames"]) == m["frames"], f"{st['nb_read_frames']} video frames, {m['frames']} images")
        for png in ("video_first_frame.png", "video_last_frame.png"):
            check(os.path.getsize(os.path.join(out, png)) > 1000, f"{png} missing or empty")

        # --- plots
        for png in ("hand_error.png", "gaze_error.png", "joints.png", "velocities.png"):
            p = os.path.join(out, "plots", png)
            check(os.path.exists(p) and os.path.getsize(p) > 10000, f"plots/{png} missing or empty")

    print("outputs check:", "OK" if not failures else f"{len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
