#include "camera_worker.hpp"

#include "reemvs/sim/renderer.hpp"
#include "stopwatch.hpp"

namespace reemvs {

CameraWorker::CameraWorker(const mjModel& m, int cam, cv::Size size, const RenderFlags& flags, int depth)
    : m_(m), cam_(cam), flags_(flags) {
  slots_.reserve(static_cast<size_t>(std::max(depth, 0)));
  for (int i = 0; i < depth; ++i) {
    slots_.emplace_back(m);
    slots_.back().image.create(size, CV_8UC3);
  }
  worker_ = std::make_unique<RenderWorker>(m, depth, RenderWorker::Results::Returned,
                                           [this](OffscreenRenderer& r, mjData& d, int i) {
                                             Slot& slot = slots_[static_cast<size_t>(i)];
                                             slot.state.applyTo(m_, d);
                                             r.renderInto(m_, d, cam_, slot.image, flags_);
                                             render_s_ += r.lastDrawSeconds();
                                             readback_s_ += r.lastReadbackSeconds();
                                           });
}

void CameraWorker::submit(const mjData& d) {
  slots_[static_cast<size_t>(worker_->acquire())].state.capture(d);
  worker_->submit();
}

const cv::Mat& CameraWorker::oldest() {
  const auto t0 = Clock::now();
  const int i = worker_->waitOldest();
  wait_s_ += since(t0);
  return slots_[static_cast<size_t>(i)].image;
}

void CameraWorker::release() { worker_->releaseOldest(); }

}  // namespace reemvs
