#pragma once
// The head camera and perception as one stage of the loop, built from its
// configs alone (camera, perception, the schedule the runner sets): a frame is
// captured every CameraSchedule::frame_every steps, and its observations
// arrive latency_steps later (the runner masks them by its events).  One
// capture/arrived path whether the image is rendered in the loop or, with a
// latency of a physics step or more (ArUco, no video), on a thread of its own
// (CameraWorker) meanwhile: detection stays on the loop's thread, in frame
// order, so the trace is the same either way.
//
// The image goes through the image-formation chain (perception/image_chain.hpp)
// to the detector (ArUco, or the user's: perception/detector.hpp), or, with
// ideal perception, the true poses to IdealPerception.
//
// Exposure (CameraSchedule::exposure_steps > 0): the image of a frame integrates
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
#include "reemvs/perception/detector.hpp"
#include "reemvs/perception/ideal_perception.hpp"
#include "reemvs/perception/image_chain.hpp"
#include "reemvs/perception/occlusion.hpp"
#include "reemvs/perception/sight.hpp"
#include "reemvs/run/trace.hpp"
#include "reemvs/scenario/scenario.hpp"
#include "reemvs/sim/renderer.hpp"
#include "reemvs/sim/world.hpp"

namespace reemvs {

// When the camera captures and when its observations arrive, in physics
// steps: the runner's decision (cameraSchedule in runner.cpp), from the
// camera's rate, latency and exposure.
struct CameraSchedule {
  long frame_every = 1;     // a frame every this many steps
  long latency_steps = 0;   // from the end of the exposure to the observations' arrival
  long exposure_steps = 0;  // the exposure (motion blur); 0: an instant
  int subframes = 1;        // renders averaged over the exposure
  double timestep_s = 0.001;
};

class HeadCamera {
 public:
  // What a frame captured in the loop gave at once (for the video).
  struct Capture {
    const cv::Mat* image = nullptr;  // null with ideal perception and no video
    Observations observations;
    double stamp = 0;  // s: the capture's time, or the exposure's middle
  };

  // m: the true world's model; `detector` empty: ArUco; seed: the run's
  // (the sensor's noise, ideal perception's).  may_pipeline: the run allows
  // the camera's own thread; need_images: whole images are wanted in the loop
  // (the video, a Python session's) even with ideal perception;
  // may_render_regions: the run allows rendering only ArUco's search region
  // (below).
  HeadCamera(const mjModel& m, const CameraConfig& camera, const PerceptionConfig& perception,
             const CameraSchedule& schedule, std::uint64_t seed, const DetectorFactory& detector, bool may_pipeline,
             bool need_images, bool may_render_regions = true);
  ~HeadCamera();

  bool pipelined() const { return worker_ != nullptr; }
  // Frames are rendered only where the built-in ArUco searches first
  // (ArucoPerception::searchRegion, OffscreenRenderer::renderRegionInto), and
  // whole when it finds nothing there: in the loop, with the pinhole image as
  // rendered (no camera effect, whose pixels depend on their neighbours' and
  // on the noise drawn for the whole frame), no exposure, no image wanted
  // whole, and a renderer that can.  The detections are those of whole
  // frames (the trace hashes are unchanged); the image outside the region is
  // an earlier frame's.  The frames so rendered, and of those the ones
  // rendered whole again (a marker not found in the region).
  int regionFrames() const { return region_frames_; }
  int regionMisses() const { return region_misses_; }
  // Images in which the built-in ArUco followed the markers instead of
  // searching (perception.follow_markers; 0 for another detector).
  int followedFrames() const;
  // The true intrinsics (rendering, ideal perception, recording): never a controller's.
  const CameraIntrinsics& intrinsics() const { return K_; }
  // What the robot believes them to be: the true ones with the scenario's
  // calibration error (perception.calibration); the detector's and the controller's.
  // The image chain's rectification makes the detector's image a pinhole image of these.
  const CameraIntrinsics& believedIntrinsics() const { return K_believed_; }
  int id() const { return cam_; }
  int frames() const { return frames_; }
  // The image of the newest frame captured in the loop (through the image
  // chain: what the detector saw), valid until the next capture; null when
  // none was made in the loop (ideal perception without video, a pipelined camera).
  const cv::Mat* lastImage() const { return last_.image; }
  // A frame is captured at step k.
  bool due(long k) const { return k % sch_.frame_every == 0; }
  // The camera needs the world's image at step k: a frame starts, or an exposure goes on.
  bool wantsImage(long k) const { return due(k) || (exposing_ && k == next_subframe_); }

  // Captures frame k (time t) of the world, whose positions must be current
  // (World::syncPositions).  In the loop: renders and observes it now and
  // returns what that gave; pipelined: hands it to the camera's thread and
  // returns null.
  const Capture* capture(long k, double t, World& world, StageTimes& st);
  // The newest frame whose latency has passed by step k, if one arrived (each
  // frame arrives once, in order): its observations and its stamp (the
  // capture's time, or the exposure's middle).
  // With each frame, why a marker it missed was missed (perception/sight.hpp),
  // told from the world at its capture: the run's diagnostics only.
  struct Sights {
    MarkerSight hand, object;
  };
  struct Arrival {
    double stamp = 0;
    Observations observations;
    Sights sights;
  };
  std::optional<Arrival> arrived(long k, StageTimes& st);
  // Stops the camera's thread and adds its totals to st.
  void finish(StageTimes& st);

 private:
  const mjModel& m_;
  CameraConfig c_;
  PerceptionConfig p_;
  CameraSchedule sch_;
  int cam_;
  CameraIntrinsics K_, K_believed_;
  HandMarkerSet hand_set_;  // the scenario's perception.hand_markers
  MarkerSpec object_spec_;
  int hand_site_, object_site_;
  std::unique_ptr<CameraWorker> worker_;
  RendererLease renderer_;  // leaseRenderer: kept for the process's next run when reuse is on
  bool render_every_frame_ = false;  // ArUco or a video; else renderer_ (if any) serves arucoInBands only
  ArucoPerception* region_detector_ = nullptr;  // the detector, when frames are rendered by regions
  // Ideal perception's frames in ArUco's bands, with the built-in ArUco:
  // searched first around the markers, and (band_regions_: a pinhole image as
  // rendered) rendered only there (arucoInBands).
  ArucoPerception* band_detector_ = nullptr;
  bool band_regions_ = false;
  std::optional<cv::Rect> region_;  // this frame's, when only it was rendered
  cv::Mat frame_;                   // the frame rendered by regions
  int region_frames_ = 0, region_misses_ = 0;
  ArucoPerception* builtin_ = nullptr;  // detector_, when it is the built-in ArUco
  bool both_seen_before_ = false;       // both markers detected in the previous frame
  // The world's image from the head camera now, its render and readback timed into st.
  const cv::Mat& renderNow(World& world, StageTimes& st);
  void chargeRender(StageTimes& st) const;  // the renderer's last render and readback into st
  ImageChain chain_;  // the render to what the detector sees
  // Through the chain; `img` is replaced by what the detector sees.
  void throughTheLens(const cv::Mat*& img, StageTimes& st);
  std::unique_ptr<Detector> detector_;
  IdealPerception ideal_;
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
    Sights sights;
  };
  // Why each marker not detected in `ob` (null: not yet known, both) would be
  // missed, from the world now.
  Sights sightsNow(const World& world, const Observations* ob) const;
  std::deque<Pending> pending_;
  Capture last_;
  int frames_ = 0;
  // The exposure in progress.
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
