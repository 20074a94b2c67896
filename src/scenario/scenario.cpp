#include "reemvs/scenario/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include "reemvs/core/errors.hpp"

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
  return (file.empty() ? std::filesystem::current_path() : file.parent_path()) / model;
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

namespace {

// Strict reader over one YAML mapping: typed getters with defaults, and an
// error for every key that nobody asked for.
class Reader {
 public:
  // queried: if given, every key path looked up is added to it (scenarioKeys()).
  Reader(YAML::Node node, std::string path, const std::string& file, std::set<std::string>* queried = nullptr)
      : node_(node), path_(std::move(path)), file_(file), queried_(queried) {
    if (node_ && !node_.IsNull() && !node_.IsMap()) fail(path_, node_, "expected a mapping");
  }

  [[noreturn]] void fail(const std::string& key, const YAML::Node& at, const std::string& what) const {
    const int line = at ? at.Mark().line + 1 : (node_ ? node_.Mark().line + 1 : 0);
    throw InputError(file_, key, line > 0 ? line : 0, what);
  }

  std::string keyPath(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  bool has(const std::string& key) const { return node_ && node_.IsMap() && node_[key]; }

  YAML::Node raw(const std::string& key) {
    used_.insert(key);
    if (queried_) queried_->insert(keyPath(key));
    return has(key) ? node_[key] : YAML::Node(YAML::NodeType::Undefined);
  }

  double number(const std::string& key, double def, const std::function<bool(double)>& ok = nullptr,
                const char* range = "") {
    YAML::Node n = raw(key);
    if (!n) return def;
    double v = 0;
    if (!n.IsScalar()) fail(keyPath(key), n, "expected a number");
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(keyPath(key), n, "expected a number, got '" + n.Scalar() + "'");
    }
    if (!std::isfinite(v)) fail(keyPath(key), n, "expected a finite number");
    if (ok && !ok(v)) fail(keyPath(key), n, std::string("out of range: ") + std::to_string(v) + " (" + range + ")");
    return v;
  }

  int integer(const std::string& key, int def, const std::function<bool(int)>& ok = nullptr, const char* range = "") {
    YAML::Node n = raw(key);
    if (!n) return def;
    int v = 0;
    try {
      if (!n.IsScalar()) throw YAML::Exception(n.Mark(), "");
      v = n.as<int>();
    } catch (const YAML::Exception&) {
      fail(keyPath(key), n, "expected an integer");
    }
    if (ok && !ok(v)) fail(keyPath(key), n, std::string("out of range: ") + std::to_string(v) + " (" + range + ")");
    return v;
  }

  std::uint64_t seed(const std::string& key, std::uint64_t def) {
    YAML::Node n = raw(key);
    if (!n) return def;
    try {
      if (!n.IsScalar() || n.Scalar().starts_with("-")) throw YAML::Exception(n.Mark(), "");
      return n.as<std::uint64_t>();
    } catch (const YAML::Exception&) {
      fail(keyPath(key), n, "expected a non-negative integer");
    }
  }

  bool boolean(const std::string& key, bool def) {
    YAML::Node n = raw(key);
    if (!n) return def;
    try {
      if (!n.IsScalar()) throw YAML::Exception(n.Mark(), "");
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(keyPath(key), n, "expected true or false");
    }
  }

  std::string text(const std::string& key, const std::string& def, const std::vector<std::string>& allowed = {}) {
    YAML::Node n = raw(key);
    if (!n) return def;
    if (!n.IsScalar()) fail(keyPath(key), n, "expected a string");
    const std::string v = n.Scalar();
    if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(keyPath(key), n, "unknown value '" + v + "' (expected one of: " + list + ")");
    }
    return v;
  }

