#include "camera_worker.hpp"

#include <memory>
#include <stdexcept>

#include "reemvs/sim/mujoco.hpp"
#include "stopwatch.hpp"

namespace reemvs {

CameraWorker::CameraWorker(const mjModel& m, int cam, cv::Size size, const RenderFlags& flags, int depth)
    : m_(m), cam_(cam), size_(size), flags_(flags) {
  if (depth < 1) throw std::invalid_argument("camera worker: depth must be at least 1");
  slots_.reserve(static_cast<size_t>(depth));
  for (int i = 0; i < depth; ++i) {
    slots_.emplace_back(m);
    slots_.back().image.create(size, CV_8UC3);
  }
  thread_ = std::thread([this] { work(); });
  // Wait until the worker has its GL context, so that a failure is reported here.
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait(lock, [this] { return started_; });
  if (error_) {
    lock.unlock();
    thread_.join();
    std::rethrow_exception(error_);
  }
}

CameraWorker::~CameraWorker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void CameraWorker::submit(const mjData& d) {
  std::unique_lock<std::mutex> lock(mutex_);
  const long depth = static_cast<long>(slots_.size());
  cv_.wait(lock, [&] { return error_ || submitted_ - released_ < depth; });
  if (error_) std::rethrow_exception(error_);
  // The slot is free: not released yet only for frames in [released_, submitted_).
  slots_[static_cast<size_t>(submitted_ % depth)].state.capture(d);
  ++submitted_;
  lock.unlock();
  cv_.notify_all();
}

const cv::Mat& CameraWorker::oldest() {
  const auto t0 = Clock::now();
  std::unique_lock<std::mutex> lock(mutex_);
  if (released_ == submitted_) throw std::logic_error("camera worker: no frame submitted");
  cv_.wait(lock, [this] { return error_ || rendered_ > released_; });
  wait_s_ += since(t0);
  if (error_) std::rethrow_exception(error_);
  return slots_[static_cast<size_t>(released_ % static_cast<long>(slots_.size()))].image;
}

void CameraWorker::release() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (released_ < rendered_) ++released_;
  }
  cv_.notify_all();
}

double CameraWorker::renderSeconds() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return render_s_;
}

double CameraWorker::readbackSeconds() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return readback_s_;
}

void CameraWorker::work() {
  std::unique_ptr<OffscreenRenderer> renderer;
  DataPtr data;
  try {
    renderer = std::make_unique<OffscreenRenderer>(m_);  // its context is current on this thread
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
    Slot* slot;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait(lock, [this] { return stop_ || rendered_ < submitted_; });
      if (stop_) return;
      slot = &slots_[static_cast<size_t>(rendered_ % static_cast<long>(slots_.size()))];
    }
    try {
      slot->state.applyTo(m_, *data);
      renderer->renderInto(m_, *data, cam_, slot->image, flags_);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      error_ = std::current_exception();
      cv_.notify_all();
      return;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      render_s_ += renderer->lastDrawSeconds();
      readback_s_ += renderer->lastReadbackSeconds();
      ++rendered_;
    }
    cv_.notify_all();
  }
}

}  // namespace reemvs
