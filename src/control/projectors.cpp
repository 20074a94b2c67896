#include "reemvs/control/projectors.hpp"

#include <cmath>
#include <stdexcept>

namespace reemvs {

double switchingSigmoid(double norm_e, double e0, double e1) {
  if (norm_e > e1) return 1.0;
  if (norm_e < e0) return 0.0;
  return 1.0 / (1.0 + std::exp(-12.0 * (norm_e - e0) / (e1 - e0) + 6.0));
}

MatX classicalProjector(const MatX& J, const MatX& Jpinv) {
  return MatX::Identity(J.cols(), J.cols()) - Jpinv * J;
}

MatX largeProjector(const VecX& e, const MatX& J) {
  const VecX Jte = J.transpose() * e;  // n
  const double pp = Jte.squaredNorm(); // e^T J J^T e
  if (!(pp > 0.0) || !std::isfinite(pp)) throw std::domain_error("largeProjector: e^T J J^T e must be > 0");
  return MatX::Identity(J.cols(), J.cols()) - (Jte * Jte.transpose()) / pp;
}

Projector computeProjector(const VecX& e, const MatX& J, const MatX& Jpinv, const ProjectorParams& p) {
  Projector out;
  const auto n = J.cols();
  switch (p.type) {
    case ProjectorType::None:
      out.P = MatX::Zero(n, n);
      return out;
    case ProjectorType::Classical:
      out.P = classicalProjector(J, Jpinv);
      return out;
    case ProjectorType::Large: {
      const MatX Pe = classicalProjector(J, Jpinv);
      double blend = switchingSigmoid(e.norm(), p.e0, p.e1);
      // Degenerate direction (J^T e ~ 0 relative to the scale of e and J): P_||e|| undefined.
      const double pp = (J.transpose() * e).squaredNorm();
      const double scale = e.squaredNorm() * std::max(J.squaredNorm(), 1e-300);
      if (!(pp > 1e-24 * scale)) blend = 0.0;
      out.blend = blend;
      out.P = blend > 0.0 ? MatX(blend * largeProjector(e, J) + (1.0 - blend) * Pe) : Pe;
      return out;
    }
  }
  throw std::invalid_argument("computeProjector: unknown projector type");
}

}  // namespace reemvs
