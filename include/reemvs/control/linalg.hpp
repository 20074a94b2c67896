#pragma once
// Small linear-algebra helpers shared by the control laws.
#include "reemvs/core/pose.hpp"

namespace reemvs {

// Moore-Penrose pseudo-inverse by SVD; singular values below tol * sigma_max
// are treated as zero (ViSP's vpMatrix::pseudoInverse uses 1e-6 likewise).
MatX pseudoInverse(const MatX& A, double tol = 1e-6);

// The damped least-squares step toward e: J^T (J J^T + damping^2 I)^-1 e
// (Levenberg-Marquardt's, Nakamura and Hanafusa's); a Jacobian near a
// singularity gives a bounded step where its pseudo-inverse's would explode.
VecX dampedLeastSquaresStep(const MatX& J, const VecX& e, double damping);

}  // namespace reemvs
