#include "reemvs/sim/robot.hpp"

#include <stdexcept>

#include "reemvs/core/errors.hpp"
#include "reemvs/sim/mujoco.hpp"

namespace reemvs {

Robot::Robot(const mjModel& m) {
  for (auto sv : kReemJointNames) {
    const std::string name(sv);
    JointInfo j;
    j.name = name;
    j.group = jointGroup(name);
    j.joint_id = requireId(m, mjOBJ_JOINT, name);
    if (m.jnt_type[j.joint_id] != mjJNT_HINGE) throw ModelError("joint '" + name + "' is not a hinge");
    j.qpos_adr = m.jnt_qposadr[j.joint_id];
    j.dof_adr = m.jnt_dofadr[j.joint_id];
    j.lower = m.jnt_range[2 * j.joint_id];
    j.upper = m.jnt_range[2 * j.joint_id + 1];
    if (!m.jnt_limited[j.joint_id] || !(j.lower < j.upper))
      throw ModelError("joint '" + name + "' has no valid range");
    j.actuator_id = requireId(m, mjOBJ_ACTUATOR, name);
    if (m.actuator_trnid[2 * j.actuator_id] != j.joint_id)
      throw ModelError("actuator '" + name + "' does not drive joint '" + name + "'");
    j.effort = m.actuator_forcerange[2 * j.actuator_id + 1];
    j.kv = -m.actuator_biasprm[mjNBIAS * j.actuator_id + 2];
    if (!(j.kv > 0.0)) throw ModelError("actuator '" + name + "' is not a velocity actuator (kv > 0)");
    const int nid = requireId(m, mjOBJ_NUMERIC, "velocity_limit/" + name);
    if (m.numeric_size[nid] < 1) throw ModelError("numeric velocity_limit/" + name + " is empty");
    j.velocity_limit = m.numeric_data[m.numeric_adr[nid]];
    joints_.push_back(j);
  }
}

VecX Robot::lower() const {
  VecX v(size());
  for (int i = 0; i < size(); ++i) v[i] = joint(i).lower;
  return v;
}
VecX Robot::upper() const {
  VecX v(size());
  for (int i = 0; i < size(); ++i) v[i] = joint(i).upper;
  return v;
}
VecX Robot::velocityLimits() const {
  VecX v(size());
  for (int i = 0; i < size(); ++i) v[i] = joint(i).velocity_limit;
  return v;
}

VecX Robot::jointPositions(const mjData& d) const {
  VecX q(size());
  jointPositions(d, q);
  return q;
}
void Robot::jointPositions(const mjData& d, VecX& out) const {
  out.resize(size());
  for (int i = 0; i < size(); ++i) out[i] = d.qpos[joint(i).qpos_adr];
}
VecX Robot::jointVelocities(const mjData& d) const {
  VecX v(size());
  for (int i = 0; i < size(); ++i) v[i] = d.qvel[joint(i).dof_adr];
  return v;
}
void Robot::setJointPositions(mjData& d, const VecX& q) const {
  if (q.size() != size())
    throw std::invalid_argument("joint vector: expected " + std::to_string(size()) + ", got " +
                                std::to_string(q.size()));
  for (int i = 0; i < size(); ++i) d.qpos[joint(i).qpos_adr] = q[i];
}

}  // namespace reemvs
