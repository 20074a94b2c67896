#!/usr/bin/python3
"""tools/plot_run.py draws what the run did (ctest cli.plots_honest):
  - the JLA zone from the scenario's hand.jla.rho (0.2 here, not the default
    0.1), on the joints JLA acts on (the hand task's) and never on the neck;
  - one colour per joint, the same in every plot;
  - the cycles with no measured hand error (the paper's controller with the
    object hidden by an event: it commands nothing, e_* empty in trace.csv)
    as gaps, counted, never drawn as an error of zero.
  check_plots.py REEMVS_BINARY SOURCE_DIR
"""
import os
import subprocess
import sys
import tempfile

REEMVS, SRC = sys.argv[1], sys.argv[2]
sys.path.insert(0, os.path.join(SRC, "tools"))
import plot_run  # noqa: E402

with tempfile.TemporaryDirectory() as tmp:
    run = os.path.join(tmp, "run")
    rc = subprocess.call([REEMVS, "run", os.path.join(SRC, "scenarios", "pregrasp.yaml"), "--perception", "ideal",
                          "--duration", "3", "--out", run, "--quiet", "--no-plots", "--set", "hand.jla.rho=0.2",
                          "--set", "robust.object_memory=false", "--set", "robust.acquisition=false",
                          "--set", "perception.hold_time_s=0.1",
                          "--set", "events=[{type: hide_marker, marker: object, start_s: 1.0, end_s: 1.6}]"])
    assert rc == 1, f"run exit {rc}"
    assert plot_run.main(run) == 0
    drawn = plot_run.main.drawn
    assert drawn["jla"]["rho"] == 0.2, drawn["jla"]
    assert drawn["jla"]["joints"] and not any(j.startswith("head_") for j in drawn["jla"]["joints"]), drawn["jla"]
    colours = drawn["joint_colours"]
    assert len(set(colours.values())) == len(colours), "two joints share a colour"
    with open(os.path.join(run, "trace.csv")) as f:
        next(f)
        hidden = sum(1 for line in f if 1.0 <= float(line.split(",")[0]) < 1.6)
    # The object hidden for 0.6 s at 25 Hz: the hand task idle in those cycles but the first
    # HELD_CYCLES (perception.hold_time_s = 0.1 s: the tracker holds the last pose for 2-3 images),
    # drawn as gaps.
    HELD_CYCLES = 3
    assert hidden - HELD_CYCLES <= drawn["unmeasured_cycles"] <= hidden, (drawn["unmeasured_cycles"], hidden)
    for p in ("hand_error.png", "gaze_error.png", "joints.png", "velocities.png"):
        assert os.path.getsize(os.path.join(run, "plots", p)) > 10000, p
    print(f"plots: rho {drawn['jla']['rho']} on {len(drawn['jla']['joints'])} joints, {len(colours)} colours, "
          f"{drawn['unmeasured_cycles']} unmeasured cycles drawn as gaps")

# tools/plot_campaign.py's per-factor bins: an empty bin drawn as empty (never
# as a rate of 0 of n), a bin with too few runs greyed, the others as rates.
import plot_campaign  # noqa: E402

bins = [{"lo": 0, "hi": 1, "runs": 0, "successes": 0, "rate": 0.0, "wilson95": [0.0, 1.0]},
        {"lo": 1, "hi": 2, "runs": 3, "successes": 1, "rate": 1 / 3, "wilson95": [0.06, 0.79]},
        {"lo": 2, "hi": 3, "runs": 12, "successes": 9, "rate": 0.75, "wilson95": [0.47, 0.91]}]
with tempfile.TemporaryDirectory() as tmp:
    path = os.path.join(tmp, "per_factor.png")
    kinds = plot_campaign.per_factor({"per_factor": {"can_yaw_deg": bins}, "finished": 15}, "synthetic",
                                     plot_campaign.pathlib.Path(path))
    assert kinds == {"can_yaw_deg": ["empty", "few", "ok"]}, kinds
    assert os.path.getsize(path) > 10000
    assert plot_campaign.factor_label("can_yaw_deg") == "can_yaw_deg (deg)"
print("plots: per-factor bins empty / few / ok drawn apart, factor units labelled")
