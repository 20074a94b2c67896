#include "reemvs/scenario/scenario.hpp"

#include "reemvs/core/schema.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include "reemvs/core/data_dir.hpp"
#include "reemvs/core/errors.hpp"
#include "reemvs/scenario/yaml_input.hpp"

namespace reemvs {

std::map<std::string, double> initialGraspPoseStep2() {
  return {{"torso_1", 0.0},       {"torso_2", 0.15},     {"head_1", -0.4},      {"head_2", 0.47},
          {"arm_right_1", 0.35},  {"arm_right_2", 0.67}, {"arm_right_3", -0.35}, {"arm_right_4", 1.65},
          {"arm_right_5", -0.3},  {"arm_right_6", 0.0},  {"arm_right_7", 0.5},  {"arm_left_1", -0.4},
          {"arm_left_2", 0.6},    {"arm_left_3", -0.1},  {"arm_left_4", 0.6109}, {"arm_left_5", 0.0},
          {"arm_left_6", 0.0},    {"arm_left_7", 0.0}};
}

std::filesystem::path Scenario::modelPath() const {
  if (model.is_absolute()) return model;
  const std::filesystem::path here = (file.empty() ? std::filesystem::current_path() : file.parent_path()) / model;
  const bool defaulted = model == kDefaultModel && !key_lines.count("model") && !key_overrides.count("model");
  std::error_code ec;
  if (defaulted && !std::filesystem::exists(here, ec)) {
    const std::filesystem::path shipped = dataDir() / "models" / model.filename();
    if (std::filesystem::exists(shipped, ec)) return shipped;
  }
  return here;
}

Pose Scenario::goal() const {
  const auto& q = goal_quaternion_xyzw;
  return makePose(rotationFromQuaternionXYZW(q[0], q[1], q[2], q[3]), goal_translation);
}

Pose Scenario::objectPose() const {
  return makePose(Eigen::AngleAxisd(object_yaw_deg * M_PI / 180.0, Vec3::UnitZ()).toRotationMatrix(),
                  object_position);
}

VecX Scenario::initialQ() const {
  VecX q = VecX::Zero(static_cast<Eigen::Index>(kReemJointNames.size()));
  for (const auto& [name, v] : initial_q) q[reemJointIndex(name)] = v;
  return q;
}

VecX Scenario::encoderBias() const {
  VecX b = VecX::Zero(static_cast<Eigen::Index>(kReemJointNames.size()));
  for (const auto& [name, v] : encoders.bias) b[reemJointIndex(name)] = v;
  return b;
}

std::map<std::string, double> Scenario::encoderBiasBound() const {
  std::map<std::string, double> out;
  for (const auto& name : kReemJointNames) {
    const auto own = encoders.bias_bound_by_joint_rad.find(std::string(name));
    const double b = own != encoders.bias_bound_by_joint_rad.end() ? own->second : encoders.bias_bound_rad;
    if (b > 0) out[std::string(name)] = b;
  }
  return out;
}

RobustParams Scenario::robustParams() const {
  RobustParams p = robust;
  p.bias_bound = encoderBiasBound();
  return p;
}

bool Scenario::isGazeJoint(int j) const {
  const auto& neck = gaze.params.joints.indices();
  return std::find(neck.begin(), neck.end(), j) != neck.end();
}

namespace {

// ---------------------------------------------------------------------------
// The schema, once.  visitSchema() walks every key of a scenario in file
// order, with its range and its cross-checks; three archives walk it:
//   Reader   parses YAML into a default-constructed Scenario (the struct's
//            initialisers are the defaults: stated nowhere else), with file,
//            key and line in every error;
//   Writer   emits the resolved YAML (toYaml);
//   KeyList  collects the key paths (scenarioKeys()).
// An archive offers: number, integer, seed, boolean, text, choice (an enum,
// spelled from its name table), vector<N>, jointMap, jointList, model,
// section, optionalSection, list, require.
// ---------------------------------------------------------------------------

// Lists a scenario may hold: a file is written by hand or a script, not a log.
constexpr size_t kMaxListEntries = 1000;


template <class A>
void visitGain(A& a, GainParams& g) {
  const Range gain = above(0, 100, "0 < lambda <= 100 1/s");
  a.number("lambda", g.lambda, gain);
  // The adaptive gain: a section that exists only when enabled.
  a.optionalSection("adaptive_gain", g.adaptive, [&](auto& s) {
    s.boolean("enabled", g.adaptive);
    s.number("lambda_zero", g.lambda_zero, gain);
    s.number("lambda_inf", g.lambda_inf, gain);
    s.number("slope_zero", g.slope_zero, above(0, 1e4, "0 < slope <= 1e4"));
  });
}

template <class A>
void visitCamera(A& c, CameraConfig& cam) {
  c.text("name", cam.name);
  c.number("rate_hz", cam.rate_hz, Range{[](double v) { return v > 0 && v <= 1000; }, "0 < rate <= 1000"});
  const Range size{[](double v) { return v >= 16 && v <= 4096; }, "16..4096"};
  c.integer("width", cam.width, size);
  c.integer("height", cam.height, size);
  c.number("latency_s", cam.latency_s, between(0, 1, "0..1 s"));
  c.number("exposure_s", cam.exposure_s, between(0, 0.5, "0..0.5 s"));
  c.require("exposure_s", cam.exposure_s < 1.0 / cam.rate_hz, "the exposure must end before the next frame (< 1 / rate_hz)");
  c.integer("blur_subframes", cam.blur_subframes, between(1, 64, "1..64"));
  c.section("render", [&](auto& f) {
    f.boolean("shadows", cam.render.shadows);
    f.boolean("reflections", cam.render.reflections);
    f.boolean("skybox", cam.render.skybox);
  });
  visitSchema(c, cam.effects);  // perception/image_chain.hpp
  c.vector("mount_offset_m", cam.mount_offset_m, between(-0.1, 0.1, "|x| <= 0.1 m"));
  c.vector("mount_offset_deg", cam.mount_offset_deg, between(-10, 10, "|r_i| <= 10 deg"));
}

// What the robot perceives with: the detector or ideal perception, the hand's
// markers, the tracker's hold, the believed calibration, ideal perception's rules.
template <class A>
void visitPerception(A& p, PerceptionConfig& pc) {
  p.choice("mode", pc.mode);
  p.choice("hand_markers", pc.hand_markers);
  p.number("hold_time_s", pc.hold_time_s, between(0, 3600, "0..3600 s"));
  p.boolean("follow_markers", pc.follow_markers);
  p.number("set_plate_gate_deg", pc.set_plate_gate_deg, between(0, 90, "0..90 deg"));
  p.section("calibration", [&](auto& k) {
    k.number("focal_scale", pc.calibration.focal_scale, between(0.5, 2, "0.5..2"));
    k.vector("principal_offset_px", pc.calibration.principal_offset_px, between(-100, 100, "|x| <= 100 px"));
    k.vector("distortion_offset", pc.calibration.distortion_offset, between(-2, 2, "|k_i| <= 2"));
  });
  p.section("ideal", [&](auto& i) {
    IdealPerceptionParams& ip = pc.ideal;
    i.choice("noise", ip.noise);
    i.number("translation_noise_std", ip.translation_noise_std, between(0, 1, "0..1 m"));
    i.number("rotation_noise_std", ip.rotation_noise_std, between(0, 1, "0..1 rad"));
    i.number("dropout_probability", ip.dropout_probability, kProbability);
    i.boolean("occlusion", ip.occlusion);
    i.number("max_incidence_deg", ip.max_incidence_deg, Range{[](double v) { return v > 0 && v <= 90; }, "0 < deg <= 90"});
    i.number("min_width_px", ip.min_width_px, between(0, 1000, "0..1000 px"));
    const auto band = [&](auto& b, MissedBand& x) {
      b.integer("marker", x.marker, between(0, 1023, "an ArUco id, 0..1023"));
      b.number("from_deg", x.from_deg, between(0, 90, "0..90 deg"));
      b.number("to_deg", x.to_deg, between(0, 90, "0..90 deg"));
      b.require("to_deg", x.to_deg > x.from_deg, "to_deg must exceed from_deg", /*at_mapping=*/true);
      b.choice("angle", x.angle);
    };
    i.list("missed_bands", ip.missed_bands, band);
    i.list("aruco_bands", ip.aruco_bands, band);
  });
}

// Beyond the paper (control/acquisition.hpp).
template <class A>
void visitRobust(A& r, RobustParams& rp) {
  r.boolean("limit_guard", rp.limit_guard.enabled);
  r.number("limit_margin_rad", rp.limit_guard.margin, between(0, 0.5, "0..0.5 rad"));
  r.number("neck_limit_margin_rad", rp.neck_limit_margin, between(0, 0.5, "0..0.5 rad"));
  r.number("limit_gain", rp.limit_guard.gain, above(0, 1000, "0 < gain <= 1000 1/s"));
  r.boolean("object_memory", rp.object_memory);
  r.boolean("hand_memory", rp.hand_memory);
  r.boolean("acquisition", rp.acquisition);
  r.boolean("acquisition_reach", rp.acquisition_reach);
  r.boolean("acquisition_clear", rp.acquisition_clear);
  r.number("acquisition_timeout_s", rp.acquisition_timeout_s, above(0, 1e5, "0 < T <= 1e5 s"));
  r.boolean("acquisition_timeout_from_scan", rp.acquisition_timeout_from_scan);
  r.boolean("memory_gate", rp.memory_gate);
  r.boolean("hand_view", rp.hand_view);
  r.number("hand_view_deg", rp.hand_view_deg, between(0, 89, "0..89 deg"));
  r.number("hand_view_gain", rp.hand_view_gain, between(0, 100, "0..100 1/s"));
  r.boolean("view_plan", rp.view_plan);
  r.number("view_plan_gain", rp.view_plan_gain, between(0, 100, "0..100 1/s"));
  r.boolean("view_plan_reconfigure", rp.view_plan_reconfigure);
  const Range head = between(-2 * M_PI, 2 * M_PI, "|q| <= 2 pi rad");
  r.vector("scan_pan", rp.scan_pan, head);
  r.require("scan_pan", rp.scan_pan[0] < rp.scan_pan[1], "[min, max] with min < max");
  r.vector("scan_tilt", rp.scan_tilt, head);
  r.require("scan_tilt", rp.scan_tilt[0] < rp.scan_tilt[1], "[min, max] with min < max");
}

template <class A>
void visitSchema(A& a, Scenario& s) {
  a.text("name", s.name);
  a.require("name", safeName(s.name),
            "a name is one directory name: letters, digits, '_', '-', '.', at most 100 characters, not '.' or '..'");
  a.model("model", s);
  a.number("timestep_s", s.timestep_s, between(1e-5, 0.01, "1e-5 <= dt <= 0.01"));
  a.seed("seed", s.seed);
  a.jointMap("initial_q", s.initial_q, between(-2 * M_PI, 2 * M_PI, "|q| <= 2 pi rad; the model's range is checked too"),
             /*every_joint=*/true);
  a.section("object", [&](auto& o) {
    o.vector("position", s.object_position, between(-10, 10, "|x| <= 10 m"));
    o.number("yaw_deg", s.object_yaw_deg, between(-3600, 3600, "|yaw| <= 3600 deg"));
  });
  a.section("goal", [&](auto& g) {
    g.vector("translation", s.goal_translation, between(-2, 2, "|x| <= 2 m"));
    g.vector("quaternion_xyzw", s.goal_quaternion_xyzw, between(-10, 10, "|q_i| <= 10 (normalised)"));
    g.require("quaternion_xyzw", s.goal_quaternion_xyzw.norm() >= 1e-6, "zero quaternion");
  });
  a.section("camera", [&](auto& c) { visitCamera(c, s.camera); });
  a.section("lighting", [&](auto& l) {
    l.number("scale", s.lighting.scale, between(0, 10, "0..10"));
    l.vector("colour", s.lighting.colour, between(0, 10, "0..10 per channel"));
    l.number("ambient_scale", s.lighting.ambient_scale, between(0, 10, "0..10"));
    l.number("turn_deg", s.lighting.turn_deg, between(-360, 360, "|turn| <= 360 deg"));
    l.integer("count", s.lighting.count, between(0, LightingConfig::kAllLights, "0..100"));
  });
  a.section("appearance", [&](auto& ap) {
    const Range scale = between(0, 10, "0..10 per channel");
    ap.vector("table_colour", s.appearance.table_colour, scale);
    ap.vector("object_colour", s.appearance.object_colour, scale);
    ap.vector("floor_colour", s.appearance.floor_colour, scale);
  });
  a.list("distractors", s.distractors, [&](auto& e, Distractor& x) {
    e.choice("shape", x.shape);
    e.vector("size_m", x.size_m, between(0.005, 1, "0.005..1 m"));
    e.require("size_m", x.shape != DistractorShape::Cylinder || x.size_m.x() == x.size_m.y(),
              "a cylinder's size is [diameter, diameter, height]: x and y equal");
    e.vector("position", x.position, between(-10, 10, "|x| <= 10 m"));
    e.number("yaw_deg", x.yaw_deg, between(-3600, 3600, "|yaw| <= 3600 deg"));
    e.vector("colour", x.colour, between(0, 1, "0..1 per channel"));
    e.integer("marker_id", x.marker_id, between(-1, 1023, "-1 (none) or an ArUco id, 0..1023"));
    e.require("marker_id", !isSceneMarkerId(x.marker_id),
              "the object's and the hand's ids are the scene's own markers: a distractor shows another id");
    e.number("from_s", x.from_s, between(0, 1e5, "0..1e5 s"));
    e.number("until_s", x.until_s, between(0, 1e5, "0..1e5 s"));
    e.require("until_s", x.until_s > x.from_s, "until_s must exceed from_s", /*at_mapping=*/true);
  });
  a.section("perception", [&](auto& p) { visitPerception(p, s.perception); });
  a.section("encoders", [&](auto& e) {
    e.jointMap("bias", s.encoders.bias,
               Range{[](double v) { return std::abs(v) <= kMaxEncoderBias; }, "|bias| <= 0.5 rad"}, false);
    e.number("bias_bound_rad", s.encoders.bias_bound_rad, between(0, kMaxEncoderBias, "0..0.5 rad"));
    e.jointMap("bias_bound_by_joint_rad", s.encoders.bias_bound_by_joint_rad, between(0, kMaxEncoderBias, "0..0.5 rad"),
               false);
    e.number("noise_std", s.encoders.noise_std, between(0, 0.5, "0..0.5 rad"));
    e.number("resolution", s.encoders.resolution, between(0, 0.5, "0..0.5 rad"));
  });
  a.section("motors", [&](auto& m) {
    for (auto [key, g] : {std::pair{"torso", &s.motors.torso}, std::pair{"arm", &s.motors.arm},
                          std::pair{"head", &s.motors.head}})
      m.section(key, [&](auto& gr) {
        gr.number("ki", g->ki, between(0, 1e6, "0..1e6 N m / rad"));
        gr.number("lag_s", g->lag_s, between(0, 10, "0..10 s"));
      });
  });
  a.section("control", [&](auto& c) {
    c.number("rate_hz", s.control.rate_hz,
             Range{[](double v) { return v == 0 || (v >= 0.1 && v <= 10000); }, "0 (on each image) or 0.1..10000 Hz"});
  });
  a.section("hand", [&](auto& h) {
    HandTaskParams& p = s.hand.params;
    h.boolean("enabled", s.hand.enabled);
    h.jointList("joints", p.joints);
    visitGain(h, p.gain);
    h.number("max_velocity", p.max_velocity, above(0, 10, "0 < v <= 10 rad/s"));
    h.choice("error_source", s.hand.error_source);
    h.choice("projector", p.projector.type);
    h.number("e0", p.projector.e0, between(0, 100, "0..100"));
    h.number("e1", p.projector.e1, above(0, 100, "0 < e1 <= 100"));
    h.require("e1", p.projector.e1 > p.projector.e0, "e1 must exceed e0");
    h.section("jla", [&](auto& j) {
      j.number("rho", p.jla.rho, Range{[](double v) { return v > 0 && v < 0.5; }, "0 < rho < 0.5"});
      j.number("rho1", p.jla.rho1, Range{[](double v) { return v > 0 && v <= 1; }, "0 < rho1 <= 1"});
      j.number("lambda_tune", p.jla.lambda_tune, Range{[](double v) { return v >= 0 && v <= 1; }, "0..1"});
    });
  });
  a.section("gaze", [&](auto& g) {
    g.boolean("enabled", s.gaze.enabled);
    g.number("lambda", s.gaze.params.lambda, above(0, 100, "0 < lambda <= 100 1/s"));
    g.number("max_velocity", s.gaze.params.max_velocity, above(0, 10, "0 < v <= 10 rad/s"));
    g.choice("feed_forward", s.gaze.params.feed_forward);
    g.vector("desired", s.gaze.params.desired, between(-2, 2, "|x| <= 2 (normalised image coordinates)"));
  });
  a.section("robust", [&](auto& r) { visitRobust(r, s.robust); });
  a.list("events", s.events, [&](auto& e, Event& x) {
    e.choice("type", x.type);
    e.choice("marker", x.marker);
    e.number("start_s", x.start_s, between(0, 1e5, "0..1e5 s"));
    e.number("end_s", x.end_s, between(0, 1e5, "0..1e5 s"));
    e.require("end_s", x.end_s > x.start_s, "end_s must exceed start_s", /*at_mapping=*/true);
  });
  a.section("stop", [&](auto& st) {
    st.number("duration_s", s.stop.duration_s, above(0, 1e5, "0 < T <= 1e5 s"));
    st.number("converged_translation_m", s.stop.converged_translation_m, above(0, 1, "0 < e <= 1 m"));
    st.number("converged_rotation_rad", s.stop.converged_rotation_rad, above(0, M_PI, "0 < e <= pi rad"));
    st.number("converged_hold_s", s.stop.converged_hold_s, between(0, 1e5, "0..1e5 s"));
    st.choice("filter", s.stop.filter);
    st.number("filter_window_s", s.stop.filter_window_s, above(0, 1e5, "0 < T <= 1e5 s"));
    st.number("filter_max_window_s", s.stop.filter_max_window_s, above(0, 1e5, "0 < T <= 1e5 s"));
    st.boolean("check_feasibility", s.stop.check_feasibility);
    st.require("filter_max_window_s", s.stop.filter_max_window_s >= s.stop.filter_window_s,
               "the longest window must be at least filter_window_s");
  });
}

// --- Reader: strict, over one YAML mapping; an error for every key the
// schema does not visit.
class Reader {
 public:
  Reader(YAML::Node node, std::string path, const std::string& file) : node_(node), path_(std::move(path)), file_(file) {
    if (node_ && !node_.IsNull() && !node_.IsMap()) fail(path_, node_, "expected a mapping");
    checkKeys(node_, path_, file_);
  }

