// The control laws through the nominal kinematic model, without physics or
// images: task Jacobians against finite differences, the kinematic-only closed
// loop (integrate qdot, perfect perception), and the gaze feed-forward modes.
#include <gtest/gtest.h>

#include <cmath>

#include "reemvs/control/gaze_task.hpp"
#include "reemvs/control/hand_task.hpp"
#include "reemvs/control/pbvs.hpp"
#include "reemvs/core/rng.hpp"
#include "reemvs/core/source_dir.hpp"
#include "reemvs/core/version.hpp"
#include "reemvs/scenario/scenario.hpp"
#include "reemvs/sim/kinematic_model.hpp"
#include "reemvs/sim/mujoco.hpp"

using namespace reemvs;

namespace {

// Central differences with step h have truncation error O(h^2) times the third
// derivative (order 1 here) plus rounding O(eps / h): at h = 1e-6 about 1e-8;
// the tolerance leaves two orders of margin.
constexpr double kFdStep = 1e-6;
constexpr double kFdTol = 1e-6;
// Issue: ||e|| decays as exp(-lambda t) within 5 % away from limits.
constexpr double kDecayTolerance = 0.05;
// Kinematic integration step (the physics rate).
constexpr double kDt = 0.001;

ModelPtr sceneModel() {
  static ModelPtr m = loadModel(std::string(kSourceDir) + "/models/scene_pregrasp.xml");
  return m;
}

// The default scenario's start, object and goal (what pregrasp.yaml uses).
struct PregraspSetup {
  Scenario s = parseScenario("name: kinematic\n", std::string(kSourceDir) + "/scenarios/kinematic.yaml");
  Pose wMmstar = s.objectPose() * s.goal();
};

Vec6 handError(KinematicModel& km, const VecX& q, const Pose& wMmstar) {
  km.update(MeasuredJoints::fromReadings(q, 0.0));
  return pbvsError(wMmstar.inverse() * km.handMarkerPose()).e;
}

}  // namespace

TEST(HandTask, TaskJacobianMatchesFiniteDifferencesOfTheError) {
  PregraspSetup st;
  KinematicModel km(sceneModel());
  const JointSet joints = JointSet::torsoAndRightArm();
  Rng rng(17, 0);
  for (int trial = 0; trial < 5; ++trial) {
    VecX q = st.s.initialQ();
    for (int j : joints.indices()) q[j] += 0.2 * (rng.uniform() - 0.5);
    km.update(MeasuredJoints::fromReadings(q, 0.0));
    const PbvsError err = pbvsError(st.wMmstar.inverse() * km.handMarkerPose());
    const MatX J = handTaskJacobian(err, km, joints);
    for (int k = 0; k < joints.size(); ++k) {
      VecX qp = q, qm = q;
      qp[joints[k]] += kFdStep;
      qm[joints[k]] -= kFdStep;
      const Vec6 fd = (handError(km, qp, st.wMmstar) - handError(km, qm, st.wMmstar)) / (2 * kFdStep);
      EXPECT_LT((J.col(k) - fd).norm(), kFdTol) << "joint " << kReemJointNames[joints[k]] << ", trial " << trial;
    }
  }
}

// Integrate qdot directly, perfect perception.  Velocity bounds are lifted so
// that scaling (which changes the decay on purpose) stays out of the way; the
// joints stay away from their limits on this path (checked).
TEST(HandTask, KinematicLoopDecaysAtLambda) {
  PregraspSetup st;
  KinematicModel km(sceneModel());
  HandTaskParams p;
  p.max_velocity = 100.0;
  p.projector.type = ProjectorType::None;
  VecX q = st.s.initialQ();
  const double e_start = handError(km, q, st.wMmstar).norm();
  double worst = 0;
  for (int k = 1; k <= 10000; ++k) {  // 10 s: ||e|| falls by exp(-2)
    km.update(MeasuredJoints::fromReadings(q, 0.0));
    const HandCommand c = computeHandCommand(st.wMmstar.inverse() * km.handMarkerPose(), km, p);
    ASSERT_TRUE(c.finite);
    for (int i = 0; i < p.joints.size(); ++i) q[p.joints[i]] += kDt * c.qdot[i];
    const double t = k * kDt;
    const double ratio = handError(km, q, st.wMmstar).norm() / (e_start * std::exp(-p.gain.lambda * t));
    worst = std::max(worst, std::abs(ratio - 1.0));
  }
  EXPECT_LT(worst, kDecayTolerance);
  for (int j : p.joints.indices()) {
    const JointInfo& J = km.robot().joint(j);
    EXPECT_GT(q[j], J.lower);
    EXPECT_LT(q[j], J.upper);
  }
}

