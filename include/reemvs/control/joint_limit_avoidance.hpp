#pragma once
// Joint-limit avoidance as the secondary task g of eq. 2 / eq. 5, after Marey
// and Chaumette, IROS 2010 (paper ref. [14], Fig. 1).  For joint i with range
// [qmin, qmax], dq = qmax - qmin:
//   safe zone        q in [l0min, l0max],  l0min = qmin + rho dq,  l0max = qmax - rho dq
//   transition zone  between l0 and l1,    l1min = l0min - rho rho1 dq,  l1max = l0max + rho rho1 dq
//   critical zone    beyond l1 (closer to the limit)
// With g_i = -e_i near qmin and +e_i near qmax (pointing at the limit), the
// avoidance term for joint i is
//   qdot2_i = -lambda_l(q_i) (1 + lambda_tune) b_i P g_i,   b_i = |qdot1_i| / |(P g_i)_i|
// with lambda_l the sigmoid 1/(1 + exp(-12 (q - l0)/(l1 - l0) + 6)) in the
// transition zone and 1 in the critical zone.  The adaptive gain b_i makes
// joint i move away from its limit at lambda_tune |qdot1_i| whatever the
// primary task does (ref. [14], eq. 17), so the limit is never reached.
//
// ViSP 3.5.0's vpServo::secondaryTaskJointLimitAvoidance skips joint i
// whenever b_i >= 1, i.e. exactly when the primary task drives it hardest,
// even in the critical zone (shared/reference/reem13_parameters.md).  This
// implementation applies the term for every b_i; tests/control keeps a case
// that the skipping behaviour fails.
#include "reemvs/core/pose.hpp"

namespace reemvs {

struct JlaParams {
  double rho = 0.1;          // share of the range at each end where avoidance starts (ViSP default)
  double rho1 = 0.3;         // share of rho over which the sigmoid ramps up (ViSP default)
  double lambda_tune = 0.7;  // away-from-limit speed as a share of |qdot1_i| (ViSP default)
};

struct JlaZones {
  double l0min, l0max, l1min, l1max;
};
JlaZones jlaZones(double qmin, double qmax, const JlaParams& p);

// Activation of joint i: 0 in the safe zone, the sigmoid lambda_l in the
// transition zone, 1 in the critical zone.
double jlaActivation(double q, double qmin, double qmax, const JlaParams& p);

struct JlaResult {
  VecX qdot2;       // the secondary-task velocity P g summed over the active joints
  VecX activation;  // lambda_l per joint (0 .. 1)
  int blocked = 0;  // active joints that P leaves no freedom to move ((P g_i)_i ~ 0)
};

// q, qdot1 (the primary task's velocity), qmin, qmax: size n; P: n x n.
JlaResult jointLimitAvoidance(const VecX& q, const VecX& qdot1, const VecX& qmin, const VecX& qmax,
                              const MatX& P, const JlaParams& params);

}  // namespace reemvs
