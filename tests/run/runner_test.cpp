// The control cycle as stages (control/controller.hpp, runner.cpp): the
// controllers' belief looks through the camera the images come from, and the
// cycle commands nothing while a marker is lost.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "reemvs/core/source_dir.hpp"
#include "reemvs/core/version.hpp"
#include "reemvs/control/hand_task.hpp"
#include "reemvs/control/pbvs.hpp"
#include "reemvs/control/servo_controller.hpp"
#include "reemvs/perception/aruco_perception.hpp"
#include "reemvs/run/outputs.hpp"
#include "reemvs/app/run_directory.hpp"
#include "reemvs/run/runner.hpp"
#include "reemvs/scenario/scenario.hpp"
#include "reemvs/sim/camera.hpp"
#include "reemvs/sim/renderer.hpp"
#include "reemvs/sim/world.hpp"

using namespace reemvs;
namespace fs = std::filesystem;

namespace {
// The open-loop baseline places the goal where the believed camera pose puts
// the observed object: with the belief looking through the wrong camera the
// hand misses by the cameras' offset (7 cm here).  Without encoder bias and
// with exact ideal perception it converges to the stop threshold (2 mm).
constexpr double kOpenLoopTrueErrorMax = 0.005;  // m: the regression suite's accuracy threshold
constexpr double kSecondCameraOffset = 0.07;     // m, about REEM's stereo baseline

// A copy of the models with a second head camera beside the first (REEM's right stereo camera).
fs::path modelsWithSecondCamera() {
  const fs::path dir = fs::temp_directory_path() / ("reemvs_second_camera_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy(fs::path(kSourceDir) / "models", dir / "models", fs::copy_options::recursive);
  const fs::path robot = dir / "models" / "reem_upper_body.xml";
  std::ifstream in(robot);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string xml = ss.str();
  const std::string anchor = "<camera name=\"head_camera\"";
  const size_t at = xml.find(anchor);
  EXPECT_NE(at, std::string::npos);
  const size_t end = xml.find("/>", at) + 2;
  std::ostringstream cam;
  cam << "\n<camera name=\"head_camera_right\" pos=\"0 " << -kSecondCameraOffset
      << " 0\" xyaxes=\"0 -1 0 0 0 1\" fovy=\"56.2905\"/>";
  xml.insert(end, cam.str());
  std::ofstream(robot) << xml;
  return dir / "models" / "scene_pregrasp.xml";
}
}  // namespace

TEST(RunScenario, TheBeliefLooksThroughTheCameraTheImagesComeFrom) {
  const fs::path scene = modelsWithSecondCamera();
  Scenario s = parseScenario("name: second_camera\nmodel: " + scene.string() +
                                 "\ncamera:\n  name: head_camera_right\nperception:\n  mode: ideal\n"
                                 "hand:\n  error_source: kinematic\nstop:\n  duration_s: 35\n",
                             fs::path(kSourceDir) / "scenarios" / "second_camera.yaml");
  const ModelPtr model = loadModel(s.modelPath());
  checkScenarioAgainstModel(s, *model);
  // The cycle's belief: the scenario's camera, not the model's first.
  World w(model);
  const ServoController cycle(model, controlParams(s, intrinsicsFromModel(*model, requireId(*model, mjOBJ_CAMERA, s.camera.name),
                                                                        s.camera.width, s.camera.height),
                                                     *model));
  EXPECT_EQ(cycle.belief().camera(), requireId(*model, mjOBJ_CAMERA, "head_camera_right"));
  // And closed: the open loop reaches the goal only if both agree.
  const RunResult r = runScenario(model, s);
  ASSERT_FALSE(r.trace.empty());
  EXPECT_EQ(r.status, RunStatus::Converged) << r.message;
  EXPECT_LT(r.trace.back().true_err_t, kOpenLoopTrueErrorMax);
  fs::remove_all(scene.parent_path().parent_path());
}

namespace {
// Observations as the world gives them at a scenario's start pose (ideal, exact), and the readings there.
struct StartView {
  ModelPtr model;
  CameraIntrinsics K;
  VecX q_true;
  Observations seen;
};
StartView startView(const Scenario& s) {
  StartView v;
  v.model = loadModel(s.modelPath());
  const int cam = requireId(*v.model, mjOBJ_CAMERA, s.camera.name);
  v.K = intrinsicsFromModel(*v.model, cam, s.camera.width, s.camera.height);
  World w(v.model);
  w.reset(s.initialQ());
  w.setObjectPose(s.objectPose());
  v.q_true = w.trueJointPositions();
  const Pose cMw = opticalCameraPose(w.data(), cam).inverse();
  for (auto [ob, site] : {std::pair{&v.seen.hand, "hand_marker"}, std::pair{&v.seen.object, "object_marker"}}) {
    ob->detected = true;
    ob->status = MarkerStatus::Fresh;
    ob->cMx = ObservedPose::fromGroundTruth(cMw * w.siteWorldPose(requireId(*v.model, mjOBJ_SITE, site)));
  }
  return v;
}
Observations withLost(Observations o, MarkerObservation Observations::*which) {
  (o.*which).detected = false;
  (o.*which).status = MarkerStatus::Lost;
  return o;
}
}  // namespace

TEST(ServoController, ThePapersCommandsNothingWhileAMarkerIsLostAndServoesWhenBothAreSeen) {
  const Scenario s = parseScenario("name: x\n", fs::path(kSourceDir) / "scenarios" / "x.yaml");
  const StartView v = startView(s);
  ControlParams cp = controlParams(s, v.K, *v.model);
  cp.robust = paperBehaviour();
  ServoController cycle(v.model, cp);
  const MeasuredJoints q = MeasuredJoints::fromReadings(v.q_true, 0.0);

  const ControlOutput lost = cycle.step(ControlInput{0.0, q, withLost(v.seen, &Observations::hand), true});
  const ServoDiagnostics lost_d = cycle.diagnostics();
  EXPECT_FALSE(lost.fault.has_value());
  EXPECT_FALSE(lost.hand_active);
  EXPECT_FALSE(lost_d.gaze_active);
  EXPECT_FALSE(lost.acquiring);
  EXPECT_EQ(lost.qdot.norm(), 0.0);

  const ControlOutput both = cycle.step(ControlInput{0.04, q, v.seen, true});
  const ServoDiagnostics both_d = cycle.diagnostics();
  EXPECT_FALSE(both.fault.has_value());
  EXPECT_TRUE(both.hand_active);
  EXPECT_TRUE(both_d.gaze_active);
  EXPECT_GT(both.qdot.norm(), 0.0);
  EXPECT_TRUE(both.qdot.allFinite());
  EXPECT_GT(both.e.norm(), 0.1);  // the start is far from the goal (~0.4 m)

  // The object lost: the paper's controller stops.
  const ControlOutput object_lost = cycle.step(ControlInput{0.08, q, withLost(v.seen, &Observations::object), true});
  EXPECT_FALSE(object_lost.hand_active);
  EXPECT_EQ(object_lost.qdot.norm(), 0.0);
}

// The view plan (robust.view_plan) changes the hand command only in the hand
// task's null space, toward the configuration planned: the task's own error
// rate is the command's without it (each unscaled by its velocity scale), and
// the difference points from the readings toward the plan.
TEST(ServoController, TheViewPlanMovesInTheHandTasksNullSpaceTowardThePlan) {
  const Scenario s = loadScenario(fs::path(kSourceDir) / "scenarios" / "view_plan.yaml");
  const StartView v = startView(s);
  ControlParams on = controlParams(s, v.K, *v.model);
  ASSERT_TRUE(on.robust.view_plan);
  // The limit guard off in both: its saturation in the null space would mix with the plan's term.
  on.robust.limit_guard.enabled = false;
  ControlParams off = on;
  off.robust.view_plan = false;
  ServoController planned(v.model, on), plain(v.model, off);
  const ControlInput in{0.0, MeasuredJoints::fromReadings(v.q_true, 0.0), v.seen, true};
  const ControlOutput with = planned.step(in), without = plain.step(in);
  ASSERT_FALSE(with.fault.has_value());
  ASSERT_TRUE(planned.diagnostics().view_planned);
  ASSERT_TRUE(planned.viewPlan() && planned.viewPlan()->found);
  EXPECT_FALSE(plain.diagnostics().view_planned);
  EXPECT_FALSE(plain.viewPlan().has_value());
  const JointSet& joints = on.hand.params.joints;
  VecX a(joints.size()), b(joints.size()), toward(joints.size());
  for (int k = 0; k < joints.size(); ++k) {
    a[k] = with.qdot[joints[k]] / planned.diagnostics().hand_scale;
    b[k] = without.qdot[joints[k]] / plain.diagnostics().hand_scale;
    toward[k] = planned.viewPlan()->q[joints[k]] - v.q_true[joints[k]];
  }
  const Pose mstarMm = relativeToGoal(on.oMmstar, v.seen.object.cMx.cMx(), v.seen.hand.cMx.cMx());
  const MatX J = handTaskJacobian(pbvsError(mstarMm), planned.belief(), joints);
  ASSERT_GT((a - b).norm(), 0.0);
  EXPECT_LT((J * (a - b)).norm(), 1e-9 * (J * b).norm());  // rounding: the projector is exact
  EXPECT_GT(toward.dot(a - b), 0.0);
}

TEST(ServoController, TheRobustLooksForALostHandAndRemembersTheObject) {
  // Every robust switch on but the reach (acquisition_reach: the test after this one).
  const Scenario s = parseScenario("name: x\nrobust:\n  acquisition_reach: false\n",
                                   fs::path(kSourceDir) / "scenarios" / "x.yaml");
  const StartView v = startView(s);
  ServoController cycle(v.model, controlParams(s, v.K, *v.model));
  const MeasuredJoints q = MeasuredJoints::fromReadings(v.q_true, 0.0);
  const JointSet neck = JointSet::neck();
  const auto neckSpeed = [&](const ControlOutput& o) { return Vec2(o.qdot[neck[0]], o.qdot[neck[1]]).norm(); };

  // The hand not seen: the hand task waits, the head looks at where the model puts the hand.
  const ControlOutput hand_lost = cycle.step(ControlInput{0.0, q, withLost(v.seen, &Observations::hand), true});
  const ServoDiagnostics hand_lost_d = cycle.diagnostics();
  EXPECT_TRUE(hand_lost.acquiring);
  EXPECT_FALSE(hand_lost.hand_active);
  EXPECT_TRUE(hand_lost_d.gaze_active);
  // Only the neck moves, toward the hand the exact model puts where the image would show it.
  EXPECT_GT(neckSpeed(hand_lost), 0.0);
  EXPECT_NEAR(hand_lost.qdot.norm(), neckSpeed(hand_lost), 1e-12);

  // Both seen: the servo; then the object hidden: its remembered pose, the same as the last seen at the same readings.
  const ControlOutput both = cycle.step(ControlInput{0.04, q, v.seen, true});
  const ServoDiagnostics both_d = cycle.diagnostics();
  EXPECT_TRUE(both.hand_active);
  EXPECT_EQ(both_d.object_source, MarkerStatus::Fresh);
  const ControlOutput remembered = cycle.step(ControlInput{0.08, q, withLost(v.seen, &Observations::object), true});
  const ServoDiagnostics remembered_d = cycle.diagnostics();
  EXPECT_EQ(remembered_d.object_source, MarkerStatus::Remembered);
  EXPECT_TRUE(remembered.hand_active);
  EXPECT_FALSE(remembered.acquiring);
  // Same readings, same object pose: the same error (to rounding through the world frame).
  constexpr double kRoundTripTolerance = 1e-9;
  EXPECT_LT((remembered.e - both.e).norm(), kRoundTripTolerance);
}

// acquisition_reach (on by default): before the hand is first seen, the hand
// task runs on the kinematic model's hand (status remembered), which with the
// exact model and no bias is where the image shows it: the same command as
// with the hand seen.  Once seen, a later miss is the hand memory's.
TEST(ServoController, TheRobustReachesWithTheModelsHandBeforeItIsSeen) {
  const Scenario s = parseScenario("name: x\n", fs::path(kSourceDir) / "scenarios" / "x.yaml");
  const StartView v = startView(s);
  const MeasuredJoints q = MeasuredJoints::fromReadings(v.q_true, 0.0);
  ServoController reaching(v.model, controlParams(s, v.K, *v.model));
  const ControlOutput blind = reaching.step(ControlInput{0.0, q, withLost(v.seen, &Observations::hand), true});
  EXPECT_EQ(reaching.diagnostics().hand_source, MarkerStatus::Remembered);
  EXPECT_TRUE(blind.hand_active);
  EXPECT_FALSE(blind.acquiring);
  ServoController seeing(v.model, controlParams(s, v.K, *v.model));
  const ControlOutput seen = seeing.step(ControlInput{0.0, q, v.seen, true});
  // The ideal observation against the exact model's hand: rounding through the frames.
  constexpr double kSameCommand = 1e-9;
  EXPECT_LT((blind.qdot - seen.qdot).norm(), kSameCommand);
}

TEST(ServoController, TheRobustScansForAnObjectNeverSeen) {
  // The arm held (acquisition_clear, which would move it out of view: the test after this one).
  const Scenario s = parseScenario("name: x\nrobust:\n  acquisition_clear: false\n",
                                   fs::path(kSourceDir) / "scenarios" / "x.yaml");
  const StartView v = startView(s);
  ServoController cycle(v.model, controlParams(s, v.K, *v.model));
  const MeasuredJoints q = MeasuredJoints::fromReadings(v.q_true, 0.0);
  const ControlOutput out = cycle.step(ControlInput{0.0, q, withLost(withLost(v.seen, &Observations::hand),
                                                                          &Observations::object), true});
  const ServoDiagnostics out_d = cycle.diagnostics();
  EXPECT_TRUE(out.acquiring);
  EXPECT_FALSE(out.hand_active);
  EXPECT_TRUE(out_d.gaze_active);
  const JointSet neck = JointSet::neck();
  // The scan moves the head at the gaze task's velocity bound (its leading joint), nothing else.
  EXPECT_NEAR(std::max(std::abs(out.qdot[neck[0]]), std::abs(out.qdot[neck[1]])), s.gaze.params.max_velocity, 1e-12);
  EXPECT_NEAR(out.qdot.norm(), Vec2(out.qdot[neck[0]], out.qdot[neck[1]]).norm(), 1e-12);
}

// acquisition_clear (on by default): the object never seen, the head's scan
// gone along the table's row (its two lower corners reached), and the
// model's hand in the image (pregrasp's start, where the hand is seen beside
// the can), the arm moves toward kClearArmPose in joint space, its leading
// joint at the velocity bound, the torso held, while the head scans; not
// before the row is covered, nor once the object has been seen, nor with the
// hand out of view (step1's start), nor with the switch off.
TEST(ServoController, TheRobustClearsTheViewWithTheArmUntilTheObjectIsFirstSeen) {
  const auto scenario = [](const std::string& extra) {
    return parseScenario("name: x\n" + extra, fs::path(kSourceDir) / "scenarios" / "x.yaml");
  };
  const Scenario s = scenario("");
  const StartView v = startView(s);
  const MeasuredJoints q = MeasuredJoints::fromReadings(v.q_true, 0.0);
  const Observations none = withLost(withLost(v.seen, &Observations::hand), &Observations::object);
  const JointSet& arm = s.hand.params.joints;
  const JointSet neck = JointSet::neck();
  const auto armOf = [&](const ControlOutput& o) {
    VecX a(arm.size());
    for (int k = 0; k < arm.size(); ++k) a[k] = o.qdot[arm[k]];
    return a;
  };
  // The scan taken along its lower row from readings q0 (the default box,
  // every scenario here's): from the start, to (pan min, tilt max), to (pan
  // max, tilt max).
  const auto alongTheRow = [&](ServoController& c, const VecX& q0) {
    c.step(ControlInput{0.0, MeasuredJoints::fromReadings(q0, 0.0), none, true});
    EXPECT_FALSE(c.diagnostics().clearing) << "cleared before the scan went along the table";
    VecX at = q0;
    double t = 0;
    for (const double pan : {s.robust.scan_pan[0], s.robust.scan_pan[1]}) {
      at[neck[0]] = pan, at[neck[1]] = s.robust.scan_tilt[1];
      t += 0.04;
      c.step(ControlInput{t, MeasuredJoints::fromReadings(at, t), none, true});
    }
  };
  const ModelPtr& m = v.model;
  ServoController clearing(m, controlParams(s, v.K, *m));
  alongTheRow(clearing, v.q_true);
  const ControlOutput out = clearing.step(ControlInput{0.12, MeasuredJoints::fromReadings(v.q_true, 0.12), none, true});
  ASSERT_FALSE(out.fault.has_value());
  EXPECT_TRUE(clearing.diagnostics().clearing);
  EXPECT_TRUE(out.acquiring);
  EXPECT_FALSE(out.hand_active);
  EXPECT_TRUE(clearing.diagnostics().gaze_active);  // the scan goes on
  EXPECT_GT(Vec2(out.qdot[neck[0]], out.qdot[neck[1]]).norm(), 0.0);
  // Each arm joint toward its kClearArmPose value, the torso held, the leading joint at the bound.
  const VecX a = armOf(out);
  constexpr double kRounding = 1e-12;
  EXPECT_NEAR(a.cwiseAbs().maxCoeff(), s.hand.params.max_velocity, kRounding);
  int moved = 0;
  for (const auto& [name, target] : kClearArmPose) {
    const int k = arm.find(reemJointIndex(name));
    ASSERT_GE(k, 0) << name;
    const double way = target - v.q_true[arm[k]];
    if (std::abs(way) > kRounding) {
      EXPECT_GT(a[k] * way, 0.0) << name;
      ++moved;
    }
  }
  EXPECT_EQ(moved, 6);  // pregrasp's arm (step2's) is 0.03-1.15 rad from step1's in every joint but arm_right_6
  for (int k = 0; k < arm.size(); ++k)
    if (jointGroup(kReemJointNames[static_cast<size_t>(arm[k])]) == JointGroup::Torso) {
      EXPECT_EQ(a[k], 0.0);
    }

  // Once the object has been seen, no clearing: with the object memory off,
  // so that the scan looks for the lost object again and goes along the row.
  const Scenario forgetting = scenario("robust:\n  object_memory: false\n");
  ServoController seen_once(m, controlParams(forgetting, v.K, *m));
  seen_once.step(ControlInput{-0.04, q, withLost(v.seen, &Observations::hand), true});
  alongTheRow(seen_once, v.q_true);
  seen_once.step(ControlInput{0.12, MeasuredJoints::fromReadings(v.q_true, 0.12), none, true});
  EXPECT_FALSE(seen_once.diagnostics().clearing);

  // The switch off: the arm waits.
  const Scenario off = scenario("robust:\n  acquisition_clear: false\n");
  ServoController held(m, controlParams(off, v.K, *m));
  alongTheRow(held, v.q_true);
  EXPECT_EQ(armOf(held.step(ControlInput{0.12, MeasuredJoints::fromReadings(v.q_true, 0.12), none, true})).norm(), 0.0);
  EXPECT_FALSE(held.diagnostics().clearing);

  // step1's start: the hand out of the image already, nothing to clear.
  const Scenario step1 = loadScenario(fs::path(kSourceDir) / "scenarios" / "start_step1.yaml");
  const StartView v1 = startView(step1);
  ServoController lowered(v1.model, controlParams(step1, v1.K, *v1.model));
  alongTheRow(lowered, v1.q_true);
  lowered.step(ControlInput{0.12, MeasuredJoints::fromReadings(v1.q_true, 0.12), none, true});
  EXPECT_FALSE(lowered.diagnostics().clearing);
}

// robust.view_plan_reconfigure: the hand at its goal on its memory, the
// configuration still away from the plan after the plan's travel time and
// the refutation's wait, the view is not refuted: the hand joints are driven
// straight toward the plan in joint space (the command along q_plan - q, its
// leading joint at the velocity bound); once there, the move ends, and a view
// judged unseen again from the plan is refuted, not gone to again.
TEST(ServoController, AViewTheNullSpaceDidNotReachIsGoneToInJointSpace) {
  const Scenario s = loadScenario(fs::path(kSourceDir) / "scenarios" / "view_plan.yaml");
  const StartView v = startView(s);
  ControlParams cp = controlParams(s, v.K, *v.model);
  ASSERT_TRUE(cp.robust.view_plan && cp.robust.view_plan_reconfigure);
  cp.robust.limit_guard.enabled = false;  // its box would bend the straight line
  ServoController c(v.model, cp);
  const JointSet& joints = cp.hand.params.joints;
  // The hand seen exactly at its goal beside the object, once; then its marker lost (remembered at the goal).
  Observations at_goal = v.seen;
  at_goal.hand.cMx = ObservedPose::fromGroundTruth(v.seen.object.cMx.cMx() * cp.oMmstar);
  const Observations hand_lost = withLost(at_goal, &Observations::hand);
  const ControlOutput first = c.step(ControlInput{0.0, MeasuredJoints::fromReadings(v.q_true, 0.0), at_goal, true});
  ASSERT_FALSE(first.fault.has_value());
  ASSERT_TRUE(c.viewPlan() && c.viewPlan()->found);
  const VecX q_plan = c.viewPlan()->q;
  VecX way(joints.size());
  for (int k = 0; k < joints.size(); ++k) way[k] = q_plan[joints[k]] - v.q_true[joints[k]];
  constexpr double kFarFromThePlanRad = 0.1;  // twice the controller's arrival tolerance (0.05 rad)
  ASSERT_GT(way.cwiseAbs().maxCoeff(), kFarFromThePlanRad) << "the start is at the plan already";

  // The readings held where they are: the posture never reaches the plan.
  constexpr double kCycleS = 0.04;
  constexpr double kJudgedWithinS = 12.0;  // the plan's travel time (6 s) and the wait before a refutation (1.5 s), with room
  double reconfiguring_at = -1;
  VecX command;
  for (double t = kCycleS; t < kJudgedWithinS && reconfiguring_at < 0; t += kCycleS) {
    const ControlOutput o = c.step(ControlInput{t, MeasuredJoints::fromReadings(v.q_true, t), hand_lost, true});
    ASSERT_FALSE(o.fault.has_value());
    ASSERT_EQ(c.diagnostics().hand_source, MarkerStatus::Remembered);
    command = VecX(joints.size());
    for (int k = 0; k < joints.size(); ++k) command[k] = o.qdot[joints[k]];
    constexpr double kStraight = 1e-9;  // the move's command is the way scaled: parallel to rounding
    if (o.seeking_view && command.norm() > 0 &&
        command.dot(way) / (command.norm() * way.norm()) > 1 - kStraight)
      reconfiguring_at = t;
  }
  ASSERT_GT(reconfiguring_at, 0.0) << "the hand joints were never driven straight to the plan";
  EXPECT_EQ(c.viewsRefuted(), 0);
  constexpr double kRounding = 1e-12;
  EXPECT_NEAR(command.cwiseAbs().maxCoeff(), cp.hand.params.max_velocity, kRounding);

  // At the plan (both markers on their memories, which the readings carry
  // there): the move ends, and the view is judged there; unseen, it is refuted.
  const Observations both_lost = withLost(hand_lost, &Observations::object);
  int refuted_by = -1;
  for (double t = reconfiguring_at + kCycleS; t < reconfiguring_at + kJudgedWithinS && refuted_by < 0; t += kCycleS) {
    const ControlOutput o = c.step(ControlInput{t, MeasuredJoints::fromReadings(q_plan, t), both_lost, true});
    ASSERT_FALSE(o.fault.has_value());
    if (c.viewsRefuted() > 0) refuted_by = static_cast<int>(t / kCycleS);
  }
  EXPECT_GT(refuted_by, 0) << "the view reached was not judged again";
}

TEST(TrueWorldModel, MovesTheCameraByTheMountingOffsetInItsOpticalFrame) {
  Scenario s = parseScenario("name: x\ncamera:\n  mount_offset_m: [0.002, -0.001, 0.003]\n  mount_offset_deg: [0.3, -0.2, 0.5]\n",
                             fs::path(kSourceDir) / "scenarios" / "x.yaml");
  const ModelPtr nominal = loadModel(s.modelPath());
  const ModelPtr truth = trueWorldModel(*nominal, s);
  World wn(nominal), wt(truth);
  for (World* w : {&wn, &wt}) {
    w->reset(s.initialQ());
    w->syncPositions();
  }
  const int cam = requireId(*nominal, mjOBJ_CAMERA, s.camera.name);
  // true = nominal * offset, the offset in the nominal optical frame.
  const Pose offset = opticalCameraPose(wn.data(), cam).inverse() * opticalCameraPose(wt.data(), cam);
  constexpr double kExact = 1e-9;
  EXPECT_LT((offset.translation() - s.camera.mount_offset_m).norm(), kExact);
  EXPECT_LT((thetaU(offset.linear()) * 180 / M_PI - s.camera.mount_offset_deg).norm(), 1e-7);
  // No offset: the model as compiled.
  const Scenario plain = parseScenario("name: x\n", fs::path(kSourceDir) / "scenarios" / "x.yaml");
  const ModelPtr same = trueWorldModel(*nominal, plain);
  EXPECT_EQ(same->cam_pos[3 * cam], nominal->cam_pos[3 * cam]);
  EXPECT_EQ(same->cam_quat[4 * cam + 1], nominal->cam_quat[4 * cam + 1]);
}

TEST(TrueWorldModel, LightingScalesWhatTheCameraSees) {
  const auto meanOf = [](const std::string& lighting) {
    const Scenario s = parseScenario("name: x\n" + lighting, fs::path(kSourceDir) / "scenarios" / "x.yaml");
    const ModelPtr m = trueWorldModel(*loadModel(s.modelPath()), s);
    World w(m);
    w.reset(s.initialQ());
    w.setObjectPose(s.objectPose());
    w.syncPositions();
    OffscreenRenderer r(*m);
    const cv::Mat& img = r.render(*m, w.data(), requireId(*m, mjOBJ_CAMERA, s.camera.name), 656, 492);
    return cv::mean(img);
  };
  const cv::Scalar base = meanOf(""), dim = meanOf("lighting:\n  scale: 0.3\n  ambient_scale: 0.3\n"),
                   red = meanOf("lighting:\n  colour: [1, 0.5, 0.5]\n");
  EXPECT_LT(dim[0] + dim[1] + dim[2], 0.6 * (base[0] + base[1] + base[2]));
  // BGR: red keeps its channel, loses blue and green.
  EXPECT_NEAR(red[2], base[2], 1.0);
  EXPECT_LT(red[0], base[0] - 5.0);
  EXPECT_LT(red[1], base[1] - 5.0);
}

TEST(RunScenario, ZeroExposureIsTodaysImageAndBlurKeepsTheFrameRate) {
  const auto runWith = [](const std::string& camera) {
    const Scenario s = parseScenario("name: x\ncamera:\n" + camera + "stop:\n  duration_s: 1.5\n",
                                     fs::path(kSourceDir) / "scenarios" / "x.yaml");
    RunResult r = runScenario(s);
    return std::pair{traceCsv(r, s), r};
  };
  const auto [plain, plain_r] = runWith("  rate_hz: 25\n");
  const auto [zero, zero_r] = runWith("  exposure_s: 0\n  blur_subframes: 8\n");
  EXPECT_EQ(plain, zero);  // no exposure: byte for byte the instantaneous camera's run
  const auto [blurred, blurred_r] = runWith("  exposure_s: 0.03\n  blur_subframes: 4\n");
  EXPECT_EQ(blurred_r.frames, plain_r.frames);  // subframes are not frames
  EXPECT_NE(blurred, plain);
  // Each frame's observation comes at the end of its exposure, stamped at its middle: the first
  // control cycle waits for the first exposure to end.
  ASSERT_FALSE(blurred_r.trace.empty());
  EXPECT_GE(blurred_r.trace.front().t, 0.03 - 1e-9);
  EXPECT_NEAR(plain_r.trace.front().t, 0.0, 1e-12);
  // An exposure of fewer steps than renders (0.7 ms: one step, 4 renders asked, 2 made): still every frame.
  const auto [short_exposure, short_r] = runWith("  exposure_s: 0.0007\n  blur_subframes: 4\n");
  EXPECT_EQ(short_r.frames, plain_r.frames);
  EXPECT_EQ(short_r.trace.size(), plain_r.trace.size());
}

TEST(RunScenario, EveryCameraEffectIsDeterministicForASeed) {
  // realistic_camera (noise, JPEG, lens, calibration and mounting errors) with blur, auto-exposure and dim lights.
  const auto runWith = [](std::uint64_t seed) {
    Scenario s = loadScenario(fs::path(kSourceDir) / "scenarios" / "realistic_camera.yaml",
                              {"camera.exposure_s=0.02", "camera.auto_exposure_target_dn=110", "lighting.scale=0.5",
                               "stop.duration_s=1.2"});
    s.seed = seed;
    const RunResult r = runScenario(s);
    return traceCsv(r, s);
  };
  const std::string a = runWith(1), b = runWith(1), c = runWith(2);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);  // another seed, other sensor noise
}

