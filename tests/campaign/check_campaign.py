#!/usr/bin/env python3
"""The campaign engines and their failure handling, as a user runs them.

check_campaign.py REEMVS SOURCE_DIR engines|faults

engines: one 12-run campaign (ideal perception, 3 s each) run three ways: the
  local pool with 2 jobs, GNU parallel over jobs.txt, and a single-node Slurm
  (tools/slurm_local.sh) over slurm_array.sh.  The three summary.csv are
  identical and every run's trace.csv is byte-identical across the three.
faults: a run that crashes and a run past its wall-time limit are classified
  crash and hung while the rest complete; a rerun resumes without repeating a
  finished run; report on a directory with half the runs missing says so and
  summarises the rest; a malformed campaign exits 2 and writes nothing.
"""
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import time

REEMVS, SRC, WHAT = sys.argv[1], pathlib.Path(sys.argv[2]), sys.argv[3]
RUNS = 12
# Slurm's builtin scheduler starts jobs every few seconds on this machine (12
# runs took 15 s); this bounds the wait, it is not a speed assertion.
SLURM_WAIT_S = 300

CAMPAIGN = f"""name: engines
base: {SRC}/scenarios/pregrasp.yaml
seed: 21
draws: 6
run_timeout_s: RUN_TIMEOUT
set:
  stop.duration_s: 3
  perception.mode: ideal
factors:
  can_on_table: {{x: {{uniform: [0.36, 0.40]}}, y: {{uniform: [-0.07, -0.03]}}}}
  goal_turn_deg: {{uniform: [-10, 10]}}
  hand.projector: {{grid: [classical, large]}}
  encoders.noise_std: {{uniform: [0, 0.0005]}}
"""


def run(*args, env=None, check=True):
    r = subprocess.run(list(args), capture_output=True, text=True, env=env)
    if check and r.returncode != 0:
        sys.exit(f"FAIL: {' '.join(args)} -> {r.returncode}\n{r.stdout}\n{r.stderr}")
    return r


def write_campaign(d, timeout=600):
    p = d / "engines.yaml"
    p.write_text(CAMPAIGN.replace("RUN_TIMEOUT", str(timeout)))
    return p


def report(d):
    r = run(REEMVS, "report", str(d), "--no-plots")
    return r.stdout, json.loads((d / "summary.json").read_text())


def traces(d):
    return {p.parent.parent.name: p.read_bytes() for p in sorted((d / "runs").glob("*/out/trace.csv"))}


def engines(tmp):
    c = write_campaign(tmp)
    local, par, slurm = tmp / "local", tmp / "parallel", tmp / "slurm"
    run(REEMVS, "sweep", str(c), "--out", str(local), "--jobs", "2", "--quiet")
    run(REEMVS, "sweep", str(c), "--out", str(par), "--emit-jobs", "--quiet")
    with open(par / "jobs.txt") as jobs:
        r = subprocess.run(["parallel", "--will-cite", "--joblog", str(par / "joblog"), "-j", "2"], stdin=jobs,
                           capture_output=True, text=True)
    # parallel's exit status counts failed jobs: a run that did not converge exits 1; only crashes matter here.
    lines = (par / "joblog").read_text().splitlines()[1:]
    assert len(lines) == RUNS, lines
    assert all(int(l.split("\t")[6]) <= 1 and int(l.split("\t")[7]) == 0 for l in lines), lines

    sdir = tmp / "slurmd"
    start = run("bash", str(SRC / "tools" / "slurm_local.sh"), "start", str(sdir))
    env = dict(os.environ, SLURM_CONF=str(sdir / "slurm.conf"))
    try:
        run(REEMVS, "sweep", str(c), "--out", str(slurm), "--emit-jobs", "--quiet")
        sub = run("sbatch", "--parsable", str(slurm / "slurm_array.sh"), env=env)
        job = sub.stdout.strip().split(";")[0]
        t0 = time.time()
        while time.time() - t0 < SLURM_WAIT_S:
            q = run("squeue", "-h", "-j", job, env=env, check=False)
            if q.returncode == 0 and not q.stdout.strip():
                break
            time.sleep(0.5)
        else:
            sys.exit(f"FAIL: Slurm job {job} still queued after {SLURM_WAIT_S} s")
    finally:
        run("bash", str(SRC / "tools" / "slurm_local.sh"), "stop", str(sdir), check=False)

    outs = {}
    for name, d in (("local", local), ("parallel", par), ("slurm", slurm)):
        text, summary = report(d)
        assert summary["finished"] == RUNS, (name, text)
        assert summary["by_outcome"]["crash"] == 0, (name, text)
        outs[name] = ((d / "summary.csv").read_bytes(), traces(d))
    base_csv, base_traces = outs["local"]
    assert len(base_traces) == RUNS
    for name, (csv, tr) in outs.items():
        assert csv == base_csv, f"summary.csv of {name} differs from the local pool's"
        assert tr == base_traces, f"a trace.csv of {name} differs from the local pool's"
    print(f"engines: {RUNS} runs, local pool / GNU parallel / Slurm: identical summary.csv and traces")


