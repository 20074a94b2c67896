// The Python module's native part (`reemvs._reemvs`): thin bindings of the
// library's interfaces; python/reemvs/__init__.py is the API users call.
// One more client of the loop, not a second implementation: runs go through
// runScenario / runToDirectory / Session, sweeps through runSweep, Python
// controllers and detectors through the Controller and Detector interfaces.
//
// The GIL is held throughout a run: the loop calls Python on its own thread
// (the caller's) at each control cycle; the camera's and the video's threads
// never call Python.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <sstream>

#include "reemvs/app/plugins.hpp"
#include "reemvs/app/report.hpp"
#include "reemvs/app/run_directory.hpp"
#include "reemvs/app/sweep.hpp"
#include "reemvs/campaign/campaign.hpp"
#include "reemvs/control/controller.hpp"
#include "reemvs/control/pbvs.hpp"
#include "reemvs/control/hand_task.hpp"
#include "reemvs/core/errors.hpp"
#include "reemvs/core/joints.hpp"
#include "reemvs/core/version.hpp"
#include "reemvs/perception/detector.hpp"
#include "reemvs/run/outputs.hpp"
#include "reemvs/run/runner.hpp"
#include "reemvs/scenario/scenario.hpp"
#include "reemvs/sim/kinematic_model.hpp"
#include "reemvs/sim/mujoco.hpp"

namespace py = pybind11;
using namespace reemvs;

