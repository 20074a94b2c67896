#pragma once
// Joint encoders: q_meas = quantise(q_true + bias + noise).  REEM's encoders
// were not properly zeroed (paper, Sec. V-B, Fig. 12): the bias is per joint.
#include "reemvs/core/pose.hpp"
#include "reemvs/core/rng.hpp"

namespace reemvs {

struct EncoderParams {
  VecX bias;                  // rad, per joint (size = robot joints), empty = zero
  double noise_std = 0.0;     // rad, white Gaussian per reading
  double resolution = 0.0;    // rad per count; 0 = not quantised
};

// What a controller may know about the joints: encoder readings only.  The
// only way to make one from the true state is through Encoders::read.
class MeasuredJoints {
 public:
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

class Encoders {
 public:
  Encoders(int n_joints, EncoderParams params, Rng rng);
  MeasuredJoints read(const VecX& q_true, double stamp);
  // The same into an existing reading (no allocation: the motor loops read every step).
  void read(const VecX& q_true, double stamp, MeasuredJoints& out);
  const EncoderParams& params() const { return params_; }

 private:
  EncoderParams params_;
  Rng rng_;
  VecX buf_;
};

}  // namespace reemvs