// perception.ideal.aruco_bands: a marker in one is decided by ArUco on a frame
// rendered for it (the estimate then carries ArUco's error); out of every band
// ideal perception renders nothing and its exact estimate stays exact.
TEST(RunScenario, IdealPerceptionLetsArucoDecideInItsBandsOnly) {
  const auto runWith = [](const std::string& band, bool follow = false) {
    const Scenario s = parseScenario("name: x\nperception:\n  mode: ideal\n  follow_markers: " +
                                         std::string(follow ? "true" : "false") + "\n  ideal:\n    aruco_bands: [" + band +
                                         "]\nstop:\n  duration_s: 1.0\n",
                                     fs::path(kSourceDir) / "scenarios" / "x.yaml");
    return runScenario(s);
  };
  // The hand plate in the band at every view (0-90 deg of incidence), and in one it never reaches.
  const RunResult aruco = runWith("{marker: 582, from_deg: 0, to_deg: 90}");
  const RunResult ideal = runWith("{marker: 582, from_deg: 89, to_deg: 90}");
  ASSERT_FALSE(aruco.trace.empty());
  ASSERT_FALSE(ideal.trace.empty());
  EXPECT_GT(aruco.stages.render, 0.0);
  EXPECT_EQ(ideal.stages.render, 0.0);
  // The controller's translation error against the truth's: equal with exact
  // ideal perception, apart by ArUco's pose error (0.1-1 mm at 0.6 m) with ArUco's hand.
  const auto gap = [](const RunResult& r) { return std::abs(r.trace.back().e.head<3>().norm() - r.trace.back().true_err_t); };
  EXPECT_LT(gap(ideal), 1e-9);
  EXPECT_GT(gap(aruco), 1e-6);
  EXPECT_LT(gap(aruco), 5e-3);
  // With following (the default), ArUco decides until both markers are found;
  // then it would follow them, so their bands no longer apply and ideal
  // perception's exact estimate stands at the end.
  const RunResult followed = runWith("{marker: 582, from_deg: 0, to_deg: 90}", true);
  EXPECT_GT(followed.stages.render, 0.0);
  EXPECT_GT(followed.camera_region_frames, 0);  // band frames, rendered around the markers
  EXPECT_LT(4 * followed.camera_region_frames, aruco.camera_region_frames);
  EXPECT_LT(gap(followed), 1e-9);
}