namespace {

using Mat4 = Eigen::Matrix4d;

// A joint set from indices into the full joint vector (kReemJointNames order).
JointSet jointSetOf(const std::vector<int>& indices) {
  std::vector<std::string> names;
  for (const int i : indices) {
    if (i < 0 || i >= static_cast<int>(kReemJointNames.size()))
      throw std::invalid_argument("joint index " + std::to_string(i) + " is not one of the robot's 0.." +
                                  std::to_string(kReemJointNames.size() - 1));
    names.emplace_back(kReemJointNames[static_cast<size_t>(i)]);
  }
  return JointSet(names);
}

// An object with attributes (types.SimpleNamespace) from keyword values.
py::object ns(const py::dict& d) {
  // Kept for the process's life, never released: a static py::object would be
  // destroyed after the interpreter has finalised.
  static const py::handle make = py::object(py::module_::import("types").attr("SimpleNamespace")).release();
  return make(**d);
}
Mat4 toMatrix(const Pose& p) { return p.matrix(); }
Pose toPose(const Mat4& m) {
  Pose p = Pose::Identity();
  p.linear() = m.topLeftCorner<3, 3>();
  p.translation() = m.topRightCorner<3, 1>();
  return p;
}

// The Python exception for bad input (reemvs.InputError, a ValueError) with
// file, key and line; set in PYBIND11_MODULE.
PyObject* g_input_error = nullptr;

// The message of the Python exception being handled, with its traceback.
std::string formatPythonError(py::error_already_set& e) {
  try {
    py::module_ tb = py::module_::import("traceback");
    py::list lines = tb.attr("format_exception")(e.type(), e.value(), e.trace());
    std::string out;
    for (const auto& l : lines) out += py::str(l).cast<std::string>();
    while (!out.empty() && out.back() == '\n') out.pop_back();
    return out;
  } catch (...) {
    return e.what();
  }
}

// ---------------------------------------------------------------------------
// Observations to and from Python.
py::object markerToPython(const MarkerObservation& m) {
  py::dict d;
  d["id"] = m.id;
  d["detected"] = m.detected;
  d["status"] = toString(m.status);
  d["pose"] = toMatrix(m.cMx.cMx());
  Eigen::Matrix<double, 4, 2> c;
  for (int i = 0; i < 4; ++i) c.row(i) << m.corners[static_cast<size_t>(i)].x, m.corners[static_cast<size_t>(i)].y;
  d["corners"] = c;
  d["reprojection_error"] = m.reprojection_error;
  d["stamp"] = m.stamp;
  d["markers_used"] = m.markers_used;
  return ns(d);
}

// A detection from Python: None (not seen) or a dict with "pose" (4 x 4,
// the marker in the optical frame) and optionally "corners" (4 x 2 px) and
// "reprojection_error".
MarkerObservation markerFromPython(const py::handle& h, int id, double stamp) {
  MarkerObservation m;
  m.id = id;
  m.stamp = stamp;
  if (h.is_none()) return m;
  const py::dict d = py::reinterpret_borrow<py::dict>(h);
  const Mat4 pose = d["pose"].cast<Mat4>();
  if (!pose.allFinite()) throw std::invalid_argument("the detector's pose is not finite");
  m.cMx = ObservedPose::fromImage(toPose(pose));
  if (d.contains("corners")) {
    const Eigen::Matrix<double, 4, 2> c = d["corners"].cast<Eigen::Matrix<double, 4, 2>>();
    for (int i = 0; i < 4; ++i)
      m.corners[static_cast<size_t>(i)] = ImagePoint{static_cast<float>(c(i, 0)), static_cast<float>(c(i, 1))};
  }
  if (d.contains("reprojection_error")) m.reprojection_error = d["reprojection_error"].cast<double>();
  m.detected = true;
  m.status = MarkerStatus::Fresh;
  m.markers_used = 1;
  return m;
}

py::dict inputDict(const ControlInput& in) {
  py::dict d;
  d["t"] = in.t;
  d["q"] = in.joints.q();
  d["fresh_image"] = in.fresh_image;
  d["hand"] = markerToPython(in.markers.hand);
  d["object"] = markerToPython(in.markers.object);
  return d;
}
py::object inputToPython(const ControlInput& in) { return ns(inputDict(in)); }

// The output a Python controller returned (a reemvs.ControlOutput's fields).
ControlOutput outputFromPython(const py::handle& h, int n) {
  ControlOutput out;
  const py::object qdot = h.attr("qdot");
  const Eigen::VectorXd q = qdot.cast<Eigen::VectorXd>();
  out.qdot = q;
  if (out.qdot.size() != n) {
    out.fault = "the Python controller's qdot has " + std::to_string(out.qdot.size()) + " values, not one per joint (" +
                std::to_string(n) + "); robot stopped";
  }
  out.hand_active = h.attr("hand_active").cast<bool>();
  const py::object e = h.attr("e");
  if (!e.is_none()) out.e = e.cast<Vec6>();
  out.acquiring = h.attr("acquiring").cast<bool>();
  // An object of the user's own with the fields of ControlOutput may predate this one.
  out.seeking_view = py::getattr(h, "seeking_view", py::bool_(false)).cast<bool>();
  const py::object fault = h.attr("fault");
  if (!fault.is_none()) out.fault = fault.cast<std::string>();
  const py::dict cols = h.attr("columns");
  for (const auto& [k, v] : cols) out.columns.set(k.cast<std::string>(), v.cast<double>());
  return out;
}

py::object paramsToPython(const ControlParams& p) {
  py::dict d;
  d["goal"] = toMatrix(p.oMmstar);
  d["K"] = ns(py::dict(py::arg("width") = p.K.width, py::arg("height") = p.K.height, py::arg("fx") = p.K.fx,
                       py::arg("fy") = p.K.fy, py::arg("cx") = p.K.cx, py::arg("cy") = p.K.cy));
  d["hand_joints"] = p.hand.params.joints.indices();
  d["hand_lambda"] = p.hand.params.gain.lambda;
  d["hand_max_velocity"] = p.hand.params.max_velocity;
  d["gaze_joints"] = p.gaze.params.joints.indices();
  d["gaze_lambda"] = p.gaze.params.lambda;
  d["gaze_max_velocity"] = p.gaze.params.max_velocity;
  d["camera"] = p.camera;
  d["hand_frame"] = p.hand_frame;
  d["hand_marker_frame"] = p.hand_marker_frame;
  // The hand's markers in {m} (4 x 4 each, the plate first), their black
  // squares' sides (m) and their gates (deg: the incidence beyond which the
  // detector does not use a member; 90: no gate).
  py::list faces;
  for (const Pose& f : p.hand_faces) faces.append(toMatrix(f));
  d["hand_faces"] = faces;
  d["hand_face_sides_m"] = p.hand_face_sides_m;
  std::vector<double> gates_deg;
  for (double g : p.hand_face_gates_rad) gates_deg.push_back(g * 180.0 / M_PI);
  d["hand_face_gates_deg"] = gates_deg;
  std::vector<std::string> names;
  for (auto j : kReemJointNames) names.emplace_back(j);
  d["joint_names"] = names;
  return ns(d);
}

// ---------------------------------------------------------------------------
// The robot's kinematic model for a Python controller: the nominal model
// at encoder readings (sim/kinematic_model.hpp), poses as 4 x 4 arrays.
class PyKinematics {
 public:
  PyKinematics(ModelPtr nominal, const ControlParams& p)
      : model_(std::move(nominal), p.hand_frame, p.hand_marker_frame, p.camera) {}
  void update(const Eigen::VectorXd& q) { model_.update(MeasuredJoints::fromReadings(q, 0.0)); }
  Mat4 handPose() const { return model_.handPose().matrix(); }
  Mat4 handMarkerPose() const { return model_.handMarkerPose().matrix(); }
  Mat4 cameraPose() const { return model_.cameraPose().matrix(); }
  Mat6X handJacobian(const std::vector<int>& joints) const { return model_.handJacobian(jointSetOf(joints)); }
  Mat6X cameraJacobian(const std::vector<int>& joints) const { return model_.cameraJacobian(jointSetOf(joints)); }
  Mat6 markerFromHandTwist() const { return model_.markerFromHandTwist(); }
  // J_h of eq. 7 at the model's configuration for the relative pose m*Mm.
  MatX handTaskJacobian(const Mat4& mstarMm, const std::vector<int>& joints) const {
    return reemvs::handTaskJacobian(pbvsError(toPose(mstarMm)), model_, jointSetOf(joints));
  }
  const KinematicModel& model() const { return model_; }

