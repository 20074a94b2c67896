// The run's video: the
// H.264 writer against what it was given, the renderer's in-place path, and
// the rule that recording a video changes nothing in the run.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <unistd.h>

#include "reemvs/core/source_dir.hpp"
#include "reemvs/core/version.hpp"
#include "reemvs/run/outputs.hpp"
#include "reemvs/run/runner.hpp"
#include "reemvs/scenario/scenario.hpp"
#include "reemvs/sim/mujoco.hpp"
#include "reemvs/sim/renderer.hpp"
#include "reemvs/sim/world.hpp"
#include "run/h264_writer.hpp"
#include "run/video_out.hpp"

using namespace reemvs;

namespace {

// H.264 at x264's default quality (CRF 23) keeps a flat grey frame within a
// grey level or two; a frame swapped or dropped would be off by at least the
// step between frames, kGreyStep.  Measured when written: at most 1.0 level in
// any channel, through the writer's colour conversion (OpenCV's BGR to I420).
constexpr int kGreyStep = 8;
constexpr double kGreyTolerance = 2.0;

struct TempDir {
  std::filesystem::path path;
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "reemvs_video_XXXXXX").string();
    path = mkdtemp(tmpl.data());
  }
  ~TempDir() { std::filesystem::remove_all(path); }
};

std::vector<cv::Mat> readAll(const std::filesystem::path& file) {
  cv::VideoCapture cap(file.string(), cv::CAP_FFMPEG);
  std::vector<cv::Mat> frames;
  cv::Mat f;
  while (cap.read(f)) frames.push_back(f.clone());
  return frames;
}

}  // namespace

TEST(H264Writer, FramesReadBackInOrderAndComplete) {
  TempDir d;
  const auto file = d.path / "grey.mp4";
  constexpr int kFrames = 30;
  {
    H264Writer w(file, {320, 240}, 25.0);
    cv::Mat big(300, 400, CV_8UC3);  // frames are written from a view, as the video's panes are
    for (int i = 0; i < kFrames; ++i) {
      big.setTo(cv::Scalar::all(kGreyStep * i));
      w.write(big(cv::Rect(10, 20, 320, 240)));
    }
    w.close();
    EXPECT_EQ(w.frames(), kFrames);
  }
  const auto frames = readAll(file);
  ASSERT_EQ(frames.size(), static_cast<size_t>(kFrames));
  for (int i = 0; i < kFrames; ++i) {
    EXPECT_EQ(frames[i].size(), cv::Size(320, 240));
    const cv::Scalar mean = cv::mean(frames[i]);
    for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(mean[ch], kGreyStep * i, kGreyTolerance) << "frame " << i << " channel " << ch;
  }
}

TEST(H264Writer, BadSizeOrPathIsAnErrorNamingTheFile) {
  TempDir d;
  try {
    H264Writer w(d.path / "odd.mp4", {321, 240}, 25.0);
    FAIL() << "odd width accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("odd.mp4"), std::string::npos) << e.what();
  }
  try {
    H264Writer w(d.path / "no_such_dir" / "v.mp4", {320, 240}, 25.0);
    FAIL() << "unwritable path accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_dir"), std::string::npos) << e.what();
  }
  H264Writer w(d.path / "v.mp4", {320, 240}, 25.0);
  EXPECT_THROW(w.write(cv::Mat(240, 321, CV_8UC3)), std::runtime_error);
}

TEST(Renderer, RenderIntoAViewEqualsRenderAndTouchesNothingElse) {
  const ModelPtr m = loadModel(std::filesystem::path(kSourceDir) / "models" / "scene_pregrasp.xml");
  DataPtr d = makeData(*m);
  mj_forward(m.get(), d.get());
  OffscreenRenderer r(*m);
  const int cam = requireId(*m, mjOBJ_CAMERA, "head_camera");
  const cv::Mat whole = r.render(*m, *d, cam, 320, 240).clone();
  cv::Mat big(300, 400, CV_8UC3, cv::Scalar(1, 2, 3));
  cv::Mat view = big(cv::Rect(50, 40, 320, 240));
  r.renderInto(*m, *d, cam, view);
  EXPECT_EQ(cv::norm(whole, view, cv::NORM_INF), 0.0);
  cv::Mat outside = big.clone();
  outside(cv::Rect(50, 40, 320, 240)).setTo(cv::Scalar(1, 2, 3));
  EXPECT_EQ(cv::norm(outside, cv::Mat(300, 400, CV_8UC3, cv::Scalar(1, 2, 3)), cv::NORM_INF), 0.0);
}

