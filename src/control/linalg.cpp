#include "reemvs/control/linalg.hpp"

#include <Eigen/SVD>
#include <cmath>

namespace reemvs {

MatX pseudoInverse(const MatX& A, double tol) {
  if (A.size() == 0) return MatX::Zero(A.cols(), A.rows());
  Eigen::JacobiSVD<MatX> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const VecX& s = svd.singularValues();
  const double cut = tol * (s.size() > 0 ? s[0] : 0.0);
  VecX sinv = VecX::Zero(s.size());
  for (int i = 0; i < s.size(); ++i)
    if (s[i] > cut && s[i] > 0.0) sinv[i] = 1.0 / s[i];
  return svd.matrixV() * sinv.asDiagonal() * svd.matrixU().transpose();
}

VecX dampedLeastSquaresStep(const MatX& J, const VecX& e, double damping) {
  const MatX JJt = J * J.transpose() + damping * damping * MatX::Identity(J.rows(), J.rows());
  return J.transpose() * JJt.ldlt().solve(e);
}

}  // namespace reemvs
