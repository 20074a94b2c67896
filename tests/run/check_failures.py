#!/usr/bin/env python3
"""Failures a user can see: each failed draw's cause, as the simulator knows it.

check_failures.py REEMVS SOURCE_DIR

A campaign whose draws fail in known ways (tests/run/failure_causes.yaml:
hide_marker events on the hand or the object, a neck turned away with the
gaze task off) is swept and reported: summary.json lists every draw and every
failure with its cause, failures.csv has one row per failed draw, the causes
are grouped with their counts, each failed draw's plots are drawn, and with
--video-failures each is run again with video and gives the same trace.  A
run in which the hand covers the can's lid (occlusion_by_hand without object
memory) names the palm as the occluder; one that times out with the neck at
its limit guard says so."""
import csv
import json
import os
import subprocess
import sys
import tempfile

REEMVS, SRC = sys.argv[1], sys.argv[2]
# Per draw of failure_causes.yaml (events x head_1, the grid's order): the cause
# report must name.  Draws 0000 and 0001: no event, the hand leaves the image
# (gaze off) or never enters it (neck turned away); 0002 / 0004: the event hides
# the hand / the object while it is in view; 0003 / 0005: the neck turned away,
# the marker outside the image whatever the event.
EXPECTED = {"0000": "hand_lost:outside_image", "0001": "hand_lost:outside_image",
            "0002": "hand_lost:hidden_by_event", "0003": "hand_lost:outside_image",
            "0004": "object_lost:hidden_by_event", "0005": "hand_lost:outside_image"}


def run(*args):
    return subprocess.run([REEMVS, *args], capture_output=True, text=True)


with tempfile.TemporaryDirectory() as tmp:
    camp = os.path.join(tmp, "c")
    r = run("sweep", os.path.join(SRC, "tests/run/failure_causes.yaml"), "--out", camp, "--quiet", "-j", "2")
    assert r.returncode == 0, r.stderr
    r = run("report", camp, "--video-failures")
    assert r.returncode == 0, r.stderr
    assert "differs" not in r.stderr and "failed" not in r.stderr, f"report's notes: {r.stderr}"
    with open(os.path.join(camp, "summary.json")) as f:
        s = json.load(f)
    causes = {f["id"]: f["cause"] for f in s["failures"]}
    assert causes == EXPECTED, f"causes {causes}, expected {EXPECTED}"
    assert [d["id"] for d in s["draws"]] == sorted(EXPECTED), s["draws"]
    assert all(d["cause"] == EXPECTED[d["id"]] for d in s["draws"])
    grouped = {g["cause"]: (g["count"], g["ids"]) for g in s["failures_by_cause"]}
    assert grouped == {"hand_lost:outside_image": (4, ["0000", "0001", "0003", "0005"]),
                       "hand_lost:hidden_by_event": (1, ["0002"]),
                       "object_lost:hidden_by_event": (1, ["0004"])}, grouped
    counts = [g["count"] for g in s["failures_by_cause"]]
    assert counts == sorted(counts, reverse=True), "causes not listed most first"
    for f in s["failures"]:
        assert f["marker"] in ("hand", "object") and f["lost_for_s"] > 0 and f["detail"], f
    hidden = next(f for f in s["failures"] if f["id"] == "0004")
    assert abs(hidden["lost_at_s"] - 2.0) < 0.05, hidden  # hidden from 1 s, then the 1 s hold
    with open(os.path.join(camp, "failures.csv")) as f:
        rows = list(csv.DictReader(f))
    assert {row["id"]: row["cause"] for row in rows} == EXPECTED, rows
    assert all(row["detail"] for row in rows)
    for i in EXPECTED:
        for p in ("hand_error.png", "gaze_error.png", "joints.png"):
            path = os.path.join(camp, "failed", i, "plots", p)
            assert os.path.getsize(path) > 0, f"no {path}"
        video = os.path.join(camp, "failed", i, "video")
        assert os.path.getsize(os.path.join(video, "video.mp4")) > 0, f"draw {i}: no video"
        with open(os.path.join(video, "trace.csv"), "rb") as a, \
             open(os.path.join(camp, "runs", i, "out", "trace.csv"), "rb") as b:
            assert a.read() == b.read(), f"draw {i}: the rerun with video has another trace"
    print(f"{len(EXPECTED)} failed draws, each with its cause, plots and a rerun with video")

    # The hand covers the lid: occluded, by the palm.
    out = os.path.join(tmp, "occ")
    r = run("run", os.path.join(SRC, "scenarios/occlusion_by_hand.yaml"), "--out", out, "--no-plots", "--perception",
            "ideal", "--duration", "8", "--set", "robust.object_memory=false", "--set", "robust.acquisition=false")
    assert r.returncode == 1, r.stderr
    with open(os.path.join(out, "metrics.json")) as f:
        m = json.load(f)
    fail = m["failure"]
    assert fail["cause"] == "object_lost:occluded" and fail["sight"]["occluder"] == "hand_right_palm_link", fail
    assert m["marker_events"]["object"]["first_lost_cause"]["occluder"] == "hand_right_palm_link"
    assert "why: object marker lost" in r.stdout and "occluded by hand_right_palm_link" in r.stdout, r.stdout
    print("the hand over the lid: object_lost:occluded by hand_right_palm_link, said on the last lines")

    # A run that times out with head_2 held by the limit guard says so.
    out = os.path.join(tmp, "guard")
    r = run("run", os.path.join(SRC, "scenarios/hand_only_joint_limit.yaml"), "--out", out, "--no-plots", "--perception",
            "ideal", "--duration", "8")
    assert r.returncode == 1, r.stderr
    with open(os.path.join(out, "metrics.json")) as f:
        fail = json.load(f)["failure"]
    assert fail["cause"] == "not_converged:limit_guard" and fail["joints_at_guard_at_end"] == ["head_2"], fail
    assert "at the limit guard: head_2" in fail["detail"], fail
    print("a time-out at the neck's guard: not_converged:limit_guard, head_2")
