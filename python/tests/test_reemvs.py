"""The Python package against the loop it binds (ctest python.pytest).

REEMVS_TEST_PLAIN_PBVS: the C++ plain-PBVS plugin (tests/consumer), built
with the tests, whose law examples/python/plain_pbvs.py repeats in numpy.
"""
import json
import os
import sys

import numpy as np
import pytest
import reemvs

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "examples", "python"))
from plain_pbvs import PlainPbvs  # noqa: E402

PREGRASP = reemvs.data_path("scenarios/pregrasp.yaml")
# The C++ and the numpy law solve the same least squares two ways (Eigen's
# complete orthogonal decomposition, LAPACK's SVD): their commands differ by
# rounding, 1e-15 relative, which the closed loop keeps far below this over 3 s.
SAME_LAW_TOLERANCE = 1e-9


def test_bad_input_names_file_key_and_line(tmp_path):
    f = tmp_path / "bad.yaml"
    f.write_text("name: bad\nhand:\n  lambda: -2\n")
    with pytest.raises(reemvs.InputError) as e:
        reemvs.load_scenario(f)
    assert e.value.file == str(f) and e.value.key == "hand.lambda" and e.value.line == 3
    assert isinstance(e.value, ValueError)
    with pytest.raises(reemvs.InputError) as e:
        reemvs.load_scenario(PREGRASP, set={"camera.width": 10})
    assert e.value.key == "camera.width" and "--set camera.width=10" in str(e.value)


def test_a_scenario_resolves_and_checks():
    s = reemvs.load_scenario(PREGRASP, set={"hand.lambda": 0.3, "initial_q": {"arm_right_1": 0.3}}, perception="ideal")
    y = s.resolved_yaml()
    assert "lambda: 0.3\n" in y and "mode: ideal" in y
    reemvs.check(s)


def test_a_python_law_gives_the_cpp_laws_trace():
    plugin = os.environ["REEMVS_TEST_PLAIN_PBVS"]
    cpp = reemvs.run(PREGRASP, perception="ideal", duration=3, controller=plugin)
    py = reemvs.run(PREGRASP, perception="ideal", duration=3, controller=PlainPbvs())
    assert cpp.metrics["controller"] == "plain_pbvs" and py.metrics["controller"] == "python:PlainPbvs"
    assert len(cpp.trace["time"]) == len(py.trace["time"]) > 50
    for name, a in cpp.trace.items():
        b = py.trace[name]
        if isinstance(a, list):
            assert a == b, name
        else:
            np.testing.assert_allclose(b, a, rtol=0, atol=SAME_LAW_TOLERANCE, err_msg=name)
    assert py.trace["true_err_t"][-1] < 0.7 * py.trace["true_err_t"][0]


class Raising(reemvs.Controller):
    def step(self, inp):
        if inp.t > 0.2:
            raise ZeroDivisionError("my law divided by zero")
        return reemvs.ControlOutput(np.zeros(len(inp.q)))


class Returning(reemvs.Controller):
    def __init__(self, qdot):
        self.qdot = qdot

    def step(self, inp):
        return reemvs.ControlOutput(self.qdot)


def test_a_controller_that_raises_or_sends_nonsense_stops_the_robot():
    r = reemvs.run(PREGRASP, perception="ideal", duration=2, controller=Raising())
    assert r.status == "fault"
    assert "ZeroDivisionError: my law divided by zero" in r.message and "Traceback" in r.message
    for bad in (np.zeros(3), np.full(11, np.nan)):
        r = reemvs.run(PREGRASP, perception="ideal", duration=2, controller=Returning(bad))
        assert r.status == "fault", bad
        # Nothing after the fault was sent: the last recorded command is the hold (zero) or none at all.
        assert all(np.isfinite(r.trace[c]).all() for c in r.trace if c.startswith("qdot_cmd_"))


