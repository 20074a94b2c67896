// The pipelined camera: rendering on a thread of its own
// while the loop steps the physics of the camera's latency must change nothing
// but the speed.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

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

// Rendering only ArUco's search region changes nothing but the speed: the
// trace is byte for byte that of whole frames, region frames were made, and
// a region that missed a marker was rendered whole again (occlusion_by_hand
// with the paper's plate: the palm passes over the lid; measured: 570 region
// frames of 679, 1 miss; with the hand marker set the lid partly covered is
// refused by its corner fit, ArucoPerception::kMaxSetReprojectionPx, before a
// region can miss it).  The trace hashes (tools/trace_hashes.sh) hold the
// same for every shipped scenario.
TEST(RegionRender, RunGivesTheTraceOfWholeFrames) {
  const Scenario s = loadScenario(std::filesystem::path(kSourceDir) / "scenarios" / "occlusion_by_hand.yaml",
                                  {"perception.hand_markers=plate"});
  ASSERT_EQ(s.perception.mode, PerceptionMode::Aruco);
  RunOptions whole;
  whole.region_render = false;
  const RunResult a = runScenario(s, whole);
  const RunResult b = runScenario(s);  // regions: the default
  EXPECT_EQ(a.camera_region_frames, 0);
  EXPECT_GT(b.camera_region_frames, b.frames / 2);
  EXPECT_GT(b.camera_region_misses, 0);
  EXPECT_EQ(a.frames, b.frames);
  EXPECT_EQ(traceCsv(a, s), traceCsv(b, s));
}

// Ideal perception's frames in ArUco's bands are rendered around the markers
// only (the truth says where), and searched there; the whole frame where a
// marker in a band is not found there.  The trace is the whole frames' byte
// for byte: pregrasp's first 6 s with the hand plate and the lid in bands
// that cover every view (every frame is a band frame: following, which keeps
// the markers out of their bands once found, is off).
TEST(RegionRender, BandFramesByRegionGiveTheTraceOfWholeFrames) {
  const Scenario s = loadScenario(std::filesystem::path(kSourceDir) / "scenarios" / "pregrasp.yaml",
                                  {"perception.mode=ideal", "stop.duration_s=6", "perception.follow_markers=false",
                                   "perception.ideal.aruco_bands=[{marker: 582, from_deg: 0, to_deg: 90}, "
                                   "{marker: 26, from_deg: 0, to_deg: 90}]"});
  RunOptions whole;
  whole.region_render = false;
  const RunResult a = runScenario(s, whole);
  const RunResult b = runScenario(s);
  EXPECT_EQ(a.camera_region_frames, 0);
  EXPECT_GT(b.camera_region_frames, b.frames / 2) << "band frames are no longer rendered by region";
  EXPECT_EQ(a.frames, b.frames);
  EXPECT_EQ(traceCsv(a, s), traceCsv(b, s));
}

// A lean renderer (its own textures and mipmaps; passes with no stencil, the
// geoms that cover no pixel left out, nearest first: OffscreenRenderer's
// constructor and setLeanPasses) is a speed-up only: every pixel of a whole
// frame and of a region is MuJoCo's own upload's and pass's, on scenes
// with a hand marker set, distractors with other markers, the can moved and
// turned, from poses where the arm and the view move between frames.
TEST(LeanPass, GivesMuJoCosOwnPixels) {
  const std::filesystem::path dir = std::filesystem::path(kSourceDir) / "scenarios";
  const std::vector<std::string> scenes = {"pregrasp.yaml", "hand_view.yaml", "distractor_hides_lid.yaml",
                                           "foreign_markers.yaml", "start_step1.yaml"};
  constexpr int kFrames = 40;  // per scene: a drawing order that ignores ties differs in some (measured)
  int frames = 0, culled_somewhere = 0;
  for (const std::string& name : scenes) {
    const Scenario s = loadScenario(dir / name);
    const ModelPtr m = trueWorldModel(*loadScenarioModel(s), s);
    World w(m);
    w.reset(s.initialQ());
    const int cam = requireId(*m, mjOBJ_CAMERA, s.camera.name);
    const int W = s.camera.width, H = s.camera.height;
    OffscreenRenderer own(*m, 2000, false), lean(*m);
    ASSERT_FALSE(own.leanPasses() || own.ownTextures());
    ASSERT_TRUE(lean.leanPasses() && lean.ownTextures());
    const std::vector<cv::Rect> regions = {{0, 0, 100, 80}, {200, 150, 250, 200}, {W - 130, H - 90, 130, 90}};
    cv::Mat part(H, W, CV_8UC3);
    for (int f = 0; f < kFrames; ++f) {
      for (int k = 0; k < 40; ++k) {
        // The right arm's joints and the neck, each on its own period: the
        // links overlap at their joints in many ways (where a wrong draw
        // order shows), and the view moves.
        for (int j = 4; j < 8; ++j) w.data().ctrl[j] = 0.5 * std::sin(0.21 * f * (j - 2));
        w.data().ctrl[2] = 0.3 * std::sin(0.13 * f);  // head_1
        w.data().ctrl[3] = 0.2 * std::cos(0.17 * f);  // head_2
        ASSERT_FALSE(w.step().has_value());
      }
      w.syncPositions();
      const cv::Mat expected = own.render(*m, w.data(), cam, W, H, s.camera.render).clone();
      const cv::Mat got = lean.render(*m, w.data(), cam, W, H, s.camera.render);
      ASSERT_EQ(cv::norm(got, expected, cv::NORM_INF), 0.0) << name << " frame " << f;
      for (const cv::Rect& r : regions) {
        lean.renderRegionInto(*m, w.data(), cam, part, r, s.camera.render);
        ASSERT_EQ(cv::norm(part(r), expected(r), cv::NORM_INF), 0.0) << name << " frame " << f << " region " << r;
        if (f % 8 == 0) {  // MuJoCo's own pass by region (its depth-stencil buffer) too
          own.renderRegionInto(*m, w.data(), cam, part, r, s.camera.render);
          ASSERT_EQ(cv::norm(part(r), expected(r), cv::NORM_INF), 0.0) << name << " own, frame " << f << " region " << r;
        }
      }
      ++frames;
    }
    culled_somewhere += lean.lastGeomsDrawn() < own.lastGeomsDrawn() ? 1 : 0;
  }
  EXPECT_EQ(frames, kFrames * static_cast<int>(scenes.size()));
  // The last region (a corner) leaves geoms out: culling did run.
  EXPECT_EQ(culled_somewhere, static_cast<int>(scenes.size()));
}

