// The hand-view secondary task (control/hand_view.hpp): its gradient against
// finite differences of the incidence, and its descent in the hand task's
// null space turning the best face toward the camera with the hand held still.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "reemvs/control/hand_task.hpp"
#include "reemvs/control/hand_view.hpp"
#include "reemvs/core/rng.hpp"
#include "reemvs/core/source_dir.hpp"
#include "reemvs/scenario/scenario.hpp"

using namespace reemvs;

namespace {
ModelPtr sceneModel() {
  static ModelPtr m = loadModel(std::string(kSourceDir) + "/models/scene_pregrasp.xml");
  return m;
}

// The incidence of the face at wMx seen from the model's camera at q.
double incidence(KinematicModel& km, const VecX& q, const Pose& wMx) {
  km.update(MeasuredJoints::fromReadings(q, 0.0));
  const Pose cMx = km.cameraPose().inverse() * wMx;
  return std::acos(std::clamp(cMx.linear().col(2).dot(-cMx.translation().normalized()), -1.0, 1.0));
}

// A face on the hand turned so that the camera sees it at about `deg` from its
// normal at q: the plate's frame turned about its x axis.
Pose turnedFace(double deg) { return makePose(Eigen::AngleAxisd(deg * M_PI / 180, Vec3::UnitX()).toRotationMatrix(), Vec3::Zero()); }

constexpr double kFdStep = 1e-6;
// Finite differences of acos near its argument's rounding: 1e-5 of a gradient of order 1.
constexpr double kFdTol = 1e-5;
}  // namespace

TEST(HandView, GradientIsTheIncidencesAlongTheCamerasMotionWithTheHandHeld) {
  const Scenario s;
  KinematicModel km(sceneModel());
  const JointSet joints = JointSet::torsoAndRightArm();
  Rng rng(29, 0);
  for (int trial = 0; trial < 5; ++trial) {
    VecX q = s.initialQ();
    for (int j : joints.indices()) q[j] += 0.2 * (rng.uniform() - 0.5);
    km.update(MeasuredJoints::fromReadings(q, 0.0));
    const Pose wMm = km.handMarkerPose();
    const std::vector<Pose> faces = {turnedFace(45 + 5 * trial)};
    const Pose cMm = km.cameraPose().inverse() * wMm;
    const HandView v = handViewGradient(cMm, faces, km, joints, 0.0);
    ASSERT_EQ(v.face, 0);
    const Pose wMx = wMm * faces[0];
    EXPECT_NEAR(v.incidence_rad, incidence(km, q, wMx), 1e-12);
    km.update(MeasuredJoints::fromReadings(q, 0.0));
    for (int k = 0; k < joints.size(); ++k) {
      VecX qp = q, qm = q;
      qp[joints[k]] += kFdStep, qm[joints[k]] -= kFdStep;
      // The face held where it is (the hand in the task's null space): only the camera moves.
      const double fd = (incidence(km, qp, wMx) - incidence(km, qm, wMx)) / (2 * kFdStep);
      EXPECT_NEAR(v.gradient[k], v.incidence_rad * fd, kFdTol) << "trial " << trial << " joint " << k;
    }
  }
}

TEST(HandView, NothingBelowTheThresholdOrWithNoFaceTowardTheCamera) {
  const Scenario s;
  KinematicModel km(sceneModel());
  const JointSet joints = JointSet::torsoAndRightArm();
  km.update(MeasuredJoints::fromReadings(s.initialQ(), 0.0));
  const Pose cMm = km.cameraPose().inverse() * km.handMarkerPose();
  // The best of several faces is the one chosen.
  const HandView best = handViewGradient(cMm, {turnedFace(170), turnedFace(0)}, km, joints, 0.0);
  EXPECT_EQ(best.face, 1);
  const HandView below = handViewGradient(cMm, {Pose::Identity()}, km, joints, best.incidence_rad + 0.01);
  EXPECT_EQ(below.gradient.norm(), 0.0);
  // A face turned away (the plate's back to the camera): no gradient.
  const HandView away = handViewGradient(cMm, {turnedFace(180)}, km, joints, 0.0);
  EXPECT_GE(away.incidence_rad, M_PI / 2);
  EXPECT_EQ(away.gradient.norm(), 0.0);
}