def test_a_controller_is_told_the_hand_markers_and_their_gates():
    plate = reemvs.Session(PREGRASP, perception="ideal", duration=1).params
    assert len(plate.hand_faces) == 1 and np.array_equal(plate.hand_faces[0], np.eye(4))
    assert plate.hand_face_gates_deg == [90.0]
    s = reemvs.Session(reemvs.data_path("scenarios/plate_gate.yaml"), perception="ideal", duration=1,
                       set={"perception.set_plate_gate_deg": 65}).params
    # The set: the plate, the dorsal marker (6 cm, 60 deg) and the lower plate (8 cm, the plates' gate).
    assert len(s.hand_faces) == 3 and np.array_equal(s.hand_faces[0], np.eye(4))
    assert s.hand_face_gates_deg == pytest.approx([65.0, 60.0, 65.0])
    assert s.hand_face_sides_m[0] == pytest.approx(s.hand_face_sides_m[2]) and s.hand_face_sides_m[2] > s.hand_face_sides_m[1] > 0


def test_a_session_reproduces_run_byte_for_byte():
    law = PlainPbvs()
    ran = reemvs.run(PREGRASP, perception="ideal", duration=2, controller=law)
    sess = reemvs.Session(PREGRASP, perception="ideal", duration=2)
    stepped_law = PlainPbvs()
    stepped_law.setup(sess.params, sess.kinematics)
    while (inp := sess.observe()) is not None:
        sess.step(stepped_law.step(inp))
    stepped = sess.finish()
    assert stepped.status == ran.status
    sess.reset()  # the start again, the same seeds: the same law gives the same trace
    law_again = PlainPbvs()
    law_again.setup(sess.params, sess.kinematics)
    while (inp := sess.observe()) is not None:
        sess.step(law_again.step(inp))
    assert np.array_equal(sess.finish().trace["e_norm"], stepped.trace["e_norm"], equal_nan=True)
    for name, a in ran.trace.items():
        if name == "plain_peak_qdot":
            continue  # the session's controller declared no columns
        b = stepped.trace[name]
        assert (a == b) if isinstance(a, list) else np.array_equal(a, b, equal_nan=True), name


class Blind(reemvs.Detector):
    def detect(self, image, stamp):
        assert image.shape == (self.params.K.height, self.params.K.width, 3) and image.dtype == np.uint8
        assert not image.flags.writeable
        return {"hand": None, "object": None}


class Broken(reemvs.Detector):
    def detect(self, image, stamp):
        raise RuntimeError("no markers here")


def test_a_python_detector_sees_the_images_and_its_errors_stop_the_robot():
    r = reemvs.run(PREGRASP, perception="aruco", duration=1, detector=Blind())
    assert r.status == "lost" and r.metrics["markers_visible_fraction"] == 0 and r.metrics["detector"] == "python:Blind"
    r = reemvs.run(PREGRASP, perception="aruco", duration=1, detector=Broken())
    assert r.status == "fault" and "no markers here" in r.message


def test_a_run_directory_from_python_is_the_clis(tmp_path):
    out = tmp_path / "run"
    r = reemvs.run(PREGRASP, perception="ideal", duration=1, out=out, plots=False)
    assert r.exit_code == 1 and r.out == str(out)
    for f in ("trace.csv", "metrics.json", "scenario.resolved.yaml", "manifest.json"):
        assert (out / f).is_file(), f
    assert not (out / "INCOMPLETE").exists()
    mem = reemvs.run(PREGRASP, perception="ideal", duration=1)
    assert mem.status == r.status
    np.testing.assert_allclose(r.trace["e_norm"], mem.trace["e_norm"], rtol=1e-8)  # trace.csv: 9 digits


def test_a_python_controller_in_a_sweep(tmp_path):
    campaign = tmp_path / "c.yaml"
    campaign.write_text(f"name: py_sweep\nbase: {PREGRASP}\nseed: 3\ndraws: 4\nset:\n  perception.mode: ideal\n"
                        "  stop.duration_s: 2\nfactors:\n  goal_turn_deg: {uniform: [-5, 5]}\n")
    counts = reemvs.sweep(campaign, tmp_path / "out", jobs=2, controller=PlainPbvs())
    assert counts["runs"] == 4 and counts["ran"] == 4 and counts["crashed"] == 0
    summary = reemvs.report(tmp_path / "out")
    assert summary["finished"] == 4 and "4 of 4 runs finished" in summary["table"]
    for run in sorted((tmp_path / "out" / "runs").iterdir()):
        assert json.loads((run / "out" / "metrics.json").read_text())["controller"] == "python:PlainPbvs"
