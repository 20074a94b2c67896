#!/usr/bin/env python3
"""reemvs compare: runs and campaigns side by side.

check_compare.py REEMVS SOURCE_DIR

Two runs of pregrasp (ideal perception, 3 s) with different hand gains: the
table holds both, with the difference from the first; comparison.json has the
same numbers as each run's metrics.json; the overlays are drawn.  Comparing
again into the same directory replaces the earlier comparison; a directory
that is not a comparison, or an input that is not a run, is refused (exit 2)
and nothing of the user's is touched.  Two sweeps of one campaign: success
rates, per-draw agreement, success per factor overlaid; and report --against
on the same two, whose agreement.json must match their summaries' outcomes."""
import json
import os
import subprocess
import sys
import tempfile

REEMVS, SRC = sys.argv[1], sys.argv[2]


def reemvs(*args):
    return subprocess.run([REEMVS, *args], capture_output=True, text=True)


with tempfile.TemporaryDirectory() as tmp:
    scen = os.path.join(SRC, "scenarios/pregrasp.yaml")
    a, b = os.path.join(tmp, "a"), os.path.join(tmp, "b")
    for out, gain in ((a, "0.2"), (b, "0.4")):
        r = reemvs("run", scen, "--out", out, "--perception", "ideal", "--duration", "3", "--quiet", "--no-plots",
                   "--set", f"hand.lambda={gain}")
        assert r.returncode == 1, r.stderr  # 3 s: not converged
    cmp_dir = os.path.join(tmp, "cmp")
    r = reemvs("compare", a, b, "--out", cmp_dir)
    assert r.returncode == 0, r.stderr
    assert "A: " + a in r.stdout and "B: " + b in r.stdout and "(in brackets: the difference from A)" in r.stdout, r.stdout
    with open(os.path.join(cmp_dir, "comparison.json")) as f:
        c = json.load(f)
    metrics = []
    for d in (a, b):
        with open(os.path.join(d, "metrics.json")) as f:
            metrics.append(json.load(f))
    row = next(x for x in c["metrics"] if x["metric"] == "final_true_error_t_m")
    assert row["values"] == [m["final_true_error_t_m"] for m in metrics], row
    assert abs(row["minus_first"][1] - (metrics[1]["final_true_error_t_m"] - metrics[0]["final_true_error_t_m"])) < 1e-12
    assert metrics[1]["final_true_error_t_m"] < metrics[0]["final_true_error_t_m"], "the larger gain got no closer"
    for p in ("hand_error.png", "gaze_error.png", "joints.png"):
        assert os.path.getsize(os.path.join(cmp_dir, "plots", p)) > 0, p
    r = reemvs("compare", b, a, "--out", cmp_dir, "--no-plots")  # an earlier comparison: replaced
    assert r.returncode == 0 and not os.path.exists(os.path.join(cmp_dir, "plots")), r.stderr
    foreign = os.path.join(tmp, "mine")
    os.makedirs(foreign)
    with open(os.path.join(foreign, "notes.txt"), "w") as f:
        f.write("keep me")
    r = reemvs("compare", a, b, "--out", foreign)
    assert r.returncode == 2 and "refusing" in r.stderr, (r.returncode, r.stderr)
    assert os.listdir(foreign) == ["notes.txt"]
    r = reemvs("compare", a, foreign, "--out", os.path.join(tmp, "cmp2"))
    assert r.returncode == 2 and foreign in r.stderr and not os.path.exists(os.path.join(tmp, "cmp2")), r.stderr
    print("runs: the table, comparison.json and the overlays; a foreign --out and a foreign input refused")

    camps = [os.path.join(tmp, "c1"), os.path.join(tmp, "c2")]
    for d, duration in zip(camps, ("6", "4")):
        for args in (["sweep", os.path.join(SRC, "tests/run/failure_causes.yaml"), "--out", d, "--quiet", "-j", "2",
                      "--set", f"stop.duration_s={duration}"], ["report", d, "--no-plots"]):
            r = reemvs(*args)
            assert r.returncode == 0, r.stderr
    # report --against: the outcome per draw, against the same draws run another way.
    r = reemvs("report", camps[0], "--no-plots", "--against", camps[1])
    assert r.returncode == 0 and "against " + camps[1] in r.stdout, r.stderr
    with open(os.path.join(camps[0], "agreement.json")) as f:
        agreement = json.load(f)
    outcomes = []
    for d in camps:
        with open(os.path.join(d, "summary.json")) as f:
            outcomes.append({x["id"]: x["outcome"] for x in json.load(f)["draws"]})
    agree = sum(outcomes[0][i] == outcomes[1][i] for i in outcomes[0])
    assert agreement["draws_in_both"] == 6 and agreement["outcome_agrees"] == agree, (agreement, outcomes)
    assert [(x["id"], x["a"], x["b"]) for x in agreement["per_draw"]] == \
        [(i, outcomes[0][i], outcomes[1][i]) for i in sorted(outcomes[0])], agreement["per_draw"]
    for d in camps:  # compare needs no report of its own: none is left to read
        os.remove(os.path.join(d, "summary.json"))
    r = reemvs("compare", *camps, "--out", os.path.join(tmp, "cc"))
    assert r.returncode == 0, r.stderr
    assert "success 0 / 6" in r.stdout and "outcome class agrees in" in r.stdout, r.stdout
    assert os.path.getsize(os.path.join(tmp, "cc", "plots", "per_factor.png")) > 0
    r = reemvs("compare", a, camps[0], "--out", os.path.join(tmp, "mixed"))
    assert r.returncode == 2 and "cannot be compared together" in r.stderr, r.stderr
    print("campaigns: success rates, per-draw agreement, per-factor overlay; runs and campaigns not mixed")