  // Every key of a mapping a scalar, none twice (yaml-cpp keeps both and
  // answers the first; most readers take the last: refuse instead).
  static void checkKeys(const YAML::Node& map, const std::string& path, const std::string& file) {
    if (!map || !map.IsMap()) return;
    std::map<std::string, int> seen;
    for (auto it = map.begin(); it != map.end(); ++it) {
      const int line = it->first.Mark().line + 1;
      if (!it->first.IsScalar()) throw InputError(file, path, line, "expected a scalar key (a name), got a " +
                                                      std::string(it->first.IsMap() ? "mapping" : "list"));
      const std::string k = it->first.Scalar();
      const std::string kp = path.empty() ? k : path + "." + k;
      if (const auto d = seen.find(k); d != seen.end())
        throw InputError(file, kp, line, "key given twice (lines " + std::to_string(d->second) + " and " + std::to_string(line) + ")");
      seen[k] = line;
    }
  }

  [[noreturn]] void fail(const std::string& key, const YAML::Node& at, const std::string& what) const {
    const int line = at ? at.Mark().line + 1 : (node_ ? node_.Mark().line + 1 : 0);
    throw InputError(file_, key, line > 0 ? line : 0, what);
  }

  void number(const std::string& key, double& v, const Range& range) {
    YAML::Node n = raw(key);
    if (!n) return;
    if (!n.IsScalar()) fail(keyPath(key), n, "expected a number");
    double x = 0;
    try {
      x = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(keyPath(key), n, "expected a number, got '" + n.Scalar() + "'");
    }
    if (!std::isfinite(x)) fail(keyPath(key), n, "expected a finite number");
    if (range.ok && !range.ok(x))
      fail(keyPath(key), n, std::string("out of range: ") + std::to_string(x) + " (" + range.text + ")");
    v = x;
  }

