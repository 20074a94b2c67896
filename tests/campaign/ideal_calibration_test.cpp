// Ideal perception calibrated against ArUco (campaign/ideal_calibration.hpp):
// recorded states rendered again, ArUco's detection counted per marker and
// degree of incidence, the bands where it misses; a malformed trace refused.
#include <gtest/gtest.h>

#include <fstream>

#include "reemvs/campaign/ideal_calibration.hpp"
#include "reemvs/core/errors.hpp"
#include "reemvs/core/source_dir.hpp"
#include "reemvs/perception/marker_layout.hpp"
#include "reemvs/scenario/scenario.hpp"
#include "reemvs/sim/camera.hpp"
#include "reemvs/sim/world.hpp"

using namespace reemvs;
namespace fs = std::filesystem;

namespace {

// A state recorded in the robustness campaign (ideal perception, draw 7 at
// 15.72 s): the hand plate at 60.3 deg of incidence and 44 px, within the
// rig's limits; ArUco misses it (the plate's quiet zone, a few pixels wide on
// its far side, merges with the palm behind it and the contour leaks).
const std::map<std::string, double> kMissedPlateQ = {
    {"torso_1", 0.65796},      {"torso_2", 0.20006},       {"head_1", -0.913896},    {"head_2", 0.641172},
    {"arm_right_1", 0.871872}, {"arm_right_2", 0.514287},  {"arm_right_3", -0.082579}, {"arm_right_4", 0.906538},
    {"arm_right_5", -1.059399}, {"arm_right_6", -0.08285}, {"arm_right_7", 0.086117}, {"arm_left_1", -0.39887},
    {"arm_left_2", 0.600121},  {"arm_left_3", -0.100019},  {"arm_left_4", 0.61126},  {"arm_left_5", -0.000385},
    {"arm_left_6", 0.000213},  {"arm_left_7", 2.8e-05}};

Scenario recordedScenario(const std::map<std::string, double>& q) {
  Scenario s = loadScenario(fs::path(kSourceDir) / "scenarios" / "pregrasp.yaml");
  s.perception.hand_markers = HandMarkers::Plate;
  s.perception.mode = PerceptionMode::Ideal;
  s.initial_q = q;
  s.object_position = Vec3(0.396929, -0.059112, 1.08);
  s.object_yaw_deg = 20.568;
  return s;
}

// A run directory as `reemvs run` leaves it: the resolved scenario and a
// trace whose rows (every 0.04 s for `seconds`) hold its initial q, the left
// wrist (out of the head camera's view) turned by wrist_step_rad more in
// each: by default enough to make every row a distinct state
// (IdealCalibration::kDistinctStateRad).
fs::path writeRun(const fs::path& dir, const Scenario& s, double seconds,
                  double wrist_step_rad = 1.5 * IdealCalibration::kDistinctStateRad) {
  fs::create_directories(dir);
  std::ofstream(dir / "scenario.resolved.yaml") << toYaml(s);
  std::ofstream t(dir / "trace.csv");
  t.precision(17);
  t << "time";
  for (auto n : kReemJointNames) t << ",q_true_" << n << ",q_meas_" << n;
  t << "\n";
  VecX q = s.initialQ();
  for (int k = 0; k * 0.04 <= seconds + 1e-9; ++k) {
    q[reemJointIndex("arm_left_7")] += wrist_step_rad;
    t << k * 0.04;
    for (int j = 0; j < q.size(); ++j) t << "," << q[j] << "," << q[j] + 0.01;
    t << "\n";
  }
  return dir;
}

fs::path scratch(const char* name) {
  const fs::path d = fs::temp_directory_path() / ("reemvs_ideal_calibration_" + std::string(name));
  fs::remove_all(d);
  return d;
}

}  // namespace

// The pregrasp start: both markers in view and found by ArUco; a period of
// 0.25 s over a 1 s trace recorded every 0.04 s renders rows 0, 0.28, 0.56, 0.84.
TEST(IdealCalibration, CountsArucosDetectionsOfTheRecordedStates) {
  const fs::path d = scratch("start");
  writeRun(d / "runs" / "0000" / "out", loadScenario(fs::path(kSourceDir) / "scenarios" / "pregrasp.yaml"), 1.0);
  const std::vector<fs::path> runs = findRecordedRuns({d});
  ASSERT_EQ(runs.size(), 1u);
  const IdealCalibration c = calibrateIdeal(runs, 0.25);
  EXPECT_EQ(c.runs, 1);
  EXPECT_EQ(c.states, 4);
  for (int id : {kObjectMarkerId, kHandMarkerId}) {
    int seen = 0, total = 0;
    for (const DetectionCount& b : c.by_marker.at(id)[0]) seen += b.seen, total += b.total;
    EXPECT_EQ(total, 4) << id;
    EXPECT_EQ(seen, 4) << id;
  }
  EXPECT_TRUE(c.missedBands().empty());
  fs::remove_all(d);
}

