#pragma once
// One velocity loop per joint at the physics rate: a PI on the joint velocity
// with torque saturation at the joint's effort (REEM's URDF efforts).
//
//   tau = kv (r - w) + ki * integral(r - w_enc) dt,   |tau| <= effort
//
// The proportional part is MuJoCo's velocity actuator (gain kv in the MJCF),
// so that MuJoCo's implicit integrator treats the stiff damping term
// implicitly (a stable 1 kHz loop even for the light wrist links); the
// motor loop writes ctrl = r + I / kv.  The integral part uses the velocity
// the motor loop sees: the difference of successive encoder readings.  It
// stops integrating while the torque is saturated (anti-windup).  An optional
// first-order lag (time constant tau_lag) shapes the reference r.
#include <mujoco/mujoco.h>

#include "reemvs/core/pose.hpp"
#include "reemvs/sim/robot.hpp"

namespace reemvs {

struct MotorGains {
  double ki = 0.0;         // N m / rad: integral gain on the velocity error
  double lag_s = 0.0;      // s: first-order lag of the velocity reference (0 = none)
};

struct MotorLoopParams {
  // Defaults chosen for a critically damped-looking 1 kHz loop on the
  // model's armatures; MotorLoops.VelocityStepRiseTimeAndTorqueWithinEffort in
  // tests/sim/model_test.cpp measures the step response.
  MotorGains torso{3000.0, 0.0};
  MotorGains arm{400.0, 0.0};
  MotorGains head{40.0, 0.0};
};

class MotorLoops {
 public:
  MotorLoops(const Robot& robot, const MotorLoopParams& params);

  // Start holding the current state of d: the integrators take the torque
  // that holds the current pose still (gravity and passive forces), as on a
  // robot that was already standing in that pose before the run.
  void startHolding(const mjModel& m, mjData& d);

  // Write ctrl for one physics step: reference velocities (all joints, rad/s)
  // and the encoder positions of this step (rad).
  void update(const VecX& qdot_ref, const VecX& q_encoder, double dt, const mjModel& m, mjData& d);

  // Motor torques of the last step, as MuJoCo applied them (N m).
  VecX torques(const mjData& d) const;
  const VecX& reference() const { return r_; }

 private:
  const Robot& robot_;
  VecX ki_, lag_s_, integral_, r_, q_prev_;
  bool have_prev_ = false;
};

}  // namespace reemvs
