#include "reemvs/run/stop_rule.hpp"

#include <algorithm>
#include <cmath>

namespace reemvs {

namespace {
// A window "resolves" the error when its mean's standard error is below the
// threshold: a mean below the threshold then puts the error within twice the
// threshold at one standard error.  Measured on the image_quality campaign's
// seven 2013-rule time-outs (the noisiest 11 mm / 4.8 deg per image): all
// seven then stop, 0.9-3.0 mm / 0.17-0.47 deg from the goal in truth; at
// half the threshold the noisiest does not resolve in 8 s.
constexpr double kResolvedShare = 1.0;
}  // namespace

void MeanErrorWindow::add(double t, const Vec6& e, bool hand_active) {
  now_ = t;
  if (!hand_active) {
    cycles_.clear();
    return;
  }
  if (cycles_.empty()) start_ = t;
  cycles_.emplace_back(t, e);
  while (cycles_.front().first <= t - stop_.filter_max_window_s) cycles_.pop_front();
}

std::optional<Vec6> MeanErrorWindow::resolvedMean() const {
  if (cycles_.empty() || cycles_.back().first != now_) return std::nullopt;  // the hand task did not run this cycle
  for (double w = stop_.filter_window_s;; w = std::min(2 * w, stop_.filter_max_window_s)) {
    if (now_ - start_ < w) return std::nullopt;
    Vec6 sum = Vec6::Zero(), sq = Vec6::Zero();
    double n = 0;
    for (auto it = cycles_.rbegin(); it != cycles_.rend() && it->first > now_ - w; ++it, ++n) {
      sum += it->second;
      sq += it->second.cwiseAbs2();
    }
    const Vec6 mean = sum / n;
    // The mean's variance per component: the sample variance over n.
    const Vec6 var = (sq / n - mean.cwiseAbs2()).cwiseMax(0.0) / std::max(n - 1, 1.0);
    if (std::sqrt(var.head<3>().sum()) < kResolvedShare * stop_.converged_translation_m &&
        std::sqrt(var.tail<3>().sum()) < kResolvedShare * stop_.converged_rotation_rad)
      return mean;
    if (w >= stop_.filter_max_window_s) return std::nullopt;
  }
}

}  // namespace reemvs
