#pragma once
// The head camera rendered on a thread of its own, for cameras whose images
// arrive with a latency (scenario key camera.latency_s) of at least one
// physics step: the image of frame k is taken from the state at its capture
// and needed only `latency` later, so it can be rendered while the loop steps
// the physics of that latency.  The loop hands over the capture state
// (PositionSnapshot) and, when the image is due, takes it, oldest first.
//
// Deterministic by construction: the image is a function of the captured
// positions alone (tested: pixel-identical to rendering the World's data), and
// everything that uses it (detection, control) stays on the loop's thread in
// frame order.  A run gives the same trace pipelined or not (tested).
#include <mujoco/mujoco.h>

#include <condition_variable>
#include <exception>
#include <mutex>
#include <opencv2/core.hpp>
#include <thread>
#include <vector>

#include "position_snapshot.hpp"
#include "reemvs/sim/renderer.hpp"

namespace reemvs {

class CameraWorker {
 public:
  // Renders camera `cam` of m (which must outlive this object) at `size`
  // with `flags`; at most `depth` frames in flight.  Throws if the worker's
  // GL context cannot be made.
  CameraWorker(const mjModel& m, int cam, cv::Size size, const RenderFlags& flags, int depth);
  ~CameraWorker();
  CameraWorker(const CameraWorker&) = delete;
  CameraWorker& operator=(const CameraWorker&) = delete;

  // Hands over the state to render (d's positions); waits if `depth` frames
  // are in flight.  Rethrows a failure of the worker.
  void submit(const mjData& d);
  // The oldest frame not yet released, waiting for its rendering; valid until
  // release().  Rethrows a failure of the worker.
  const cv::Mat& oldest();
  void release();

  // Totals over the frames rendered so far, on the worker's thread: drawing,
  // and waiting for the rasteriser plus the readback (as OffscreenRenderer
  // splits them); and the loop's time waiting in oldest().
  double renderSeconds() const;
  double readbackSeconds() const;
  double waitSeconds() const { return wait_s_; }

 private:
  struct Slot {
    explicit Slot(const mjModel& m) : state(m) {}
    PositionSnapshot state;
    cv::Mat image;
  };
  void work();

  const mjModel& m_;
  int cam_;
  cv::Size size_;
  RenderFlags flags_;
  std::vector<Slot> slots_;
  // Frames ever submitted, rendered, released: released <= rendered <= submitted.
  long submitted_ = 0, rendered_ = 0, released_ = 0;
  bool started_ = false, stop_ = false;
  std::exception_ptr error_;
  double render_s_ = 0, readback_s_ = 0, wait_s_ = 0;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::thread thread_;
};

}  // namespace reemvs
