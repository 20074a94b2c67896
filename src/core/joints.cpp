#include "reemvs/core/joints.hpp"

#include <stdexcept>

namespace reemvs {

JointGroup jointGroup(std::string_view name) {
  if (reemJointIndex(name) < 0) throw std::invalid_argument("unknown joint '" + std::string(name) + "'");
  if (name.starts_with("torso")) return JointGroup::Torso;
  if (name.starts_with("head")) return JointGroup::Head;
  return JointGroup::Arm;
}

int reemJointIndex(std::string_view name) {
  for (size_t i = 0; i < kReemJointNames.size(); ++i)
    if (kReemJointNames[i] == name) return static_cast<int>(i);
  return -1;
}

JointSet::JointSet(const std::vector<std::string>& names) : names_(names) {
  for (const auto& n : names) {
    const int i = reemJointIndex(n);
    if (i < 0) throw std::invalid_argument("unknown joint '" + n + "'");
    for (int j : indices_)
      if (j == i) throw std::invalid_argument("joint '" + n + "' listed twice");
    indices_.push_back(i);
  }
}

JointSet JointSet::torsoAndRightArm() {
  return JointSet({"torso_1", "torso_2", "arm_right_1", "arm_right_2", "arm_right_3", "arm_right_4",
                   "arm_right_5", "arm_right_6", "arm_right_7"});
}
JointSet JointSet::rightArm() {
  return JointSet({"arm_right_1", "arm_right_2", "arm_right_3", "arm_right_4", "arm_right_5",
                   "arm_right_6", "arm_right_7"});
}
JointSet JointSet::torso() { return JointSet({"torso_1", "torso_2"}); }
JointSet JointSet::neck() { return JointSet({"head_1", "head_2"}); }

int JointSet::find(int joint) const {
  for (size_t k = 0; k < indices_.size(); ++k)
    if (indices_[k] == joint) return static_cast<int>(k);
  return -1;
}

}  // namespace reemvs