  void integer(const std::string& key, int& v, const Range& range) {
    YAML::Node n = raw(key);
    if (!n) return;
    int x = 0;
    try {
      if (!n.IsScalar()) throw YAML::Exception(n.Mark(), "");
      x = n.as<int>();
    } catch (const YAML::Exception&) {
      fail(keyPath(key), n, "expected an integer");
    }
    if (range.ok && !range.ok(x))
      fail(keyPath(key), n, std::string("out of range: ") + std::to_string(x) + " (" + range.text + ")");
    v = x;
  }

  void seed(const std::string& key, std::uint64_t& v) {
    YAML::Node n = raw(key);
    if (!n) return;
    try {
      if (!n.IsScalar() || n.Scalar().starts_with("-")) throw YAML::Exception(n.Mark(), "");
      v = n.as<std::uint64_t>();
    } catch (const YAML::Exception&) {
      fail(keyPath(key), n, "expected a non-negative integer");
    }
  }

  void boolean(const std::string& key, bool& v) {
    YAML::Node n = raw(key);
    if (!n) return;
    try {
      if (!n.IsScalar()) throw YAML::Exception(n.Mark(), "");
      v = n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(keyPath(key), n, "expected true or false");
    }
  }

  void text(const std::string& key, std::string& v, const std::vector<std::string>& allowed = {}) {
    YAML::Node n = raw(key);
    if (!n) return;
    if (!n.IsScalar()) fail(keyPath(key), n, "expected a string");
    const std::string x = n.Scalar();
    if (!validUtf8(x)) fail(keyPath(key), n, "not valid UTF-8");
    if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), x) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      unknownValue(key, n, x, list);
    }
    v = x;
  }

  template <class E>
  void choice(const std::string& key, E& v) {
    YAML::Node n = raw(key);
    if (!n) return;
    if (!n.IsScalar()) fail(keyPath(key), n, "expected a string");
    const auto e = enumFromName<E>(n.Scalar());
    if (!e) unknownValue(key, n, n.Scalar(), enumNameList<E>());
    v = *e;
  }

  void model(const std::string& key, Scenario& s) {
    std::string m = s.model.string();
    text(key, m);
    s.model = m;
  }

  template <int N>
  void vector(const std::string& key, Eigen::Matrix<double, N, 1>& v, const Range& range) {
    YAML::Node n = raw(key);
    if (!n) return;
    if (!n.IsSequence() || n.size() != N) fail(keyPath(key), n, "expected a list of " + std::to_string(N) + " numbers");
    for (int i = 0; i < N; ++i) {
      try {
        v[i] = n[i].as<double>();
      } catch (const YAML::Exception&) {
        fail(keyPath(key), n[i], "expected a number");
      }
      if (!std::isfinite(v[i])) fail(keyPath(key), n[i], "expected a finite number");
      if (range.ok && !range.ok(v[i]))
        fail(keyPath(key), n[i], std::string("out of range: ") + std::to_string(v[i]) + " (" + range.text + ")");
    }
  }

  // Joint name -> number, merged over the default, joint names checked.
  void jointMap(const std::string& key, std::map<std::string, double>& v, const Range& range, bool /*every_joint*/) {
    YAML::Node n = raw(key);
    if (!n) return;
    if (!n.IsMap()) fail(keyPath(key), n, "expected a mapping of joint names to numbers");
    Reader sub(n, keyPath(key), file_);  // checks the keys: scalars, none twice
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string j = it->first.as<std::string>();
      if (reemJointIndex(j) < 0) fail(keyPath(key) + "." + j, it->first, "unknown joint '" + j + "'");
      double x = 0.0;
      sub.number(j, x, range);
      v[j] = x;
    }
  }

  void jointList(const std::string& key, JointSet& v) {
    YAML::Node n = raw(key);
    if (!n) return;
    if (!n.IsSequence() || n.size() == 0) fail(keyPath(key), n, "expected a non-empty list of joint names");
    std::vector<std::string> out;
    for (size_t i = 0; i < n.size(); ++i) {
      if (!n[i].IsScalar()) fail(keyPath(key), n[i], "expected a joint name");
      const std::string j = n[i].Scalar();
      if (reemJointIndex(j) < 0) fail(keyPath(key), n[i], "unknown joint '" + j + "'");
      if (std::find(out.begin(), out.end(), j) != out.end()) fail(keyPath(key), n[i], "joint '" + j + "' listed twice");
      out.push_back(j);
    }
    v = JointSet(out);
  }

  template <class F>
  void section(const std::string& key, F&& visit) {
    Reader c(raw(key), keyPath(key), file_);
    visit(c);
    c.finish();
  }

  // A section whose presence turns `present` on (its own keys may turn it off again).
  template <class F>
  void optionalSection(const std::string& key, bool& present, F&& visit) {
    if (has(key)) present = true;
    section(key, visit);
  }

  template <class T, class F>
  void list(const std::string& key, std::vector<T>& v, F&& visit) {
    YAML::Node n = raw(key);
    if (!n) return;
    if (!n.IsSequence()) fail(keyPath(key), n, "expected a list");
    if (n.size() > kMaxListEntries) fail(keyPath(key), n, "more than " + std::to_string(kMaxListEntries) + " entries");
    v.clear();
    for (size_t i = 0; i < n.size(); ++i) {
      Reader e(n[i], keyPath(key) + "[" + std::to_string(i) + "]", file_);
      T x{};
      visit(e, x);
      e.finish();
      v.push_back(x);
    }
  }

  // A check across keys, reported at `key` (or at this mapping with at_mapping).
  void require(const std::string& key, bool ok, const std::string& what, bool at_mapping = false) {
    if (ok) return;
    fail(keyPath(key), at_mapping ? node_ : raw(key), what);
  }

  void finish() const {
    if (!node_ || !node_.IsMap()) return;
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      const std::string k = it->first.as<std::string>();
      if (used_.count(k)) continue;
      const std::string near = nearestName(k, std::vector<std::string>(used_.begin(), used_.end()));
      fail(keyPath(k), it->first, near.empty() ? "unknown key" : "unknown key (did you mean '" + near + "'?)");
    }
  }

 private:
  std::string keyPath(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  bool has(const std::string& key) const { return node_ && node_.IsMap() && node_[key]; }
  YAML::Node raw(const std::string& key) {
    used_.insert(key);
    return has(key) ? node_[key] : YAML::Node(YAML::NodeType::Undefined);
  }
  [[noreturn]] void unknownValue(const std::string& key, const YAML::Node& n, const std::string& v,
                                 const std::string& list) const {
    fail(keyPath(key), n, "unknown value '" + v + "' (expected one of: " + list + ")");
  }

  YAML::Node node_;
  std::string path_;
  const std::string& file_;
  std::set<std::string> used_;
};