 private:
  KinematicModel model_;
};

// ---------------------------------------------------------------------------
// A controller written in Python, in the loop: obj.setup(params, kinematics)
// once, obj.step(input) each cycle, obj.columns() its own trace columns.
class PyController : public Controller {
 public:
  PyController(py::object obj, ModelPtr nominal, const ControlParams& p)
      : obj_(std::move(obj)), n_(static_cast<int>(kReemJointNames.size())) {
    kin_ = std::make_shared<PyKinematics>(std::move(nominal), p);
    if (py::hasattr(obj_, "setup")) obj_.attr("setup")(paramsToPython(p), py::cast(kin_));
    if (py::hasattr(obj_, "columns")) columns_ = obj_.attr("columns")().cast<std::vector<std::string>>();
  }
  ControlOutput step(const ControlInput& in) override {
    try {
      return outputFromPython(obj_.attr("step")(inputToPython(in)), n_);
    } catch (py::error_already_set& e) {
      ControlOutput out;
      out.fault = "the Python controller raised: " + formatPythonError(e);
      return out;
    } catch (const py::cast_error& e) {
      ControlOutput out;
      out.fault = std::string("the Python controller's output is not a reemvs.ControlOutput of numbers: ") + e.what();
      return out;
    }
  }
  std::vector<std::string> columns() const override { return columns_; }

