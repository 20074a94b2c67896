#include "reemvs/control/gain.hpp"

#include <cmath>

namespace reemvs {

double gainValue(const GainParams& g, const VecX& e) {
  if (!g.adaptive) return g.lambda;
  const double d = g.lambda_zero - g.lambda_inf;
  if (std::abs(d) < 1e-12) return g.lambda_inf;
  const double x = e.size() ? e.cwiseAbs().maxCoeff() : 0.0;
  return d * std::exp(-g.slope_zero * x / d) + g.lambda_inf;
}

}  // namespace reemvs
