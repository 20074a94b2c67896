// The REEM model against shared/reference/reem_facts.md, and the simulation core.
#include <gtest/gtest.h>

#include "reemvs/core/source_dir.hpp"
#include "reemvs/core/version.hpp"
#include "reemvs/perception/ideal_perception.hpp"
#include "reemvs/perception/marker_layout.hpp"
#include "reemvs/scenario/scenario.hpp"
#include "reemvs/sim/camera.hpp"
#include "reemvs/sim/kinematic_model.hpp"
#include "reemvs/sim/motor_loop.hpp"
#include "reemvs/sim/world.hpp"

using namespace reemvs;

namespace {
std::string scenePath() { return std::string(kSourceDir) + "/models/scene_pregrasp.xml"; }
std::string robotPath() { return std::string(kSourceDir) + "/models/reem_upper_body.xml"; }
// The facts table gives positions to 0.1 mm; the model is held to 1 mm.
constexpr double kFkTol = 1e-3;
}  // namespace

TEST(Model, BothFilesCompileAndStepWithoutWarnings) {
  for (const auto& p : {robotPath(), scenePath()}) {
    auto m = loadModel(p);  // a compiler warning throws
    World w(m);
    w.reset(VecX::Zero(18));
    for (int i = 0; i < 2000; ++i) ASSERT_FALSE(w.step().has_value()) << p;
    EXPECT_EQ(warningCount(w.data()), 0);
  }
}

TEST(Model, ForwardKinematicsAtZeroMatchesFactsTable) {
  auto m = loadModel(robotPath());
  World w(m);
  w.reset(VecX::Zero(18));
  struct F { const char* joint; Vec3 pos; Vec3 axis; };
  const F facts[] = {
      {"torso_1", {-0.1407, 0, 0.8725}, {0, 0, 1}},
      {"torso_2", {-0.1407, 0, 1.0710}, {0, 1, 0}},
      {"arm_right_1", {-0.1557, 0, 1.3440}, {0, -0.966, -0.259}},
      {"arm_right_2", {-0.1557, -0.2304, 1.2823}, {-1, 0, 0}},
      {"arm_right_3", {-0.1557, -0.2504, 1.1403}, {0, 0, -1}},
      {"arm_right_4", {-0.1357, -0.2504, 1.0523}, {0, -1, 0}},
      {"arm_right_5", {-0.1557, -0.2504, 0.9643}, {0, 0, -1}},
      {"arm_right_6", {-0.1557, -0.2504, 0.8143}, {-1, 0, 0}},
      {"arm_right_7", {-0.1557, -0.2504, 0.8143}, {0, 0, -1}},
      {"head_1", {-0.1647, 0, 1.4830}, {0, 0, 1}},
      {"head_2", {-0.1202, 0, 1.4830}, {0, 1, 0}},
      {"arm_left_2", {-0.1557, 0.2304, 1.2823}, {1, 0, 0}},
  };
  for (const auto& f : facts) {
    const int j = requireId(*m, mjOBJ_JOINT, f.joint);
    const Vec3 p(w.data().xanchor + 3 * j), a(w.data().xaxis + 3 * j);
    EXPECT_NEAR((p - f.pos).norm(), 0.0, kFkTol) << f.joint;
    EXPECT_NEAR((a - f.axis.normalized()).norm(), 0.0, 2e-3) << f.joint;  // axes given to 3 digits
  }
  const Pose tool = w.siteWorldPose(requireId(*m, mjOBJ_SITE, "arm_right_tool"));
  EXPECT_NEAR((tool.translation() - Vec3(-0.1557, -0.2504, 0.7683)).norm(), 0.0, kFkTol);
  EXPECT_NEAR((tool.linear().col(0) - Vec3(0, 0, -1)).norm(), 0.0, 1e-6);  // fingers down
  EXPECT_NEAR((tool.linear().col(2) - Vec3(1, 0, 0)).norm(), 0.0, 1e-6);
  const Pose grasp = w.siteWorldPose(requireId(*m, mjOBJ_SITE, "hand_right_grasping_frame"));
  EXPECT_NEAR((grasp.translation() - Vec3(-0.1377, -0.1964, 0.7133)).norm(), 0.0, kFkTol);
  const int cam = requireId(*m, mjOBJ_CAMERA, "head_camera");
  const Pose wMc = opticalCameraPose(w.data(), cam);
  EXPECT_NEAR((wMc.translation() - Vec3(-0.0352, 0.0444, 1.5933)).norm(), 0.0, kFkTol);
  EXPECT_GT(wMc.linear().col(2).x(), 0.99);  // looks almost exactly along +x
}

