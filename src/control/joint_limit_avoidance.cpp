#include "reemvs/control/joint_limit_avoidance.hpp"

#include <cmath>
#include <stdexcept>

namespace reemvs {

JlaZones jlaZones(double qmin, double qmax, const JlaParams& p) {
  const double dq = qmax - qmin;
  JlaZones z;
  z.l0min = qmin + p.rho * dq;
  z.l0max = qmax - p.rho * dq;
  z.l1min = z.l0min - p.rho * p.rho1 * dq;
  z.l1max = z.l0max + p.rho * p.rho1 * dq;
  return z;
}

double jlaActivation(double q, double qmin, double qmax, const JlaParams& p) {
  const JlaZones z = jlaZones(qmin, qmax, p);
  auto ramp = [](double x) { return 1.0 / (1.0 + std::exp(-12.0 * x + 6.0)); };
  if (q >= z.l0min && q <= z.l0max) return 0.0;
  if (q < z.l1min || q > z.l1max) return 1.0;
  if (q > z.l0max) return ramp((q - z.l0max) / (z.l1max - z.l0max));
  return ramp((q - z.l0min) / (z.l1min - z.l0min));
}

JlaResult jointLimitAvoidance(const VecX& q, const VecX& qdot1, const VecX& qmin, const VecX& qmax,
                              const MatX& P, const JlaParams& params) {
  const auto n = q.size();
  if (qdot1.size() != n || qmin.size() != n || qmax.size() != n || P.rows() != n || P.cols() != n)
    throw std::invalid_argument("jointLimitAvoidance: expected sizes n = " + std::to_string(n));
  JlaResult r;
  r.qdot2 = VecX::Zero(n);
  r.activation = VecX::Zero(n);
  // Below this (P g_i)_i the projector leaves joint i no freedom: the gain b_i would blow up.
  constexpr double kMinProjectedComponent = 1e-9;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double a = jlaActivation(q[i], qmin[i], qmax[i], params);
    r.activation[i] = a;
    if (a <= 0.0) continue;
    const double mid = 0.5 * (qmin[i] + qmax[i]);
    const double g_sign = q[i] < mid ? -1.0 : 1.0;  // g_i points at the nearer limit
    const VecX Pg = P.col(i) * g_sign;
    const double Pg_ii = std::abs(Pg[i]);
    if (Pg_ii < kMinProjectedComponent) {
      ++r.blocked;
      continue;
    }
    const double b = std::abs(qdot1[i]) / Pg_ii;
    r.qdot2 -= a * (1.0 + params.lambda_tune) * b * Pg;
  }
  return r;
}

}  // namespace reemvs
