#include "reemvs/sim/motor_loop.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace reemvs {

MotorLoops::MotorLoops(const Robot& robot, const MotorLoopParams& p)
    : robot_(robot),
      ki_(robot.size()),
      lag_s_(robot.size()),
      integral_(VecX::Zero(robot.size())),
      r_(VecX::Zero(robot.size())),
      q_prev_(VecX::Zero(robot.size())) {
  for (int i = 0; i < robot.size(); ++i) {
    const MotorGains& g = robot.joint(i).group == JointGroup::Torso ? p.torso
                          : robot.joint(i).group == JointGroup::Head ? p.head
                                                                     : p.arm;
    ki_[i] = g.ki;
    lag_s_[i] = g.lag_s;
  }
}

void MotorLoops::startHolding(const mjModel& m, mjData& d) {
  // qfrc_bias: gravity (and Coriolis, zero at rest) at the current pose.
  mj_forward(&m, &d);
  for (int i = 0; i < robot_.size(); ++i) {
    const JointInfo& j = robot_.joint(i);
    integral_[i] = std::clamp(d.qfrc_bias[j.dof_adr], -j.effort, j.effort);
    r_[i] = 0.0;
    d.ctrl[j.actuator_id] = integral_[i] / j.kv;
  }
  have_prev_ = false;
}

void MotorLoops::update(const VecX& qdot_ref, const VecX& q_enc, double dt, const mjModel&, mjData& d) {
  if (qdot_ref.size() != robot_.size() || q_enc.size() != robot_.size())
    throw std::invalid_argument("MotorLoops::update: expected " + std::to_string(robot_.size()) + " joints");
  for (int i = 0; i < robot_.size(); ++i) {
    const JointInfo& j = robot_.joint(i);
    // Reference shaping (first-order lag).
    if (lag_s_[i] > 0.0) {
      r_[i] += (dt / (lag_s_[i] + dt)) * (qdot_ref[i] - r_[i]);
    } else {
      r_[i] = qdot_ref[i];
    }
    const double w_enc = have_prev_ ? (q_enc[i] - q_prev_[i]) / dt : 0.0;
    const double err = r_[i] - w_enc;
    // Torque the actuator would apply with the current integral (P part uses the true rate,
    // as MuJoCo's actuator does): saturated -> integrate only if that unwinds.
    const double tau = j.kv * (r_[i] - d.qvel[j.dof_adr]) + integral_[i];
    const bool saturated_up = tau >= j.effort && err > 0.0;
    const bool saturated_down = tau <= -j.effort && err < 0.0;
    if (!saturated_up && !saturated_down) {
      integral_[i] = std::clamp(integral_[i] + ki_[i] * err * dt, -j.effort, j.effort);
    }
    d.ctrl[j.actuator_id] = r_[i] + integral_[i] / j.kv;
    q_prev_[i] = q_enc[i];
  }
  have_prev_ = true;
}

VecX MotorLoops::torques(const mjData& d) const {
  VecX t(robot_.size());
  for (int i = 0; i < robot_.size(); ++i) t[i] = d.actuator_force[robot_.joint(i).actuator_id];
  return t;
}

}  // namespace reemvs
