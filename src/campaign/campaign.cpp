#include "reemvs/campaign/campaign.hpp"

#include "reemvs/core/data_dir.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include "reemvs/core/errors.hpp"
#include "reemvs/core/joints.hpp"
#include "reemvs/core/rng.hpp"
#include "reemvs/run/runner.hpp"
#include "reemvs/run/scene.hpp"
#include "reemvs/scenario/yaml_input.hpp"
#include "reemvs/sim/robot.hpp"

namespace reemvs {

namespace {

std::string numberText(double v);  // shortest text that reads back to v (below)

// The 2013 start configurations a perturbation may be taken around
// (reem13_parameters.md); joints not listed are those of step 2.
std::map<std::string, double> initialGraspPoseStep1() {
  std::map<std::string, double> q = initialGraspPoseStep2();
  const std::pair<const char*, double> step1[] = {
      {"torso_1", 0.0},       {"torso_2", 0.0},      {"head_1", -0.3},      {"head_2", 0.47},
      {"arm_right_1", -0.75}, {"arm_right_2", 0.7},  {"arm_right_3", 0.8},  {"arm_right_4", 1.8},
      {"arm_right_5", 0.0},   {"arm_right_6", 0.0},  {"arm_right_7", 0.0}};
  for (const auto& [j, v] : step1) q[j] = v;
  return q;
}


class Node {
 public:
  Node(YAML::Node n, std::string key, const std::string& file) : n_(n), key_(std::move(key)), file_(file) {}
  [[noreturn]] void fail(const std::string& what) const { throw InputError(file_, key_, line(), what); }
  int line() const { return n_ ? n_.Mark().line + 1 : 0; }
  const YAML::Node& yaml() const { return n_; }
  const std::string& key() const { return key_; }

  void requireMap() const {
    if (!n_.IsMap()) fail("expected a mapping");
  }
  // Children of a mapping, with every key checked against `allowed`.
  std::vector<std::pair<std::string, Node>> entries(const std::set<std::string>& allowed = {}) const {
    requireMap();
    std::vector<std::pair<std::string, Node>> out;
    std::set<std::string> seen;
    for (auto it = n_.begin(); it != n_.end(); ++it) {
      if (!it->first.IsScalar()) Node(it->first, key_, file_).fail("expected a scalar key");
      const std::string k = it->first.Scalar();
      const std::string path = key_.empty() ? k : key_ + "." + k;
      if (!allowed.empty() && !allowed.count(k)) Node(it->first, path, file_).fail("unknown key");
      if (!seen.insert(k).second) Node(it->first, path, file_).fail("key given twice");
      out.emplace_back(k, Node(it->second, path, file_));
    }
    return out;
  }
  double number() const {
    if (!n_.IsScalar()) fail("expected a number");
    double v = 0;
    try {
      v = n_.as<double>();
    } catch (const YAML::Exception&) {
      fail("expected a number, got '" + n_.Scalar() + "'");
    }
    if (!std::isfinite(v)) fail("expected a finite number");
    return v;
  }
  long integer(long lo, long hi) const {
    long v = 0;
    try {
      if (!n_.IsScalar()) throw YAML::Exception(n_.Mark(), "");
      v = n_.as<long>();
    } catch (const YAML::Exception&) {
      fail("expected an integer");
    }
    if (v < lo || v > hi) fail("out of range: " + std::to_string(v) + " (" + std::to_string(lo) + ".." + std::to_string(hi) + ")");
    return v;
  }
  std::string text() const {
    if (!n_.IsScalar()) fail("expected a string");
    return n_.Scalar();
  }
  std::vector<Node> list(size_t min_size) const {
    if (!n_.IsSequence() || n_.size() < min_size)
      fail("expected a list of at least " + std::to_string(min_size) + " value" + (min_size == 1 ? "" : "s"));
    std::vector<Node> out;
    for (size_t i = 0; i < n_.size(); ++i) out.emplace_back(n_[i], key_ + "[" + std::to_string(i) + "]", file_);
    return out;
  }
  // The value as YAML text (flow style), for an override.
  std::string yamlText() const {
    YAML::Emitter e;
    e.SetDoublePrecision(17);
    e << YAML::Flow << n_;
    return e.c_str();
  }