  template <int N>
  Eigen::Matrix<double, N, 1> vector(const std::string& key, const Eigen::Matrix<double, N, 1>& def) {
    YAML::Node n = raw(key);
    if (!n) return def;
    if (!n.IsSequence() || n.size() != N) fail(keyPath(key), n, "expected a list of " + std::to_string(N) + " numbers");
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) {
      try {
        v[i] = n[i].as<double>();
      } catch (const YAML::Exception&) {
        fail(keyPath(key), n[i], "expected a number");
      }
      if (!std::isfinite(v[i])) fail(keyPath(key), n[i], "expected a finite number");
    }
    return v;
  }

  // Mapping joint name -> number, with joint names checked.
  std::map<std::string, double> jointMap(const std::string& key, const std::map<std::string, double>& def,
                                         const std::function<bool(double)>& ok = nullptr, const char* range = "") {
    YAML::Node n = raw(key);
    if (!n) return def;
    if (!n.IsMap()) fail(keyPath(key), n, "expected a mapping of joint names to numbers");
    std::map<std::string, double> out = def;
    Reader sub(n, keyPath(key), file_);
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string j = it->first.as<std::string>();
      if (reemJointIndex(j) < 0) fail(keyPath(key) + "." + j, it->first, "unknown joint '" + j + "'");
      out[j] = sub.number(j, 0.0, ok, range);
    }
    return out;
  }

  std::vector<std::string> jointList(const std::string& key, const std::vector<std::string>& def) {
    YAML::Node n = raw(key);
    if (!n) return def;
    if (!n.IsSequence() || n.size() == 0) fail(keyPath(key), n, "expected a non-empty list of joint names");
    std::vector<std::string> out;
    for (size_t i = 0; i < n.size(); ++i) {
      if (!n[i].IsScalar()) fail(keyPath(key), n[i], "expected a joint name");
      const std::string j = n[i].Scalar();
      if (reemJointIndex(j) < 0) fail(keyPath(key), n[i], "unknown joint '" + j + "'");
      if (std::find(out.begin(), out.end(), j) != out.end()) fail(keyPath(key), n[i], "joint '" + j + "' listed twice");
      out.push_back(j);
    }
    return out;
  }

  Reader child(const std::string& key) { return Reader(raw(key), keyPath(key), file_, queried_); }

  void finish() const {
    if (!node_ || !node_.IsMap()) return;
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      const std::string k = it->first.as<std::string>();
      if (!used_.count(k)) fail(keyPath(k), it->first, "unknown key");
    }
  }

 private:
  YAML::Node node_;
  std::string path_;
  const std::string& file_;
  std::set<std::string>* queried_ = nullptr;
  std::set<std::string> used_;
};

const auto positive = [](double v) { return v > 0.0; };
const auto nonNegative = [](double v) { return v >= 0.0; };
const auto probability = [](double v) { return v >= 0.0 && v <= 1.0; };

// Largest encoder bias accepted: beyond this it is a wrong file, not a miscalibration.
constexpr double kMaxEncoderBias = 0.5;

GainParams readGain(Reader& r, const GainParams& def) {
  GainParams g = def;
  g.lambda = r.number("lambda", def.lambda, positive, "> 0");
  Reader a = r.child("adaptive_gain");
  if (r.has("adaptive_gain")) {
    g.adaptive = a.boolean("enabled", true);
    g.lambda_zero = a.number("lambda_zero", def.lambda_zero, positive, "> 0");
    g.lambda_inf = a.number("lambda_inf", def.lambda_inf, positive, "> 0");
    g.slope_zero = a.number("slope_zero", def.slope_zero, positive, "> 0");
  }
  a.finish();
  return g;
}

void recordKeyLines(const YAML::Node& node, const std::string& prefix, std::map<std::string, int>& out) {
  if (!node.IsMap()) return;
  for (const auto& kv : node) {
    const std::string key = prefix.empty() ? kv.first.as<std::string>() : prefix + "." + kv.first.as<std::string>();
    out[key] = kv.first.Mark().line + 1;
    recordKeyLines(kv.second, key, out);
  }
}

}  // namespace

int Scenario::lineOf(const std::string& key) const {
  const auto it = key_lines.find(key);
  return it == key_lines.end() ? 0 : it->second;
}

namespace {
// The `--set` argument an error at `key` belongs to: the override of the key,
// of a mapping above it ("camera={width: 1280}") or of a key below it
// ("hand.lambda.x=1" makes hand.lambda a mapping).  The most specific wins
// (map order puts "camera" before "camera.width"); nullptr when none.
const std::string* overrideOf(const std::map<std::string, std::string>& overrides, const std::string& key) {
  const std::string* found = nullptr;
  for (const auto& [k, arg] : overrides)
    if (key == k || key.rfind(k + ".", 0) == 0 || k.rfind(key + ".", 0) == 0) found = &arg;
  return found;
}
}  // namespace

