#!/usr/bin/env python3
"""Run directories that do not lie, as a user meets them.

check_faults.py REEMVS SOURCE_DIR
- SIGINT and SIGTERM mid-run: exit 130 / 143; trace.csv was on disk during the
  run (streamed) and is complete after; metrics.json says interrupted; the
  video plays (ffprobe); no INCOMPLETE.
- A second run into the same --out: nothing of the first stays (a video run,
  then one without video, leaves no video.mp4).
- A non-empty --out that holds no run is refused (exit 2, untouched) unless --force.
- A full disk (REEMVS_OUTPUT_BYTE_LIMIT, the output layer's write-failure
  hook): whatever the limit, the directory is complete or marked INCOMPLETE,
  and the exit code says which (3: outputs incomplete); with --video too.
- Bad input through the CLI: exit 2 and no directory.
"""
import json
import os
import pathlib
import signal
import subprocess
import sys
import tempfile
import time

REEMVS, SRC = sys.argv[1], pathlib.Path(sys.argv[2])
PREGRASP = str(SRC / "scenarios" / "pregrasp.yaml")
PROMISED = ["scenario.resolved.yaml", "trace.csv", "metrics.json", "plots/hand_error.png"]


def fail(msg):
    sys.exit("FAIL: " + msg)


def run(*args, env=None):
    return subprocess.run([REEMVS, *args], capture_output=True, text=True, env=env)


def interrupted(tmp, sig, expect):
    out = tmp / f"sig{sig}"
    p = subprocess.Popen([REEMVS, "run", PREGRASP, "--video", "--out", str(out), "--quiet"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    part = out / "trace.csv.part"
    t0 = time.time()
    rows_seen = 0
    while time.time() - t0 < 60:  # a bound, not a speed assertion
        if part.exists():
            rows_seen = max(0, len(part.read_text().splitlines()) - 1)
            if rows_seen >= 30:  # more than a simulated second of cycles, flushed as it ran
                break
        time.sleep(0.1)
    if rows_seen < 30:
        p.kill()
        fail(f"trace.csv.part had {rows_seen} rows during the run")
    p.send_signal(sig)
    p.wait(timeout=120)
    if p.returncode != expect:
        fail(f"signal {sig}: exit {p.returncode}, expected {expect}: {p.stderr.read()}")
    m = json.loads((out / "metrics.json").read_text())
    if m["status"] != "interrupted":
        fail(f"metrics status {m['status']}")
    rows = (out / "trace.csv").read_text().splitlines()
    if len(rows) < rows_seen + 1 or (out / "trace.csv.part").exists() or (out / "INCOMPLETE").exists():
        fail(f"after signal {sig}: {len(rows)} trace rows, part {part.exists()}, INCOMPLETE {(out / 'INCOMPLETE').exists()}")
    probe = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
                            "stream=nb_read_frames", "-of", "csv=p=0", str(out / "video.mp4")], capture_output=True, text=True)
    if probe.returncode != 0 or int(probe.stdout.strip() or 0) < 10:
        fail(f"video after signal {sig} does not play: {probe.stdout} {probe.stderr}")
    return len(rows) - 1, int(probe.stdout.strip())


with tempfile.TemporaryDirectory() as t:
    tmp = pathlib.Path(t)
    for sig, code in ((signal.SIGINT, 130), (signal.SIGTERM, 143)):
        rows, frames = interrupted(tmp, sig, code)
        print(f"signal {int(sig)}: exit {code}, {rows} trace rows, video of {frames} frames, metrics interrupted")

    # A second run into the same directory leaves nothing of the first.
    d = tmp / "again"
    r1 = run("run", PREGRASP, "--perception", "ideal", "--duration", "1", "--video", "--out", str(d), "--quiet", "--no-plots")
    assert (d / "video.mp4").exists(), r1.stderr
    r2 = run("run", PREGRASP, "--perception", "ideal", "--duration", "1", "--out", str(d), "--quiet", "--no-plots")
    if (d / "video.mp4").exists() or (d / "video_first_frame.png").exists():
        fail("the first run's video stayed beside the second run's files")

    # A directory that is not a run's.
    mine = tmp / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("mine")
    r = run("run", PREGRASP, "--perception", "ideal", "--duration", "1", "--out", str(mine), "--quiet", "--no-plots")
    if r.returncode != 2 or not (mine / "notes.txt").exists() or (mine / "trace.csv").exists():
        fail(f"non-empty --out: exit {r.returncode}, {list(mine.iterdir())}")
    r = run("run", PREGRASP, "--perception", "ideal", "--duration", "1", "--out", str(mine), "--quiet", "--no-plots", "--force")
    if (mine / "notes.txt").exists() or not (mine / "metrics.json").exists():
        fail("--force did not clear and write")

    # A full disk at every stage: complete, or marked INCOMPLETE.
    outcomes = {}
    for limit, video in ((10, False), (2000, False), (20000, False), (200000, False), (2000000, False),
                         (20000000, False), (200000, True), (20000000, True)):
        d = tmp / f"full{limit}{'v' if video else ''}"
        env = dict(os.environ, REEMVS_OUTPUT_BYTE_LIMIT=str(limit))
        r = run("run", PREGRASP, "--perception", "ideal", "--duration", "2", "--out", str(d), "--quiet",
                *(["--video"] if video else []), env=env)
        complete = all((d / f).exists() and (d / f).stat().st_size > 0 for f in PROMISED)
        marked = (d / "INCOMPLETE").exists()
        if not complete and not marked:
            fail(f"byte limit {limit}: exit {r.returncode}, no INCOMPLETE and missing files: {sorted(p.name for p in d.rglob('*'))}")
        if marked and r.returncode != 3:  # exit 3: outputs incomplete (README, exit codes)
            fail(f"byte limit {limit}: INCOMPLETE but exit {r.returncode}, not 3")
        if not marked and r.returncode == 3:
            fail(f"byte limit {limit}: exit 3 but the directory is complete")
        outcomes[(limit, video)] = "complete" if complete and not marked else "INCOMPLETE"
    if "complete" not in outcomes.values() or "INCOMPLETE" not in outcomes.values():
        fail(f"the limits did not reach both outcomes: {outcomes}")
    print("full disk:", outcomes)

    # Bad input through the CLI: exit 2, nothing written.
    bad = {"dup.yaml": "hand: {lambda: 0.2}\nhand: {lambda: -5}\n", "doc.yaml": "name: a\n---\nname: b\n",
           "dotdot.yaml": "name: ..\n", "huge.yaml": "stop: {duration_s: 1e308}\n"}
    for name, text in bad.items():
        f = tmp / name
        f.write_text(text)
        d = tmp / ("out_" + name)
        r = run("run", str(f), "--out", str(d), "--quiet")
        if r.returncode != 2 or d.exists() or name not in r.stderr:
            fail(f"{name}: exit {r.returncode}, wrote {d.exists()}: {r.stderr}")
        if run("check", str(f)).returncode != 2:
            fail(f"check accepted {name}")
    for args in (["--duration", "nan"], ["--duration", "1e308"], ["--seed", "99999999999999999999"]):
        d = tmp / "out_args"
        r = run("run", PREGRASP, *args, "--out", str(d), "--quiet")
        if r.returncode != 2 or d.exists():
            fail(f"{args}: exit {r.returncode}: {r.stderr}")
    print("interrupts, reruns, foreign directories, full disks and bad input: no directory lies")
