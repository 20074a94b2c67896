// The view plan (control/view_plan.hpp): on the nominal model, the
// configuration it returns reaches the goal inside the box, sees both markers
// inside the image with the neck pointed as the gaze points it, and sees a
// hand face within ArUco's set gate at a goal (scenarios/view_plan.yaml,
// hard.yaml's draw 17) where the configuration reached from the start alone
// does not.
#include <gtest/gtest.h>

#include <array>
#include <filesystem>

#include "reemvs/control/view_plan.hpp"
#include "reemvs/core/measured_joints.hpp"
#include "reemvs/core/source_dir.hpp"
#include "reemvs/perception/aruco_perception.hpp"
#include "reemvs/perception/marker_layout.hpp"
#include "reemvs/perception/observation.hpp"
#include "reemvs/run/runner.hpp"
#include "reemvs/scenario/scenario.hpp"
#include "reemvs/sim/camera.hpp"
#include "reemvs/sim/world.hpp"

using namespace reemvs;

namespace {

struct Case {
  Scenario s;
  ModelPtr nominal;
  ControlParams p;
  ViewPlanQuery query;
};

// The query the controller makes at the scenario's start, with the object's
// pose and the goal as the truth has them (the plan is tested here, not the
// estimates), and the limits less the guard's margins.
Case viewPlanCase() {
  Case c;
  c.s = loadScenario(std::filesystem::path(kSourceDir) / "scenarios" / "view_plan.yaml");
  c.nominal = loadScenarioModel(c.s);
  const mjModel& m = *c.nominal;
  const int cam = requireId(m, mjOBJ_CAMERA, c.s.camera.name);
  c.p = controlParams(c.s, intrinsicsFromModel(m, cam, c.s.camera.width, c.s.camera.height), m);
  World w(trueWorldModel(m, c.s));
  w.reset(c.s.initialQ());
  w.setObjectPose(c.s.objectPose());
  w.syncPositions();
  c.query.wMo = w.siteWorldPose(requireId(w.model(), mjOBJ_SITE, objectMarkerSpec(m).site));
  c.query.wMm_goal = c.query.wMo * c.s.goal();
  c.query.faces = c.p.hand_faces;
  c.query.face_sides_m = c.p.hand_face_sides_m;
  c.query.object_side_m = c.p.object_marker_side_m;
  c.query.joints = c.p.hand.params.joints;
  c.query.neck = c.p.gaze.params.joints;
  c.query.K = c.p.K;
  const Robot robot(m);
  c.query.lo = robot.lower();
  c.query.hi = robot.upper();
  for (int j = 0; j < robot.size(); ++j) {
    const double margin = c.p.robust.guardMargin(robot.joint(j).name, c.query.neck.contains(j));
    c.query.lo[j] += margin;
    c.query.hi[j] -= margin;
  }
  return c;
}

double bestFaceDeg(KinematicModel& km, const VecX& q, const ViewPlanQuery& query) {
  km.update(MeasuredJoints::fromReadings(q, 0));
  const Pose cMw = km.cameraPose().inverse();
  double best = 180;
  for (const Pose& f : query.faces) best = std::min(best, incidenceDeg(cMw * (query.wMm_goal * f)));
  return best;
}

}  // namespace

TEST(ViewPlan, ReachesTheGoalInsideTheBoxWithBothMarkersInTheImage) {
  Case c = viewPlanCase();
  KinematicModel km(c.nominal);
  const VecX q0 = c.s.initialQ();
  const ViewPlan plan = planView(km, q0, c.query);
  ASSERT_TRUE(plan.found);
  EXPECT_GT(plan.reached, 1);
  for (int j = 0; j < q0.size(); ++j) {
    const bool planned = c.query.joints.contains(j) || c.query.neck.contains(j);
    if (planned) {
      EXPECT_GE(plan.q[j], c.query.lo[j]) << j;
      EXPECT_LE(plan.q[j], c.query.hi[j]) << j;
    } else {
      EXPECT_EQ(plan.q[j], q0[j]) << "joint " << j << " is not the plan's";
    }
  }
  km.update(MeasuredJoints::fromReadings(plan.q, 0));
  const Pose mMg = km.handMarkerPose().inverse() * c.query.wMm_goal;
  EXPECT_LT(mMg.translation().norm(), kPlanReachM);
  EXPECT_LT(thetaU(mMg.linear()).norm(), kPlanReachRad);
  const Pose wMc = km.cameraPose();
  const std::array<Vec3, 2> markers = {Vec3(c.query.wMm_goal.translation()), Vec3(c.query.wMo.translation())};
  for (const Vec3& wP : markers) {
    const Vec3 cP = wMc.inverse() * wP;
    ASSERT_GT(cP.z(), 0);
    const Vec2 px = c.query.K.project(cP);
    EXPECT_GE(px.x(), c.query.margin_px);
    EXPECT_LE(px.x(), c.query.K.width - c.query.margin_px);
    EXPECT_GE(px.y(), c.query.margin_px);
    EXPECT_LE(px.y(), c.query.K.height - c.query.margin_px);
  }
  EXPECT_NEAR(bestFaceDeg(km, plan.q, c.query), plan.hand_incidence_rad * 180 / M_PI, 1e-9);
}

