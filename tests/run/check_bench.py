#!/usr/bin/env python3
"""reemvs bench writes the figures the README names, finite and
consistent with each other.  Asserts nothing about speed: a slow machine passes."""
import json
import math
import subprocess
import sys
import tempfile
import pathlib

REQUIRED = ["rtf_aruco", "rtf_aruco_video", "rtf_ideal", "rtf_physics_only", "overhead_ratio",
            "irreducible_ratio", "ideal_over_physics", "video_over_aruco", "rtf_aruco_pipelined",
            "rtf_aruco_whole_frames", "aruco_over_whole_frames", "aruco_over_physics", "rtf_aruco_searched",
            "aruco_over_searched"]
STAGES = ["physics", "motors", "render", "readback", "detection", "control", "recording", "video"]
REPEAT = 2


def main():
    exe, src = sys.argv[1], pathlib.Path(sys.argv[2])
    with tempfile.TemporaryDirectory() as d:
        out = pathlib.Path(d) / "bench.json"
        p = subprocess.run([exe, "bench", str(src / "scenarios/pregrasp.yaml"), "--duration", "0.4",
                            "--repeat", str(REPEAT), "--json", str(out)], capture_output=True, text=True)
        assert p.returncode == 0, p.stderr
        b = json.loads(out.read_text())
    assert b["repeat"] == REPEAT and len(b["rounds"]) == REPEAT, b.get("rounds")
    for k in REQUIRED:
        v = b[k]
        assert math.isfinite(v) and v > 0, (k, v)
        lo, hi = b["range"][k]
        assert lo <= v <= hi, (k, lo, v, hi)  # a median lies within its range
        assert sorted(r[k] for r in b["rounds"]) == sorted([lo, hi]), k  # two rounds: the range is theirs
    for s in STAGES:
        assert b["stage_time_s"][s] >= 0, s
    # The loop cannot take less wall time than its stages' sum.
    assert b["overhead_ratio"] >= 1.0 - 1e-9, b["overhead_ratio"]
    assert b["irreducible_ratio"] >= b["overhead_ratio"] - 1e-9
    assert b["per_call_ms"]["render"] > 0 and b["per_call_ms"]["detection_and_pose"] > 0
    assert b["per_call_ms"]["render_whole_frames"] > 0 and b["per_call_ms"]["readback_whole_frames"] > 0
    assert b["per_call_ms"]["detection_and_pose_searched"] > 0
    # The ratios are those of their figures, round by round.
    for r in b["rounds"]:
        assert math.isclose(r["aruco_over_whole_frames"], r["rtf_aruco"] / r["rtf_aruco_whole_frames"], rel_tol=1e-9)
        assert math.isclose(r["aruco_over_physics"], r["rtf_aruco"] / r["rtf_physics_only"], rel_tol=1e-9)
        assert math.isclose(r["aruco_over_searched"], r["rtf_aruco"] / r["rtf_aruco_searched"], rel_tol=1e-9)
    assert p.stdout.startswith("reemvs bench: pregrasp"), p.stdout[:80]
    print("bench json ok")


if __name__ == "__main__":
    main()