// Driven toward the elbow limit: the goal of hand_only_joint_limit.yaml, the
// hand-marker pose at an arm configuration with the elbow at 2.069 rad, inside
// its avoidance zone (beyond 2.042 rad; limit 2.269).  The avoidance keeps
// every joint inside its range at every step and the projection operator
// leaves the decrease of ||e|| intact.
// (A goal with the elbow at 2.2 rad drives arm_right_7 past its limit at
// t = 13.8 s: by then ||e|| < e0, the operator is the classical one, and its
// one-dimensional null space leaves the avoidance no room.  The
// Marey-Chaumette gain guarantees the limits only where P leaves the joint
// free to move.)
TEST(HandTask, AvoidanceKeepsJointsInsideWhileTheErrorDecreases) {
  PregraspSetup st;
  KinematicModel km(sceneModel());
  HandTaskParams p;
  p.joints = JointSet::rightArm();
  VecX q_goal = st.s.initialQ();
  const double goal_arm[7] = {0.061, 0.892, -0.129, 2.069, -0.677, -0.323, 0.077};
  for (int i = 0; i < 7; ++i) q_goal[p.joints[i]] = goal_arm[i];
  km.update(MeasuredJoints::fromReadings(q_goal, 0.0));
  const Pose wMmstar = km.handMarkerPose();
  VecX q = st.s.initialQ();
  double previous = handError(km, q, wMmstar).norm();
  const double start = previous;
  bool avoided = false;
  for (int k = 0; k < 30000; ++k) {
    km.update(MeasuredJoints::fromReadings(q, 0.0));
    const HandCommand c = computeHandCommand(wMmstar.inverse() * km.handMarkerPose(), km, p);
    ASSERT_TRUE(c.finite);
    avoided |= c.jla_activation.maxCoeff() > 0;
    for (int i = 0; i < p.joints.size(); ++i) q[p.joints[i]] += kDt * c.qdot[i];
    for (int j : p.joints.indices()) {
      const JointInfo& J = km.robot().joint(j);
      ASSERT_GT(q[j], J.lower) << kReemJointNames[j] << " at step " << k;
      ASSERT_LT(q[j], J.upper) << kReemJointNames[j] << " at step " << k;
    }
    const double now = handError(km, q, wMmstar).norm();
    // One integration step of exponential decay, with the step's O(dt^2) slack.
    ASSERT_LE(now, previous * (1.0 + 1e-6)) << "||e|| rose at step " << k;
    previous = now;
  }
  EXPECT_TRUE(avoided);
  EXPECT_LT(previous, 0.1 * start);
}

// Gaze law (eq. 9): with the feed-forward terms the commanded neck motion
// cancels what the torso and arm motion does to the feature, so the feature
// follows e' = -lambda e; each mode compensates exactly its terms of eq. 8.
class GazeFeedForward : public ::testing::TestWithParam<FeedForward> {};

TEST_P(GazeFeedForward, FeatureRateIsWhatTheModeCompensates) {
  PregraspSetup st;
  KinematicModel km(sceneModel());
  GazeTaskParams gp;
  gp.feed_forward = GetParam();
  gp.max_velocity = 100.0;
  const JointSet hand = JointSet::torsoAndRightArm();
  const Vec3 wPo = st.s.objectPose().translation();
  Rng rng(23, 0);
  VecX q = st.s.initialQ();
  VecX qdot_h(hand.size());
  for (int i = 0; i < hand.size(); ++i) qdot_h[i] = 0.2 * (rng.uniform() - 0.5);
  km.update(MeasuredJoints::fromReadings(q, 0.0));
  const Pose cMw = km.cameraPose().inverse();
  const GazeCommand g = computeGazeCommand(cMw * km.handMarkerPose().translation(), cMw * wPo, km, hand, qdot_h, gp);
  ASSERT_TRUE(g.finite);
  // The terms of eq. 8 by central differences: the feature's rate from the
  // camera moving with the neck (J_n qdot_n) or the torso (J_t qdot_t), the
  // hand marker held where it is; and from the hand moving with all the hand
  // task's joints, the camera held (J_h qdot_h).
  auto feature = [&](const VecX& q_camera, const VecX& q_hand) {
    km.update(MeasuredJoints::fromReadings(q_hand, 0.0));
    const Vec3 wPm = km.handMarkerPose().translation();
    km.update(MeasuredJoints::fromReadings(q_camera, 0.0));
    const Pose cMw2 = km.cameraPose().inverse();
    const Vec3 mid = 0.5 * (cMw2 * wPm + cMw2 * wPo);
    return Vec2(mid.x() / mid.z(), mid.y() / mid.z());
  };
  VecX v_neck = VecX::Zero(q.size()), v_torso = VecX::Zero(q.size()), v_hand = VecX::Zero(q.size());
  for (int i = 0; i < gp.joints.size(); ++i) v_neck[gp.joints[i]] = g.qdot[i];
  for (int i = 0; i < hand.size(); ++i) {
    v_hand[hand[i]] = qdot_h[i];
    if (jointGroup(kReemJointNames[hand[i]]) == JointGroup::Torso) v_torso[hand[i]] = qdot_h[i];
  }
  const double h = kFdStep;
  const Vec2 neck = (feature(q + h * v_neck, q) - feature(q - h * v_neck, q)) / (2 * h);
  const Vec2 torso = (feature(q + h * v_torso, q) - feature(q - h * v_torso, q)) / (2 * h);
  const Vec2 arm = (feature(q, q + h * v_hand) - feature(q, q - h * v_hand)) / (2 * h);
  const Vec2 desired = -gp.lambda * g.e;
  // Eq. 9: J_n qdot_n = -lambda e - (the terms the mode compensates).
  Vec2 expected_neck = desired;
  if (gp.feed_forward != FeedForward::None) expected_neck -= torso;
  if (gp.feed_forward == FeedForward::TorsoArm) expected_neck -= arm;
  EXPECT_LT((neck - expected_neck).norm(), kFdTol * (1.0 + desired.norm()));
  if (gp.feed_forward == FeedForward::TorsoArm) {
    // The whole motion then makes the feature decay at lambda.
    const VecX v_all = v_neck + v_hand;
    const Vec2 all = (feature(q + h * v_all, q + h * v_all) - feature(q - h * v_all, q - h * v_all)) / (2 * h);
    EXPECT_LT((all - desired).norm(), kFdTol * (1.0 + desired.norm()));
  }
}

INSTANTIATE_TEST_SUITE_P(AllModes, GazeFeedForward,
                         ::testing::Values(FeedForward::None, FeedForward::Torso, FeedForward::TorsoArm),
                         [](const auto& info) {
                           return info.param == FeedForward::None    ? std::string("None")
                                  : info.param == FeedForward::Torso ? std::string("Torso")
                                                                     : std::string("TorsoArm");
                         });