InputError Scenario::errorAt(const std::string& key, const std::string& what) const {
  if (const std::string* arg = overrideOf(key_overrides, key)) return InputError(*arg, key, 0, what);
  return InputError(file.string(), key, lineOf(key), what);
}

namespace {
Scenario parse(const std::string& yaml, const std::filesystem::path& file, std::set<std::string>* queried);
}

Scenario parseScenario(const std::string& yaml, const std::filesystem::path& file) { return parse(yaml, file, nullptr); }

std::set<std::string> scenarioKeys() {
  std::set<std::string> keys;
  parse("name: keys\n", "keys.yaml", &keys);
  return keys;
}

namespace {
Scenario parse(const std::string& yaml, const std::filesystem::path& file, std::set<std::string>* queried) {
  const std::string fname = file.string();
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::ParserException& e) {
    throw InputError(fname, "", e.mark.line + 1, std::string("YAML syntax error: ") + e.msg);
  }
  Scenario s;
  s.file = file;
  s.initial_q = initialGraspPoseStep2();
  if (!root || root.IsNull()) return s;
  Reader r(root, "", fname, queried);
  s.name = r.text("name", file.stem().string());
  s.model = r.text("model", s.model.string());
  s.timestep_s = r.number("timestep_s", s.timestep_s, [](double v) { return v > 0 && v <= 0.01; }, "0 < dt <= 0.01");
  s.seed = r.seed("seed", s.seed);
  s.initial_q = r.jointMap("initial_q", s.initial_q);
  {
    Reader o = r.child("object");
    s.object_position = o.vector<3>("position", s.object_position);
    s.object_yaw_deg = o.number("yaw_deg", s.object_yaw_deg);
    o.finish();
  }
  {
    Reader g = r.child("goal");
    s.goal_translation = g.vector<3>("translation", s.goal_translation);
    s.goal_quaternion_xyzw = g.vector<4>("quaternion_xyzw", s.goal_quaternion_xyzw);
    if (s.goal_quaternion_xyzw.norm() < 1e-6) g.fail("goal.quaternion_xyzw", g.raw("quaternion_xyzw"), "zero quaternion");
    g.finish();
  }
  {
    Reader c = r.child("camera");
    s.camera.name = c.text("name", s.camera.name);
    s.camera.rate_hz = c.number("rate_hz", s.camera.rate_hz, [](double v) { return v > 0 && v <= 1000; }, "0 < rate <= 1000");
    s.camera.width = c.integer("width", s.camera.width, [](int v) { return v >= 16 && v <= 4096; }, "16..4096");
    s.camera.height = c.integer("height", s.camera.height, [](int v) { return v >= 16 && v <= 4096; }, "16..4096");
    s.camera.latency_s = c.number("latency_s", s.camera.latency_s, nonNegative, ">= 0");
    Reader f = c.child("render");
    s.camera.render.shadows = f.boolean("shadows", s.camera.render.shadows);
    s.camera.render.reflections = f.boolean("reflections", s.camera.render.reflections);
    s.camera.render.skybox = f.boolean("skybox", s.camera.render.skybox);
    f.finish();
    c.finish();
  }
  {
    Reader p = r.child("perception");
    const std::string mode = p.text("mode", "aruco", {"aruco", "ideal"});
    s.perception.mode = mode == "ideal" ? PerceptionMode::Ideal : PerceptionMode::Aruco;
    s.perception.hold_time_s = p.number("hold_time_s", s.perception.hold_time_s, nonNegative, ">= 0");
    Reader i = p.child("ideal");
    s.perception.ideal.translation_noise_std = i.number("translation_noise_std", 0.0, nonNegative, ">= 0");
    s.perception.ideal.rotation_noise_std = i.number("rotation_noise_std", 0.0, nonNegative, ">= 0");
    s.perception.ideal.dropout_probability = i.number("dropout_probability", 0.0, probability, "0..1");
    i.finish();
    p.finish();
  }
  {
    Reader e = r.child("encoders");
    s.encoders.bias = e.jointMap("bias", {}, [](double v) { return std::abs(v) <= kMaxEncoderBias; }, "|bias| <= 0.5 rad");
    s.encoders.noise_std = e.number("noise_std", 0.0, nonNegative, ">= 0");
    s.encoders.resolution = e.number("resolution", 0.0, nonNegative, ">= 0");
    e.finish();
  }
  {
    Reader m = r.child("motors");
    auto group = [&](const std::string& key, MotorGains& g) {
      Reader gr = m.child(key);
      g.ki = gr.number("ki", g.ki, nonNegative, ">= 0");
      g.lag_s = gr.number("lag_s", g.lag_s, nonNegative, ">= 0");
      gr.finish();
    };
    group("torso", s.motors.torso);
    group("arm", s.motors.arm);
    group("head", s.motors.head);
    m.finish();
  }
  {
    Reader c = r.child("control");
    s.control.rate_hz = c.number("rate_hz", 0.0, nonNegative, ">= 0 (0 = on each image)");
    c.finish();
  }
  {
    Reader h = r.child("hand");
    s.hand.enabled = h.boolean("enabled", true);
    s.hand.params.joints = JointSet(h.jointList("joints", JointSet::torsoAndRightArm().names()));
    s.hand.params.gain = readGain(h, s.hand.params.gain);
    s.hand.params.max_velocity = h.number("max_velocity", 0.2, positive, "> 0");
    const std::string src = h.text("error_source", "vision", {"vision", "kinematic"});
    s.hand.error_source = src == "kinematic" ? HandErrorSource::Kinematic : HandErrorSource::Vision;
    const std::string proj = h.text("projector", "large", {"none", "classical", "large"});
    s.hand.params.projector.type = proj == "none" ? ProjectorType::None
                                   : proj == "classical" ? ProjectorType::Classical
                                                         : ProjectorType::Large;
    s.hand.params.projector.e0 = h.number("e0", 0.1, nonNegative, ">= 0");
    s.hand.params.projector.e1 = h.number("e1", 0.7, positive, "> 0");
    if (!(s.hand.params.projector.e1 > s.hand.params.projector.e0)) h.fail("hand.e1", h.raw("e1"), "e1 must exceed e0");
    Reader j = h.child("jla");
    s.hand.params.jla.rho = j.number("rho", 0.1, [](double v) { return v > 0 && v < 0.5; }, "0 < rho < 0.5");
    s.hand.params.jla.rho1 = j.number("rho1", 0.3, [](double v) { return v > 0 && v <= 1; }, "0 < rho1 <= 1");
    s.hand.params.jla.lambda_tune = j.number("lambda_tune", 0.7, [](double v) { return v >= 0 && v <= 1; }, "0..1");
    j.finish();
    h.finish();
  }
  {
    Reader g = r.child("gaze");
    s.gaze.enabled = g.boolean("enabled", true);
    s.gaze.params.lambda = g.number("lambda", 0.5, positive, "> 0");
    s.gaze.params.max_velocity = g.number("max_velocity", 0.2, positive, "> 0");
    const std::string ff = g.text("feed_forward", "torso_arm", {"none", "torso", "torso_arm"});
    s.gaze.params.feed_forward = ff == "none" ? FeedForward::None : ff == "torso" ? FeedForward::Torso : FeedForward::TorsoArm;
    s.gaze.params.desired = g.vector<2>("desired", Vec2::Zero());
    g.finish();
  }
  {
    YAML::Node ev = r.raw("events");
    if (ev) {
      if (!ev.IsSequence()) r.fail("events", ev, "expected a list");
      for (size_t i = 0; i < ev.size(); ++i) {
        Reader e(ev[i], "events[" + std::to_string(i) + "]", fname);
        Event x;
        x.type = e.text("type", "hide_marker", {"hide_marker"});
        x.marker = e.text("marker", "hand", {"hand", "object"});
        x.start_s = e.number("start_s", 0.0, nonNegative, ">= 0");
        x.end_s = e.number("end_s", 0.0, nonNegative, ">= 0");
        if (!(x.end_s > x.start_s)) e.fail(e.keyPath("end_s"), ev[i], "end_s must exceed start_s");
        e.finish();
        s.events.push_back(x);
      }
    }
  }
  {
    Reader st = r.child("stop");
    s.stop.duration_s = st.number("duration_s", s.stop.duration_s, positive, "> 0");
    s.stop.converged_translation_m = st.number("converged_translation_m", s.stop.converged_translation_m, positive, "> 0");
    s.stop.converged_rotation_rad = st.number("converged_rotation_rad", s.stop.converged_rotation_rad, positive, "> 0");
    s.stop.converged_hold_s = st.number("converged_hold_s", s.stop.converged_hold_s, nonNegative, ">= 0");
    st.finish();
  }
  r.finish();
  recordKeyLines(root, "", s.key_lines);
  if (!queried && !std::filesystem::exists(s.modelPath()))
    throw InputError(fname, "model", root["model"] ? root["model"].Mark().line + 1 : 0,
                     "model file not found: " + s.modelPath().string());
  return s;
}

}  // namespace

