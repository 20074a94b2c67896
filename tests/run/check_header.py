#!/usr/bin/python3
"""`reemvs run` says what it runs and how it ended (ctest cli.run_header):
the header names the scenario, the model, the perception, the controller's
behaviour (the robust default, the paper's, or which switches differ) and
the camera effects on; the last lines give the time to converge and each
marker's losses.
  check_header.py REEMVS_BINARY SOURCE_DIR
"""
import os
import subprocess
import sys
import tempfile

REEMVS, SRC = sys.argv[1], sys.argv[2]
REFERENCE = os.path.join(SRC, "scenarios", "reference.yaml")  # every key at its default
PREGRASP = os.path.join(SRC, "scenarios", "pregrasp.yaml")    # the paper's scenario: some switches off


def run(*args, scenario=REFERENCE):
    with tempfile.TemporaryDirectory() as tmp:
        p = subprocess.run([REEMVS, "run", scenario, "--out", os.path.join(tmp, "r"), "--no-plots", *args],
                           capture_output=True, text=True)
        assert p.returncode in (0, 1), p.stderr
        return p.stdout


out = run("--perception", "ideal", "--duration", "1")
assert "reemvs run: scenario reference (" in out and "scene_pregrasp.xml" in out, out
assert "perception ideal, detector none (ideal perception); controller built-in, robust (the defaults" in out, out
assert "camera effects: none (an ideal pinhole); seed 1, 1 s at most" in out, out
# pregrasp.yaml is not the defaults: the header says which switches it turns off.
assert "controller built-in, robust with limit guard on, object memory off, hand memory off, acquisition off" in \
    run("--perception", "ideal", "--duration", "1", scenario=PREGRASP)
paper = ["--set", "robust.limit_guard=false", "--set", "robust.object_memory=false", "--set", "robust.hand_memory=false",
         "--set", "robust.acquisition=false"]
assert "controller built-in, the paper's (2013: every robust switch off)" in run("--perception", "ideal", "--duration", "1", *paper)
mixed = run("--perception", "ideal", "--duration", "1", "--set", "robust.hand_memory=false", "--set", "camera.latency_s=0.04",
            "--set", "camera.noise.read_std_dn=2")
assert "robust with limit guard on, object memory on, hand memory off, acquisition on" in mixed, mixed
assert "camera effects: sensor noise, latency 40 ms" in mixed, mixed
# The paper's controller with the object hidden for 0.6 s: one loss of the object, its time and length.
hidden = run("--perception", "ideal", "--duration", "3", *paper, "--set", "perception.hold_time_s=0.1",
             "--set", "events=[{type: hide_marker, marker: object, start_s: 1.0, end_s: 1.6}]")
assert "object marker lost 1 time (first at 1.08 s, 0.52 s in all)" in hidden, hidden  # hold 0.1 s: lost from the 3rd image
assert "hand marker" not in hidden, hidden
converged = run("--perception", "ideal")
assert "status converged at " in converged and "no marker lost" in converged, converged
print("run header and last line: scenario, model, perception, behaviour, effects; converged time, marker losses")
