#pragma once
// REEM's joints by name, and joint subsets (name <-> index).
#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace reemvs {

// The 18 joints of the upper-body model, in model (qpos) order.
inline constexpr std::array<std::string_view, 18> kReemJointNames = {
    "torso_1",     "torso_2",     "head_1",      "head_2",      "arm_right_1", "arm_right_2",
    "arm_right_3", "arm_right_4", "arm_right_5", "arm_right_6", "arm_right_7", "arm_left_1",
    "arm_left_2",  "arm_left_3",  "arm_left_4",  "arm_left_5",  "arm_left_6",  "arm_left_7"};

// Motor-loop gain groups.
enum class JointGroup { Torso, Head, Arm };

// The group of a REEM joint name; throws std::invalid_argument for an unknown name.
JointGroup jointGroup(std::string_view name);

// Index of a REEM joint in kReemJointNames, or -1.
int reemJointIndex(std::string_view name);

// An ordered subset of the robot's joints, e.g. q_h = torso + right arm.
// Holds indices into the full joint vector (kReemJointNames order).
class JointSet {
 public:
  JointSet() = default;
  // Throws std::invalid_argument naming the first unknown joint.
  explicit JointSet(const std::vector<std::string>& names);
  static JointSet torsoAndRightArm();
  static JointSet rightArm();
  static JointSet torso();
  static JointSet neck();

  int size() const { return static_cast<int>(indices_.size()); }
  bool empty() const { return indices_.empty(); }
  const std::vector<int>& indices() const { return indices_; }
  const std::vector<std::string>& names() const { return names_; }
  int operator[](int k) const { return indices_[static_cast<size_t>(k)]; }
  // Position of full-vector index `joint` in this set, or -1.
  int find(int joint) const;
  bool contains(int joint) const { return find(joint) >= 0; }

 private:
  std::vector<std::string> names_;
  std::vector<int> indices_;
};

}  // namespace reemvs