TEST(Model, JointRangesAndVelocityLimitsMatchFactsTableExactly) {
  auto m = loadModel(robotPath());
  Robot r(*m);
  struct L { const char* name; double lo, hi, vel, effort; };
  const L facts[] = {{"torso_1", -1.308997, 1.308997, 1.0, 30},   {"torso_2", -0.261799, 0.785398, 1.0, 80},
                     {"head_1", -1.308997, 1.308997, 3.0, 3.4},   {"head_2", -0.261799, 0.785398, 3.0, 3.26},
                     {"arm_right_1", -0.785398, 3.141593, 2.7, 44.64}, {"arm_right_2", -0.261799, 2.094395, 3.66, 22.32},
                     {"arm_right_3", -2.356194, 2.748894, 4.58, 17.86}, {"arm_right_4", 0, 2.268928, 4.58, 17.86},
                     {"arm_right_5", -2.094395, 2.094395, 1.95, 3},     {"arm_right_6", -1.570796, 1.570796, 1.76, 6.6},
                     {"arm_right_7", -2.094395, 2.094395, 1.76, 6.6}};
  for (const auto& f : facts) {
    const JointInfo& j = r.joint(reemJointIndex(f.name));
    EXPECT_EQ(j.lower, f.lo) << f.name;
    EXPECT_EQ(j.upper, f.hi) << f.name;
    EXPECT_EQ(j.velocity_limit, f.vel) << f.name;
    EXPECT_EQ(j.effort, f.effort) << f.name;
    const std::string name = f.name;
    if (name.starts_with("arm_right_")) {  // the left arm has the same limits
      const JointInfo& left = r.joint(reemJointIndex("arm_left_" + name.substr(10)));
      EXPECT_EQ(left.lower, f.lo) << left.name;
      EXPECT_EQ(left.upper, f.hi) << left.name;
      EXPECT_EQ(left.velocity_limit, f.vel) << left.name;
    }
  }
}

TEST(Model, MarkersInsideTheImageAtStartPose) {
  auto m = loadModel(scenePath());
  World w(m);
  w.reset(Scenario{}.initialQ());
  w.setObjectPose(Scenario{}.objectPose());
  const int cam = requireId(*m, mjOBJ_CAMERA, "head_camera");
  const CameraIntrinsics K = intrinsicsFromModel(*m, cam, 656, 492);
  const Pose wMc = opticalCameraPose(w.data(), cam);
  // The start must show both markers: at least 20 px margin at initial_grasp_pose_step2.
  constexpr double kMinMarginPx = 20.0;
  for (const auto& spec : {handMarkerSpec(*m), objectMarkerSpec(*m)}) {
    const Pose cMx = wMc.inverse() * w.siteWorldPose(requireId(*m, mjOBJ_SITE, spec.site));
    const auto c = projectMarkerCorners(K, cMx, spec.side);
    EXPECT_GE(borderMargin(c, K.width, K.height), kMinMarginPx) << spec.site;
    EXPECT_LT(cMx.linear().col(2).dot(cMx.translation().normalized()), -0.5) << spec.site << " must face the camera";
    std::printf("%s: %.0f x %.0f px bounding box\n", spec.site.c_str(),
                std::max({c[0].x, c[1].x, c[2].x, c[3].x}) - std::min({c[0].x, c[1].x, c[2].x, c[3].x}),
                std::max({c[0].y, c[1].y, c[2].y, c[3].y}) - std::min({c[0].y, c[1].y, c[2].y, c[3].y}));
  }
}

