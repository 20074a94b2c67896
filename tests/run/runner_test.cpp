// The control cycle as stages (run/control_cycle.hpp, runner.cpp): the
// controllers' belief looks through the camera the images come from, and the
// cycle commands nothing while a marker is lost.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "reemvs/core/source_dir.hpp"
#include "reemvs/core/version.hpp"
#include "reemvs/run/control_cycle.hpp"
#include "reemvs/run/runner.hpp"
#include "reemvs/scenario/scenario.hpp"
#include "reemvs/sim/camera.hpp"
#include "reemvs/sim/world.hpp"

using namespace reemvs;
namespace fs = std::filesystem;

namespace {
// The open-loop baseline places the goal where the believed camera pose puts
// the observed object: with the belief looking through the wrong camera the
// hand misses by the cameras' offset (7 cm here).  Without encoder bias and
// with exact ideal perception it converges to the stop threshold (2 mm).
constexpr double kOpenLoopTrueErrorMax = 0.005;  // m: the regression suite's accuracy threshold
constexpr double kSecondCameraOffset = 0.07;     // m, about REEM's stereo baseline

// A copy of the models with a second head camera beside the first (REEM's right stereo camera).
fs::path modelsWithSecondCamera() {
  const fs::path dir = fs::temp_directory_path() / ("reemvs_second_camera_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy(fs::path(kSourceDir) / "models", dir / "models", fs::copy_options::recursive);
  const fs::path robot = dir / "models" / "reem_upper_body.xml";
  std::ifstream in(robot);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string xml = ss.str();
  const std::string anchor = "<camera name=\"head_camera\"";
  const size_t at = xml.find(anchor);
  EXPECT_NE(at, std::string::npos);
  const size_t end = xml.find("/>", at) + 2;
  std::ostringstream cam;
  cam << "\n<camera name=\"head_camera_right\" pos=\"0 " << -kSecondCameraOffset
      << " 0\" xyaxes=\"0 -1 0 0 0 1\" fovy=\"56.2905\"/>";
  xml.insert(end, cam.str());
  std::ofstream(robot) << xml;
  return dir / "models" / "scene_pregrasp.xml";
}
}  // namespace

TEST(RunScenario, TheBeliefLooksThroughTheCameraTheImagesComeFrom) {
  const fs::path scene = modelsWithSecondCamera();
  Scenario s = parseScenario("name: second_camera\nmodel: " + scene.string() +
                                 "\ncamera:\n  name: head_camera_right\nperception:\n  mode: ideal\n"
                                 "hand:\n  error_source: kinematic\nstop:\n  duration_s: 35\n",
                             fs::path(kSourceDir) / "scenarios" / "second_camera.yaml");
  const ModelPtr model = loadModel(s.modelPath());
  checkScenarioAgainstModel(s, *model);
  // The cycle's belief: the scenario's camera, not the model's first.
  World w(model);
  const PaperController cycle(model, controlParams(s, intrinsicsFromModel(*model, requireId(*model, mjOBJ_CAMERA, s.camera.name),
                                                                        s.camera.width, s.camera.height)));
  EXPECT_EQ(cycle.belief().camera(), requireId(*model, mjOBJ_CAMERA, "head_camera_right"));
  // And closed: the open loop reaches the goal only if both agree.
  const RunResult r = runScenario(model, s);
  ASSERT_FALSE(r.trace.empty());
  EXPECT_EQ(r.status, RunStatus::Converged) << r.message;
  EXPECT_LT(r.trace.back().true_err_t, kOpenLoopTrueErrorMax);
  fs::remove_all(scene.parent_path().parent_path());
}

TEST(PaperController, CommandsNothingWhileAMarkerIsLostAndServoesWhenBothAreSeen) {
  const Scenario s = parseScenario("name: x\n", fs::path(kSourceDir) / "scenarios" / "x.yaml");
  const ModelPtr model = loadModel(s.modelPath());
  const int cam = requireId(*model, mjOBJ_CAMERA, s.camera.name);
  const CameraIntrinsics K = intrinsicsFromModel(*model, cam, s.camera.width, s.camera.height);
  PaperController cycle(model, controlParams(s, K));
  // Observations as the world gives them at the start pose (ideal, exact).
  World w(model);
  w.reset(s.initialQ());
  w.setObjectPose(s.objectPose());
  const Pose cMw = opticalCameraPose(w.data(), cam).inverse();
  const MeasuredJoints q = MeasuredJoints::fromReadings(w.trueJointPositions(), 0.0);
  Observations seen;
  for (auto [ob, site] : {std::pair{&seen.hand, "hand_marker"}, std::pair{&seen.object, "object_marker"}}) {
    ob->detected = true;
    ob->status = MarkerStatus::Fresh;
    ob->cMx = ObservedPose::fromGroundTruth(cMw * w.siteWorldPose(requireId(*model, mjOBJ_SITE, site)));
  }
  Observations hand_lost = seen;
  hand_lost.hand.detected = false;
  hand_lost.hand.status = MarkerStatus::Lost;

  const ControlOutput lost = cycle.step(ControlInput{0.0, q, hand_lost, true});
  EXPECT_FALSE(lost.fault.has_value());
  EXPECT_FALSE(lost.hand_active);
  EXPECT_FALSE(lost.gaze_active);
  EXPECT_EQ(lost.qdot.norm(), 0.0);

  const ControlOutput both = cycle.step(ControlInput{0.04, q, seen, true});
  EXPECT_FALSE(both.fault.has_value());
  EXPECT_TRUE(both.hand_active);
  EXPECT_TRUE(both.gaze_active);
  EXPECT_GT(both.qdot.norm(), 0.0);
  EXPECT_TRUE(both.qdot.allFinite());
  EXPECT_GT(both.e.norm(), 0.1);  // the start is far from the goal (~0.4 m)
}
