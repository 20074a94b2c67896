#include "reemvs/control/limit_guard.hpp"

#include <algorithm>
#include <stdexcept>

#include "reemvs/control/linalg.hpp"
#include "reemvs/control/velocity_scaling.hpp"

namespace reemvs {

VelocityBox limitVelocityBox(const VecX& q, const VecX& qmin, const VecX& qmax, double vmax,
                             const LimitGuardParams& p) {
  return limitVelocityBox(q, qmin, qmax, vmax, p, VecX::Constant(q.size(), p.margin));
}

VelocityBox limitVelocityBox(const VecX& q, const VecX& qmin, const VecX& qmax, double vmax,
                             const LimitGuardParams& p, const VecX& margins) {
  const auto n = q.size();
  if (qmin.size() != n || qmax.size() != n || margins.size() != n)
    throw std::invalid_argument("limitVelocityBox: size mismatch");
  if (!(vmax > 0) || !(p.gain > 0) || !(margins.array() >= 0).all())
    throw std::invalid_argument("limitVelocityBox: bad parameters");
  VelocityBox b{VecX(n), VecX(n)};
  for (Eigen::Index i = 0; i < n; ++i) {
    b.hi[i] = std::clamp(p.gain * (qmax[i] - margins[i] - q[i]), -vmax, vmax);
    b.lo[i] = std::clamp(-p.gain * (q[i] - qmin[i] - margins[i]), -vmax, vmax);
    if (b.lo[i] > b.hi[i]) b.lo[i] = b.hi[i] = 0.5 * (b.lo[i] + b.hi[i]);  // a range narrower than twice the margin
  }
  return b;
}

GuardedVelocity clipToBox(const VecX& qdot, const VelocityBox& box) {
  GuardedVelocity g;
  g.qdot = qdot.cwiseMax(box.lo).cwiseMin(box.hi);
  for (Eigen::Index i = 0; i < qdot.size(); ++i) g.saturated += g.qdot[i] != qdot[i] ? 1 : 0;
  return g;
}

namespace {
// How far qdot_i lies outside [lo_i, hi_i], relative to the box's width (0 inside).
double excess(double v, double lo, double hi) {
  const double w = std::max(hi - lo, 1e-12);
  if (v > hi) return (v - hi) / w;
  if (v < lo) return (lo - v) / w;
  return 0.0;
}
}  // namespace

GuardedVelocity saturateInNullSpace(const MatX& J, const VecX& qdot, const VelocityBox& box) {
  const auto n = qdot.size();
  if (J.cols() != n || box.lo.size() != n || box.hi.size() != n)
    throw std::invalid_argument("saturateInNullSpace: size mismatch");
  const VecX task = J * qdot;  // the task velocity the unguarded command gives
  std::vector<bool> fixed(static_cast<size_t>(n), false);
  VecX out = qdot;
  GuardedVelocity g;
  for (Eigen::Index round = 0; round < n; ++round) {
    Eigen::Index worst = -1;
    double worst_excess = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double x = fixed[static_cast<size_t>(i)] ? 0.0 : excess(out[i], box.lo[i], box.hi[i]);
      if (x > worst_excess) {
        worst_excess = x;
        worst = i;
      }
    }
    if (worst < 0) break;
    fixed[static_cast<size_t>(worst)] = true;
    out[worst] = std::clamp(out[worst], box.lo[worst], box.hi[worst]);
    ++g.saturated;
    // Re-solve the task over the free joints, the saturated ones at their edge.
    std::vector<Eigen::Index> free;
    for (Eigen::Index i = 0; i < n; ++i)
      if (!fixed[static_cast<size_t>(i)]) free.push_back(i);
    if (free.empty()) break;
    VecX rhs = task;
    for (Eigen::Index i = 0; i < n; ++i)
      if (fixed[static_cast<size_t>(i)]) rhs -= J.col(i) * out[i];
    MatX Jf(J.rows(), static_cast<Eigen::Index>(free.size()));
    for (size_t k = 0; k < free.size(); ++k) Jf.col(static_cast<Eigen::Index>(k)) = J.col(free[k]);
    // The free joints keep their own null-space part (the avoidance term) and take up the rest.
    VecX own(static_cast<Eigen::Index>(free.size()));
    for (size_t k = 0; k < free.size(); ++k) own[static_cast<Eigen::Index>(k)] = out[free[k]];
    const MatX Jfp = pseudoInverse(Jf);
    const VecX solved = own + Jfp * (rhs - Jf * own);
    for (size_t k = 0; k < free.size(); ++k) out[free[k]] = solved[static_cast<Eigen::Index>(k)];
  }
  // What the last re-solve left outside (all joints saturated, or rounding): clipped.
  g.qdot = out.cwiseMax(box.lo).cwiseMin(box.hi);
  return g;
}

GuardedScaled guardThenScale(const MatX& J, const VecX& qdot, const VelocityBox& positions, double vmax) {
  if (!(vmax > 0)) throw std::invalid_argument("guardThenScale: vmax must be > 0");
  GuardedScaled out;
  const GuardedVelocity g = saturateInNullSpace(J, qdot, positions);
  const ScaledVelocity s = scaleToBounds(g.qdot, VecX::Constant(qdot.size(), vmax));
  const VelocityBox bounded{positions.lo.cwiseMax(-vmax).cwiseMin(vmax), positions.hi.cwiseMax(-vmax).cwiseMin(vmax)};
  out.qdot = clipToBox(s.qdot, bounded).qdot;
  out.saturated = g.saturated;
  out.scale = s.factor;
  out.finite = s.finite && out.qdot.allFinite();
  if (!out.finite) out.qdot.setZero();
  return out;
}

}  // namespace reemvs