// The truth/belief wall: a controller is given the intrinsics the robot
// believes (the true ones with perception.calibration's error), as the
// detector is, never the camera's true ones.
TEST(RunScenario, ControllersAreGivenTheBelievedIntrinsicsNotTheTrueOnes) {
  Scenario s = loadScenario(fs::path(kSourceDir) / "scenarios" / "pregrasp.yaml",
                            {"perception.mode=ideal", "stop.duration_s=0.2", "perception.calibration.focal_scale=1.05",
                             "perception.calibration.principal_offset_px=[3, -2]"});
  const ModelPtr model = loadModel(s.modelPath());
  const int cam = mj_name2id(model.get(), mjOBJ_CAMERA, s.camera.name.c_str());
  ASSERT_GE(cam, 0);
  const CameraIntrinsics truth = intrinsicsFromModel(*model, cam, s.camera.width, s.camera.height);
  CameraIntrinsics given{};
  RunOptions opt;
  opt.controller = [&given](ModelPtr nominal, const ControlParams& p) -> std::unique_ptr<Controller> {
    given = p.K;
    return std::make_unique<ServoController>(nominal, p);
  };
  (void)runScenario(model, s, opt);
  EXPECT_DOUBLE_EQ(given.fx, truth.fx * 1.05);
  EXPECT_DOUBLE_EQ(given.fy, truth.fy * 1.05);
  EXPECT_DOUBLE_EQ(given.cx, truth.cx + 3);
  EXPECT_DOUBLE_EQ(given.cy, truth.cy - 2);
}

