#pragma once
// A thread that renders from its own OSMesa context and its own mjData: the
// skeleton that the pipelined head camera (camera_worker.hpp) and the video
// (video_out.hpp) share, written once because it is the riskiest code here.
//
// Work goes through `depth` slots in strict order.  The owner fills the slot
// that acquire() names (waiting until it is free) and hands it over with
// submit(); the worker runs job(renderer, data, slot) on each slot in order.
// Two ways results come back:
//   Returned  the owner takes them in order: waitOldest() gives the slot of
//             the oldest submitted item once its job has run, and
//             releaseOldest() frees it (the camera: images for detection);
//   Consumed  the job is the end of the line and a slot is free again as soon
//             as its job has run (the video: encoded and written).
// The GL context and the mjData are made on the worker thread (a context is
// current on one thread); the constructor waits for them, so that a failure
// to make them is thrown there.  A failure of a job is rethrown to the owner
// by the next call, and the worker stops.
#include <mujoco/mujoco.h>

#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace reemvs {

class OffscreenRenderer;

class RenderWorker {
 public:
  enum class Results { Returned, Consumed };
  using Job = std::function<void(OffscreenRenderer&, mjData&, int slot)>;

  // m must outlive this object.  Throws std::invalid_argument for depth < 1,
  // and what making the context or the data threw.
  RenderWorker(const mjModel& m, int depth, Results results, Job job);
  // Stops after the job in progress; queued work is dropped.
  ~RenderWorker();
  RenderWorker(const RenderWorker&) = delete;
  RenderWorker& operator=(const RenderWorker&) = delete;

  int depth() const { return depth_; }
  // The slot to fill next; waits until it is free.  Calling it again before
  // submit() names the same slot.
  int acquire();
  void submit();
  // Returned only: the oldest submitted slot, once its job has run; valid
  // until releaseOldest().  Throws std::logic_error when nothing is pending.
  int waitOldest();
  void releaseOldest();
  // Runs every submitted job, then stops the thread (idempotent).
  void finish();
  // Stops the thread after the job in progress, dropping queued work (idempotent).
  void stop();

 private:
  void work();
  void rethrowLocked();  // caller holds mutex_
  void end(bool drain);

  const mjModel& m_;
  const int depth_;
  const Results results_;
  Job job_;
  // Items ever submitted, whose job ran, released: released <= done <= submitted
  // (equal released and done when results are consumed).
  long submitted_ = 0, done_ = 0, released_ = 0;
  bool started_ = false, stop_ = false, drain_ = false;
  std::exception_ptr error_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::thread thread_;
};

}  // namespace reemvs