namespace {
std::string readScenarioText(const std::filesystem::path& file) {
  std::ifstream f(file);
  if (!f) throw InputError(file.string(), "", 0, "cannot read scenario file");
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}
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
      value = YAML::Load(ov.substr(eq + 1));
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

std::string toYaml(const Scenario& s) {
  YAML::Emitter y;
  y.SetDoublePrecision(17);
  auto vec = [&](const auto& v) {
    y << YAML::Flow << YAML::BeginSeq;
    for (int i = 0; i < v.size(); ++i) y << v[i];
    y << YAML::EndSeq;
  };
  auto proj = [](ProjectorType t) { return t == ProjectorType::None ? "none" : t == ProjectorType::Classical ? "classical" : "large"; };
  auto ff = [](FeedForward f) { return f == FeedForward::None ? "none" : f == FeedForward::Torso ? "torso" : "torso_arm"; };
  y << YAML::BeginMap;
  y << YAML::Key << "name" << YAML::Value << s.name;
  y << YAML::Key << "model" << YAML::Value << s.modelPath().lexically_normal().string();
  y << YAML::Key << "timestep_s" << YAML::Value << s.timestep_s;
  y << YAML::Key << "seed" << YAML::Value << s.seed;
  y << YAML::Key << "initial_q" << YAML::Value << YAML::BeginMap;
  for (auto n : kReemJointNames) {
    auto it = s.initial_q.find(std::string(n));
    y << YAML::Key << std::string(n) << YAML::Value << (it == s.initial_q.end() ? 0.0 : it->second);
  }
  y << YAML::EndMap;
  y << YAML::Key << "object" << YAML::Value << YAML::BeginMap << YAML::Key << "position" << YAML::Value;
  vec(s.object_position);
  y << YAML::Key << "yaw_deg" << YAML::Value << s.object_yaw_deg << YAML::EndMap;
  y << YAML::Key << "goal" << YAML::Value << YAML::BeginMap << YAML::Key << "translation" << YAML::Value;
  vec(s.goal_translation);
  y << YAML::Key << "quaternion_xyzw" << YAML::Value;
  vec(s.goal_quaternion_xyzw);
  y << YAML::EndMap;
  y << YAML::Key << "camera" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "name" << YAML::Value << s.camera.name << YAML::Key << "rate_hz" << YAML::Value << s.camera.rate_hz;
  y << YAML::Key << "width" << YAML::Value << s.camera.width << YAML::Key << "height" << YAML::Value << s.camera.height;
  y << YAML::Key << "latency_s" << YAML::Value << s.camera.latency_s;
  y << YAML::Key << "render" << YAML::Value << YAML::BeginMap << YAML::Key << "shadows" << YAML::Value
    << s.camera.render.shadows << YAML::Key << "reflections" << YAML::Value << s.camera.render.reflections
    << YAML::Key << "skybox" << YAML::Value << s.camera.render.skybox << YAML::EndMap;
  y << YAML::EndMap;
  y << YAML::Key << "perception" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "mode" << YAML::Value << (s.perception.mode == PerceptionMode::Ideal ? "ideal" : "aruco");
  y << YAML::Key << "hold_time_s" << YAML::Value << s.perception.hold_time_s;
  y << YAML::Key << "ideal" << YAML::Value << YAML::BeginMap << YAML::Key << "translation_noise_std" << YAML::Value
    << s.perception.ideal.translation_noise_std << YAML::Key << "rotation_noise_std" << YAML::Value
    << s.perception.ideal.rotation_noise_std << YAML::Key << "dropout_probability" << YAML::Value
    << s.perception.ideal.dropout_probability << YAML::EndMap << YAML::EndMap;
  y << YAML::Key << "encoders" << YAML::Value << YAML::BeginMap << YAML::Key << "bias" << YAML::Value << YAML::BeginMap;
  for (const auto& [k, v] : s.encoders.bias) y << YAML::Key << k << YAML::Value << v;
  y << YAML::EndMap << YAML::Key << "noise_std" << YAML::Value << s.encoders.noise_std << YAML::Key << "resolution"
    << YAML::Value << s.encoders.resolution << YAML::EndMap;
  y << YAML::Key << "motors" << YAML::Value << YAML::BeginMap;
  for (auto [k, g] : {std::pair{"torso", s.motors.torso}, std::pair{"arm", s.motors.arm}, std::pair{"head", s.motors.head}})
    y << YAML::Key << k << YAML::Value << YAML::BeginMap << YAML::Key << "ki" << YAML::Value << g.ki << YAML::Key
      << "lag_s" << YAML::Value << g.lag_s << YAML::EndMap;
  y << YAML::EndMap;
  y << YAML::Key << "control" << YAML::Value << YAML::BeginMap << YAML::Key << "rate_hz" << YAML::Value
    << s.control.rate_hz << YAML::EndMap;
  const auto& h = s.hand.params;
  y << YAML::Key << "hand" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "enabled" << YAML::Value << s.hand.enabled;
  y << YAML::Key << "joints" << YAML::Value << YAML::Flow << h.joints.names();
  y << YAML::Key << "lambda" << YAML::Value << h.gain.lambda;
  if (h.gain.adaptive)
    y << YAML::Key << "adaptive_gain" << YAML::Value << YAML::BeginMap << YAML::Key << "enabled" << YAML::Value << true
      << YAML::Key << "lambda_zero" << YAML::Value << h.gain.lambda_zero << YAML::Key << "lambda_inf" << YAML::Value
      << h.gain.lambda_inf << YAML::Key << "slope_zero" << YAML::Value << h.gain.slope_zero << YAML::EndMap;
  y << YAML::Key << "max_velocity" << YAML::Value << h.max_velocity;
  y << YAML::Key << "error_source" << YAML::Value << (s.hand.error_source == HandErrorSource::Kinematic ? "kinematic" : "vision");
  y << YAML::Key << "projector" << YAML::Value << proj(h.projector.type);
  y << YAML::Key << "e0" << YAML::Value << h.projector.e0 << YAML::Key << "e1" << YAML::Value << h.projector.e1;
  y << YAML::Key << "jla" << YAML::Value << YAML::BeginMap << YAML::Key << "rho" << YAML::Value << h.jla.rho
    << YAML::Key << "rho1" << YAML::Value << h.jla.rho1 << YAML::Key << "lambda_tune" << YAML::Value
    << h.jla.lambda_tune << YAML::EndMap;
  y << YAML::EndMap;
  y << YAML::Key << "gaze" << YAML::Value << YAML::BeginMap << YAML::Key << "enabled" << YAML::Value << s.gaze.enabled
    << YAML::Key << "lambda" << YAML::Value << s.gaze.params.lambda << YAML::Key << "max_velocity" << YAML::Value
    << s.gaze.params.max_velocity << YAML::Key << "feed_forward" << YAML::Value << ff(s.gaze.params.feed_forward)
    << YAML::Key << "desired" << YAML::Value;
  vec(s.gaze.params.desired);
  y << YAML::EndMap;
  y << YAML::Key << "events" << YAML::Value << YAML::BeginSeq;
  for (const auto& e : s.events)
    y << YAML::BeginMap << YAML::Key << "type" << YAML::Value << e.type << YAML::Key << "marker" << YAML::Value
      << e.marker << YAML::Key << "start_s" << YAML::Value << e.start_s << YAML::Key << "end_s" << YAML::Value << e.end_s
      << YAML::EndMap;
  y << YAML::EndSeq;
  y << YAML::Key << "stop" << YAML::Value << YAML::BeginMap << YAML::Key << "duration_s" << YAML::Value
    << s.stop.duration_s << YAML::Key << "converged_translation_m" << YAML::Value << s.stop.converged_translation_m
    << YAML::Key << "converged_rotation_rad" << YAML::Value << s.stop.converged_rotation_rad << YAML::Key
    << "converged_hold_s" << YAML::Value << s.stop.converged_hold_s << YAML::EndMap;
  y << YAML::EndMap;
  return std::string(y.c_str()) + "\n";
}

}  // namespace reemvs