def faults(tmp):
    c = write_campaign(tmp, timeout=4)
    d = tmp / "faults"
    env = dict(os.environ, REEMVS_SWEEP_FAULT="crash=0002,hang=0007")
    run(REEMVS, "sweep", str(c), "--out", str(d), "--jobs", "2", "--quiet", env=env)
    text, s = report(d)
    assert s["by_outcome"]["crash"] == 1 and s["by_outcome"]["hung"] == 1, text
    assert s["finished"] == RUNS and s["missing"] == 0, text
    assert json.loads((d / "runs" / "0002" / "outcome.json").read_text())["status"] == "crash"
    assert json.loads((d / "runs" / "0007" / "outcome.json").read_text())["status"] == "hung"
    stamps = {p: p.stat().st_mtime_ns for p in (d / "runs").glob("*/out/trace.csv")}
    assert len(stamps) == RUNS - 2
    # Resume: nothing finished is run again.
    r = run(REEMVS, "sweep", str(c), "--out", str(d), "--jobs", "2")
    assert "0 run now" in r.stdout and f"{RUNS} already done" in r.stdout, r.stdout
    assert stamps == {p: p.stat().st_mtime_ns for p in (d / "runs").glob("*/out/trace.csv")}
    # A run killed mid-way (its INCOMPLETE left behind), or one a signal cut
    # short (metrics status interrupted: the sweep was stopped), is run again.
    (d / "runs" / "0003" / "out" / "INCOMPLETE").write_text("")
    m = d / "runs" / "0005" / "out" / "metrics.json"
    m.write_text(m.read_text().replace('"status": "converged"', '"status": "interrupted"')
                 .replace('"status": "timeout"', '"status": "interrupted"').replace('"status": "lost"', '"status": "interrupted"'))
    assert '"status": "interrupted"' in m.read_text()
    r = run(REEMVS, "sweep", str(c), "--out", str(d), "--jobs", "2")
    assert "2 run now" in r.stdout, r.stdout
    # Half the runs missing: a partial summary that says so.
    for i in range(0, RUNS, 2):
        shutil.rmtree(d / "runs" / f"{i:04d}" / "out", ignore_errors=True)
        (d / "runs" / f"{i:04d}" / "outcome.json").unlink(missing_ok=True)
    text, s = report(d)
    assert s["missing"] == RUNS // 2 and s["finished"] == RUNS // 2, text
    assert f"{RUNS // 2} missing" in text, text
    full = (d / "summary.csv").read_text().splitlines()
    assert sum(1 for l in full[1:] if ",missing," in l) == RUNS // 2
    # A malformed campaign: exit 2, file:line and key named, nothing written.
    bad = tmp / "bad.yaml"
    bad.write_text(f"base: {SRC}/scenarios/pregrasp.yaml\ndraws: 2\nfactors:\n  hand.lamda: {{uniform: [0.1, 0.2]}}\n")
    r = run(REEMVS, "sweep", str(bad), "--out", str(tmp / "bad_out"), check=False)
    assert r.returncode == 2 and "bad.yaml:4" in r.stderr and "factors.hand.lamda" in r.stderr, r.stderr
    assert not (tmp / "bad_out").exists()
    print("faults: crash and hung classified, resume repeats nothing finished, partial report, bad campaign exit 2")


with tempfile.TemporaryDirectory() as t:
    {"engines": engines, "faults": faults}[WHAT](pathlib.Path(t))
