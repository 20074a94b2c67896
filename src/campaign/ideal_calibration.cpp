#include "reemvs/campaign/ideal_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>

#include "reemvs/core/errors.hpp"
#include "reemvs/perception/aruco_perception.hpp"
#include "reemvs/perception/occlusion.hpp"
#include "reemvs/run/runner.hpp"
#include "reemvs/scenario/scenario.hpp"
#include "reemvs/sim/renderer.hpp"
#include "reemvs/sim/world.hpp"

namespace reemvs {

void IdealCalibration::add(int marker, const Pose& cMx, bool seen) {
  Counts& counts = by_marker[marker];
  for (size_t k = 0; k < std::size(kAngles); ++k) {
    std::vector<DetectionCount>& bins = counts[k];
    bins.resize(kBins);
    const int bin = std::clamp(static_cast<int>(viewAngleDeg(cMx, kAngles[k])), 0, kBins - 1);
    DetectionCount& b = bins[static_cast<size_t>(bin)];
    ++b.total;
    b.seen += seen;
  }
}

namespace {
size_t angleIndex(ViewAngle a) {
  return static_cast<size_t>(std::find(std::begin(IdealCalibration::kAngles), std::end(IdealCalibration::kAngles), a) -
                             std::begin(IdealCalibration::kAngles));
}
bool below(const DetectionCount& b, double rate) { return b.total >= IdealCalibration::kMinStates && b.seen < rate * b.total; }
bool missedBin(const DetectionCount& b) { return below(b, IdealCalibration::kMissedBelowRate); }
}  // namespace

std::vector<MissedBand> IdealCalibration::bandsOf(int marker, ViewAngle a, double below_rate) const {
  std::vector<MissedBand> out;
  const std::vector<DetectionCount>& bins = by_marker.at(marker)[angleIndex(a)];
  for (int i = 0; i < kBins; ++i) {
    if (!below(bins[static_cast<size_t>(i)], below_rate)) continue;
    if (!out.empty() && out.back().to_deg == i) out.back().to_deg = i + 1;
    else out.push_back({marker, static_cast<double>(i), static_cast<double>(i + 1), a});
  }
  return out;
}

int IdealCalibration::agreement(int marker, ViewAngle a) const {
  int n = 0;
  for (const DetectionCount& b : by_marker.at(marker)[angleIndex(a)]) n += missedBin(b) ? b.total - b.seen : b.seen;
  return n;
}

namespace {
// The angle whose missed bands agree with ArUco on the most of a marker's states (ties: the first).
ViewAngle bestAngle(const IdealCalibration& c, int marker) {
  ViewAngle best = IdealCalibration::kAngles[0];
  for (const ViewAngle a : IdealCalibration::kAngles)
    if (c.agreement(marker, a) > c.agreement(marker, best)) best = a;
  return best;
}

std::string setSnippet(const char* key, const std::vector<MissedBand>& bands) {
  std::ostringstream snippet;
  snippet << "perception.ideal." << key << "=[";
  for (size_t k = 0; k < bands.size(); ++k)
    snippet << (k ? ", " : "") << "{marker: " << bands[k].marker << ", from_deg: " << bands[k].from_deg
            << ", to_deg: " << bands[k].to_deg << ", angle: " << nameOf(bands[k].angle) << "}";
  snippet << "]";
  return snippet.str();
}

nlohmann::json bandsJson(const std::vector<MissedBand>& bands) {
  nlohmann::json out = nlohmann::json::array();
  for (const MissedBand& b : bands)
    out.push_back({{"marker", b.marker}, {"from_deg", b.from_deg}, {"to_deg", b.to_deg}, {"angle", nameOf(b.angle)}});
  return out;
}
}  // namespace

std::vector<MissedBand> IdealCalibration::missedBands() const {
  std::vector<MissedBand> out;
  for (const auto& entry : by_marker)
    for (const MissedBand& b : bandsOf(entry.first, bestAngle(*this, entry.first))) out.push_back(b);
  return out;
}

std::vector<MissedBand> IdealCalibration::arucoBands() const {
  std::vector<MissedBand> out;
  for (const auto& entry : by_marker)
    for (const MissedBand& b : bandsOf(entry.first, bestAngle(*this, entry.first), kArucoDecidesBelowRate)) out.push_back(b);
  return out;
}

nlohmann::json IdealCalibration::toJson() const {
  nlohmann::json j;
  j["runs"] = runs;
  j["states"] = states;
  j["bin_deg"] = 1;
  j["missed_below_rate"] = kMissedBelowRate;
  j["min_states"] = kMinStates;
  const std::vector<MissedBand> mb = missedBands();
  for (const auto& [id, counts] : by_marker) {
    nlohmann::json& marker = j["markers"][std::to_string(id)];
    int total = 0;
    for (const DetectionCount& b : counts[0]) total += b.total;
    for (size_t k = 0; k < std::size(kAngles); ++k) {
      nlohmann::json rows = nlohmann::json::array();
      for (int i = 0; i < kBins; ++i) {
        const DetectionCount& b = counts[k][static_cast<size_t>(i)];
        if (b.total == 0) continue;
        rows.push_back({{"from_deg", i}, {"seen", b.seen}, {"total", b.total}, {"rate", double(b.seen) / b.total}});
      }
      marker[nameOf(kAngles[k])] = {{"bins", rows}, {"agreement", total ? double(agreement(id, kAngles[k])) / total : 1.0}};
    }
  }
  j["missed_bands"] = bandsJson(mb);
  j["set"] = setSnippet("missed_bands", mb);
  j["aruco_decides_below_rate"] = kArucoDecidesBelowRate;
  const std::vector<MissedBand> ab = arucoBands();
  j["aruco_bands"] = bandsJson(ab);
  j["set_aruco_bands"] = setSnippet("aruco_bands", ab);
  return j;
}

std::vector<std::filesystem::path> findRecordedRuns(const std::vector<std::filesystem::path>& dirs) {
  namespace fs = std::filesystem;
  std::vector<fs::path> out;
  const auto isRun = [](const fs::path& d) { return fs::exists(d / "trace.csv") && fs::exists(d / "scenario.resolved.yaml"); };
  for (const fs::path& dir : dirs) {
    if (!fs::is_directory(dir)) throw InputError(dir.string(), "", 0, "not a directory");
    if (isRun(dir)) out.push_back(dir);
    for (const auto& e : fs::recursive_directory_iterator(dir))
      if (e.is_directory() && isRun(e.path())) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  if (out.empty())
    throw InputError(dirs.empty() ? "" : dirs.front().string(), "", 0,
                     "no recorded run (a directory with trace.csv and scenario.resolved.yaml) under it");
  return out;
}

namespace {

// The rows of trace.csv every period_s: time and the true joint positions.
struct TraceState {
  double t;
  VecX q;
};

std::vector<TraceState> sampleTrace(const std::filesystem::path& file, const Robot& robot, double period_s) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), "", 0, "cannot read");
  const auto split = [](const std::string& line) {
    std::vector<std::string> v;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) v.push_back(x);
    return v;
  };
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = split(line);
  std::vector<size_t> col;
  const auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw InputError(file.string(), name, 1, "no such column in the header");
    return static_cast<size_t>(it - header.begin());
  };
  col.push_back(column("time"));
  for (int j = 0; j < robot.size(); ++j) col.push_back(column("q_true_" + robot.joint(j).name));
  std::vector<TraceState> out;
  double next = -1e300;
  for (int n = 2; std::getline(in, line); ++n) {
    const std::vector<std::string> v = split(line);
    std::vector<double> x(col.size());
    for (size_t k = 0; k < col.size(); ++k) {
      char* end = nullptr;
      const char* s = col[k] < v.size() ? v[col[k]].c_str() : "";
      x[k] = std::strtod(s, &end);
      if (end == s || *end != '\0' || !std::isfinite(x[k]))
        throw InputError(file.string(), header[col[k]], n, "expected a finite number, got '" + std::string(s) + "'");
    }
    if (x[0] < next - 1e-9) continue;  // rows a period apart, whatever their rounding
    const VecX q = Eigen::Map<const VecX>(x.data() + 1, robot.size());
    if (!out.empty() && (q - out.back().q).cwiseAbs().maxCoeff() < IdealCalibration::kDistinctStateRad) continue;
    next = x[0] + period_s;
    out.push_back({x[0], q});
  }
  return out;
}