// mjr_render draws the first opaque reflective plane or box first, blended,
// reflections on or off: a scene with one keeps every geom where MuJoCo has it.
TEST(LeanPass, AReflectiveGeomKeepsMuJoCosPixels) {
  const std::filesystem::path models = std::filesystem::path(kSourceDir) / "models";
  std::ifstream in(models / "scene_pregrasp.xml");
  std::stringstream text;
  text << in.rdbuf();
  std::string xml = text.str();
  const std::string wood = "<material name=\"wood\" rgba=\"0.62 0.45 0.3 1\" specular=\"0.1\"/>";
  const size_t at = xml.find(wood);
  ASSERT_NE(at, std::string::npos);
  xml.replace(at, wood.size(), "<material name=\"wood\" rgba=\"0.62 0.45 0.3 1\" specular=\"0.1\" reflectance=\"0.3\"/>");
  const ModelPtr m = loadModelFromString(xml, models);
  World w(m);
  const Scenario s;
  w.reset(s.initialQ());
  const int cam = requireId(*m, mjOBJ_CAMERA, s.camera.name);
  OffscreenRenderer own(*m, 2000, false), lean(*m);
  for (int f = 0; f < 6; ++f) {
    for (int k = 0; k < 60; ++k) {
      w.data().ctrl[6] = 0.4;
      w.data().ctrl[2] = -0.3;
      ASSERT_FALSE(w.step().has_value());
    }
    w.syncPositions();
    const cv::Mat expected = own.render(*m, w.data(), cam, s.camera.width, s.camera.height).clone();
    ASSERT_EQ(cv::norm(lean.render(*m, w.data(), cam, s.camera.width, s.camera.height), expected, cv::NORM_INF), 0.0)
        << "frame " << f;
    EXPECT_EQ(lean.lastGeomsDrawn(), own.lastGeomsDrawn());  // nothing left out
  }
}

// The region render (OffscreenRenderer::renderRegionInto) is a speed-up only:
// inside its region, every pixel is the whole frame's, whatever the region
// (at the image's corners, its middle, one pixel, the whole frame) and the pose.
TEST(RegionRender, PixelsInsideTheRegionAreTheWholeFramesPixels) {
  const ModelPtr m = loadModel(scenePath());
  World w(m);
  const Scenario s;
  w.reset(s.initialQ());
  const int cam = requireId(*m, mjOBJ_CAMERA, s.camera.name);
  const int W = s.camera.width, H = s.camera.height;
  OffscreenRenderer whole(*m), part(*m);
  ASSERT_TRUE(part.rendersParts(s.camera.render));
  const std::vector<cv::Rect> regions = {{0, 0, W, H},         {0, 0, 100, 80},          {W - 130, H - 90, 130, 90},
                                         {200, 150, 250, 200}, {W / 2, H / 2, 1, 1},     {0, H - 64, W, 64},
                                         {W - 64, 0, 64, H},   {313, 97, 171, 243}};
  cv::Mat img(H, W, CV_8UC3);
  int compared = 0;
  for (int f = 0; f < 6; ++f) {
    for (int k = 0; k < 60; ++k) {
      w.data().ctrl[6] = 0.4;  // arm_right_3: the arm moves between frames
      w.data().ctrl[2] = -0.3;  // head_1: so does the view
      ASSERT_FALSE(w.step().has_value());
    }
    w.syncPositions();
    const cv::Mat expected = whole.render(*m, w.data(), cam, W, H, s.camera.render).clone();
    for (const cv::Rect& r : regions) {
      img.setTo(cv::Scalar(255, 0, 255));
      part.renderRegionInto(*m, w.data(), cam, img, r, s.camera.render);
      ASSERT_EQ(cv::norm(img(r), expected(r), cv::NORM_INF), 0.0) << "frame " << f << " region " << r;
      // Outside the region nothing was written.
      cv::Mat outside = img.clone();
      outside(r).setTo(cv::Scalar(255, 0, 255));
      EXPECT_EQ(cv::norm(outside, cv::Mat(H, W, CV_8UC3, cv::Scalar(255, 0, 255)), cv::NORM_INF), 0.0) << "region " << r;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 6 * static_cast<int>(regions.size()));
  // And the whole renderer, used after regions, still renders the whole frame.
  const cv::Mat after = part.render(*m, w.data(), cam, W, H, s.camera.render);
  EXPECT_EQ(cv::norm(after, whole.render(*m, w.data(), cam, W, H, s.camera.render), cv::NORM_INF), 0.0);
  cv::Mat bad(H, W, CV_8UC3);
  EXPECT_THROW(part.renderRegionInto(*m, w.data(), cam, bad, cv::Rect(W - 10, 0, 20, 10), s.camera.render),
               std::invalid_argument);
}