// A recorded state in which ArUco misses the plate that the rig's rules pass:
// enough of it make a missed band around its incidence, and ideal perception
// with that band misses the plate there too.
TEST(IdealCalibration, AStateArucoMissesBecomesAMissedBand) {
  const fs::path d = scratch("missed");
  const Scenario s = recordedScenario(kMissedPlateQ);
  writeRun(d, s, 0.04 * (IdealCalibration::kMinStates - 1));
  const IdealCalibration c = calibrateIdeal(findRecordedRuns({d}), 0.04);
  ASSERT_EQ(c.states, IdealCalibration::kMinStates);
  const std::vector<MissedBand> bands = c.missedBands();
  ASSERT_EQ(bands.size(), 1u);
  EXPECT_EQ(bands[0].marker, kHandMarkerId);
  EXPECT_EQ(bands[0].to_deg - bands[0].from_deg, 1.0);
  EXPECT_LE(bands[0].from_deg, 60.3);
  EXPECT_GT(bands[0].to_deg, 60.3);
  EXPECT_EQ(c.toJson()["missed_bands"].size(), 1u);
  // Where ArUco decides holds the missed band (its rate is below that threshold too).
  const std::vector<MissedBand> decides = c.arucoBands();
  ASSERT_EQ(decides.size(), 1u);
  EXPECT_LE(decides[0].from_deg, bands[0].from_deg);
  EXPECT_GE(decides[0].to_deg, bands[0].to_deg);
  // Ideal perception's rules pass the plate there, and miss it with the band.
  const ModelPtr m = loadModel(s.modelPath());
  World w(m);
  w.reset(s.initialQ());
  const int cam = requireId(*m, mjOBJ_CAMERA, s.camera.name);
  const CameraIntrinsics K = intrinsicsFromModel(*m, cam, s.camera.width, s.camera.height);
  const MarkerSpec plate = handMarkerSpec(*m);
  const Pose cMm = opticalCameraPose(w.data(), cam).inverse() * w.siteWorldPose(requireId(*m, mjOBJ_SITE, plate.site));
  IdealPerceptionParams rules;
  EXPECT_TRUE(idealRulesPass(K, rules, plate.id, plate.side, cMm));
  rules.missed_bands = bands;
  EXPECT_FALSE(idealRulesPass(K, rules, plate.id, plate.side, cMm));
  // Fewer states than kMinStates say nothing about a rate.
  const fs::path few = scratch("few");
  writeRun(few, s, 0.04 * (IdealCalibration::kMinStates - 2));
  EXPECT_TRUE(calibrateIdeal(findRecordedRuns({few}), 0.04).missedBands().empty());
  // A robot standing still is one state, however long it stands.
  const fs::path still = scratch("still");
  writeRun(still, s, 1.0, /*wrist_step_rad=*/0.0);
  EXPECT_EQ(calibrateIdeal(findRecordedRuns({still}), 0.04).states, 1);
  fs::remove_all(still);
  fs::remove_all(d);
  fs::remove_all(few);
}

TEST(IdealCalibration, AMalformedTraceNamesItsFileColumnAndLine) {
  const fs::path d = scratch("bad");
  writeRun(d, recordedScenario(kMissedPlateQ), 0.2);
  {
    std::ofstream t(d / "trace.csv", std::ios::app);
    t << "0.3,abc\n";
  }
  try {
    calibrateIdeal(findRecordedRuns({d}), 0.1);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(e.file().find("trace.csv"), std::string::npos);
    EXPECT_EQ(e.key(), "q_true_torso_1");
    EXPECT_EQ(e.line(), 8);  // header, six rows (0 .. 0.2 s), then the bad one
  }
  EXPECT_THROW(findRecordedRuns({scratch("empty")}), InputError);  // not a directory
  fs::remove_all(d);
}