TEST(Video, RecordingChangesNothingInTheRunAndHoldsEveryImage) {
  TempDir d;
  Scenario s = loadScenario(std::filesystem::path(kSourceDir) / "scenarios" / "pregrasp.yaml");
  s.perception.mode = PerceptionMode::Aruco;
  s.stop.duration_s = 1.5;
  const RunResult plain = runScenario(s);
  RunOptions opt;
  opt.video = true;
  opt.video_path = d.path / "video.mp4";
  const RunResult with_video = runScenario(s, opt);
  EXPECT_EQ(traceCsv(plain, s), traceCsv(with_video, s));
  const auto frames = readAll(opt.video_path);
  EXPECT_EQ(static_cast<int>(frames.size()), with_video.frames);
  EXPECT_TRUE(std::filesystem::exists(d.path / "video_first_frame.png"));
  EXPECT_TRUE(std::filesystem::exists(d.path / "video_last_frame.png"));
  ASSERT_FALSE(frames.empty());
  EXPECT_EQ(frames[0].size(), cv::Size(s.camera.width + 640, s.camera.height));
}

TEST(Video, ExternalViewShowsTheObjectWhereTheWorldHasIt) {
  // The worker renders from its own mjData: the object (a mocap body) must be
  // handed over with the joints, or a scenario that moves it is filmed wrong.
  TempDir d;
  const ModelPtr m = loadModel(std::filesystem::path(kSourceDir) / "models" / "scene_pregrasp.xml");
  World w(m);
  const int object = requireId(*m, mjOBJ_BODY, "object");
  Pose wMo = w.bodyWorldPose(object);
  wMo.translation() += Vec3(-0.10, 0.15, 0.0);  // well away from the model's default place
  w.setObjectPose(wMo);
  const int ext = requireId(*m, mjOBJ_CAMERA, "external_camera");
  const cv::Size head(64, 48), pane(320, 240);
  {
    VideoOut v(d.path / "video.mp4", 25.0, *m, ext, head, pane);
    v.headPane().setTo(cv::Scalar::all(0));
    v.commit(w.data(), Vec3::Zero(), false);  // one point: no trail segment drawn
    v.finish();
  }
  const cv::Mat first = cv::imread((d.path / "video_first_frame.png").string());
  ASSERT_FALSE(first.empty());
  OffscreenRenderer r(*m);
  const cv::Mat direct = r.render(*m, w.data(), ext, pane.width, pane.height);
  // The pane as rendered above its label (the bottom rows say what the pane is).
  constexpr int kLabelRows = 30;
  const cv::Rect above(0, 0, pane.width, pane.height - kLabelRows);
  EXPECT_EQ(cv::norm(first(cv::Rect(head.width, 0, pane.width, pane.height))(above), direct(above), cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(first(cv::Rect(head.width, pane.height - kLabelRows, pane.width, kLabelRows)),
                     direct(cv::Rect(0, pane.height - kLabelRows, pane.width, kLabelRows)), cv::NORM_INF),
            0.0);  // the label is drawn
}

// The head pane's caption: the first frame of a run (before any control cycle)
// says only the time; later frames the last cycle's errors and statuses, a
// quantity the cycle did not measure said so, never a number.
TEST(VideoCaption, SaysTheTimeFirstThenTheLastCyclesErrors) {
  std::vector<TraceRow> trace;
  EXPECT_EQ(videoCaption(0.0, trace), "t 0.00 s");
  TraceRow r;
  r.t = 0.04;
  r.hand_active = false;
  r.gaze_active = false;
  r.true_err_t = 0.1234;
  r.true_err_r = 0.5 * M_PI / 180;
  r.hand_status = MarkerStatus::Lost;
  r.object_status = MarkerStatus::Fresh;
  trace.push_back(r);
  EXPECT_EQ(videoCaption(0.04, trace),
            "t 0.04 s  vision: not measured  gaze -\ntruth |e_t| 123.4 mm |e_r| 0.50 deg\n"
            "hand marker lost, object marker fresh");
  r.hand_active = r.gaze_active = true;
  r.e << 0.003, 0.0, 0.004, 0.0, 0.0, 1.0 * M_PI / 180;
  r.gaze_e_px = Vec2(30, 40);
  r.hand_status = MarkerStatus::Remembered;
  trace.push_back(r);
  EXPECT_EQ(videoCaption(0.08, trace),
            "t 0.08 s  vision |e_t| 5.0 mm |e_r| 1.00 deg  gaze 50 px\ntruth |e_t| 123.4 mm |e_r| 0.50 deg\n"
            "hand marker remembered, object marker fresh");
}
