"""reemvs from Python: scenarios, runs, campaigns, and controllers and
detectors written in Python in the closed loop.

    import reemvs
    s = reemvs.load_scenario("scenarios/pregrasp.yaml", set={"hand.lambda": 0.3})
    r = reemvs.run(s, perception="ideal")
    print(r.status, r.metrics["final_true_error_t_m"], r.trace["e_norm"][-1])

The loop is reemvs's own (rendering, ArUco, motors, recording, metrics): this
package is one more client of its interfaces, so a run from Python gives the
trace a run from the command line gives.  Units: metres, radians, seconds;
poses are 4 x 4 homogeneous matrices aMb (frame b in frame a), twists (v, w).

A controller: subclass Controller and implement step(inp) -> ControlOutput.
`inp` has t (s), q (encoder readings, rad, all 11 joints in
params.joint_names order), fresh_image (bool), hand and object (each with
detected, status "fresh" | "held" | "lost", pose (the marker in the camera's
optical frame, cMm / cMo), corners (4 x 2 px), stamp (s)).  Nothing in it is
the true world.

A detector: subclass Detector and implement detect(image, stamp) -> dict with
"hand" and "object", each None (not seen) or {"pose": 4 x 4 cMx, "corners":
4 x 2 px}.  `image` is the head camera's frame (H x W x 3 uint8 BGR,
read-only, valid during the call), through every camera effect and the
robot's rectification: a pinhole image of the believed intrinsics
(setup(params): params.K, params.hand, params.object).
"""
import json
import os
import sys

import numpy as np


def _find_data_dir():
    """The data directory (models, scenarios, plot scripts) beside this package."""
    here = os.path.dirname(os.path.abspath(__file__))
    for cand in (os.path.join(here, "..", "..", "reemvs-data"),                 # the build tree
                 os.path.join(here, "..", "..", "..", "..", "share", "reemvs")):  # <prefix>/lib/python3/dist-packages
        if os.path.isdir(os.path.join(cand, "models")):
            return os.path.normpath(cand)
    return None


if not os.environ.get("REEMVS_DATA_DIR"):
    _data = _find_data_dir()
    if _data:
        os.environ["REEMVS_DATA_DIR"] = _data

# The native module's symbols made global, so that a C++ plugin loaded into
# this process (controller="libx.so") resolves against them, as it does
# against the reemvs executable.
_flags = sys.getdlopenflags()
sys.setdlopenflags(_flags | os.RTLD_GLOBAL)
try:
    from . import _reemvs
finally:
    sys.setdlopenflags(_flags)

__version__ = _reemvs.__version__


def data_path(relative):
    """A file of reemvs's data directory (models/, scenarios/): data_path("scenarios/pregrasp.yaml")."""
    return os.path.join(os.environ.get("REEMVS_DATA_DIR", ""), relative)

InputError = _reemvs.InputError  # a ValueError with .file, .key, .line, .detail
Scenario = _reemvs.Scenario
Kinematics = _reemvs.Kinematics
relative_to_goal = _reemvs.relative_to_goal
pbvs_error = _reemvs.pbvs_error

__all__ = ["InputError", "Scenario", "Kinematics", "ControlOutput", "Controller", "Detector", "RunResult",
           "Session", "data_path", "load_scenario", "check", "run", "sweep", "report", "relative_to_goal", "pbvs_error"]


