#pragma once
// Joint encoders: q_meas = quantise(q_true + bias + noise).  REEM's encoders
// were not properly zeroed (paper, Sec. V-B, Fig. 12): the bias is per joint.
#include "reemvs/core/measured_joints.hpp"
#include "reemvs/core/pose.hpp"
#include "reemvs/core/rng.hpp"

namespace reemvs {

struct EncoderParams {
  VecX bias;                  // rad, per joint (size = robot joints), empty = zero
  double noise_std = 0.0;     // rad, white Gaussian per reading
  double resolution = 0.0;    // rad per count; 0 = not quantised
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