// The shortest decimal text that reads back as exactly v (0.03, not
// yaml-cpp's 0.029999999999999999): the resolved YAML is for people too.
std::string shortest(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// --- Writer: the resolved YAML, every key, in schema order.
class Writer {
 public:
  explicit Writer(YAML::Emitter& y) : y_(y) {}
  void number(const char* key, double v, const Range&) { y_ << YAML::Key << key << YAML::Value << shortest(v); }
  void integer(const char* key, int v, const Range&) { y_ << YAML::Key << key << YAML::Value << v; }
  void seed(const char* key, std::uint64_t v) { y_ << YAML::Key << key << YAML::Value << v; }
  void boolean(const char* key, bool v) { y_ << YAML::Key << key << YAML::Value << v; }
  void text(const char* key, const std::string& v, const std::vector<std::string>& = {}) {
    y_ << YAML::Key << key << YAML::Value << v;
  }
  template <class E>
  void choice(const char* key, E v) {
    y_ << YAML::Key << key << YAML::Value << nameOf(v);
  }
  void model(const char* key, const Scenario& s) {
    y_ << YAML::Key << key << YAML::Value << std::filesystem::absolute(s.modelPath()).lexically_normal().string();
  }
  template <int N>
  void vector(const char* key, const Eigen::Matrix<double, N, 1>& v, const Range&) {
    y_ << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (int i = 0; i < N; ++i) y_ << shortest(v[i]);
    y_ << YAML::EndSeq;
  }
  void jointMap(const char* key, const std::map<std::string, double>& v, const Range&, bool every_joint) {
    y_ << YAML::Key << key << YAML::Value << YAML::BeginMap;
    if (every_joint) {
      for (auto n : kReemJointNames) {
        const auto it = v.find(std::string(n));
        y_ << YAML::Key << std::string(n) << YAML::Value << shortest(it == v.end() ? 0.0 : it->second);
      }
    } else {
      for (const auto& [k, x] : v) y_ << YAML::Key << k << YAML::Value << shortest(x);
    }
    y_ << YAML::EndMap;
  }
  void jointList(const char* key, const JointSet& v) { y_ << YAML::Key << key << YAML::Value << YAML::Flow << v.names(); }
  template <class F>
  void section(const char* key, F&& visit) {
    y_ << YAML::Key << key << YAML::Value << YAML::BeginMap;
    visit(*this);
    y_ << YAML::EndMap;
  }
  template <class F>
  void optionalSection(const char* key, bool present, F&& visit) {
    if (present) section(key, visit);
  }
  template <class T, class F>
  void list(const char* key, std::vector<T>& v, F&& visit) {
    y_ << YAML::Key << key << YAML::Value << YAML::BeginSeq;
    for (T& x : v) {
      y_ << YAML::BeginMap;
      visit(*this, x);
      y_ << YAML::EndMap;
    }
    y_ << YAML::EndSeq;
  }
  void require(const char*, bool, const char*, bool = false) {}

 private:
  YAML::Emitter& y_;
};

// --- KeyList: every key path of the schema.
class KeyList {
 public:
  KeyList(std::set<std::string>& out, std::string path = "") : out_(out), path_(std::move(path)) {}
  template <class... T>
  void number(const char* key, T&&...) { add(key); }
  template <class... T>
  void integer(const char* key, T&&...) { add(key); }
  template <class... T>
  void seed(const char* key, T&&...) { add(key); }
  template <class... T>
  void boolean(const char* key, T&&...) { add(key); }
  template <class... T>
  void text(const char* key, T&&...) { add(key); }
  template <class... T>
  void choice(const char* key, T&&...) { add(key); }
  template <class... T>
  void model(const char* key, T&&...) { add(key); }
  template <class... T>
  void vector(const char* key, T&&...) { add(key); }
  template <class... T>
  void jointMap(const char* key, T&&...) { add(key); }
  template <class... T>
  void jointList(const char* key, T&&...) { add(key); }
  template <class F>
  void section(const char* key, F&& visit) {
    add(key);
    KeyList c(out_, keyPath(key));
    visit(c);
  }
  template <class F>
  void optionalSection(const char* key, bool, F&& visit) { section(key, visit); }
  template <class T, class F>
  void list(const char* key, std::vector<T>&, F&&) { add(key); }  // items are not key paths
  void require(const char*, bool, const char*, bool = false) {}

 private:
  std::string keyPath(const char* key) const { return path_.empty() ? key : path_ + "." + key; }
  void add(const char* key) { out_.insert(keyPath(key)); }
  std::set<std::string>& out_;
  std::string path_;
};

void recordKeyLines(const YAML::Node& node, const std::string& prefix, std::map<std::string, int>& out) {
  if (node.IsSequence()) {  // a list's mappings: "distractors[0].marker_id"
    for (size_t i = 0; i < node.size(); ++i) recordKeyLines(node[i], prefix + "[" + std::to_string(i) + "]", out);
    return;
  }
  if (!node.IsMap()) return;
  for (const auto& kv : node) {
    const std::string key = prefix.empty() ? kv.first.as<std::string>() : prefix + "." + kv.first.as<std::string>();
    out[key] = kv.first.Mark().line + 1;
    recordKeyLines(kv.second, key, out);
  }
}

// The `--set` argument an error at `key` belongs to: the override of the key,
// of a mapping above it ("camera={width: 1280}") or of a key below it
// ("hand.lambda.x=1" makes hand.lambda a mapping).  The most specific wins
// (map order puts "camera" before "camera.width"); nullptr when none.
const std::string* overrideOf(const std::map<std::string, std::string>& overrides, const std::string& key) {
  const std::string* found = nullptr;
  for (const auto& [k, arg] : overrides)
    if (key == k || key.rfind(k + ".", 0) == 0 || key.rfind(k + "[", 0) == 0 || k.rfind(key + ".", 0) == 0) found = &arg;
  return found;
}

}  // namespace