 private:
  py::object obj_;
  int n_;
  std::shared_ptr<PyKinematics> kin_;
  std::vector<std::string> columns_;
};

// A detector written in Python: obj.setup(params) once, obj.detect(image,
// stamp) on each image (image: H x W x 3 uint8 BGR, read-only, a view of
// the frame valid during the call) returning {"hand": ..., "object": ...}.
class PyDetector : public Detector {
 public:
  PyDetector(py::object obj, const DetectorParams& p) : obj_(std::move(obj)), hand_id_(p.hand.primary().id), object_id_(p.object.id) {
    if (py::hasattr(obj_, "setup")) {
      py::dict d;
      d["K"] = ns(py::dict(py::arg("width") = p.K.width, py::arg("height") = p.K.height, py::arg("fx") = p.K.fx,
                           py::arg("fy") = p.K.fy, py::arg("cx") = p.K.cx, py::arg("cy") = p.K.cy));
      py::list hand;
      for (size_t k = 0; k < p.hand.members.size(); ++k) {
        const HandMarker& m = p.hand.members[k];
        hand.append(ns(py::dict(py::arg("id") = m.spec.id, py::arg("side") = m.spec.side,
                                py::arg("pose_in_hand_marker") = toMatrix(m.mMx),
                                py::arg("gate_deg") = memberGateDeg(p.hand, k, p.set_plate_gate_deg))));
      }
      d["hand"] = hand;
      d["object"] = ns(py::dict(py::arg("id") = p.object.id, py::arg("side") = p.object.side));
      obj_.attr("setup")(ns(d));
    }
  }
  Observations detect(const cv::Mat& bgr, double stamp) override {
    // A view of the frame, no copy: read-only, valid while detect() runs.
    py::array_t<std::uint8_t> img({bgr.rows, bgr.cols, bgr.channels()},
                                  {static_cast<py::ssize_t>(bgr.step[0]), static_cast<py::ssize_t>(bgr.elemSize()),
                                   static_cast<py::ssize_t>(1)},
                                  bgr.data, py::capsule(bgr.data, [](void*) {}));
    py::detail::array_proxy(img.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
    const py::object r = obj_.attr("detect")(img, stamp);
    Observations ob;
    const py::dict d = r.cast<py::dict>();
    ob.hand = markerFromPython(d.contains("hand") ? py::handle(d["hand"]) : py::handle(py::none()), hand_id_, stamp);
    ob.object = markerFromPython(d.contains("object") ? py::handle(d["object"]) : py::handle(py::none()), object_id_, stamp);
    return ob;
  }
  void reset() override {
    if (py::hasattr(obj_, "reset")) obj_.attr("reset")();
  }

 private:
  py::object obj_;
  int hand_id_, object_id_;
};

ControllerFactory pythonController(const py::object& obj) {
  return [obj](ModelPtr nominal, const ControlParams& p) -> std::unique_ptr<Controller> {
    return std::make_unique<PyController>(obj, std::move(nominal), p);
  };
}
DetectorFactory pythonDetector(const py::object& obj) {
  return [obj](const DetectorParams& p) -> std::unique_ptr<Detector> { return std::make_unique<PyDetector>(obj, p); };
}

// controller / detector: None, a plugin path (str), or a Python object.
void chooseController(const py::object& c, ControllerFactory& f, std::string& name) {
  if (c.is_none()) return;
  if (py::isinstance<py::str>(c)) {
    const LoadedController l = loadControllerPlugin(c.cast<std::string>());
    f = l.factory;
    name = l.name;
    return;
  }
  f = pythonController(c);
  name = "python:" + py::str(c.get_type().attr("__name__")).cast<std::string>();
}
void chooseDetector(const py::object& d, DetectorFactory& f, std::string& name) {
  if (d.is_none()) return;
  if (py::isinstance<py::str>(d)) {
    const LoadedDetector l = loadDetectorPlugin(d.cast<std::string>());
    f = l.factory;
    name = l.name;
    return;
  }
  f = pythonDetector(d);
  name = "python:" + py::str(d.get_type().attr("__name__")).cast<std::string>();
}

// The trace as columns, in visitTraceRow's order: a number column's values,
// or a text column's (the marker statuses).
struct ColumnCollector {
  std::vector<std::vector<double>> numbers;
  std::vector<std::vector<std::string>> texts;
  size_t col = 0;  // the next column of the row being visited
  void grow() {
    if (col == numbers.size()) numbers.emplace_back(), texts.emplace_back();
  }
  void number(const TraceColumn&, double x) {
    grow();
    numbers[col++].push_back(x);
  }
  void joint(const TraceColumn& c, std::string_view, double x) { number(c, x); }
  void extra(size_t, double x) { number({}, x); }
  void text(const TraceColumn&, const char* s) {
    grow();
    texts[col++].emplace_back(s);
  }
};

// name -> numpy array (numbers) or list of str (marker statuses).
py::dict traceToPython(const std::vector<TraceRow>& rows, const std::vector<std::string>& extra) {
  std::vector<std::string> names;
  std::string h = traceCsvHeader(extra);
  h.pop_back();
  std::stringstream ss(h);
  for (std::string n; std::getline(ss, n, ',');) names.push_back(n);
  ColumnCollector c;
  for (const TraceRow& row : rows) {
    c.col = 0;
    visitTraceRow(row, c);
  }
  py::dict out;
  for (size_t k = 0; k < names.size(); ++k) {
    if (k < c.texts.size() && !c.texts[k].empty()) {
      out[py::str(names[k])] = c.texts[k];
      continue;
    }
    const std::vector<double> none;
    const std::vector<double>& v = k < c.numbers.size() ? c.numbers[k] : none;
    py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
    std::copy(v.begin(), v.end(), a.mutable_data());
    out[py::str(names[k])] = a;
  }
  return out;
}

py::dict resultToPython(const RunResult& r, const Scenario& s, const std::string& controller, const std::string& detector) {
  py::dict d;
  d["status"] = toString(r.status);
  d["message"] = r.message;
  nlohmann::json m = computeMetrics(r, s);
  m["controller"] = controller;
  m["detector"] = detector;
  d["metrics_json"] = m.dump();
  d["trace"] = traceToPython(r.trace, r.extra_columns);
  return d;
}

// A stepping session for Python: the loop paused at each control cycle.
class PySession {
 public:
  PySession(const Scenario& s, const py::object& detector) : s_(s) {
    model_ = loadScenarioModel(s);
    checkScenarioAgainstModel(s, *model_);
    RunOptions opt;
    opt.region_render = false;  // observe(image=True) gives the whole frame
    std::string name;
    chooseDetector(detector, opt.detector, name);
    session_ = std::make_unique<Session>(model_, s_, opt);
  }
  py::object params() const { return paramsToPython(session_->params()); }
  std::shared_ptr<PyKinematics> kinematics() const { return std::make_shared<PyKinematics>(model_, session_->params()); }
  // The next cycle's input, or None once the run has ended.
  py::object observe(bool image) {
    if (have_) return current(image);
    if (!session_->next(in_)) return py::none();
    have_ = true;
    return current(image);
  }
  // Applies the output to the cycle observe() gave (calling observe() first if needed); false once ended.
  bool step(const py::object& output) {
    if (!have_ && observe(false).is_none()) return false;
    have_ = false;
    session_->apply(outputFromPython(output, static_cast<int>(kReemJointNames.size())));
    return !session_->ended();
  }
  py::dict finish() {
    const RunResult r = session_->finish();
    return resultToPython(r, s_, "python:session", "aruco");
  }

