#pragma once
// Joint-limit guard: what keeps every joint of every task strictly inside its
// limits, whatever the task asks (beyond the paper, whose only
// treatment of limits is the hand task's avoidance, eq. 4-5, and which lets
// the gaze task drive the neck into its stops).
//
// Each joint gets a velocity box [lo, hi]: the velocity bound, narrowed near
// a limit so that the velocity toward it is at most gain x the distance to
// (limit - margin), and negative beyond that point:
//   hi = min(vmax, gain (qmax - margin - q)),
//   lo = max(-vmax, -gain (q - qmin - margin)).
// Inside the margin the box excludes 0: the joint is servoed back to
// limit - margin at the same gain, so that nothing (a task's command, the
// sag of a motor loop holding a link against gravity) keeps it there.  A
// joint approaches limit - margin as a first-order lag of time constant
// 1/gain and passes it by at most the motor loop's tracking error.
//
// Under an encoder bias b the limits are known in encoder coordinates only:
// the guard works on the readings, so the true joint stops at
// limit - margin - b; it stays strictly inside its limits as long as |b| is
// below the margin (less the motor loop's overshoot).  A scenario that states
// its calibration tolerance (encoders.bias_bound_rad) gets a margin of at
// least that bound plus the overshoot on every joint (RobustParams::guardMargin).
//
// For a redundant task (the hand, 9 joints for 6 constraints) a joint that
// would leave its box is saturated at the box's edge and the task velocity it
// no longer provides is redistributed over the others (saturation in the
// null space, after Flacco, De Luca, Khatib, "Control of redundant robots
// under hard joint constraints: saturation in the null space", T-RO 2015,
// in its simplest form: one joint at a time, most violating first).  For the
// 2-DOF neck, which has no redundancy, the command is clipped to the box: the
// gaze error then stays where the limit stops it.
#include "reemvs/core/pose.hpp"

namespace reemvs {

struct LimitGuardParams {
  bool enabled = true;
  double margin = 0.06;  // rad: above the largest encoder bias expected (the robustness campaign's: 0.05 rad)
  double gain = 4.0;     // 1/s: the velocity toward a limit is at most gain x the distance left
};

struct VelocityBox {
  VecX lo, hi;  // rad/s, per joint; lo <= hi (0 outside [lo, hi] inside the margin)
};

// The box of each joint at positions q (rad; the encoder readings) with limits
// [qmin, qmax] and velocity bound vmax (rad/s, > 0).
VelocityBox limitVelocityBox(const VecX& q, const VecX& qmin, const VecX& qmax, double vmax,
                             const LimitGuardParams& params);
// The same with a margin per joint (rad, >= 0), params.margin unused.
VelocityBox limitVelocityBox(const VecX& q, const VecX& qmin, const VecX& qmax, double vmax,
                             const LimitGuardParams& params, const VecX& margins);

struct GuardedVelocity {
  VecX qdot;
  int saturated = 0;  // joints held at their box's edge
};

// Non-redundant tasks: qdot clipped to the box, joint by joint.
GuardedVelocity clipToBox(const VecX& qdot, const VelocityBox& box);

// Redundant tasks: qdot (inside the velocity bounds, possibly outside the box)
// with the task Jacobian J (m x n).  Joints outside the box are saturated one
// at a time, most violating first, the task velocity J qdot re-solved over
// the remaining joints (least squares, each keeping its own null-space part),
// until every joint is inside its box or all are saturated; what the last
// re-solve leaves outside is clipped.  Always inside the box.
GuardedVelocity saturateInNullSpace(const MatX& J, const VecX& qdot, const VelocityBox& box);

// A redundant task's command guarded before it is scaled (paper, Sec. IV's
// velocity scaling): qdot, not yet scaled, saturated in the null space on
// `positions` (the box limitVelocityBox gives with vmax infinite: the
// limits' part alone), then scaled to vmax (scaleToBounds), then clipped to
// the box bounded at vmax (a joint inside its margin keeps the speed back out
// that the scaling may have cut).  Scaled first, a joint pressed toward its
// limit would set the factor of every joint, although the guard then holds it
// still.  finite false (qdot zero): a non-finite value appeared.
struct GuardedScaled {
  VecX qdot;
  int saturated = 0;
  double scale = 1.0;  // the velocity-scaling factor of the guarded command
  bool finite = true;
};
GuardedScaled guardThenScale(const MatX& J, const VecX& qdot, const VelocityBox& positions, double vmax);

}  // namespace reemvs
