#include "reemvs/control/acquisition.hpp"

#include <algorithm>
#include <cmath>

namespace reemvs {

RobustParams paperBehaviour() {
  RobustParams p;
  p.limit_guard.enabled = false;
  p.object_memory = false;
  p.hand_memory = false;
  p.acquisition = false;
  p.acquisition_reach = false;
  p.acquisition_clear = false;
  p.acquisition_timeout_from_scan = false;
  p.memory_gate = false;
  p.hand_view = false;
  p.view_plan = false;
  return p;
}

namespace {
bool agree(const Pose& a, const Pose& b) {
  return (a.translation() - b.translation()).norm() <= MarkerMemory::kAgreeM &&
         rotationAngle(a.linear().transpose() * b.linear()) <= MarkerMemory::kAgreeRad;
}
}  // namespace

bool MarkerMemory::offer(const Pose& x, bool gate) {
  if (gate && value_ && !agree(*value_, x)) {
    // Disagrees with the memory: one more of a run of agreeing candidates, or the first of a new run.
    candidate_count_ = candidate_ && agree(*candidate_, x) ? candidate_count_ + 1 : 1;
    candidate_ = x;
    if (candidate_count_ < kConfirmDetections) return false;
  }
  value_ = x;
  candidate_.reset();
  candidate_count_ = 0;
  return true;
}

double RobustParams::guardMargin(const std::string& joint, bool neck) const {
  const double configured = neck ? neck_limit_margin : limit_guard.margin;
  const auto b = bias_bound.find(joint);
  if (b == bias_bound.end() || b->second <= 0) return configured;
  return std::max(configured, b->second + kGuardOvershootRad);
}

Vec2 HeadScan::corner(int k) const {
  // The table first: (pan min, tilt max) -> (pan max, tilt max), then the row
  // above: (pan max, tilt min) -> (pan min, tilt min).
  switch (k % 4) {
    case 0: return {pan_[0], tilt_[1]};
    case 1: return {pan_[1], tilt_[1]};
    case 2: return {pan_[1], tilt_[0]};
    default: return {pan_[0], tilt_[0]};
  }
}

Vec2 HeadScan::velocity(const Vec2& head, double vmax) {
  if (!started_) {
    started_ = true;
    next_ = 0;
    corners_reached_ = 0;
  }
  if ((corner(next_) - head).norm() < kReached) {
    next_ = (next_ + 1) % 4;
    ++corners_reached_;
  }
  const Vec2 d = corner(next_) - head;
  const double m = d.cwiseAbs().maxCoeff();
  if (m < 1e-12) return Vec2::Zero();
  // Straight to the corner, the leading joint at vmax (slowing within the last 0.1 rad).
  const double speed = std::min(vmax, vmax * m / 0.1);
  return d / m * speed;
}

double HeadScan::coverageTime(const Vec2& head, double vmax) const {
  if (!(vmax > 0) || !head.allFinite()) return 0;
  HeadScan scan(*this);
  scan.reset();
  Vec2 q = head;
  double t = 0;
  // Bounded, for a box the law could not go round (it cannot happen with
  // min < max, which the schema requires): ten times the path at the bound,
  // and kCoverageSlackS for the slow approach to the corners.
  const double longest = 2 * ((pan_[1] - pan_[0]) + (tilt_[1] - tilt_[0])) + (q - corner(0)).cwiseAbs().sum();
  const double t_max = 10 * longest / vmax + kCoverageSlackS;
  for (int corners = 0; corners < 5 && t < t_max; t += kCoverageStepS) {
    const int before = scan.next_;
    q += scan.velocity(q, vmax) * kCoverageStepS;
    if (scan.next_ != before) ++corners;  // reached the corner it was heading for
  }
  return t;
}

double acquisitionTimeout(const RobustParams& p, const Vec2& head, double vmax) {
  if (!p.acquisition_timeout_from_scan) return p.acquisition_timeout_s;
  const HeadScan scan(p);
  return std::max(p.acquisition_timeout_s, scan.coverageTime(head, vmax) + kHandAfterScanS);
}

}  // namespace reemvs
