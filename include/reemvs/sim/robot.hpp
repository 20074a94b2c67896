#pragma once
// What the model says about each REEM joint: addresses, limits, velocity
// limit, effort, actuator.  Built once from a compiled model; constant.
#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include "reemvs/core/joints.hpp"
#include "reemvs/core/pose.hpp"

namespace reemvs {

struct JointInfo {
  std::string name;
  JointGroup group;
  int joint_id = -1;
  int qpos_adr = -1;
  int dof_adr = -1;
  int actuator_id = -1;
  double lower = 0.0;           // rad
  double upper = 0.0;           // rad
  double velocity_limit = 0.0;  // rad/s, URDF <limit velocity>
  double effort = 0.0;          // N m, the actuator's forcerange
  double kv = 0.0;              // N m s/rad, the velocity actuator's gain
};

class Robot {
 public:
  // Throws ModelError if a REEM joint, its actuator or its velocity limit is missing.
  explicit Robot(const mjModel& m);

  int size() const { return static_cast<int>(joints_.size()); }
  const JointInfo& joint(int i) const { return joints_[static_cast<size_t>(i)]; }
  const std::vector<JointInfo>& joints() const { return joints_; }
  VecX lower() const;
  VecX upper() const;
  VecX velocityLimits() const;

  // Read the robot's joint positions / velocities from an mjData.
  VecX jointPositions(const mjData& d) const;
  void jointPositions(const mjData& d, VecX& out) const;  // into out (resized once)
  VecX jointVelocities(const mjData& d) const;
  // Write joint positions into an mjData (does not run kinematics).
  void setJointPositions(mjData& d, const VecX& q) const;

 private:
  std::vector<JointInfo> joints_;
};

}  // namespace reemvs