// While the controller seeks a view (ControlOutput::seeking_view), the stop
// rule does not hold on a remembered pose: a controller at the goal on its
// hand memory from the first cycle ends converged_remembered one hold after
// it stops seeking, and never while it seeks.
TEST(RunScenario, AStopOnMemoryWaitsWhileTheControllerSeeksAView) {
  const Scenario s = loadScenario(fs::path(kSourceDir) / "scenarios" / "pregrasp.yaml",
                                  {"perception.mode=ideal", "stop.duration_s=3"});
  struct AtTheGoalOnMemory : Controller {
    explicit AtTheGoalOnMemory(double seek_until) : seek_until_(seek_until) {}
    ControlOutput step(const ControlInput& in) override {
      ControlOutput out;
      out.qdot = VecX::Zero(in.joints.q().size());
      out.hand_active = true;  // e = 0: at the goal
      out.columns.set(kColumnHandRemembered, 1);
      out.seeking_view = in.t < seek_until_;
      return out;
    }
    double seek_until_;
  };
  const auto run = [&s](double seek_until) {
    RunOptions opt;
    opt.controller = [seek_until](ModelPtr, const ControlParams&) -> std::unique_ptr<Controller> {
      return std::make_unique<AtTheGoalOnMemory>(seek_until);
    };
    return runScenario(s, opt);
  };
  const RunResult plain = run(0.0), seeking = run(1.0), always = run(1e9);
  ASSERT_EQ(plain.status, RunStatus::ConvergedRemembered);
  EXPECT_LT(plain.time_to_converge_s, 0.05);
  EXPECT_EQ(plain.seeking_view_s, 0.0);
  ASSERT_EQ(seeking.status, RunStatus::ConvergedRemembered);
  EXPECT_GE(seeking.time_to_converge_s, 1.0);
  EXPECT_LT(seeking.time_to_converge_s, 1.05);
  EXPECT_NEAR(seeking.sim_time_s, seeking.time_to_converge_s + s.stop.converged_hold_s, 0.05);
  EXPECT_NEAR(seeking.seeking_view_s, 1.0, 0.05);
  EXPECT_EQ(always.status, RunStatus::Timeout);
}