def _yaml(v):
    """A Python value as the YAML text of a --set override."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float, np.integer, np.floating)):
        return repr(float(v)) if isinstance(v, (float, np.floating)) else str(int(v))
    if isinstance(v, np.ndarray):
        return _yaml(v.tolist())
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_yaml(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k}: {_yaml(x)}" for k, x in v.items()) + "}"
    return str(v)


def _overrides(set=None, perception=None, duration=None, seed=None):
    out = [f"{k}={_yaml(v)}" for k, v in (set or {}).items()]
    if perception is not None:
        out.append(f"perception.mode={perception}")
    if duration is not None:
        out.append(f"stop.duration_s={_yaml(float(duration))}")
    if seed is not None:
        out.append(f"seed={int(seed)}")
    return out


def load_scenario(path, set=None, perception=None, duration=None, seed=None):
    """Reads and validates a scenario, with overrides as `reemvs run --set`
    does: set={"hand.lambda": 0.3, "initial_q": {"arm_right_1": 0.05}}.
    Bad input raises InputError naming the file, the key and the line."""
    return _reemvs.load_scenario(os.fspath(path), _overrides(set, perception, duration, seed))


def _scenario(s, set=None, perception=None, duration=None, seed=None):
    if isinstance(s, Scenario):
        if set or perception or duration is not None or seed is not None:
            raise ValueError("overrides go with a scenario file: load_scenario(path, set=..., perception=...)")
        return s
    return load_scenario(s, set, perception, duration, seed)


def check(scenario, set=None):
    """Validates a scenario (a path or a Scenario) against its model; raises InputError."""
    _reemvs.check(_scenario(scenario, set))


class ControlOutput:
    """What a controller returns each cycle: qdot (rad/s, one per joint);
    hand_active and e (the hand-marker error against the goal, translation m
    then theta-u rad, paper eq. 6) from which convergence is judged;
    acquiring (looking for a marker; too long ends the run lost);
    seeking_view (moving to see a marker acted on from memory: no stop on a
    remembered pose meanwhile); fault (a message: the robot is stopped, the
    run ends with status fault); columns (name -> value, for the names
    Controller.columns() declares)."""

    __slots__ = ("qdot", "hand_active", "e", "acquiring", "seeking_view", "fault", "columns")

    def __init__(self, qdot, hand_active=False, e=None, acquiring=False, fault=None, columns=None,
                 seeking_view=False):
        self.qdot = np.asarray(qdot, dtype=float)
        self.hand_active = bool(hand_active)
        self.e = None if e is None else np.asarray(e, dtype=float)
        self.acquiring = bool(acquiring)
        self.seeking_view = bool(seeking_view)
        self.fault = fault
        self.columns = dict(columns or {})


class Controller:
    """Base of a controller written in Python.  setup(params, kinematics) is
    called once before the first cycle: params has goal (oMm*, 4 x 4), K
    (the believed intrinsics), hand_joints, hand_lambda, hand_max_velocity,
    gaze_joints, gaze_lambda, gaze_max_velocity, joint_names, hand_faces
    (each hand marker in the hand-marker frame, 4 x 4, the plate first),
    hand_face_sides_m, hand_face_gates_deg (the detector's gate of each: 90
    for a plate alone); kinematics is
    the robot's nominal model (Kinematics: update(q), hand_marker_pose(),
    camera_pose(), hand_task_jacobian(mstarMm, joints), ...).  An exception
    in step() ends the run with status fault and the traceback in its message."""

    def setup(self, params, kinematics):
        self.params = params
        self.kinematics = kinematics

    def step(self, inp):
        raise NotImplementedError("implement step(inp) -> reemvs.ControlOutput")

    def columns(self):
        """Names of this controller's own trace columns (set them in ControlOutput.columns)."""
        return []


class Detector:
    """Base of a detector written in Python (see the module's docstring).
    setup(params) once: params.K (believed intrinsics: fx, fy, cx, cy, width,
    height), params.hand (a list of markers: id, side in m, pose_in_hand_marker
    4 x 4, gate_deg: the incidence beyond which the built-in ArUco does not
    use that member, which the feasibility oracle assumes; report the hand as
    cMm, the first member's frame), params.object (id, side)."""

    def setup(self, params):
        self.params = params

    def detect(self, image, stamp):
        raise NotImplementedError("implement detect(image, stamp) -> {'hand': ..., 'object': ...}")

    def reset(self):
        """The next image does not follow the last: forget what consecutive images taught."""


def _read_trace_csv(path):
    with open(path, encoding="utf-8") as f:
        names = f.readline().strip().split(",")
        rows = [line.rstrip("\n").split(",") for line in f]
    out = {}
    for i, n in enumerate(names):
        col = [r[i] if i < len(r) else "" for r in rows]
        if n in ("hand_marker", "object_marker"):
            out[n] = col
        else:
            out[n] = np.array([float(x) if x != "" else np.nan for x in col])
    return out


class RunResult:
    """A finished run: status (converged | converged_remembered | timeout |
    lost | fault | interrupted), message, metrics (metrics.json's keys, README "Reading the
    outputs"), trace (trace.csv's columns by name: numpy arrays, the marker
    status columns lists of str), out (the run directory, when written) and
    exit_code (what `reemvs run` would exit with, when written)."""

    def __init__(self, status, message, metrics, trace, out=None, exit_code=None):
        self.status, self.message, self.metrics, self.trace = status, message, metrics, trace
        self.out, self.exit_code = out, exit_code

    @property
    def converged(self):
        return self.status == "converged"

    @property
    def time_to_converge_s(self):
        return self.metrics.get("time_to_converge_s")

    def __repr__(self):
        t = self.metrics.get("final_true_error_t_m")
        return f"RunResult(status={self.status!r}, final true error {1e3 * t:.2f} mm)" if t is not None else \
            f"RunResult(status={self.status!r})"