int Scenario::lineOf(const std::string& key) const {
  const auto it = key_lines.find(key);
  return it == key_lines.end() ? 0 : it->second;
}

InputError Scenario::errorAt(const std::string& key, const std::string& what) const {
  if (const std::string* arg = overrideOf(key_overrides, key)) return InputError(*arg, key, 0, what);
  return InputError(file.string(), key, lineOf(key), what);
}

std::set<std::string> scenarioKeys() {
  std::set<std::string> keys;
  KeyList k(keys);
  Scenario s;
  visitSchema(k, s);
  return keys;
}

Scenario parseScenario(const std::string& yaml, const std::filesystem::path& file) {
  const std::string fname = file.string();
  YAML::Node root = parseOneDocument(normaliseLineBreaks(yaml), fname);
  Scenario s;
  s.file = file;
  s.name = file.stem().string();  // the default name
  if (root && !root.IsNull() && !root.IsMap())
    throw InputError(fname, "", root.Mark().line + 1, "expected a mapping of scenario keys (scenarios/reference.yaml)");
  if (!root || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);  // an empty file: every default
  Reader r(root, "", fname);
  visitSchema(r, s);
  r.finish();
  recordKeyLines(root, "", s.key_lines);
  std::error_code ec;
  const auto model_status = std::filesystem::status(s.modelPath(), ec);
  if (!std::filesystem::is_regular_file(model_status))
    throw InputError(fname, "model", root["model"] ? root["model"].Mark().line + 1 : 0,
                     (std::filesystem::exists(model_status) ? "not a regular file (a directory, FIFO or device): "
                                                            : "model file not found: ") +
                         s.modelPath().string());
  return s;
}