// A controller's own trace columns (Controller::columns()) follow the loop's
// in trace.csv, an empty field in a cycle that sets none; a name that would
// break the CSV or repeat a column is refused before the run.
TEST(RunScenario, AControllersOwnColumnsFollowTheLoopsInTheTrace) {
  const Scenario s = loadScenario(fs::path(kSourceDir) / "scenarios" / "pregrasp.yaml",
                                  {"perception.mode=ideal", "stop.duration_s=0.5"});
  struct Counting : Controller {
    explicit Counting(std::vector<std::string> names) : names_(std::move(names)) {}
    int cycles = 0;
    ControlOutput step(const ControlInput& in) override {
      ControlOutput out;
      out.qdot = VecX::Zero(in.joints.q().size());
      if (++cycles % 2 == 0) out.columns.set("my_cycle", cycles);  // every other cycle only
      return out;
    }
    std::vector<std::string> columns() const override { return names_; }
    std::vector<std::string> names_;
  };
  RunOptions opt;
  opt.controller = [](ModelPtr, const ControlParams&) -> std::unique_ptr<Controller> {
    return std::make_unique<Counting>(std::vector<std::string>{"my_cycle"});
  };
  const RunResult r = runScenario(s, opt);
  ASSERT_EQ(r.extra_columns, std::vector<std::string>{"my_cycle"});
  const std::string header = traceCsvHeader(r.extra_columns);
  EXPECT_EQ(header.substr(header.size() - std::string(",both_visible,my_cycle\n").size()), ",both_visible,my_cycle\n");
  ASSERT_GE(r.trace.size(), 4u);
  const std::string odd = traceCsvRow(r.trace[0]), even = traceCsvRow(r.trace[1]);
  EXPECT_EQ(odd.substr(odd.size() - 2), ",\n");      // cycle 1 set nothing: an empty field
  EXPECT_EQ(even.substr(even.size() - 3), ",2\n");   // cycle 2 set 2

  for (const std::string bad : {"my,cycle", "time", "jla_torso_1", "", "dup", "gaze_active"}) {
    RunOptions o;
    o.controller = [bad](ModelPtr, const ControlParams&) -> std::unique_ptr<Controller> {
      return std::make_unique<Counting>(bad == "dup" ? std::vector<std::string>{"a", "a"} : std::vector<std::string>{bad});
    };
    EXPECT_THROW((void)runScenario(s, o), InputError) << bad;
  }
}

