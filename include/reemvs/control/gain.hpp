#pragma once
// Servo gain: constant, or adaptive in ViSP's vpAdaptiveGain form
//   lambda(x) = (lambda_0 - lambda_inf) exp(-lambda'_0 x / (lambda_0 - lambda_inf)) + lambda_inf
// with x the infinity norm of the task error: lambda_0 at x = 0, lambda_inf for
// large x, slope lambda'_0 at 0.
#include "reemvs/core/pose.hpp"

namespace reemvs {

struct GainParams {
  double lambda = 0.2;          // constant gain (1/s); the 2013 hand gain gain_torso_arm
  bool adaptive = false;
  double lambda_zero = 0.8;     // lambda_0 (1/s), adaptive only
  double lambda_inf = 0.2;      // lambda_inf (1/s), adaptive only
  double slope_zero = 4.0;      // lambda'_0, adaptive only
};

double gainValue(const GainParams& g, const VecX& e);

}  // namespace reemvs
