#pragma once
// What a controller may know about the joints: encoder readings only.
#include <utility>

#include "reemvs/core/pose.hpp"

namespace reemvs {

class Encoders;  // sim/encoder.hpp: the only maker of readings from the true joints

// Encoder readings of every joint at one time.  The only way to make one
// from the true state is through Encoders::read.
class MeasuredJoints {
 public:
  MeasuredJoints() = default;  // no readings (q() empty)
  const VecX& q() const { return q_; }
  double stamp() const { return stamp_; }
  // Readings from encoders outside this simulator: a real robot's, another
  // simulator's (a program that embeds the controllers), or a test's.  Inside
  // reemvs's loop only Encoders::read makes them from the true joints; grep
  // fromReadings lists every other use.
  static MeasuredJoints fromReadings(const VecX& q, double stamp) { return MeasuredJoints(q, stamp); }

 private:
  friend class Encoders;
  MeasuredJoints(VecX q, double stamp) : q_(std::move(q)), stamp_(stamp) {}
  VecX q_;
  double stamp_ = 0.0;
};

}  // namespace reemvs