// A detector of the user's (RunOptions::detector) is made from the believed
// intrinsics, sees every image, and replaces ArUco: a detector that is ArUco
// gives the built-in run's trace byte for byte, one that finds nothing leaves
// the robot without its markers.
TEST(RunScenario, AUsersDetectorReplacesArucoAndIsGivenTheBelievedIntrinsics) {
  const Scenario s = loadScenario(fs::path(kSourceDir) / "scenarios" / "pregrasp.yaml",
                                  {"perception.mode=aruco", "stop.duration_s=1", "perception.calibration.focal_scale=1.02"});
  const ModelPtr model = loadModel(s.modelPath());
  const int cam = mj_name2id(model.get(), mjOBJ_CAMERA, s.camera.name.c_str());
  const CameraIntrinsics truth = intrinsicsFromModel(*model, cam, s.camera.width, s.camera.height);
  struct Counted : Detector {
    Counted(const DetectorParams& p, int& calls) : aruco(p.K, p.hand, p.object), calls_(calls) {}
    Observations detect(const cv::Mat& bgr, double stamp) override {
      ++calls_;
      return aruco.detect(bgr, stamp);
    }
    void reset() override { aruco.reset(); }
    ArucoPerception aruco;
    int& calls_;
  };
  int calls = 0;
  CameraIntrinsics given{};
  RunOptions opt;
  opt.detector = [&](const DetectorParams& p) -> std::unique_ptr<Detector> {
    given = p.K;
    return std::make_unique<Counted>(p, calls);
  };
  const RunResult mine = runScenario(model, s, opt);
  const RunResult builtin = runScenario(model, s);
  EXPECT_DOUBLE_EQ(given.fx, truth.fx * 1.02);
  EXPECT_GT(mine.frames, 10);  // 25 Hz over 1 s
  EXPECT_EQ(calls, mine.frames);
  ASSERT_EQ(mine.trace.size(), builtin.trace.size());
  for (size_t i = 0; i < mine.trace.size(); ++i) ASSERT_EQ(traceCsvRow(mine.trace[i]), traceCsvRow(builtin.trace[i])) << i;

  struct Blind : Detector {
    Observations detect(const cv::Mat&, double) override { return {}; }
  };
  RunOptions blind;
  blind.detector = [](const DetectorParams&) -> std::unique_ptr<Detector> { return std::make_unique<Blind>(); };
  const RunResult none = runScenario(model, s, blind);
  EXPECT_EQ(none.status, RunStatus::Lost);
  ASSERT_FALSE(none.trace.empty());
  for (const TraceRow& row : none.trace) {
    EXPECT_FALSE(row.both_visible);
    EXPECT_FALSE(row.hand_active);
  }
}

