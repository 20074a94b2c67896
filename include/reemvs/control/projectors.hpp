#pragma once
// Projection operators of the redundancy framework (paper, Sec. II).
//
//   qdot = -lambda J^+ e + P g                                       (eq. 2)
//   classical:  P_e = I_n - J^+ J                                    (Sec. II, [13])
//   large:      P_||e|| = I_n - J^T e e^T J / (e^T J J^T e)           (eq. 3)
//   switched:   P_lambda = lbar(||e||) P_||e|| + (1 - lbar(||e||)) P_e (eq. 4)
// lbar is the sigmoid of ViSP's vpServo::computeProjectionOperators:
//   0 for ||e|| < e0, 1 for ||e|| > e1, 1/(1 + exp(-12 (||e||-e0)/(e1-e0) + 6)) between.
// P_||e|| is singular at e -> 0; it is never evaluated where lbar = 0, and a
// degenerate e^T J J^T e falls back to P_e, so no value is ever non-finite.
#include "reemvs/core/enum_names.hpp"
#include "reemvs/core/pose.hpp"

namespace reemvs {

enum class ProjectorType {
  None,       // no secondary task at all (the ablation baseline)
  Classical,  // P_e
  Large,      // P_lambda, eq. 4 (the paper's choice; 2013 joint_limit_avoidance_algorithm = 2)
};
inline constexpr EnumName<ProjectorType> kProjectorTypeNames[] = {
    {ProjectorType::None, "none"}, {ProjectorType::Classical, "classical"}, {ProjectorType::Large, "large"}};
constexpr const auto& enumNames(ProjectorType) { return kProjectorTypeNames; }

struct ProjectorParams {
  ProjectorType type = ProjectorType::Large;
  double e0 = 0.1;  // ||e|| below which only P_e acts (ViSP's hard-coded value)
  double e1 = 0.7;  // ||e|| above which only P_||e|| acts (ViSP's hard-coded value)
};

// The switching sigmoid lbar(||e||) of eq. 4.
double switchingSigmoid(double norm_e, double e0, double e1);

// P_e = I - J^+ J, with J^+ given.
MatX classicalProjector(const MatX& J, const MatX& Jpinv);

// P_||e|| of eq. 3.  Precondition: e^T J J^T e > 0 (throws std::domain_error otherwise).
MatX largeProjector(const VecX& e, const MatX& J);

struct Projector {
  MatX P;             // n x n; zero matrix for ProjectorType::None
  double blend = 0.0; // lbar(||e||) actually used (0 for Classical and None)
};

// The operator selected by params for task error e, Jacobian J and its pseudo-inverse.
Projector computeProjector(const VecX& e, const MatX& J, const MatX& Jpinv, const ProjectorParams& params);

}  // namespace reemvs
