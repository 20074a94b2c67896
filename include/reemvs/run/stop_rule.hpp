#pragma once
// The moving-mean stop rule's judgement (stop.filter: moving_mean,
// scenario.hpp's StopFilter): the hand error's mean over the shortest of the
// windows W, 2W, 4W, ... up to the longest (stop.filter_window_s,
// filter_max_window_s) whose mean is resolved, i.e. its standard error (the
// cycles' sample spread over sqrt(n), summed over the three translation and
// the three rotation components) below the threshold it is judged against.
// A window counts once the hand task has run that long without a break.
// The runner stops on it; the metrics use it to tell a time-out's noise from
// a real residual.
#include <deque>
#include <optional>
#include <utility>

#include "reemvs/core/pose.hpp"
#include "reemvs/scenario/scenario.hpp"

namespace reemvs {

class MeanErrorWindow {
 public:
  explicit MeanErrorWindow(const StopConfig& stop) : stop_(stop) {}
  // One control cycle: its time and the controller's hand error; a cycle
  // without the hand task starts the windows over.
  void add(double t, const Vec6& e, bool hand_active);
  // The mean over the shortest resolved window, if one is.
  std::optional<Vec6> resolvedMean() const;

 private:
  StopConfig stop_;
  std::deque<std::pair<double, Vec6>> cycles_;  // (t, e), the longest window's
  double start_ = 0;                            // s: the hand task's first cycle since its last break
  double now_ = 0;
};

}  // namespace reemvs