// A user's controller that fills only qdot (no avoidance activations) still
// gets a full trace row, and one that throws stops the robot with status
// fault and its message, never a crash.
TEST(RunScenario, AControllerThatThrowsEndsTheRunWithAFault) {
  const Scenario s = loadScenario(fs::path(kSourceDir) / "scenarios" / "pregrasp.yaml",
                                  {"perception.mode=ideal", "stop.duration_s=2"});
  struct Throwing : Controller {
    int cycles = 0;
    ControlOutput step(const ControlInput& in) override {
      if (++cycles > 10) throw std::runtime_error("my law diverged");
      ControlOutput out;
      out.qdot = VecX::Zero(in.joints.q().size());
      return out;
    }
  };
  RunOptions opt;
  opt.controller = [](ModelPtr, const ControlParams&) -> std::unique_ptr<Controller> { return std::make_unique<Throwing>(); };
  const RunResult r = runScenario(s, opt);
  EXPECT_EQ(r.status, RunStatus::Fault);
  EXPECT_NE(r.message.find("my law diverged"), std::string::npos) << r.message;
  ASSERT_EQ(r.trace.size(), 10u);
  const auto fields = [](const std::string& line) { return std::count(line.begin(), line.end(), ',') + 1; };
  for (const TraceRow& row : r.trace) EXPECT_EQ(fields(traceCsvRow(row)), fields(traceCsvHeader()));
}