// Each face counts against its own gate: a face seen more squarely than
// another, but with a gate narrower by more than the difference, is ranked
// after it; and the face chosen is descended until it is as far inside its
// own gate as the widest gate's face would be inside the threshold.
TEST(HandView, EachFaceIsRankedAndDescendedAgainstItsOwnGate) {
  const Scenario s;
  KinematicModel km(sceneModel());
  const JointSet joints = JointSet::torsoAndRightArm();
  km.update(MeasuredJoints::fromReadings(s.initialQ(), 0.0));
  const Pose cMm = km.cameraPose().inverse() * km.handMarkerPose();
  const Pose square = turnedFace(20), grazing = turnedFace(40);
  const double th_square = handViewGradient(cMm, {square}, km, joints, 0.0).incidence_rad;
  const double th_grazing = handViewGradient(cMm, {grazing}, km, joints, 0.0).incidence_rad;
  ASSERT_LT(th_square, th_grazing);
  ASSERT_LT(th_grazing, M_PI / 2);
  // The same gate for both (none given): the squarer face.
  EXPECT_EQ(handViewGradient(cMm, {square, grazing}, km, joints, 0.0).face, 0);
  // The squarer face's gate narrower by 5 deg more than it is squarer: the other.
  const double kGate = 70 * M_PI / 180, kBeyond = 5 * M_PI / 180;
  const std::vector<double> gates = {kGate - (th_grazing - th_square) - kBeyond, kGate};
  const HandView ranked = handViewGradient(cMm, {square, grazing}, km, joints, 0.0, gates);
  EXPECT_EQ(ranked.face, 1);
  EXPECT_DOUBLE_EQ(ranked.incidence_rad, th_grazing);
  // A face with a gate 10 deg narrower than the widest (here a face turned
  // away, never ranked first) is descended to 10 deg below the threshold: a
  // threshold 5 deg above its incidence gives no gradient alone, and one with
  // the gates.
  const double kNarrower = 10 * M_PI / 180, theta0 = th_square + 5 * M_PI / 180;
  EXPECT_EQ(handViewGradient(cMm, {square}, km, joints, theta0).gradient.norm(), 0.0);
  const HandView narrow =
      handViewGradient(cMm, {square, turnedFace(180)}, km, joints, theta0, {kGate - kNarrower, kGate});
  EXPECT_EQ(narrow.face, 0);
  const HandView alone = handViewGradient(cMm, {square}, km, joints, theta0 - kNarrower);
  EXPECT_GT(alone.gradient.norm(), 0.0);
  EXPECT_LT((narrow.gradient - alone.gradient).norm(), 1e-12);
}

TEST(HandView, DescentInTheNullSpaceTurnsTheFaceTowardTheCameraAndHoldsTheHand) {
  // The hand task at its goal (zero error) with a face seen at a grazing
  // angle: integrating the command with the view's descent lowers the face's
  // incidence while the hand stays put.
  const Scenario s;
  KinematicModel km(sceneModel());
  HandTaskParams hp = s.hand.params;
  hp.projector.type = ProjectorType::None;  // the view's descent alone in the null space
  VecX q = s.initialQ();
  km.update(MeasuredJoints::fromReadings(q, 0.0));
  const Pose wMmstar = km.handMarkerPose();
  const std::vector<Pose> faces = {turnedFace(60)};
  const double theta0 = 30 * M_PI / 180, gain = RobustParams{}.hand_view_gain;
  const double start = incidence(km, q, wMmstar * faces[0]);
  constexpr double kDt = 0.002;
  constexpr int kSteps = 2500;  // 5 s
  for (int i = 0; i < kSteps; ++i) {
    km.update(MeasuredJoints::fromReadings(q, 0.0));
    const Pose cMm = km.cameraPose().inverse() * km.handMarkerPose();
    const HandView v = handViewGradient(cMm, faces, km, hp.joints, theta0);
    const HandCommand hc = computeHandCommand(wMmstar.inverse() * km.handMarkerPose(), km, hp, gain * v.gradient);
    ASSERT_TRUE(hc.finite);
    for (int k = 0; k < hp.joints.size(); ++k) q[hp.joints[k]] += kDt * hc.qdot[k];
  }
  km.update(MeasuredJoints::fromReadings(q, 0.0));
  const double end = incidence(km, q, km.handMarkerPose() * faces[0]);
  std::printf("face incidence %.1f -> %.1f deg in 5 s; hand moved %.2f mm\n", start * 180 / M_PI, end * 180 / M_PI,
              1e3 * (km.handMarkerPose().translation() - wMmstar.translation()).norm());
  // Measured 72.6 -> 66.9 deg at the default gain: from one configuration the
  // null space moves the camera little about the hand (the projection keeps a
  // tenth of the gradient), so the turn is slow, and steady.
  constexpr double kAtLeastDeg = 3.0;
  EXPECT_LT(end, start - kAtLeastDeg * M_PI / 180);
  // The hand held: the PBVS task keeps it at the goal (its own correction, lambda, against the drift).
  constexpr double kHeldM = 0.002;
  EXPECT_LT((km.handMarkerPose().translation() - wMmstar.translation()).norm(), kHeldM);
}
