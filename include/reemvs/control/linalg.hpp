#pragma once
// Small linear-algebra helpers shared by the control laws.
#include "reemvs/core/pose.hpp"

namespace reemvs {

// Moore-Penrose pseudo-inverse by SVD; singular values below tol * sigma_max
// are treated as zero (ViSP's vpMatrix::pseudoInverse uses 1e-6 likewise).
MatX pseudoInverse(const MatX& A, double tol = 1e-6);

}  // namespace reemvs
