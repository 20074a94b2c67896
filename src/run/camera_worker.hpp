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

#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "position_snapshot.hpp"
#include "render_worker.hpp"
#include "reemvs/sim/renderer.hpp"

namespace reemvs {

class CameraWorker {
 public:
  // Renders camera `cam` of m (which must outlive this object) at `size`
  // with `flags`; at most `depth` frames in flight.  Throws if the worker's
  // GL context cannot be made.
  CameraWorker(const mjModel& m, int cam, cv::Size size, const RenderFlags& flags, int depth);

  // Hands over the state to render (d's positions); waits if `depth` frames
  // are in flight.  Rethrows a failure of the worker.
  void submit(const mjData& d);
  // The oldest frame not yet released, waiting for its rendering; valid until
  // release().  Rethrows a failure of the worker.
  const cv::Mat& oldest();
  void release();
  // Stops the worker (frames not yet taken are dropped); the totals below are final after it.
  void stop() { worker_->stop(); }

  // Totals over the frames rendered so far, on the worker's thread: drawing,
  // and waiting for the rasteriser plus the readback (as OffscreenRenderer
  // splits them); and the loop's time waiting in oldest().  Read them after stop().
  double renderSeconds() const { return render_s_; }
  double readbackSeconds() const { return readback_s_; }
  double waitSeconds() const { return wait_s_; }

 private:
  struct Slot {
    explicit Slot(const mjModel& m) : state(m) {}
    PositionSnapshot state;
    cv::Mat image;
  };

  const mjModel& m_;
  int cam_;
  RenderFlags flags_;
  std::vector<Slot> slots_;
  double render_s_ = 0, readback_s_ = 0;  // written by the worker's job only
  double wait_s_ = 0;
  std::unique_ptr<RenderWorker> worker_;  // last: stopped before the slots go
};

}  // namespace reemvs
