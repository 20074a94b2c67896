// The pipelined camera: rendering on a thread of its own
// while the loop steps the physics of the camera's latency must change nothing
// but the speed.
#include <gtest/gtest.h>

#include <filesystem>

#include "reemvs/core/source_dir.hpp"
#include "reemvs/core/version.hpp"
#include "reemvs/run/outputs.hpp"
#include "reemvs/run/runner.hpp"
#include "reemvs/scenario/scenario.hpp"
#include "reemvs/sim/renderer.hpp"
#include "reemvs/sim/world.hpp"
#include "run/camera_worker.hpp"

using namespace reemvs;

namespace {
std::filesystem::path scenePath() { return std::filesystem::path(kSourceDir) / "models" / "scene_pregrasp.xml"; }
}  // namespace

TEST(CameraWorker, ImagesArePixelIdenticalToRenderingTheWorldInOrder) {
  const ModelPtr m = loadModel(scenePath());
  World w(m);
  const Scenario s;
  w.reset(s.initialQ());
  Pose wMo = w.bodyWorldPose(requireId(*m, mjOBJ_BODY, "object"));
  wMo.translation() += Vec3(0.03, -0.02, 0.0);  // the object too is handed over
  w.setObjectPose(wMo);
  const int cam = requireId(*m, mjOBJ_CAMERA, s.camera.name);
  const cv::Size size(s.camera.width, s.camera.height);
  constexpr int kFrames = 5, kDepth = 3;
  CameraWorker worker(*m, cam, size, s.camera.render, kDepth);
  OffscreenRenderer direct(*m);
  std::vector<cv::Mat> expected;
  int taken = 0;
  for (int f = 0; f < kFrames; ++f) {
    // Move the arm between frames, so that frames differ and order shows.
    for (int k = 0; k < 40; ++k) {
      w.data().ctrl[6] = 0.5;  // arm_right_3's velocity actuator
      ASSERT_FALSE(w.step().has_value());
    }
    w.syncPositions();
    expected.push_back(direct.render(*m, w.data(), cam, size.width, size.height, s.camera.render).clone());
    worker.submit(w.data());
    if (f >= kDepth - 1) {  // keep the worker full, take the oldest
      EXPECT_EQ(cv::norm(worker.oldest(), expected[taken], cv::NORM_INF), 0.0) << "frame " << taken;
      worker.release();
      ++taken;
    }
  }
  for (; taken < kFrames; ++taken) {
    EXPECT_EQ(cv::norm(worker.oldest(), expected[taken], cv::NORM_INF), 0.0) << "frame " << taken;
    worker.release();
  }
  EXPECT_GT(cv::norm(expected.front(), expected.back(), cv::NORM_INF), 0.0);  // the frames did differ
  EXPECT_THROW(worker.oldest(), std::logic_error);                            // nothing left to take
}

TEST(CameraWorker, PipelinedRunGivesTheTraceOfTheRunRenderingInTheLoop) {
  Scenario s = loadScenario(std::filesystem::path(kSourceDir) / "scenarios" / "pregrasp.yaml",
                            {"camera.latency_s=0.04", "stop.duration_s=2"});
  s.perception.mode = PerceptionMode::Aruco;
  RunOptions in_loop;
  in_loop.pipelined_camera = false;
  const RunResult a = runScenario(s, in_loop);
  const RunResult b = runScenario(s);  // pipelined: the default
  EXPECT_FALSE(a.camera_pipelined);
  EXPECT_TRUE(b.camera_pipelined);
  EXPECT_EQ(a.frames, b.frames);
  EXPECT_EQ(traceCsv(a, s), traceCsv(b, s));
}