 private:
  py::object current(bool image) {
    py::dict d = inputDict(in_);
    if (image) {
      const cv::Mat* img = session_->lastImage();
      if (img) {
        py::array_t<std::uint8_t> a({img->rows, img->cols, img->channels()});
        for (int r = 0; r < img->rows; ++r)
          std::memcpy(a.mutable_data(r), img->ptr(r), static_cast<size_t>(img->cols * img->channels()));
        d["image"] = a;
      } else {
        d["image"] = py::none();
      }
    }
    return ns(d);
  }
  Scenario s_;
  ModelPtr model_;
  std::unique_ptr<Session> session_;
  ControlInput in_;
  bool have_ = false;
};

}  // namespace

PYBIND11_MODULE(_reemvs, m) {
  m.doc() = "reemvs native bindings; use the reemvs package";
  m.attr("__version__") = kVersion;
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  g_input_error = input_error.ptr();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      py::object exc = py::reinterpret_borrow<py::object>(g_input_error)(e.what());
      exc.attr("file") = e.file();
      exc.attr("key") = e.key();
      exc.attr("line") = e.line();
      exc.attr("detail") = e.detail();
      PyErr_SetObject(g_input_error, exc.ptr());
    }
  });

  py::class_<Scenario>(m, "Scenario")
      .def_property_readonly("name", [](const Scenario& s) { return s.name; })
      .def_property_readonly("seed", [](const Scenario& s) { return s.seed; })
      .def_property_readonly("file", [](const Scenario& s) { return s.file.string(); })
      .def_property_readonly("model", [](const Scenario& s) { return s.modelPath().string(); })
      .def_property_readonly("perception", [](const Scenario& s) { return std::string(toString(s.perception.mode)); })
      .def_property_readonly("duration_s", [](const Scenario& s) { return s.stop.duration_s; })
      .def("resolved_yaml", [](const Scenario& s) { return toYaml(s); });
  m.def("load_scenario", [](const std::string& path, const std::vector<std::string>& overrides) {
    return loadScenario(path, overrides);
  });
  m.def("check", [](const Scenario& s) {
    checkScenarioAgainstModel(s, *loadScenarioModel(s));
  });

  py::class_<PyKinematics, std::shared_ptr<PyKinematics>>(m, "Kinematics")
      .def("update", &PyKinematics::update, "set the believed configuration from encoder readings (rad, all joints)")
      .def("hand_pose", &PyKinematics::handPose, "wMh, 4 x 4")
      .def("hand_marker_pose", &PyKinematics::handMarkerPose, "wMm, 4 x 4")
      .def("camera_pose", &PyKinematics::cameraPose, "wMc (optical frame), 4 x 4")
      .def("hand_jacobian", &PyKinematics::handJacobian, "hJ(q_joints): 6 x n, twist (v, w) in the hand frame")
      .def("camera_jacobian", &PyKinematics::cameraJacobian, "cJ(q_joints): 6 x n, twist in the camera frame")
      .def("marker_from_hand_twist", &PyKinematics::markerFromHandTwist, "mVh, 6 x 6")
      .def("hand_task_jacobian", &PyKinematics::handTaskJacobian, py::arg("mstarMm"), py::arg("joints"),
           "J_h = L_e mVh hJ (paper eq. 7) for the relative pose m*Mm: 6 x n");

  m.def("relative_to_goal", [](const Mat4& oMmstar, const Mat4& cMo, const Mat4& cMm) {
    return toMatrix(relativeToGoal(toPose(oMmstar), toPose(cMo), toPose(cMm)));
  }, "m*Mm = (cMo oMm*)^-1 cMm, 4 x 4");
  m.def("pbvs_error", [](const Mat4& mstarMm) {
    const PbvsError e = pbvsError(toPose(mstarMm));
    return py::make_tuple(e.e, e.L);
  }, "the PBVS error e (6: m*t_m, m*thetau_m) and its interaction matrix L_e (6 x 6), paper eq. 6");

  m.def("run", [](const Scenario& s, const py::object& controller, const py::object& detector, const std::string& out,
                  bool video, bool plots) {
    const ModelPtr model = loadScenarioModel(s);
    checkScenarioAgainstModel(s, *model, video);
    std::string cname = "built-in", dname = "aruco";
    if (out.empty()) {
      RunOptions opt;
      chooseController(controller, opt.controller, cname);
      chooseDetector(detector, opt.detector, dname);
      const RunResult r = runScenario(model, s, opt);
      return resultToPython(r, s, cname, s.perception.looksAtImages() ? dname : "none");
    }
    RunDirectoryOptions o;
    chooseController(controller, o.controller, o.controller_name);
    chooseDetector(detector, o.detector, o.detector_name);
    o.quiet = true;
    o.video = video;
    o.plots = plots;
    py::dict d;
    d["exit_code"] = runToDirectory(model, s, out, o);
    return d;
  }, py::arg("scenario"), py::arg("controller"), py::arg("detector"), py::arg("out"), py::arg("video"), py::arg("plots"));

  py::class_<PySession>(m, "Session")
      .def(py::init<const Scenario&, const py::object&>(), py::arg("scenario"), py::arg("detector"))
      .def("params", &PySession::params)
      .def("kinematics", &PySession::kinematics)
      .def("observe", &PySession::observe, py::arg("image") = false)
      .def("step", &PySession::step)
      .def("finish", &PySession::finish);

  m.def("sweep", [](const std::string& campaign, const std::string& out, int jobs, const py::object& controller,
                    bool force) {
    const Campaign c = loadCampaign(campaign);
    SweepOptions so;
    so.out = out;
    so.jobs = jobs;
    so.progress = false;
    so.force = force;
    so.executable = "";
    if (!controller.is_none()) {
      LoadedController l;
      chooseController(controller, l.factory, l.name);
      so.controller = l;
      // A Python controller is one object: each run gets it fresh in a
      // process of its own, as the docstring promises (a worker that ran
      // draw after draw would hand it the last run's state).
      so.reuse_workers = py::isinstance<py::str>(controller);
    }
    const SweepResult r = runSweep(c, so);
    py::dict d;
    d["runs"] = r.runs;
    d["ran"] = r.ran;
    d["skipped"] = r.skipped;
    d["successes"] = r.successes;
    d["crashed"] = r.crashed;
    d["hung"] = r.hung;
    d["unfinished"] = r.unfinished;
    d["wall_s"] = r.wall_s;
    return d;
  });
  m.def("report", [](const std::string& dir) {
    ReportOptions ro;
    ro.plots = false;
    ro.quiet = true;
    const CampaignReport rep = writeCampaignReport(dir, ro).report;
    py::dict d;
    d["summary_json"] = rep.summary.dump();
    d["table"] = rep.table;
    return d;
  });
}