// One run's states, rendered and detected.
void calibrateRun(const ModelPtr& compiled, const Scenario& s, const std::filesystem::path& trace, double period_s,
                  IdealCalibration& out) {
  World w(trueWorldModel(*compiled, s));
  const mjModel& m = w.model();
  const int cam = requireId(m, mjOBJ_CAMERA, s.camera.name);
  const CameraIntrinsics K = intrinsicsFromModel(m, cam, s.camera.width, s.camera.height);
  const HandMarkerSet hand = handMarkers(m, s.perception.hand_markers);
  const MarkerSpec object = objectMarkerSpec(m);
  const int hand_site = requireId(m, mjOBJ_SITE, hand.primary().site);
  const int object_site = requireId(m, mjOBJ_SITE, object.site);
  // Each marker, its occlusion test, its pose in the hand's frame, and the
  // detector that decides it: one per hand member, that member alone (a set
  // of one: its own detection, no gate), the object decided by the primary's
  // (every detector finds the object alike).
  struct Marker {
    MarkerSpec spec;
    Pose mMx;  // identity for the object (its pose is its site's)
    bool on_hand;
    OcclusionTest occlusion;
    size_t detector;
  };
  std::vector<Marker> markers;
  std::vector<ArucoPerception> detectors;
  for (const HandMarker& hm : hand.members) {
    markers.push_back({hm.spec, hm.mMx, true, OcclusionTest(m, hm.spec), detectors.size()});
    detectors.emplace_back(K, HandMarkerSet(hm.spec), object);
  }
  markers.push_back({object, Pose::Identity(), false, OcclusionTest(m, object), 0});
  IdealPerceptionParams rules = s.perception.ideal;
  rules.missed_bands.clear();  // what the rig's rules pass, which the bands are to correct
  OffscreenRenderer renderer(m);
  std::vector<std::optional<Observations>> found(detectors.size());
  for (const TraceState& st : sampleTrace(trace, w.robot(), period_s)) {
    w.reset(st.q);
    w.setObjectPose(s.objectPose());
    const Pose wMc = opticalCameraPose(w.data(), cam), cMw = wMc.inverse();
    const Pose wMm = w.siteWorldPose(hand_site), wMo = w.siteWorldPose(object_site);
    const cv::Mat* image = nullptr;
    std::fill(found.begin(), found.end(), std::nullopt);
    for (const Marker& mk : markers) {
      const Pose wMx = mk.on_hand ? wMm * mk.mMx : wMo;
      if (!idealRulesPass(K, rules, mk.spec.id, mk.spec.side, cMw * wMx)) continue;
      if (rules.occlusion && mk.occlusion.hidden(m, w.data(), wMc.translation(), wMx)) continue;
      if (!image) image = &renderer.render(m, w.data(), cam, K.width, K.height, s.camera.render);
      std::optional<Observations>& ob = found[mk.detector];
      if (!ob) {  // each detector once per image, from scratch (states are not consecutive frames)
        detectors[mk.detector].reset();
        ob = detectors[mk.detector].detect(*image, st.t);
      }
      out.add(mk.spec.id, cMw * wMx, mk.on_hand ? ob->hand.detected : ob->object.detected);
    }
    ++out.states;
  }
  ++out.runs;
}

}  // namespace

IdealCalibration calibrateIdeal(const std::vector<std::filesystem::path>& runs, double period_s) {
  if (!(period_s > 0)) throw std::invalid_argument("calibrateIdeal: period_s must be positive");
  IdealCalibration out;
  std::map<std::filesystem::path, ModelPtr> models;  // each scene compiled once
  for (const std::filesystem::path& run : runs) {
    const Scenario s = loadScenario(run / "scenario.resolved.yaml");
    ModelPtr& model = models[s.modelPath()];
    if (!model) model = loadModel(s.modelPath());
    checkScenarioAgainstModel(s, *model);
    calibrateRun(model, s, run / "trace.csv", period_s, out);
  }
  return out;
}

}  // namespace reemvs
