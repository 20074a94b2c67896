#include "render_worker.hpp"

#include <memory>
#include <stdexcept>

#include "reemvs/sim/mujoco.hpp"
#include "reemvs/sim/renderer.hpp"

namespace reemvs {

RenderWorker::RenderWorker(const mjModel& m, int depth, Results results, Job job)
    : m_(m), depth_(depth), results_(results), job_(std::move(job)) {
  if (depth < 1) throw std::invalid_argument("render worker: depth must be at least 1");
  thread_ = std::thread([this] { work(); });
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait(lock, [this] { return started_; });
  if (error_) {
    lock.unlock();
    thread_.join();
    std::rethrow_exception(error_);
  }
}

RenderWorker::~RenderWorker() { stop(); }

void RenderWorker::rethrowLocked() {
  if (error_) std::rethrow_exception(error_);
}

int RenderWorker::acquire() {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait(lock, [this] { return error_ || submitted_ - released_ < depth_; });
  rethrowLocked();
  return static_cast<int>(submitted_ % depth_);
}

void RenderWorker::submit() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    rethrowLocked();
    if (submitted_ - released_ >= depth_) throw std::logic_error("render worker: submit without a free slot");
    ++submitted_;
  }
  cv_.notify_all();
}

int RenderWorker::waitOldest() {
  std::unique_lock<std::mutex> lock(mutex_);
  if (results_ != Results::Returned) throw std::logic_error("render worker: results are consumed by the job");
  if (released_ == submitted_) throw std::logic_error("render worker: nothing submitted");
  cv_.wait(lock, [this] { return error_ || done_ > released_; });
  rethrowLocked();
  return static_cast<int>(released_ % depth_);
}

void RenderWorker::releaseOldest() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (released_ < done_) ++released_;
  }
  cv_.notify_all();
}

void RenderWorker::end(bool drain) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    drain_ = drain;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void RenderWorker::finish() {
  end(true);
  std::lock_guard<std::mutex> lock(mutex_);
  rethrowLocked();
}

void RenderWorker::stop() { end(false); }

void RenderWorker::work() {
  RendererLease renderer;
  DataPtr data;
  try {
    renderer = leaseRenderer(m_);  // its context is current on this thread
    data = makeData(m_);
  } catch (...) {
    std::lock_guard<std::mutex> lock(mutex_);
    error_ = std::current_exception();
    started_ = true;
    cv_.notify_all();
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    started_ = true;
  }
  cv_.notify_all();
  for (;;) {
    int slot;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait(lock, [this] { return stop_ || done_ < submitted_; });
      if (done_ == submitted_ || (stop_ && !drain_)) return;
      slot = static_cast<int>(done_ % depth_);
    }
    try {
      job_(*renderer, *data, slot);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      error_ = std::current_exception();
      cv_.notify_all();
      return;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++done_;
      if (results_ == Results::Consumed) released_ = done_;
    }
    cv_.notify_all();
  }
}

}  // namespace reemvs
