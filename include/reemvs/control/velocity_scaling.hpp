#pragma once
// Joint velocity scaling (paper, Sec. IV): when any component exceeds its
// bound, the whole vector is scaled by one factor so that every bound holds;
// the direction is kept.  A non-finite input gives zero velocity.
#include "reemvs/core/pose.hpp"

namespace reemvs {

struct ScaledVelocity {
  VecX qdot;
  double factor = 1.0;   // applied scale, in (0, 1]; 0 for a non-finite input
  bool finite = true;    // false if the input had a non-finite component
};

// bounds: per-joint positive bounds (rad/s), same size as qdot.
ScaledVelocity scaleToBounds(const VecX& qdot, const VecX& bounds);

}  // namespace reemvs