// A run that converges with the hand through a distractor (the simulation's
// are never touched) is no success: exit 1, as for a run that did not
// converge, while metrics.json says converged and why it does not count.  The
// same run without the post exits 0.
TEST(RunToDirectory, ARunConvergedThroughADistractorExitsOne) {
  // A post through the fingers at pregrasp's goal (feasibility_test.cpp's), clear of the camera's view of the plates.
  const std::string post = "distractors=[{shape: cylinder, size_m: [0.03, 0.03, 0.4], position: [0.644, 0.002, 0.85]}]";
  for (const bool with_post : {true, false}) {
    std::vector<std::string> sets = {"perception.mode=ideal"};
    if (with_post) sets.push_back(post);
    const Scenario s = loadScenario(fs::path(kSourceDir) / "scenarios" / "pregrasp.yaml", sets);
    const fs::path dir = fs::temp_directory_path() / ("reemvs_obstructed_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    RunDirectoryOptions o;
    o.quiet = true;
    o.plots = false;
    const int code = runToDirectory(loadModel(s.modelPath()), s, dir, o);
    std::ifstream in(dir / "metrics.json");
    const nlohmann::json m = nlohmann::json::parse(in);
    EXPECT_EQ(m["status"], "converged") << with_post;
    if (with_post) {
      EXPECT_EQ(code, 1);
      EXPECT_EQ(m["feasibility"]["reason"], "obstructed");
    } else {
      EXPECT_EQ(code, 0);
      EXPECT_TRUE(m["feasibility"]["feasible"].get<bool>());
    }
    fs::remove_all(dir);
  }
}

// Exit code 3 says an output could not be written, nothing else: a run that
// fails for another reason once its directory exists (a controller whose
// constructor throws) raises that error, and the directory stays marked.
TEST(RunToDirectory, AnErrorThatIsNoWriteFailureIsNotOutputsIncomplete) {
  const Scenario s = loadScenario(fs::path(kSourceDir) / "scenarios" / "pregrasp.yaml",
                                  {"perception.mode=ideal", "stop.duration_s=0.5"});
  const fs::path dir = fs::temp_directory_path() / ("reemvs_throwing_ctor_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  RunDirectoryOptions o;
  o.quiet = true;
  o.plots = false;
  o.controller = [](ModelPtr, const ControlParams&) -> std::unique_ptr<Controller> {
    throw std::runtime_error("my controller cannot start");
  };
  EXPECT_THROW(runToDirectory(loadModel(s.modelPath()), s, dir, o), std::runtime_error);
  EXPECT_TRUE(fs::exists(dir / "INCOMPLETE"));
  fs::remove_all(dir);
}