 private:
  YAML::Node n_;
  std::string key_;
  const std::string& file_;
};

Distribution readDistribution(const Node& n) {
  const auto e = n.entries({"uniform", "normal", "choice", "grid", "clip"});
  Distribution d;
  int kinds = 0;
  const Node* clip = nullptr;
  for (const auto& [k, v] : e) {
    if (k == "clip") {
      clip = &v;
      continue;
    }
    ++kinds;
    if (k == "uniform" || k == "normal") {
      const auto ab = v.list(2);
      if (ab.size() != 2) v.fail("expected [" + std::string(k == "uniform" ? "lo, hi" : "mean, std") + "]");
      d.kind = k == "uniform" ? Distribution::Kind::Uniform : Distribution::Kind::Normal;
      d.a = ab[0].number();
      d.b = ab[1].number();
      if (k == "uniform" && d.a > d.b) v.fail("lo > hi");
      if (k == "normal" && d.b < 0) v.fail("std < 0");
    } else {
      d.kind = k == "choice" ? Distribution::Kind::Choice : Distribution::Kind::Grid;
      for (const Node& x : v.list(1)) d.values.push_back(x.yamlText());
    }
  }
  if (kinds != 1) n.fail("expected exactly one of uniform, normal, choice, grid");
  if (clip) {
    if (d.kind != Distribution::Kind::Normal) clip->fail("clip applies to a normal distribution only");
    const auto lh = clip->list(2);
    if (lh.size() != 2) clip->fail("expected [lo, hi]");
    d.clipped = true;
    d.lo = lh[0].number();
    d.hi = lh[1].number();
    if (d.lo > d.hi) clip->fail("lo > hi");
  }
  return d;
}

// The least and the largest value a numeric distribution draws (a normal's
// whole line unless clipped).
std::pair<double, double> support(const Distribution& d) {
  switch (d.kind) {
    case Distribution::Kind::Uniform: return {d.a, d.b};
    case Distribution::Kind::Normal:
      return d.clipped ? std::pair{d.lo, d.hi} : std::pair{-HUGE_VAL, HUGE_VAL};
    case Distribution::Kind::Choice:
    case Distribution::Kind::Grid: {
      double lo = HUGE_VAL, hi = -HUGE_VAL;
      for (const std::string& v : d.values) lo = std::min(lo, std::stod(v)), hi = std::max(hi, std::stod(v));
      return {lo, hi};
    }
  }
  return {0, 0};
}

Distribution readNumeric(const Node& n) {
  Distribution d = readDistribution(n);
  if (!d.numeric() && d.kind != Distribution::Kind::Choice) n.fail("expected uniform, normal or choice of numbers");
  if (d.kind == Distribution::Kind::Choice)
    for (const auto& v : d.values) {
      try {
        (void)std::stod(v);
      } catch (...) {
        n.fail("expected numbers, got '" + v + "'");
      }
    }
  return d;
}

std::vector<std::string> readJoints(const Node& n) {
  std::vector<std::string> out;
  for (const Node& j : n.list(1)) {
    const std::string name = j.text();
    if (reemJointIndex(name) < 0) j.fail("unknown joint '" + name + "'");
    if (std::find(out.begin(), out.end(), name) != out.end()) j.fail("joint '" + name + "' listed twice");
    out.push_back(name);
  }
  return out;
}

// A scenario key path a factor may set: a leaf of the schema, or one joint of a joint map.
bool isScenarioLeaf(const std::string& key) {
  static const std::set<std::string> keys = scenarioKeys();
  if (!keys.count(key)) {
    for (const char* map : {"initial_q.", "encoders.bias."})
      if (key.rfind(map, 0) == 0 && reemJointIndex(key.substr(std::string(map).size())) >= 0) return true;
    return false;
  }
  // A section is not a leaf: some other key starts with it.
  const auto it = keys.upper_bound(key);
  return it == keys.end() || it->rfind(key + ".", 0) != 0;
}

// The most distractors a draw may ask for before the base model is read
// (whose slots then bound it: scene_pregrasp.xml has 4).
constexpr int kMaxDistractors = 16;

// Keys the campaign sets for every draw itself: a factor or a `set` on them would do nothing.
bool setByTheCampaign(const std::string& key) { return key == "name" || key == "seed"; }
constexpr const char* kSetByTheCampaign =
    "set by the campaign for every draw (name: <campaign>_<id>; seed: from the campaign's seed and the draw)";

Factor readFactor(const std::string& name, const Node& n) {
  Factor f;
  f.name = name;
  f.line = n.line();
  if (setByTheCampaign(name)) throw InputError("", "factors." + name, f.line, kSetByTheCampaign);
  if (name == "can_on_table") {
    f.kind = Factor::Kind::CanOnTable;
    for (const auto& [k, v] : n.entries({"x", "y", "yaw_deg"})) f.parts[k] = readNumeric(v);
    if (f.parts.empty()) n.fail("expected at least one of x, y, yaw_deg");
  } else if (name == "goal_turn_deg") {
    f.kind = Factor::Kind::GoalTurn;
    f.dist = readNumeric(n);
  } else if (name == "start_perturbation") {
    f.kind = Factor::Kind::StartPerturbation;
    bool have_joints = false, have_delta = false;
    for (const auto& [k, v] : n.entries({"around", "joints", "delta"})) {
      if (k == "around") {
        // One configuration, or a list of them, one drawn uniformly per draw.
        f.around.clear();
        const std::vector<Node> names = v.yaml().IsSequence() ? v.list(1) : std::vector<Node>{v};
        for (const Node& a : names) {
          const std::string name = a.text();
          if (name != "base" && name != "initial_grasp_pose_step1" && name != "initial_grasp_pose_step2")
            a.fail("unknown value '" + name + "' (expected one of: base, initial_grasp_pose_step1, initial_grasp_pose_step2)");
          if (std::find(f.around.begin(), f.around.end(), name) != f.around.end()) a.fail("'" + name + "' listed twice");
          f.around.push_back(name);
        }
      } else if (k == "joints") {
        f.joints = readJoints(v), have_joints = true;
      } else {
        f.dist = readNumeric(v), have_delta = true;
      }
    }
    if (!have_joints || !have_delta) n.fail("expected joints and delta");
  } else if (name == "encoder_bias") {
    f.kind = Factor::Kind::EncoderBias;
    bool have_joints = false, have_value = false;
    std::optional<Node> count;
    for (const auto& [k, v] : n.entries({"joints", "count", "value"})) {
      if (k == "joints") f.joints = readJoints(v), have_joints = true;
      if (k == "value") f.dist = readNumeric(v), have_value = true;
      if (k == "count") count.emplace(v);
    }
    if (!have_joints || !have_value) n.fail("expected joints and value");
    f.count = count ? static_cast<int>(count->integer(1, static_cast<long>(f.joints.size()))) : 0;
    const double worst = f.dist.kind == Distribution::Kind::Uniform ? std::max(std::abs(f.dist.a), std::abs(f.dist.b))
                         : f.dist.clipped                            ? std::max(std::abs(f.dist.lo), std::abs(f.dist.hi))
                                                                     : 0.0;
    if (worst > kMaxEncoderBias)
      n.fail("biases beyond " + numberText(kMaxEncoderBias) + " rad (the scenario's bound)");
  } else if (name == "distractors") {
    f.kind = Factor::Kind::Distractors;
    for (const auto& [k, v] : n.entries({"count", "x", "y", "yaw_deg", "width_m", "depth_m", "height_m", "shapes",
                                         "marker_ids", "marker_share"})) {
      if (k == "shapes") {
        f.shapes.clear();
        for (const Node& x : v.list(1)) {
          const std::string shape = x.text();
          if (!enumFromName<DistractorShape>(shape)) x.fail("unknown shape '" + shape + "' (expected box or cylinder)");
          f.shapes.push_back(shape);
        }
      } else if (k == "marker_ids") {
        for (const Node& x : v.list(1)) {
          const int id = static_cast<int>(x.integer(0, 1023));
          if (isSceneMarkerId(id)) x.fail("the object's and the hand's ids are the scene's own markers: a distractor shows another id");
          f.marker_ids.push_back(id);
        }
      } else {
        Distribution d;
        if (v.yaml().IsScalar()) {  // a constant
          d.kind = Distribution::Kind::Uniform, d.a = d.b = v.number();
        } else {
          d = readNumeric(v);
        }
        // Every value the part can draw inside what the scenario accepts (its own
        // keys' ranges; count: the slots a model may hold), checked here, at this line.
        const auto [lo, hi] = k == "count"          ? std::pair{0.0, static_cast<double>(kMaxDistractors)}
                              : k == "marker_share" ? std::pair{0.0, 1.0}
                              : k == "yaw_deg"      ? std::pair{-3600.0, 3600.0}
                              : k == "x" || k == "y" ? std::pair{-10.0, 10.0}
                                                     : std::pair{0.005, 1.0};  // the sides and the height, m
        const auto [a, b] = support(d);
        if (a < lo || b > hi)
          v.fail("draws outside " + numberText(lo) + ".." + numberText(hi) +
                 (d.kind == Distribution::Kind::Normal && !d.clipped ? " (a normal distribution: clip it)" : ""));
        f.parts[k] = d;
      }
    }
    if (!f.parts.count("count")) n.fail("expected count (how many distractors a draw puts on the table)");
    if (f.parts.count("marker_share") && f.marker_ids.empty()) n.fail("marker_share needs marker_ids to draw from");
  } else {
    if (!isScenarioLeaf(name))
      throw InputError("", "factors." + name, f.line, "not a scenario key (the key paths of scenarios/reference.yaml)");
    f.kind = Factor::Kind::Key;
    f.dist = readDistribution(n);
  }
  return f;
}

std::string numberText(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// splitmix64: decorrelates (seed, index) pairs into generator seeds.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}
constexpr std::uint64_t kStreamCampaignDraws = 101;  // beside core/rng.hpp's scenario streams

}  // namespace

double sampleNumber(const Distribution& d, Rng& rng) {
  switch (d.kind) {
    case Distribution::Kind::Uniform: return d.a + (d.b - d.a) * rng.uniform();
    case Distribution::Kind::Normal: {
      const double v = d.a + d.b * rng.normal();
      return d.clipped ? std::clamp(v, d.lo, d.hi) : v;
    }
    case Distribution::Kind::Choice:
    case Distribution::Kind::Grid: {
      const size_t i = std::min(d.values.size() - 1, static_cast<size_t>(rng.uniform() * d.values.size()));
      return std::stod(d.values[i]);
    }
  }
  return 0;
}

Campaign parseCampaign(const std::string& yaml, const std::filesystem::path& file) {
  const std::string fname = file.string();
  const YAML::Node root = parseOneDocument(normaliseLineBreaks(yaml), fname);
  Campaign c;
  c.file = file;
  c.name = file.stem().string();
  const Node top(root, "", fname);
  if (!root || !root.IsMap()) top.fail("expected a mapping with base and factors");
  // A run is named <campaign>_<id>, one safe directory name.
  const size_t max_name = kMaxNameLength - 1 - kMaxRunIdDigits;
  const auto goodName = [max_name](const std::string& n) { return safeName(n) && n.size() <= max_name; };
  const std::string name_rule = "letters, digits, '_', '-', '.'; at most " + std::to_string(max_name) + " characters";
  bool have_base = false, have_draws = false;
  for (const auto& [k, v] : top.entries({"name", "base", "seed", "draws", "run_timeout_s", "set", "success", "factors"})) {
    if (k == "name") {
      c.name = v.text();
      if (!goodName(c.name)) v.fail("'" + c.name + "' is not one safe directory name (" + name_rule + ")");
    } else if (k == "base") {
      const std::filesystem::path given(v.text());
      c.base = given;
      if (c.base.is_relative()) c.base = file.parent_path() / c.base;
      c.base = std::filesystem::absolute(c.base).lexically_normal();
      std::error_code ec;
      // A relative base that is not there (a campaign file copied out of the
      // tree, base: ../pregrasp.yaml): the shipped scenario of that name.
      const std::filesystem::path shipped = dataDir() / "scenarios" / given.filename();
      if (given.is_relative() && !std::filesystem::exists(c.base, ec) && std::filesystem::is_regular_file(shipped, ec))
        c.base = shipped.lexically_normal();
      if (!std::filesystem::is_regular_file(c.base, ec))
        v.fail("base scenario not found: " + c.base.string() + (ec ? " (" + ec.message() + ")" : "") +
               " (relative to the campaign file; nor is there a shipped scenario " + shipped.string() + ")");
      have_base = true;
    } else if (k == "seed") {
      try {
        if (!v.yaml().IsScalar() || v.yaml().Scalar().starts_with("-")) throw YAML::Exception(v.yaml().Mark(), "");
        c.seed = v.yaml().as<std::uint64_t>();
      } catch (const YAML::Exception&) {
        v.fail("expected a non-negative integer");
      }
    } else if (k == "draws") {
      c.draws = static_cast<int>(v.integer(1, kMaxCampaignRuns));
      have_draws = true;
    } else if (k == "run_timeout_s") {
      c.run_timeout_s = v.number();
      if (!(c.run_timeout_s > 0)) v.fail("out of range (> 0)");
    } else if (k == "set") {
      for (const auto& [sk, sv] : v.entries()) {
        if (!isScenarioLeaf(sk) && !scenarioKeys().count(sk)) sv.fail("not a scenario key");
        if (setByTheCampaign(sk)) sv.fail(kSetByTheCampaign);
        c.set.push_back(sk + "=" + sv.yamlText());
      }
    } else if (k == "success") {
      for (const auto& [sk, sv] : v.entries({"true_error_t_m", "true_error_r_deg"})) {
        const double x = sv.number();
        if (!(x > 0)) sv.fail("out of range (> 0)");
        (sk == "true_error_t_m" ? c.success.true_error_t_m : c.success.true_error_r_deg) = x;
      }
    } else {
      for (const auto& [fk, fv] : v.entries()) {
        try {
          c.factors.push_back(readFactor(fk, fv));
        } catch (const InputError& e) {
          throw InputError(fname, e.key().empty() ? fk : e.key(), e.line(), e.detail());
        }
      }
    }
  }
  if (!have_base) top.fail("missing key 'base' (the scenario every draw starts from)");
  const bool grid = std::any_of(c.factors.begin(), c.factors.end(), [](const Factor& f) {
    return f.kind == Factor::Kind::Key && f.dist.kind == Distribution::Kind::Grid;
  });
  if (!have_draws && !grid) top.fail("missing key 'draws' (or a grid factor)");
  if (!goodName(c.name))
    top.fail("the file's name gives the campaign the name '" + c.name + "', not one safe directory name (" + name_rule +
             "): set `name:`");
  // The runs the design makes, bounded before a draw is made.
  long runs = c.draws;
  for (const Factor& f : c.factors)
    if (f.kind == Factor::Kind::Key && f.dist.kind == Distribution::Kind::Grid) {
      runs *= static_cast<long>(f.dist.values.size());
      if (runs > kMaxCampaignRuns)
        throw InputError(fname, "factors." + f.name, f.line,
                         "the grid's cells times draws exceed " + std::to_string(kMaxCampaignRuns) +
                             " runs, the most one campaign directory holds (split it: reemvs sweep --seed N)");
    }
  // The base must be a valid scenario, with the campaign's `set` applied.
  Scenario base;
  try {
    base = loadScenario(c.base, c.set);
  } catch (const InputError& e) {
    if (e.file().rfind("--set", 0) == 0) throw InputError(fname, "set." + e.key(), 0, e.detail());
    throw;
  }
  // A distractor count within the base model's slots.
  for (const Factor& f : c.factors) {
    if (f.kind != Factor::Kind::Distractors) continue;
    const int slots = distractorSlots(*loadScenarioModel(base));
    if (support(f.parts.at("count")).second > slots)
      throw InputError(fname, "factors.distractors.count", f.line,
                       "draws more distractors than the base model's " + std::to_string(slots) + " slots (" +
                           base.modelPath().string() + ")");
  }
  return c;
}

Campaign loadCampaign(const std::filesystem::path& file) { return parseCampaign(readInputFile(file, "campaign"), file); }

namespace {

// A key factor's value: the grid's for this cell, or drawn; its override and,
// a number where the value reads as one, its recorded value.
void drawKey(const Factor& f, const std::string* grid_value, Rng& rng, Draw& d) {
  std::string v;
  if (grid_value) {
    v = *grid_value;
  } else if (f.dist.kind == Distribution::Kind::Choice) {
    v = f.dist.values[std::min(f.dist.values.size() - 1, static_cast<size_t>(rng.uniform() * f.dist.values.size()))];
  } else {
    v = numberText(sampleNumber(f.dist, rng));
  }
  d.overrides.push_back(f.name + "=" + v);
  const YAML::Node y = YAML::Load(v);
  if (y.IsScalar()) {
    try {
      d.values[f.name] = y.as<double>();
    } catch (const YAML::Exception&) {
      d.values[f.name] = y.Scalar();
    }
  } else {
    d.values[f.name] = v;
  }
}

void drawCanOnTable(const Factor& f, const Scenario& base, Rng& rng, Draw& d) {
  Vec3 p = base.object_position;
  double yaw = base.object_yaw_deg;
  for (const auto& [part, dist] : f.parts) {
    const double v = sampleNumber(dist, rng);
    (part == "x" ? p.x() : part == "y" ? p.y() : yaw) = v;
    d.values[f.name + "." + part] = v;
  }
  d.overrides.push_back("object.position=[" + numberText(p.x()) + ", " + numberText(p.y()) + ", " + numberText(p.z()) + "]");
  d.overrides.push_back("object.yaw_deg=" + numberText(yaw));
}

void drawGoalTurn(const Factor& f, const Scenario& base, Rng& rng, Draw& d) {
  // The goal turned about the object marker's z (the can's axis): oMm*' = Rz(theta) oMm*.
  const double deg = sampleNumber(f.dist, rng);
  const Mat3 Rz = Eigen::AngleAxisd(deg * M_PI / 180.0, Vec3::UnitZ()).toRotationMatrix();
  const Pose g = base.goal();
  const Vec3 t = Rz * g.translation();
  const Eigen::Quaterniond q(Rz * g.linear());
  d.overrides.push_back("goal.translation=[" + numberText(t.x()) + ", " + numberText(t.y()) + ", " + numberText(t.z()) + "]");
  d.overrides.push_back("goal.quaternion_xyzw=[" + numberText(q.x()) + ", " + numberText(q.y()) + ", " +
                        numberText(q.z()) + ", " + numberText(q.w()) + "]");
  d.values[f.name] = deg;
}

// A joint map as a flow mapping, e.g. {arm_right_1: 0.1, arm_right_2: -0.05}.
std::string flowMap(const std::vector<std::pair<std::string, double>>& entries) {
  std::string map = "{";
  for (const auto& [j, v] : entries) map += (map.size() > 1 ? ", " : "") + j + ": " + numberText(v);
  return map + "}";
}

// The base model's joint ranges, by name.
using JointRanges = std::map<std::string, std::pair<double, double>>;

JointRanges jointRanges(const Scenario& base) {
  const ModelPtr m = loadScenarioModel(base);
  const Robot robot(*m);
  JointRanges out;
  for (int j = 0; j < robot.size(); ++j) out[robot.joint(j).name] = {robot.joint(j).lower, robot.joint(j).upper};
  return out;
}

// A perturbed joint that would leave its range is folded back inside from the
// limit it crossed (a start 0.035 rad from arm_right_1's lower limit, as
// step1's, perturbed by up to 0.15 rad), by kFoldInsideRad at least.
constexpr double kFoldInsideRad = 1e-3;
double foldInside(double q, const std::pair<double, double>& range) {
  const auto [lo, hi] = range;
  if (q < lo) q = lo + (lo - q);
  if (q > hi) q = hi - (q - hi);
  return std::clamp(q, lo + kFoldInsideRad, hi - kFoldInsideRad);
}

void drawStartPerturbation(const Factor& f, const Scenario& base, const JointRanges& ranges, Rng& rng, Draw& d) {
  // Which configuration: the only one, or one of the list drawn uniformly
  // (recorded as start.around, its index in the list; one name draws nothing,
  // so campaigns that name one keep their draws).
  size_t which = 0;
  if (f.around.size() > 1) {
    which = std::min(f.around.size() - 1, static_cast<size_t>(rng.uniform() * static_cast<double>(f.around.size())));
    d.values["start.around"] = static_cast<double>(which);
  }
  const std::string& around = f.around[which];
  std::map<std::string, double> q = around == "base"                       ? base.initial_q
                                    : around == "initial_grasp_pose_step1" ? initialGraspPoseStep1()
                                                                           : initialGraspPoseStep2();
  for (const std::string& j : f.joints) {
    const double from = q[j];
    double delta = sampleNumber(f.dist, rng);
    q[j] += delta;
    const auto r = ranges.find(j);
    if (r != ranges.end() && (q[j] < r->second.first || q[j] > r->second.second)) {
      q[j] = foldInside(q[j], r->second);
      delta = q[j] - from;  // the perturbation applied
    }
    d.values["start." + j] = delta;
  }
  d.overrides.push_back("initial_q=" + flowMap({q.begin(), q.end()}));
}

void drawEncoderBias(const Factor& f, Rng& rng, Draw& d) {
  // `count` joints of the list, chosen without replacement, each with a drawn bias.
  std::vector<std::string> pool = f.joints;
  const size_t k = f.count > 0 ? static_cast<size_t>(f.count) : pool.size();
  for (size_t a = 0; a < k; ++a) {
    const size_t b = a + std::min(pool.size() - a - 1, static_cast<size_t>(rng.uniform() * (pool.size() - a)));
    std::swap(pool[a], pool[b]);
  }
  std::map<std::string, double> bias;
  for (size_t a = 0; a < k; ++a) bias[pool[a]] = sampleNumber(f.dist, rng);
  std::vector<std::pair<std::string, double>> set;  // in the factor's order
  for (const std::string& j : f.joints) {
    const auto it = bias.find(j);
    d.values["bias." + j] = it == bias.end() ? 0.0 : it->second;
    if (it != bias.end()) set.emplace_back(j, it->second);
  }
  d.overrides.push_back("encoders.bias=" + flowMap(set));
}

// The base's table top and the can, for placing distractors: a footprint
// (bounding circle) on the table, clear of the can and of each other.
constexpr double kTableTopZ = 0.85;          // m, models/scene_pregrasp.xml's counter
constexpr double kCanRadiusM = 0.0375;       // m, the can's body (scene_pregrasp.xml)
constexpr double kClearanceM = 0.01;         // m, the least gap between footprints
constexpr int kPlacementTries = 100;         // draws of a position before a distractor is left out

// Draw defaults: a distractor the size of kitchen clutter on the counter of
// scene_pregrasp.xml, in front of the robot.
Distribution uniformOf(double a, double b) {
  Distribution d;
  d.kind = Distribution::Kind::Uniform, d.a = a, d.b = b;
  return d;
}

// One of v, uniformly.
template <class T>
const T& pick(const std::vector<T>& v, Rng& rng) {
  return v[std::min(v.size() - 1, static_cast<size_t>(rng.uniform() * static_cast<double>(v.size())))];
}

void drawDistractors(const Factor& f, const Scenario& base, Rng& rng, Draw& d) {
  const auto part = [&](const char* name, double lo, double hi) {
    const auto it = f.parts.find(name);
    return sampleNumber(it == f.parts.end() ? uniformOf(lo, hi) : it->second, rng);
  };
  // The can where this draw put it (can_on_table, drawn before in the file's order), else the base's.
  Vec3 can = base.object_position;
  for (const std::string& o : d.overrides)
    if (o.rfind("object.position=", 0) == 0) {
      const YAML::Node p = YAML::Load(o.substr(16));
      can = Vec3(p[0].as<double>(), p[1].as<double>(), p[2].as<double>());
    }
  const int count = std::max(0, static_cast<int>(std::lround(part("count", 0, 0))));
  std::vector<std::pair<Vec2, double>> placed = {{Vec2(can.x(), can.y()), kCanRadiusM}};  // footprint centre, radius
  std::string list = "[";
  int n = 0, with_marker = 0;
  for (int i = 0; i < count; ++i) {
    const std::string& shape = pick(f.shapes, rng);
    const double width = part("width_m", 0.05, 0.12), height = part("height_m", 0.05, 0.3);
    const double depth = shape == "cylinder" ? width : part("depth_m", 0.05, 0.12);
    const double yaw = part("yaw_deg", 0, 360);
    const Vec3 colour(rng.uniform(), rng.uniform(), rng.uniform());
    int marker = -1;
    if (!f.marker_ids.empty() && rng.uniform() < part("marker_share", 0.5, 0.5))
      marker = pick(f.marker_ids, rng);
    const double radius = std::hypot(width, depth) / 2;
    std::optional<Vec2> at;
    for (int t = 0; t < kPlacementTries && !at; ++t) {
      const Vec2 c(part("x", 0.15, 0.6), part("y", -0.55, 0.2));
      if (std::all_of(placed.begin(), placed.end(), [&](const auto& p) {
            return (p.first - c).norm() >= p.second + radius + kClearanceM;
          }))
        at = c;
    }
    if (!at) continue;  // no room left: fewer distractors this draw
    placed.emplace_back(*at, radius);
    list += std::string(n ? ", " : "") + "{shape: " + shape + ", size_m: [" + numberText(width) + ", " +
            numberText(depth) + ", " + numberText(height) + "], position: [" + numberText(at->x()) + ", " +
            numberText(at->y()) + ", " + numberText(kTableTopZ) + "], yaw_deg: " + numberText(yaw) + ", colour: [" +
            numberText(colour.x()) + ", " + numberText(colour.y()) + ", " + numberText(colour.z()) +
            "], marker_id: " + std::to_string(marker) + "}";
    ++n;
    with_marker += marker >= 0;
  }
  d.overrides.push_back("distractors=" + list + "]");
  d.values[f.name + ".count"] = n;
  d.values[f.name + ".with_marker"] = with_marker;
}

}  // namespace

std::vector<Draw> makeDraws(const Campaign& c) {
  // The grid: every combination of the grid factors' values, in factor order.
  std::vector<const Factor*> grids;
  for (const Factor& f : c.factors)
    if (f.kind == Factor::Kind::Key && f.dist.kind == Distribution::Kind::Grid) grids.push_back(&f);
  size_t cells = 1;
  for (const Factor* g : grids) cells *= g->dist.values.size();
  const Scenario base = loadScenario(c.base, c.set);
  const bool perturbs = std::any_of(c.factors.begin(), c.factors.end(),
                                    [](const Factor& f) { return f.kind == Factor::Kind::StartPerturbation; });
  const JointRanges ranges = perturbs ? jointRanges(base) : JointRanges{};

  std::vector<Draw> out;
  const size_t total = cells * static_cast<size_t>(c.draws);
  const int width = std::max<int>(4, static_cast<int>(std::to_string(total - 1).size()));
  for (size_t i = 0; i < total; ++i) {
    Draw d;
    d.index = static_cast<int>(i);
    d.id = std::to_string(i);
    d.id.insert(0, static_cast<size_t>(std::max(0, width - static_cast<int>(d.id.size()))), '0');
    Rng rng(mix(c.seed ^ mix(i)), kStreamCampaignDraws);
    size_t cell = i / static_cast<size_t>(c.draws);
    std::map<const Factor*, std::string> grid_value;
    for (auto g = grids.rbegin(); g != grids.rend(); ++g) {
      grid_value[*g] = (*g)->dist.values[cell % (*g)->dist.values.size()];
      cell /= (*g)->dist.values.size();
    }
    // Every factor in the file's order, each from the draw's one stream.
    for (const Factor& f : c.factors) {
      switch (f.kind) {
        case Factor::Kind::Key: {
          const auto g = grid_value.find(&f);
          drawKey(f, g == grid_value.end() ? nullptr : &g->second, rng, d);
          break;
        }
        case Factor::Kind::CanOnTable: drawCanOnTable(f, base, rng, d); break;
        case Factor::Kind::GoalTurn: drawGoalTurn(f, base, rng, d); break;
        case Factor::Kind::StartPerturbation: drawStartPerturbation(f, base, ranges, rng, d); break;
        case Factor::Kind::EncoderBias: drawEncoderBias(f, rng, d); break;
        case Factor::Kind::Distractors: drawDistractors(f, base, rng, d); break;
      }
    }
    out.push_back(std::move(d));
  }
  return out;
}

Scenario drawScenario(const Campaign& c, const Draw& d, const std::vector<std::string>& extra) {
  std::vector<std::string> all = c.set;
  all.insert(all.end(), extra.begin(), extra.end());
  all.insert(all.end(), d.overrides.begin(), d.overrides.end());
  Scenario s;
  try {
    s = loadScenario(c.base, all);
  } catch (const InputError& e) {
    // A drawn value the scenario refuses (out of its range): the campaign's design is at fault.
    throw InputError(c.file.string(), "factors", 0, "draw " + d.id + ": " + e.what());
  }
  s.name = c.name + "_" + d.id;
  s.seed = mix(c.seed + 0x5eed) ^ mix(static_cast<std::uint64_t>(d.index)) ;
  s.seed >>= 1;  // fits a signed 64-bit integer too (YAML readers, --seed)
  return s;
}

}  // namespace reemvs
