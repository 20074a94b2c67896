// The feasibility oracle (campaign/feasibility.hpp) on the shipped scene: a
// reachable goal in view, a goal out of the arm's reach, and a reachable goal
// at which the paper's plate faces away from the camera.
#include <gtest/gtest.h>

#include <filesystem>

#include "reemvs/campaign/feasibility.hpp"
#include "reemvs/core/source_dir.hpp"
#include "reemvs/perception/marker_layout.hpp"
#include "reemvs/run/runner.hpp"
#include "reemvs/sim/world.hpp"

using namespace reemvs;

namespace {
Scenario pregrasp(const std::vector<std::string>& sets = {}) {
  return loadScenario(std::filesystem::path(kSourceDir) / "scenarios" / "pregrasp.yaml", sets);
}
}  // namespace

TEST(Feasibility, PregraspIsFeasibleAndItsConfigurationReachesTheGoal) {
  const Scenario s = pregrasp();
  const ModelPtr m = loadScenarioModel(s);
  const Feasibility f = checkFeasibility(s, *m);
  ASSERT_TRUE(f.feasible) << f.detail;
  EXPECT_LT(f.reach_error_t_m, kReachTranslationM);
  EXPECT_LT(f.reach_error_r_rad, kReachRotationRad);
  // The configuration found, in a world of its own: the hand marker at the goal, every joint inside its limits.
  World w(trueWorldModel(*m, s));
  w.setObjectPose(s.objectPose());
  w.reset(f.q);
  const Pose goal = w.siteWorldPose(requireId(w.model(), mjOBJ_SITE, objectMarkerSpec(w.model()).site)) * s.goal();
  const Pose at = w.siteWorldPose(requireId(w.model(), mjOBJ_SITE, handMarkerSpec(w.model()).site));
  EXPECT_LT((at.translation() - goal.translation()).norm(), kReachTranslationM);
  for (int j = 0; j < w.robot().size(); ++j) {
    EXPECT_GT(f.q[j], w.robot().joint(j).lower) << w.robot().joint(j).name;
    EXPECT_LT(f.q[j], w.robot().joint(j).upper) << w.robot().joint(j).name;
  }
}

// The verdict is the scene's, not the start's: the head turned away at the
// start (it can turn back) and the can moved along the counter change nothing.
TEST(Feasibility, TheVerdictDoesNotDependOnWhereTheHeadStartsOrWhereTheCanIs) {
  for (const char* head : {"initial_q.head_1=0.6", "initial_q.head_1=-1.0"}) {
    const Scenario s = pregrasp({head});
    const Feasibility f = checkFeasibility(s, *loadScenarioModel(s));
    EXPECT_TRUE(f.feasible) << head << ": " << f.detail;
  }
  const Scenario moved = pregrasp({"object.position=[0.34, -0.15, 1.08]"});
  const Feasibility f = checkFeasibility(moved, *loadScenarioModel(moved));
  EXPECT_TRUE(f.feasible) << f.detail;
}

TEST(Feasibility, AGoalOutOfReachIsUnreachable) {
  // 60 cm in front of the lid and 30 cm above it: measured 300 mm from the closest configuration.
  const Scenario s = pregrasp({"goal.translation=[0.6, 0.0, 0.3]"});
  const Feasibility f = checkFeasibility(s, *loadScenarioModel(s));
  EXPECT_FALSE(f.feasible);
  EXPECT_EQ(f.reason, "unreachable");
  EXPECT_GT(f.reach_error_t_m, kReachTranslationM);
}

TEST(Feasibility, AGoalWithThePlateTurnedAwayIsNotInView) {
  // The 2013 goal turned half a turn about the marker's x: reachable, the plate facing away from every neck pose.
  const Scenario s = pregrasp({"goal.quaternion_xyzw=[0.75374, 0.04446, -0.0111, 0.6556]"});
  const Feasibility f = checkFeasibility(s, *loadScenarioModel(s));
  EXPECT_FALSE(f.feasible);
  EXPECT_EQ(f.reason, "not_in_view") << f.detail;
  EXPECT_LT(f.reach_error_t_m, kReachTranslationM);
}

