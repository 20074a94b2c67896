#include "reemvs/control/velocity_scaling.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace reemvs {

ScaledVelocity scaleToBounds(const VecX& qdot, const VecX& bounds) {
  if (qdot.size() != bounds.size()) throw std::invalid_argument("scaleToBounds: size mismatch");
  ScaledVelocity out;
  if (!qdot.allFinite()) {
    out.qdot = VecX::Zero(qdot.size());
    out.factor = 0.0;
    out.finite = false;
    return out;
  }
  double f = 1.0;
  for (Eigen::Index i = 0; i < qdot.size(); ++i) {
    if (!(bounds[i] > 0.0)) throw std::invalid_argument("scaleToBounds: bounds must be > 0");
    const double a = std::abs(qdot[i]);
    if (a > bounds[i]) f = std::min(f, bounds[i] / a);
  }
  out.factor = f;
  out.qdot = qdot * f;
  return out;
}

}  // namespace reemvs