TEST(World, TruthAfterAStepIsOfTheCurrentJointPositionsAndLeavesThePhysicsAlone) {
  // mj_step leaves positions one step behind qpos; the World's truth must not be.
  auto m = loadModel(scenePath());
  World a(m), b(m);
  a.reset(Scenario{}.initialQ());
  b.reset(Scenario{}.initialQ());
  const int tool = requireId(*m, mjOBJ_SITE, "arm_right_tool");
  const int joint = 6;  // arm_right_3: moves the tool
  DataPtr fresh = makeData(*m);
  double lag = 0;
  for (int k = 0; k < 200; ++k) {
    a.data().ctrl[joint] = b.data().ctrl[joint] = 0.5;  // a velocity actuator: the arm moves
    ASSERT_FALSE(a.step().has_value());
    ASSERT_FALSE(b.step().has_value());
    const Vec3 stale = Eigen::Map<const Vec3>(a.data().site_xpos + 3 * tool);
    const Vec3 read = a.siteWorldPose(tool).translation();  // synchronises a, not b
    std::copy(a.data().qpos, a.data().qpos + m->nq, fresh->qpos);
    std::copy(a.data().mocap_pos, a.data().mocap_pos + 3 * m->nmocap, fresh->mocap_pos);
    std::copy(a.data().mocap_quat, a.data().mocap_quat + 4 * m->nmocap, fresh->mocap_quat);
    mj_kinematics(m.get(), fresh.get());
    EXPECT_EQ(read, Vec3(Eigen::Map<const Vec3>(fresh->site_xpos + 3 * tool))) << "step " << k;
    lag = std::max(lag, (stale - read).norm());
  }
  EXPECT_GT(lag, 0.0);  // without the synchronisation the tool would be read a step late
  for (int i = 0; i < m->nq; ++i) EXPECT_EQ(a.data().qpos[i], b.data().qpos[i]) << "qpos " << i;
  for (int i = 0; i < m->nv; ++i) EXPECT_EQ(a.data().qvel[i], b.data().qvel[i]) << "qvel " << i;
}