// A goal at which every face of the hand marker set is seen beyond its
// member's gate from every configuration the search finds, with the plates'
// gate at 60 deg (perception.set_plate_gate_deg, the gate before session 21):
// pregrasp's goal turned 55 deg about the plate's y axis (turned in steps
// about each axis, the one turn where the gate decides: at 40 deg, which the
// search's former 9 starts called not in view, its 33 find a face within the
// gate; at 50 and 55 they find none; beyond 55-60 ideal perception's rules
// fail too).  With the built-in ArUco, which does not use a member beyond its
// gate, the draw is not in view; ideal perception's rules (to 78 deg) pass
// it; and with the plates' default gate (70 deg) ArUco's test passes it too.
TEST(Feasibility, AGoalWhoseHandFacesAreAllBeyondTheSetsGateIsNotInViewForArUco) {
  const std::vector<std::string> draw = {"perception.hand_markers=set",
                                         "goal.quaternion_xyzw=[-0.602025, 0.357889, -0.263275, 0.663451]"};
  std::vector<std::string> aruco = draw, ideal = draw, aruco_default = draw;
  aruco.push_back("perception.mode=aruco");
  aruco.push_back("perception.set_plate_gate_deg=60");
  ideal.push_back("perception.mode=ideal");
  aruco_default.push_back("perception.mode=aruco");
  const Scenario sa = pregrasp(aruco), si = pregrasp(ideal), sd = pregrasp(aruco_default);
  const Feasibility fa = checkFeasibility(sa, *loadScenarioModel(sa));
  EXPECT_FALSE(fa.feasible);
  EXPECT_EQ(fa.reason, "not_in_view") << fa.detail;
  EXPECT_NE(fa.detail.find("set gate"), std::string::npos) << fa.detail;
  EXPECT_LT(fa.reach_error_t_m, kReachTranslationM);
  const Feasibility fi = checkFeasibility(si, *loadScenarioModel(si));
  EXPECT_TRUE(fi.feasible) << fi.detail;
  const Feasibility fd = checkFeasibility(sd, *loadScenarioModel(sd));
  EXPECT_TRUE(fd.feasible) << fd.detail;
}

// The hand at pregrasp's goal: the palm centred at (0.558, -0.067, 1.113),
// the fingers' box at (0.644, 0.002, 1.093) (measured).  A post standing
// through the fingers makes the goal one no real hand can take, the
// simulation's distractors being untouchable; the same post 9 cm to the side
// (clear of the hand by more than the points' spacing), or gone before the
// run's end (where the oracle judges the scene), does not.
TEST(Feasibility, AGoalThroughADistractorIsObstructed) {
  const auto post = [](const std::string& position, const std::string& until = "") {
    return pregrasp({"distractors=[{shape: cylinder, size_m: [0.03, 0.03, 0.4], position: " + position + until + "}]"});
  };
  const Scenario through = post("[0.644, 0.002, 0.85]");
  const Feasibility f = checkFeasibility(through, *loadScenarioModel(through));
  EXPECT_FALSE(f.feasible);
  EXPECT_EQ(f.reason, "obstructed") << f.detail;
  EXPECT_NE(f.detail.find("distractor_1"), std::string::npos) << f.detail;
  const Scenario beside = post("[0.644, 0.09, 0.85]");
  const Feasibility b = checkFeasibility(beside, *loadScenarioModel(beside));
  EXPECT_NE(b.reason, "obstructed") << b.detail;
  const Scenario gone = post("[0.644, 0.002, 0.85]", ", until_s: 30");
  const Feasibility g = checkFeasibility(gone, *loadScenarioModel(gone));
  EXPECT_NE(g.reason, "obstructed") << g.detail;
}

// Every shipped scenario is a goal the robot can take (README: "Every shipped
// scenario is feasible"): a scenario edited into an infeasible one, by a
// distractor through the hand or a goal out of reach, fails here.
TEST(Feasibility, EveryShippedScenarioIsFeasible) {
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::filesystem::path(kSourceDir) / "scenarios")) {
    if (entry.path().extension() != ".yaml") continue;
    const Scenario s = loadScenario(entry.path());
    const Feasibility f = checkFeasibility(s, *loadScenarioModel(s));
    EXPECT_TRUE(f.feasible) << entry.path().filename() << ": " << f.reason << ": " << f.detail;
    ++checked;
  }
  EXPECT_GE(checked, 15);  // the shipped set (18 files when written)
}

// A box over the whole can (its lid inside; clear of the hand at the goal,
// which a box 20 cm wide and 35 cm tall would cut): the lid is hidden from every
// configuration, so the goal is not in view; the same box taken away before
// the run's end does not count, the oracle judging the scene at the end.
TEST(Feasibility, ADistractorHidingTheLidToTheEndIsNotInView) {
  const std::string box = "distractors=[{shape: box, size_m: [0.14, 0.14, 0.26], position: [0.38, -0.05, 0.85]";
  const Scenario hidden = pregrasp({box + "}]"});
  const Feasibility f = checkFeasibility(hidden, *loadScenarioModel(hidden));
  EXPECT_FALSE(f.feasible);
  EXPECT_EQ(f.reason, "not_in_view") << f.detail;
  const Scenario gone = pregrasp({box + ", until_s: 30}]"});
  ASSERT_LT(30.0, gone.stop.duration_s);
  const Feasibility g = checkFeasibility(gone, *loadScenarioModel(gone));
  EXPECT_TRUE(g.feasible) << g.detail;
}
