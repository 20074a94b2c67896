#pragma once
// The run's video: head-camera pane (what the controllers saw, annotated by the
// loop) beside an external view of the robot with the hand's trail.
//
// The loop only fills the head pane and hands over the positions; the
// external view is rendered, the trail drawn and the frame encoded on a worker
// thread with its own OSMesa context and its own mjData, in frame order.  The
// video is an output only: nothing the worker does feeds back into the
// simulation, so runs stay deterministic with or without it.
#include <mujoco/mujoco.h>

#include <array>
#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "h264_writer.hpp"
#include "position_snapshot.hpp"
#include "render_worker.hpp"
#include "reemvs/core/pose.hpp"
#include "reemvs/perception/observation.hpp"
#include "reemvs/run/trace.hpp"
#include "reemvs/sim/camera.hpp"

namespace reemvs {

// The head pane's caption, a line each: the time and the last recorded hand
// error as the controller measured it (vision) and as it is (truth), the gaze
// error; each marker's status.  Only the time before the first cycle (the
// first frame of a run comes before any).
std::string videoCaption(double t, const std::vector<TraceRow>& trace);

class OffscreenRenderer;

class VideoOut {
 public:
  static constexpr int kBuffers = 4;  // frames in flight between the loop and the encoder

  // Opens `path` (H.264 MP4) at `fps`, the frame's size rounded up to even
  // (4:2:0) with black; `ext_cam` is the external camera's id in m,
  // which must outlive this object.  Throws if the writer or the worker's GL
  // context cannot be created.
  VideoOut(const std::filesystem::path& path, double fps, const mjModel& m, int ext_cam, cv::Size head, cv::Size ext);
  ~VideoOut();
  VideoOut(const VideoOut&) = delete;
  VideoOut& operator=(const VideoOut&) = delete;

  // The head pane of the next frame, to draw into; waits for a free buffer.
  cv::Mat headPane();
  // Hands the frame over: the external view is rendered at d's joint positions
  // and mocap poses (the object);
  // `hand_world` (the true hand-marker position) extends the trail, red while
  // joint-limit avoidance acts.  Rethrows a failure of the worker.
  void commit(const mjData& d, const Vec3& hand_world, bool jla_active);
  // The loop's whole frame: the head pane shows `image` (what the controllers
  // saw) with the observed marker frames, the image centre, the gaze target
  // and `caption`; then commit(d, hand_world, jla_active).
  void addFrame(const cv::Mat& image, const Observations& ob, const CameraIntrinsics& K, const std::string& caption,
                const mjData& d, const Vec3& hand_world, bool jla_active);
  // Encodes what is queued and closes the file, then writes the first and last
  // frames as PNG beside it.  Rethrows a failure of the worker.  Idempotent.
  void finish();

  // Worker seconds, final after finish(): rendering and drawing the external
  // pane, and the H.264 encoder.
  double externalSeconds() const { return external_s_; }
  double encodeSeconds() const { return encode_s_; }

 private:
  struct Slot {
    explicit Slot(const mjModel& m) : state(m) {}
    cv::Mat frame;              // head pane | external pane
    PositionSnapshot state;     // the state to render the external view at
    Vec3 hand = Vec3::Zero();
    bool jla = false;
  };
  void job(OffscreenRenderer& r, mjData& d, int slot);  // on the worker: external view, trail, encode
  void composeExternal(OffscreenRenderer& r, mjData& d, Slot& slot);
  // Blends the trail layers over the external pane within box.
  void blendTrail(cv::Mat& ext, const cv::Rect& box);

  std::filesystem::path path_;
  const mjModel& m_;
  int ext_cam_;
  cv::Size head_, ext_;
  CameraIntrinsics ext_K_;  // the external pane's camera model
  bool ext_fixed_ = true;   // the external camera is fixed in the world
  std::unique_ptr<H264Writer> writer_;
  std::vector<Slot> slots_;  // kBuffers of them
  int last_ = -1;  // slot of the last frame written (worker only until finished); -1: none yet
  bool finished_ = false;

  // The trail, kept as an overlay drawn once per segment (the external camera
  // is fixed in the world; if it moves, the overlay is redrawn each frame).
  struct TrailPoint {
    Vec3 world;
    bool jla;
  };
  std::vector<TrailPoint> trail_;
  cv::Mat trail_color_, trail_alpha_;
  cv::Rect trail_box_;

  double external_s_ = 0, encode_s_ = 0;  // written by the worker only
  std::unique_ptr<RenderWorker> worker_;  // last: stopped before what its job uses goes
};

}  // namespace reemvs