def run(scenario, perception=None, out=None, video=False, plots=True, controller=None, detector=None, set=None,
        duration=None, seed=None):
    """Runs a scenario (a path, with set=/perception=/duration=/seed=
    overrides, or a Scenario) and returns a RunResult.  controller /
    detector: None (the built-in ones), a Controller / Detector instance, or
    the path of a plugin (.so).  With out=DIR it writes the run directory
    `reemvs run --out DIR` writes (plots unless plots=False, video.mp4 with
    video=True) and reads the result back from it."""
    s = _scenario(scenario, set, perception, duration, seed)
    if isinstance(controller, os.PathLike):
        controller = os.fspath(controller)
    if isinstance(detector, os.PathLike):
        detector = os.fspath(detector)
    if out is None:
        if video:
            raise ValueError("video=True needs out=DIR (video.mp4 is written into the run directory)")
        r = _reemvs.run(s, controller, detector, "", False, False)
        m = json.loads(r["metrics_json"])
        return RunResult(r["status"], r["message"], m, r["trace"])
    out = os.fspath(out)
    r = _reemvs.run(s, controller, detector, out, bool(video), bool(plots))
    with open(os.path.join(out, "metrics.json"), encoding="utf-8") as f:
        m = json.load(f)
    return RunResult(m["status"], m.get("message", ""), m, _read_trace_csv(os.path.join(out, "trace.csv")), out,
                     r["exit_code"])


class Session:
    """The loop one control cycle at a time, for a caller that owns the
    controller's side (a learning loop, a bridge of its own):

        sess = reemvs.Session("scenarios/pregrasp.yaml", perception="ideal")
        while (inp := sess.observe()) is not None:
            sess.step(reemvs.ControlOutput(my_law(inp)))
        result = sess.finish()

    reset() starts again from the scenario's start; observe(image=False) gives the next cycle's input (what a controller
    gets; with image=True also .image, the newest head-camera frame or None);
    step(output) applies a ControlOutput (or an array of joint velocities) and
    steps the world on; False once the run has ended.  The same commands give
    the trace run() gives, byte for byte."""

    def __init__(self, scenario, perception=None, set=None, duration=None, seed=None, detector=None):
        self._s = _scenario(scenario, set, perception, duration, seed)
        self._detector = detector
        self.reset()

    def reset(self):
        """Back to the scenario's start: a fresh world, the same seeds (the same commands give the same trace)."""
        self._impl = _reemvs.Session(self._s, self._detector)
        self.params = self._impl.params()
        self.kinematics = self._impl.kinematics()

    def observe(self, image=False):
        return self._impl.observe(image)

    def step(self, output):
        if not isinstance(output, ControlOutput):
            output = ControlOutput(output)
        return self._impl.step(output)

    def finish(self):
        r = self._impl.finish()
        return RunResult(r["status"], r["message"], json.loads(r["metrics_json"]), r["trace"])


def sweep(campaign, out, jobs=2, controller=None, force=False):
    """Runs a campaign (`reemvs sweep CAMPAIGN --out OUT --jobs N`): forked
    workers, each draw's run directory under OUT/runs; resumes what is
    finished.  controller: None, a Controller instance (each worker keeps a
    copy of it) or a plugin path.  Returns the counts (runs, ran, skipped,
    successes, crashed, hung, unfinished)."""
    if isinstance(controller, os.PathLike):
        controller = os.fspath(controller)
    return _reemvs.sweep(os.fspath(campaign), os.fspath(out), int(jobs), controller, bool(force))


def report(out):
    """The campaign's report (`reemvs report OUT --no-plots`): writes
    summary.json, summary.csv, failures.csv and index.html and returns the
    summary as a dict (its "draws" and "failures" per draw, "failures_by_cause"),
    with "table", the text `reemvs report` prints."""
    r = _reemvs.report(os.fspath(out))
    summary = json.loads(r["summary_json"])
    summary["table"] = r["table"]
    return summary