TEST(ViewPlan, FindsAFaceWithinTheGateWhereTheStartsOwnReachDoesNot) {
  Case c = viewPlanCase();
  KinematicModel km(c.nominal);
  const VecX q0 = c.s.initialQ();
  const ViewPlan plan = planView(km, q0, c.query);
  ASSERT_TRUE(plan.found);
  EXPECT_LT(plan.hand_incidence_rad * 180 / M_PI, kSetMemberGateDeg);
  // The configuration the damped least squares reaches from the start
  // alone (the nearest solution, as the hand task's pseudo-inverse would
  // take): every face beyond the gate.
  VecX q = q0;
  ASSERT_TRUE(reachGoal(km, q, c.query));
  EXPECT_GT(bestFaceDeg(km, q, c.query), kSetMemberGateDeg);
}

// Given each face's gate (the detector's, as the controller passes them),
// the plan ranks its views by how far inside its own gate the best face is
// seen: the face it reports is inside its gate, and no other face at the plan
// is seen farther inside its own.
TEST(ViewPlan, RanksEachFaceAgainstItsOwnGate) {
  Case c = viewPlanCase();
  c.query.face_gates_rad = c.p.hand_face_gates_rad;
  ASSERT_EQ(c.query.face_gates_rad.size(), c.query.faces.size());
  KinematicModel km(c.nominal);
  const ViewPlan plan = planView(km, c.s.initialQ(), c.query);
  ASSERT_TRUE(plan.found);
  ASSERT_GE(plan.hand_face, 0);
  const auto k = static_cast<size_t>(plan.hand_face);
  EXPECT_LT(plan.hand_incidence_rad, c.query.face_gates_rad[k]);
  km.update(MeasuredJoints::fromReadings(plan.q, 0));
  const Pose cMw = km.cameraPose().inverse();
  const double chosen = plan.hand_incidence_rad - c.query.face_gates_rad[k];
  for (size_t f = 0; f < c.query.faces.size(); ++f) {
    const double inc = incidenceDeg(cMw * (c.query.wMm_goal * c.query.faces[f])) * M_PI / 180;
    if (f == k) EXPECT_NEAR(inc, plan.hand_incidence_rad, 1e-9);
    // A face ranked lower may only be hidden (the plan counts a hidden face out).
    else if (inc - c.query.face_gates_rad[f] < chosen - 1e-9)
      ADD_FAILURE() << "face " << f << " is seen " << (chosen - (inc - c.query.face_gates_rad[f])) * 180 / M_PI
                    << " deg farther inside its gate than the face the plan chose (" << k << ")";
  }
}

// A view refuted at the goal (a marker the plan expected stayed unseen) is
// not planned again: with the plan's own camera centre refuted, the next
// plan still reaches the goal and sees both markers, from a camera centre at
// least the refuted radius away.
TEST(ViewPlan, PlansNoViewNearARefutedCamera) {
  Case c = viewPlanCase();
  KinematicModel km(c.nominal);
  const VecX q0 = c.s.initialQ();
  const ViewPlan first = planView(km, q0, c.query);
  ASSERT_TRUE(first.found);
  // The camera centre reported is the model's at the plan, the neck pointed.
  km.update(MeasuredJoints::fromReadings(first.q, 0));
  EXPECT_LT((km.cameraPose().translation() - first.camera).norm(), 1e-12);
  c.query.refuted_cameras = {first.camera};
  const ViewPlan second = planView(km, q0, c.query);
  ASSERT_TRUE(second.found);
  EXPECT_GE((second.camera - first.camera).norm(), c.query.refuted_radius_m);
  EXPECT_LT(second.hand_incidence_rad, M_PI / 2);
  // Every view refuted within a radius that covers them all: none is left.
  c.query.refuted_radius_m = 10.0;
  EXPECT_FALSE(planView(km, q0, c.query).found);
}

// With the hand task's joint-limit avoidance given, the plan weighs its
// activation (kPlanJlaRad): the configuration chosen is never deeper in
// JLA's zones than the one chosen without it (its cost is the smaller with
// the term), and at this goal it is shallower.
TEST(ViewPlan, WeighsJointLimitAvoidanceAtThePlannedConfiguration) {
  Case c = viewPlanCase();
  KinematicModel km(c.nominal);
  const VecX q0 = c.s.initialQ();
  const auto activation = [&](const VecX& q) {
    double sum = 0;
    for (int j : c.query.joints.indices()) {
      const JointInfo& info = km.robot().joint(j);
      sum += jlaActivation(q[j], info.lower, info.upper, c.p.hand.params.jla);
    }
    return sum;
  };
  const ViewPlan plain = planView(km, q0, c.query);
  c.query.jla = c.p.hand.params.jla;
  const ViewPlan weighed = planView(km, q0, c.query);
  ASSERT_TRUE(plain.found);
  ASSERT_TRUE(weighed.found);
  ASSERT_GT(activation(plain.q), 0.0) << "the plan without the term is outside JLA's zones: the case shows nothing";
  EXPECT_LT(activation(weighed.q), activation(plain.q));
}
