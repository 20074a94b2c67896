#pragma once
// The head camera and perception as one stage of the loop: a frame is
// captured every 1/rate_hz of simulated time, and its observations arrive
// camera.latency_s later, masked by the scenario's hide_marker events.  One
// capture/arrived path whether the image is rendered in the loop or, with a
// latency of a physics step or more (ArUco, no video), on a thread of its own
// (CameraWorker) meanwhile: detection stays on the loop's thread, in frame
// order, so the trace is the same either way.
//
// Exposure (camera.exposure_s > 0, ArUco): the image of a frame integrates
// the scene over the exposure, as camera.blur_subframes renders spread evenly
// from the frame's start to its end, averaged (motion blur rendered honestly:
// the joints and the hand move between them); the image is complete at the
// end of the exposure, its observations carry the exposure's middle as their
// stamp and arrive camera.latency_s after its end.  The camera then renders
// in the loop (no thread of its own).
//
// This stage is the simulated sensor: it reads the true world (to render, or,
// for ideal perception, to take the true marker poses), and hands on only
// observations.
#include <deque>
#include <memory>
#include <optional>

#include "camera_worker.hpp"
#include "reemvs/perception/aruco_perception.hpp"
#include "reemvs/perception/ideal_perception.hpp"
#include "reemvs/perception/lens.hpp"
#include "reemvs/perception/occlusion.hpp"
#include "reemvs/perception/sensor.hpp"
#include "reemvs/run/recorder.hpp"
#include "reemvs/scenario/scenario.hpp"
#include "reemvs/sim/renderer.hpp"
#include "reemvs/sim/world.hpp"

namespace reemvs {

class HeadCamera {
 public:
  // What a frame captured in the loop gave at once (for the video).
  struct Capture {
    const cv::Mat* image = nullptr;  // null with ideal perception and no video
    Observations observations;
  };

  // may_pipeline: the run allows the camera's own thread; need_images: images
  // are wanted in the loop (the video) even with ideal perception.
  HeadCamera(const mjModel& m, const Scenario& s, bool may_pipeline, bool need_images);

  bool pipelined() const { return worker_ != nullptr; }
  // The true intrinsics (rendering, ideal perception, recording): never a controller's.
  const CameraIntrinsics& intrinsics() const { return K_; }
  // What the robot believes them to be: the true ones with the scenario's
  // calibration error (perception.calibration); the detector's and the controller's.
  const CameraIntrinsics& believedIntrinsics() const { return K_believed_; }
  int id() const { return cam_; }
  int frames() const { return frames_; }
  // A frame is captured at step k.
  bool due(long k) const { return k % frame_every_ == 0; }
  // The camera needs the world's image at step k: a frame starts, or an exposure goes on.
  bool wantsImage(long k) const { return due(k) || (exposing_ && k == next_subframe_); }

  // Captures frame k (time t) of the world, whose positions must be current
  // (World::syncPositions).  In the loop: renders and observes it now and
  // returns what that gave; pipelined: hands it to the camera's thread and
  // returns null.
  const Capture* capture(long k, double t, World& world, StageTimes& st);
  // The observations of the newest frame whose latency has passed by step k,
  // if one arrived (each frame arrives once, in order).
  std::optional<Observations> arrived(long k, StageTimes& st);
  // Stops the camera's thread and adds its totals to st.
  void finish(StageTimes& st);

 private:
  void maskHidden(Observations& ob, double stamp) const;

  const mjModel& m_;
  const Scenario& s_;
  int cam_;
  CameraIntrinsics K_, K_believed_;
  HandMarkerSet hand_set_;  // the scenario's perception.hand_markers
  MarkerSpec object_spec_;
  int hand_site_, object_site_;
  long frame_every_, latency_steps_;
  std::unique_ptr<CameraWorker> worker_;
  std::unique_ptr<OffscreenRenderer> renderer_;
  bool render_every_frame_ = false;  // ArUco or a video; else renderer_ (if any) serves arucoInBands only
  // The world's image from the head camera now, its render and readback timed into st.
  const cv::Mat& renderNow(World& world, StageTimes& st);
  LensDistortion lens_;          // the true lens
  Rectification rectification_;  // the robot's, from its calibration
  LensThenRectification lens_then_rectification_;  // both as one remap, when no JPEG lies between them
  // With a Bayer sensor (camera.bayer), its samples taken straight through
  // the lens (then the rectification, unless JPEG lies between them); empty
  // for a pinhole: the render's own pixels are sampled.
  MosaicRemap sampling_;
  // The image through the lens, as samples, exposed, with the sensor's noise,
  // demosaiced, compressed, then rectified.
  cv::Mat distorted_, raw_, exposed_, sensed_, colour_, compressed_, rectified_;
  // Through the lens and back with the believed calibration; `img` is
  // replaced by what the detector sees.
  void throughTheLens(const cv::Mat*& img, StageTimes& st);
  bool separateLens() const;  // JPEG between the lens and the rectification: two remaps
  ArucoPerception aruco_;
  IdealPerception ideal_;
  SensorNoise sensor_;  // the sensor's noise and the transport's JPEG (with JPEG, between the lens and the rectification)
  std::vector<OcclusionTest> hand_occlusion_;  // one per member of the hand's set
  OcclusionTest object_occlusion_;
  Occlusion hidden_;  // this frame's occlusion decisions (ideal perception)
  IdealPerceptionParams rules_without_bands_;  // ideal perception's rules, its missed bands left out
  // perception.ideal.aruco_bands: the markers in one, decided by ArUco on this
  // frame's image (rendered now if the frame has none).
  void arucoInBands(World& world, const Pose& cMm, const Pose& cMo, double stamp, StageTimes& st);
  // Frames waiting for their latency: due step, capture time, observations
  // (made at capture, or when due from the camera thread's image).
  struct Pending {
    long due;
    double stamp;
    Observations ob;
  };
  std::deque<Pending> pending_;
  Capture last_;
  int frames_ = 0;
  // Exposure: steps it lasts, renders averaged, and the one in progress.
  long exposure_steps_ = 0;
  int subframes_ = 1;
  bool exposing_ = false;
  int subframe_ = 0;           // renders accumulated so far
  long exposure_start_ = 0, next_subframe_ = 0;
  double exposure_stamp_ = 0;  // s: the exposure's middle
  cv::Mat accumulated_, exposed_image_;
  // One render of the exposure in progress; returns the frame's capture when it was the last.
  const Capture* exposeSubframe(long k, World& world, StageTimes& st);
  // Detection (or ideal perception) on the frame's image, then queued for its latency.
  const Capture* observe(long k, double stamp, World& world, StageTimes& st);
};

}  // namespace reemvs
