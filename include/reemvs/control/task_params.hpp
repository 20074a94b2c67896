#pragma once
// The parameters of the built-in controller's two tasks (paper, Sec. III),
// as plain values: what a scenario's hand and gaze sections set, and what
// ControlParams (control/controller.hpp) hands every controller.  No
// kinematics here: the laws are hand_task.hpp and gaze_task.hpp.
#include "reemvs/control/gain.hpp"
#include "reemvs/control/joint_limit_avoidance.hpp"
#include "reemvs/control/projectors.hpp"
#include "reemvs/core/enum_names.hpp"
#include "reemvs/core/joints.hpp"
#include "reemvs/core/pose.hpp"

namespace reemvs {

struct HandTaskParams {
  JointSet joints = JointSet::torsoAndRightArm();
  GainParams gain{};                 // 2013: gain_torso_arm = 0.2
  ProjectorParams projector{};       // 2013: joint_limit_avoidance_algorithm = 2 (large)
  JlaParams jla{};
  double max_velocity = 0.2;         // rad/s, 2013 max_joint_velocity
};

enum class FeedForward {
  None,      // no compensation (paper Fig. 9c)
  Torso,     // 2013 torso_compensation_to_gaze
  TorsoArm,  // 2013 torso_compensation_to_gaze + torso_arm_compensation_to_gaze
};
inline constexpr EnumName<FeedForward> kFeedForwardNames[] = {
    {FeedForward::None, "none"}, {FeedForward::Torso, "torso"}, {FeedForward::TorsoArm, "torso_arm"}};
constexpr const auto& enumNames(FeedForward) { return kFeedForwardNames; }

struct GazeTaskParams {
  JointSet joints = JointSet::neck();
  double lambda = 0.5;                   // 1/s, 2013 gain_head
  FeedForward feed_forward = FeedForward::TorsoArm;
  Vec2 desired = Vec2::Zero();           // x*, y* (normalised), the image centre by default
  double max_velocity = 0.2;             // rad/s, 2013 max_joint_velocity
};

// Where the hand task's error comes from: both markers seen (the servo), or
// the kinematic model and one look at the object (the open-loop baseline).
enum class HandErrorSource { Vision, Kinematic };
inline constexpr EnumName<HandErrorSource> kHandErrorSourceNames[] = {{HandErrorSource::Vision, "vision"},
                                                                      {HandErrorSource::Kinematic, "kinematic"}};
constexpr const auto& enumNames(HandErrorSource) { return kHandErrorSourceNames; }

struct HandConfig {
  bool enabled = true;
  HandTaskParams params{};
  HandErrorSource error_source = HandErrorSource::Vision;
};

struct GazeConfig {
  bool enabled = true;
  GazeTaskParams params{};
};

}  // namespace reemvs