TEST(MotorLoops, HoldStillAtStartPoseForTenSeconds) {
  auto m = loadModel(scenePath());
  World w(m);
  const VecX q0 = Scenario{}.initialQ();
  w.reset(q0);
  MotorLoops motors(w.robot(), MotorLoopParams{});
  motors.startHolding(w.model(), w.data());
  Encoders enc(18, {}, Rng(1));
  // The motor loops hold still: no joint drifts more than 1e-3 rad in 10 s at zero command.
  constexpr double kMaxDrift = 1e-3;
  double worst = 0;
  for (int k = 0; k < 10000; ++k) {
    motors.update(VecX::Zero(18), enc.read(w.trueJointPositions(), w.time()).q(), 0.001, w.model(), w.data());
    ASSERT_FALSE(w.step().has_value());
    worst = std::max(worst, (w.trueJointPositions() - q0).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, kMaxDrift);
}

TEST(MotorLoops, VelocityStepRiseTimeAndTorqueWithinEffort) {
  auto m = loadModel(scenePath());
  const VecX q0 = Scenario{}.initialQ();
  // Measured rise times to 90 % of a 0.2 rad/s step: 0.030-0.038 s over the arm
  // joints (printed below; docs/measurements.md); 0.25 s bounds them with margin: a
  // loop that slow would still settle within about 6 control periods of 0.04 s.
  constexpr double kMaxRiseTime = 0.25;
  for (int a = 4; a <= 10; ++a) {
    World w(m);
    w.reset(q0);
    MotorLoops motors(w.robot(), MotorLoopParams{});
    motors.startHolding(w.model(), w.data());
    Encoders enc(18, {}, Rng(1));
    VecX cmd = VecX::Zero(18);
    cmd[a] = 0.2;
    double rise = -1;
    for (int k = 0; k < 500; ++k) {
      motors.update(cmd, enc.read(w.trueJointPositions(), w.time()).q(), 0.001, w.model(), w.data());
      ASSERT_FALSE(w.step().has_value());
      const VecX tau = motors.torques(w.data());
      for (int j = 0; j < 18; ++j) ASSERT_LE(std::abs(tau[j]), w.robot().joint(j).effort + 1e-9);
      if (rise < 0 && w.trueJointVelocities()[a] >= 0.18) rise = w.time();
    }
    std::printf("%s: 90 %% rise time %.3f s\n", w.robot().joint(a).name.c_str(), rise);
    EXPECT_GT(rise, 0.0) << w.robot().joint(a).name;
    EXPECT_LT(rise, kMaxRiseTime) << w.robot().joint(a).name;
  }
}

TEST(KinematicModel, JacobiansMatchFiniteDifferences) {
  auto m = loadModel(scenePath());
  KinematicModel km(m);
  const VecX q0 = Scenario{}.initialQ();
  const JointSet js = JointSet::torsoAndRightArm();
  km.update(MeasuredJoints::fromReadings(q0, 0));
  const Mat6X Jh = km.handJacobian(js);
  const Mat6X Jc = km.cameraJacobian(JointSet({"torso_1", "torso_2", "head_1", "head_2"}));
  const Pose h0 = km.handPose(), c0 = km.cameraPose();
  constexpr double kStep = 1e-6;
  // Central differences: error O(step^2) ~ 1e-12 plus round-off ~ 1e-16/step = 1e-10.
  constexpr double kTol = 1e-7;
  auto twistIn = [](const Pose& M0, const Pose& Mp, const Pose& Mm) {
    Vec6 v;
    v.head<3>() = M0.linear().transpose() * (Mp.translation() - Mm.translation()) / (2 * kStep);
    v.tail<3>() = (thetaU(M0.linear().transpose() * Mp.linear()) - thetaU(M0.linear().transpose() * Mm.linear())) / (2 * kStep);
    return v;
  };
  for (int k = 0; k < js.size(); ++k) {
    VecX qp = q0, qm = q0;
    qp[js[k]] += kStep, qm[js[k]] -= kStep;
    km.update(MeasuredJoints::fromReadings(qp, 0));
    const Pose hp = km.handPose();
    km.update(MeasuredJoints::fromReadings(qm, 0));
    const Pose hm = km.handPose();
    EXPECT_NEAR((twistIn(h0, hp, hm) - Jh.col(k)).norm(), 0.0, kTol) << js.names()[k];
  }
  const JointSet cs({"torso_1", "torso_2", "head_1", "head_2"});
  for (int k = 0; k < cs.size(); ++k) {
    VecX qp = q0, qm = q0;
    qp[cs[k]] += kStep, qm[cs[k]] -= kStep;
    km.update(MeasuredJoints::fromReadings(qp, 0));
    const Pose cp = km.cameraPose();
    km.update(MeasuredJoints::fromReadings(qm, 0));
    const Pose cm = km.cameraPose();
    EXPECT_NEAR((twistIn(c0, cp, cm) - Jc.col(k)).norm(), 0.0, kTol) << cs.names()[k];
  }
  EXPECT_GT(Jc.norm(), 0.1);  // the camera moves with the neck
}

TEST(KinematicModel, EncoderBiasShiftsBelievedHandAsForwardKinematicsPredicts) {
  auto m = loadModel(scenePath());
  World truth(m);
  const VecX q0 = Scenario{}.initialQ();
  truth.reset(q0);
  EncoderParams ep;
  ep.bias = VecX::Zero(18);
  ep.bias[reemJointIndex("arm_right_1")] = 0.05;
  Encoders enc(18, ep, Rng(1));
  KinematicModel km(m);
  km.update(enc.read(truth.trueJointPositions(), 0));
  const Vec3 believed = km.handPose().translation();
  const Vec3 real = truth.siteWorldPose(requireId(*m, mjOBJ_SITE, "arm_right_tool")).translation();
  // FK prediction: the hand turns about the arm_right_1 axis by 0.05 rad.
  const int j = requireId(*m, mjOBJ_JOINT, "arm_right_1");
  const Vec3 anchor(truth.data().xanchor + 3 * j), axis(truth.data().xaxis + 3 * j);
  const Vec3 predicted = anchor + Eigen::AngleAxisd(0.05, axis) * (real - anchor);
  EXPECT_NEAR((believed - predicted).norm(), 0.0, 1e-9);
  EXPECT_GT((believed - real).norm(), 0.01);
}
