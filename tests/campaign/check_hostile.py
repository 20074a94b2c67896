#!/usr/bin/env python3
"""Hostile and unlucky use of run, report and sweep: no shell, no data loss,
sweeps that survive their own faults, campaign files refused as scenarios are.

check_hostile.py REEMVS SOURCE_DIR
- A path holding ', ;, $(...) and a newline as run --out and as a campaign
  directory for sweep and report: nothing is executed (no file appears beside
  it) and the plots are written into that very path.
- Foreign files: a campaign directory with a user's file in a run directory
  (--emit-jobs, and --force too, keep it); a directory holding a stray
  INCOMPLETE beside a user's file is refused by run (exit 2, untouched).
- Sweeps: a second sweep into a directory in use is refused (exit 2); SIGTERM
  to a sweep stops its workers and exits 143, SIGKILL kills them with it, and
  resume completes exactly the runs cut short; a worker sent SIGTERM while
  the sweep lives is 'interrupted', not 'crash', and redone; a deleted
  trace.csv or a truncated or [] metrics.json is redone on resume; report
  names every unfinished run, survives a symlink-loop run directory, and
  refuses a campaign.json whose success criteria are gone (exit 2).
- Campaign files: non-UTF-8, names with a space or a newline or 300 long, a
  second document, a symlink-loop base, /dev/zero, a FIFO, draws 1e6, a grid
  past the cap, a factor on name: exit 2 with file:line, nothing written.
- A FIFO as model: exit 2, no hang; a dangling symlink as --out: exit 2.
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
# Bounds on waits, not speed assertions: a run of this campaign takes 1-3 s here.
WAIT_S = 120


def fail(msg):
    sys.exit("FAIL: " + msg)


def run(*args, timeout=300):
    return subprocess.run([REEMVS, *map(str, args)], capture_output=True, text=True, timeout=timeout)


def campaign(tmp, name, draws, duration, extra=""):
    p = tmp / f"{name}.yaml"
    p.write_text(f"name: {name}\nbase: {PREGRASP}\nseed: 5\ndraws: {draws}\nset:\n  stop.duration_s: {duration}\n"
                 f"  perception.mode: ideal\n  stop.converged_hold_s: 1000\nfactors:\n  goal_turn_deg: {{uniform: [-5, 5]}}\n{extra}")
    return p


def workers_of(out):
    """PIDs of processes whose command line names the campaign directory `out` (the sweep and its workers)."""
    r = subprocess.run(["pgrep", "-f", "--", f"--out {out}"], capture_output=True, text=True)
    return [int(x) for x in r.stdout.split()]


def wait_for(cond, what):
    t0 = time.time()
    while time.time() - t0 < WAIT_S:
        if cond():
            return
        time.sleep(0.1)
    fail("timed out waiting for " + what)


def summary(d):
    r = run("report", d, "--no-plots")
    if r.returncode != 0:
        fail(f"report {d}: exit {r.returncode}: {r.stderr}")
    return json.loads((d / "summary.json").read_text()), r.stdout


def no_injection(tmp):
    weird = "o';touch INJECTED;'$(touch INJECTED2)\nx"
    d = tmp / weird
    r = run("run", PREGRASP, "--perception", "ideal", "--duration", "1", "--out", d, "--quiet")
    if list(tmp.glob("INJECTED*")) or list(pathlib.Path.cwd().glob("INJECTED*")):
        fail("run --out: a path became a command")
    if r.returncode not in (0, 1) or not (d / "plots" / "hand_error.png").exists():
        fail(f"run --out {weird!r}: exit {r.returncode}, plots {(d / 'plots').exists()}: {r.stderr}")
    c = campaign(tmp, "inject", 2, 1)
    cd = tmp / ("c" + weird)
    if run("sweep", c, "--out", cd, "--jobs", "2", "--quiet").returncode != 0:
        fail("sweep into a path with quotes")
    r = run("report", cd)
    if list(tmp.glob("INJECTED*")) or r.returncode != 0 or not (cd / "plots").is_dir():
        fail(f"report: exit {r.returncode}, plots {(cd / 'plots').exists()}: {r.stderr}")
    print("no shell: run and report with ', ;, $(...) and a newline in the path execute nothing")


def no_data_loss(tmp):
    c = campaign(tmp, "foreign", 2, 1)
    v = tmp / "V"
    (v / "runs" / "0000").mkdir(parents=True)
    (v / "runs" / "0000" / "thesis.tex").write_text("x")
    r = run("sweep", c, "--out", v, "--emit-jobs", "--quiet")
    if r.returncode != 2 or not (v / "runs" / "0000" / "thesis.tex").exists():
        fail(f"--emit-jobs into a foreign directory: exit {r.returncode}: {r.stderr}")
    r = run("sweep", c, "--out", v, "--emit-jobs", "--quiet", "--force")
    if r.returncode != 0 or not (v / "runs" / "0000" / "thesis.tex").exists() or not (v / "jobs.txt").exists():
        fail(f"--force cleared a file no sweep writes: exit {r.returncode}: {r.stderr}")
    r = run("sweep", c, "--out", v, "--emit-jobs", "--quiet")  # now a campaign directory: rerun keeps it too
    if r.returncode != 0 or not (v / "runs" / "0000" / "thesis.tex").exists():
        fail(f"a rerun of --emit-jobs: exit {r.returncode}: {r.stderr}")
    f = tmp / "F"
    f.mkdir()
    (f / "precious.txt").write_text("x")
    (f / "INCOMPLETE").touch()
    r = run("run", PREGRASP, "--perception", "ideal", "--duration", "1", "--out", f, "--quiet")
    if r.returncode != 2 or not (f / "precious.txt").exists():
        fail(f"a stray INCOMPLETE passed for an earlier run: exit {r.returncode}")
    # A user's files that happen to bear the names of reemvs's marks are not marks.
    for name, text in (("manifest.json", '{"my": "precious"}'), ("INCOMPLETE", "my notes")):
        u = tmp / ("mark_" + name)
        u.mkdir()
        (u / name).write_text(text)
        r = run("run", PREGRASP, "--perception", "ideal", "--duration", "1", "--out", u, "--quiet", "--no-plots")
        if r.returncode != 2 or (u / name).read_text() != text:
            fail(f"a user's {name} was taken for reemvs's: exit {r.returncode}")
    cu = tmp / "camp_manifest"
    cu.mkdir()
    (cu / "manifest.json").write_text("precious")
    r = run("sweep", c, "--out", cu, "--emit-jobs", "--quiet")
    if r.returncode != 2 or (cu / "manifest.json").read_text() != "precious":
        fail(f"sweep overwrote a user's manifest.json: exit {r.returncode}")
    link = tmp / "dangling"
    link.symlink_to(tmp / "nowhere")
    r = run("run", PREGRASP, "--perception", "ideal", "--duration", "1", "--out", link, "--quiet")
    if r.returncode != 2 or (tmp / "nowhere").exists():
        fail(f"a dangling symlink as --out: exit {r.returncode}")
    print("no data loss: foreign files kept by --emit-jobs, --force and rerun; a stray INCOMPLETE refused; dangling --out exit 2")


def sweeps(tmp):
    # 6 draws of 60 s ideal runs (about 2-3 s each here), two workers.
    c = campaign(tmp, "faults", 6, 60)
    d = tmp / "S"
    p = subprocess.Popen([REEMVS, "sweep", str(c), "--out", str(d), "--jobs", "2", "--quiet"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    wait_for(lambda: len(list(d.glob("runs/*/out/trace.csv.part"))) >= 2, "two runs to start")
    second = run("sweep", c, "--out", d, "--jobs", "2", "--quiet")
    if second.returncode != 2 or "in use by another sweep" not in second.stderr:
        fail(f"a second sweep into a directory in use: exit {second.returncode}: {second.stderr}")
    p.send_signal(signal.SIGTERM)
    p.wait(timeout=WAIT_S)
    if p.returncode != 143:
        fail(f"SIGTERM to the sweep: exit {p.returncode}: {p.stderr.read()}")
    if workers_of(d):
        fail(f"workers outlived the sweep: {workers_of(d)}")
    s, text = summary(d)
    cut = [u["id"] for u in s["unfinished"]]
    if len(cut) != 2 or s["by_outcome"]["crash"] != 0 or any(u["outcome"] != "interrupted" for u in s["unfinished"]):
        fail(f"after SIGTERM: {text}")
    if s["finished"] == 0 and (s["final_true_error_t_m"]["median"] is not None or s["run_wall_time_s"]["sum"] != 0):
        fail(f"an interrupted run's figures counted as a result's: {text}")
    # SIGKILL: the workers die with the sweep (parent-death signal).
    p = subprocess.Popen([REEMVS, "sweep", str(c), "--out", str(d), "--jobs", "2", "--quiet"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    wait_for(lambda: len(workers_of(d)) >= 3, "the sweep's workers")
    p.kill()
    p.wait()
    wait_for(lambda: not workers_of(d), "the workers to die with the sweep")
    # A worker sent SIGTERM while the sweep lives: interrupted, redone on resume.
    p = subprocess.Popen([REEMVS, "sweep", str(c), "--out", str(d), "--jobs", "1", "--quiet"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    # A worker in its run's loop (its trace still .part), not one finishing its
    # outputs or exiting: under the sanitizers a worker's exit (the leak check)
    # takes long enough to be hit, and a signal then interrupts nothing.
    wait_for(lambda: len(workers_of(d)) >= 2 and any(d.glob("runs/*/out/trace.csv.part")), "a worker in its run")
    worker = [w for w in workers_of(d) if w != p.pid][0]
    os.kill(worker, signal.SIGTERM)
    p.wait(timeout=WAIT_S * 3)
    if p.returncode != 0:
        fail(f"sweep after one worker was sent SIGTERM: exit {p.returncode}: {p.stderr.read()}")
    s, text = summary(d)
    if s["by_outcome"]["crash"] != 0 or s["by_outcome"]["interrupted"] != 1:
        fail(f"a worker's SIGTERM recorded as: {text}")
    r = run("sweep", c, "--out", d, "--jobs", "2")
    if "1 run now" not in r.stdout:
        fail(f"resume did not redo the interrupted run: {r.stdout}")
    s, text = summary(d)
    if s["finished"] != 6 or s["unfinished"]:
        fail(f"after resume: {text}")
    # Damaged runs are redone: a deleted trace, a truncated and an empty-list metrics.json.
    (d / "runs" / "0000" / "out" / "trace.csv").unlink()
    m1 = d / "runs" / "0001" / "out" / "metrics.json"
    m1.write_text(m1.read_text()[:40])
    (d / "runs" / "0002" / "out" / "metrics.json").write_text("[]")
    s, text = summary(d)
    if sorted(u["id"] for u in s["unfinished"]) != ["0000", "0001", "0002"] or "trace.csv is missing" not in text:
        fail(f"damaged runs not named: {text}")
    r = run("sweep", c, "--out", d, "--jobs", "2")
    if "3 run now" not in r.stdout:
        fail(f"resume did not redo the damaged runs: {r.stdout}")
    # A run directory that cannot be read: named, and the summary still written.
    loop = d / "runs" / "0003" / "out"
    subprocess.run(["rm", "-rf", str(loop)], check=True)
    loop.symlink_to(loop)
    s, text = summary(d)
    if [u["id"] for u in s["unfinished"]] != ["0003"] or s["finished"] != 5:
        fail(f"a symlink loop as a run directory: {text}")
    cj = d / "campaign.json"
    j = json.loads(cj.read_text())
    j["success"] = {}
    cj.write_text(json.dumps(j))
    r = run("report", d, "--no-plots")
    if r.returncode != 2 or "success.true_error_t_m" not in r.stderr:
        fail(f"campaign.json with success: {{}}: exit {r.returncode}: {r.stderr}")
    print(f"sweeps: lock, SIGTERM (cut short {cut}), SIGKILL, a worker's SIGTERM, damaged runs redone, report names them")


def bad_campaigns(tmp):
    head = f"base: {PREGRASP}\ndraws: 2\n"
    (tmp / "loop_a").symlink_to(tmp / "loop_b")
    (tmp / "loop_b").symlink_to(tmp / "loop_a")
    fifo = tmp / "fifo.yaml"
    os.mkfifo(fifo)
    cases = {
        "nonutf8.yaml": (b"name: \xff\xfe\n" + head.encode(), 1),
        "space.yaml": ("name: a b\n" + head, 1),
        "newline.yaml": ('name: "a\\nb"\n' + head, 1),
        "long.yaml": ("name: " + "x" * 300 + "\n" + head, 1),
        "twodoc.yaml": (head + "---\nname: b\n", 3),
        "loopbase.yaml": (f"base: {tmp / 'loop_a'}\ndraws: 2\n", 1),
        "million.yaml": (f"base: {PREGRASP}\ndraws: 1000000\n", 2),
        "grid.yaml": (head.replace("draws: 2", "draws: 1000") + "factors:\n"
                      "  hand.lambda: {grid: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]}\n"
                      "  gaze.lambda: {grid: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]}\n"
                      "  hand.max_velocity: {grid: [0.1, 0.2]}\n", 6),
        "factorname.yaml": (head + "factors:\n  name: {choice: [a, b]}\n", 4),
        "cr.yaml": ("# comment\r" + head.replace("\n", "\r") + "nosuch: 1\r", 4),
    }
    for name, (text, line) in cases.items():
        f = tmp / name
        f.write_bytes(text if isinstance(text, bytes) else text.encode())
        out = tmp / ("out_" + name)
        r = run("sweep", f, "--out", out, "--quiet", timeout=60)
        if r.returncode != 2 or out.exists() or f"{name}:{line}" not in r.stderr:
            fail(f"{name}: exit {r.returncode}, wrote {out.exists()}: {r.stderr}")
    for f in ("/dev/zero", str(fifo)):
        r = run("sweep", f, "--out", tmp / "out_dev", "--quiet", timeout=60)
        if r.returncode != 2 or (tmp / "out_dev").exists() or "not a regular file" not in r.stderr:
            fail(f"{f}: exit {r.returncode}: {r.stderr}")
    # Models whose files MuJoCo would block on, or that are no files: refused, never read.
    inc = tmp / "inc"
    (inc / "sub").mkdir(parents=True)
    (inc / "main.xml").write_text('<mujoco><include file="sub/a.xml"/></mujoco>\n')
    (inc / "sub" / "a.xml").write_text('<mujoco><include file="b.xml"/></mujoco>\n')
    (inc / "sub" / "b.xml").write_text("<mujoco/>\n")
    os.mkfifo(inc / "b.xml")  # where MuJoCo 2.2.2 looks for a nested include: beside the top file
    cube = tmp / "cube"
    cube.mkdir()
    (cube / "main.xml").write_text('<mujoco><asset><texture name="t" type="cube" fileright="r.png"/></asset></mujoco>\n')
    os.mkfifo(cube / "r.png")
    proc = tmp / "proc"
    proc.mkdir()
    (proc / "main.xml").write_text('<mujoco><include file="/proc/self/pagemap"/></mujoco>\n')
    for model in (inc / "main.xml", cube / "main.xml", proc / "main.xml"):
        sc = tmp / "hostile_model.yaml"
        sc.write_text(f"name: m\nmodel: {model}\n")
        r = run("check", sc, timeout=60)
        if r.returncode != 2 or (str(model.parent) not in r.stderr and "/proc/self/pagemap" not in r.stderr):
            fail(f"model {model}: exit {r.returncode}: {r.stderr}")
    model_fifo = tmp / "model.xml"
    os.mkfifo(model_fifo)
    sc = tmp / "fifo_model.yaml"
    sc.write_text(f"name: m\nmodel: {model_fifo}\n")
    for cmd in (["check", sc], ["run", sc, "--out", tmp / "out_model", "--quiet"]):
        r = run(*cmd, timeout=60)
        if r.returncode != 2 or "fifo_model.yaml:2" not in r.stderr:
            fail(f"a FIFO as model ({cmd[0]}): exit {r.returncode}: {r.stderr}")
    print(f"campaign files: {len(cases) + 2} hostile cases refused with exit 2 and file:line; a FIFO model refused")


with tempfile.TemporaryDirectory() as t:
    tmp = pathlib.Path(t)
    os.chdir(tmp)
    no_injection(tmp)
    no_data_loss(tmp)
    bad_campaigns(tmp)
    sweeps(tmp)