std::string toYaml(const Scenario& s) {
  YAML::Emitter y;
  y.SetDoublePrecision(17);
  y << YAML::BeginMap;
  Writer w(y);
  visitSchema(w, const_cast<Scenario&>(s));  // the Writer only reads
  y << YAML::EndMap;
  return std::string(y.c_str()) + "\n";
}

namespace {
std::string readScenarioText(const std::filesystem::path& file) { return readInputFile(file, "scenario"); }
}  // namespace

Scenario loadScenario(const std::filesystem::path& file) { return parseScenario(readScenarioText(file), file); }

Scenario loadScenario(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  const std::string text = readScenarioText(file);
  Scenario base = parseScenario(text, file);
  if (overrides.empty()) return base;
  YAML::Node root = YAML::Load(text);
  if (!root || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  std::map<std::string, std::string> applied;  // key path -> the argument that set it last
  for (const std::string& ov : overrides) {
    const std::string arg = "--set " + ov;
    const auto eq = ov.find('=');
    if (eq == std::string::npos || eq == 0) throw InputError(arg, "", 0, "expected KEY=VALUE, e.g. hand.lambda=0.3");
    const std::string key = ov.substr(0, eq);
    YAML::Node value;
    try {
      value = YAML::Load(normaliseLineBreaks(ov.substr(eq + 1)));
    } catch (const YAML::Exception& e) {
      throw InputError(arg, key, 0, std::string("value is not YAML: ") + e.what());
    }
    std::vector<std::string> parts;
    for (size_t p = 0, q; p <= key.size(); p = q + 1) {
      q = key.find('.', p);
      if (q == std::string::npos) q = key.size();
      if (q == p) throw InputError(arg, key, 0, "empty key part");
      parts.push_back(key.substr(p, q - p));
    }
    YAML::Node cur;
    cur.reset(root);
    std::string prefix;
    for (size_t i = 0; i + 1 < parts.size(); ++i) {
      if (!cur.IsMap()) throw InputError(arg, key, 0, "'" + prefix + "' is not a mapping");
      if (!cur[parts[i]] || cur[parts[i]].IsNull()) cur[parts[i]] = YAML::Node(YAML::NodeType::Map);
      YAML::Node next = cur[parts[i]];
      cur.reset(next);
      prefix += (prefix.empty() ? "" : ".") + parts[i];
    }
    if (!cur.IsMap()) throw InputError(arg, key, 0, "the parent of '" + parts.back() + "' is not a mapping");
    cur[parts.back()] = value;
    applied[key] = arg;
  }
  YAML::Emitter out;
  out << root;
  try {
    Scenario s = parseScenario(out.c_str(), file);
    s.key_lines = base.key_lines;  // lines in the file; overridden keys have none
    for (const auto& [key, arg] : applied) s.key_lines.erase(key);
    s.key_overrides = std::move(applied);
    return s;
  } catch (const InputError& e) {
    // The file was valid, so the error is in an override: name the argument.
    const std::string* arg = overrideOf(applied, e.key());
    throw InputError(arg ? *arg : std::string("--set"), e.key(), 0, e.detail());
  }
}

}  // namespace reemvs
