#pragma once
// The feasibility oracle (harder-world issue): before a run, on the true
// model (the simulator's, never a controller's), is there a joint
// configuration of the hand task's joints inside the box the limit guard
// lets them reach in truth (the limits less its margins, shifted by the
// scenario's encoder bias) that puts the hand marker at the goal, and a neck
// pose inside the neck's box from which both markers are in
// the image with a margin, by the scenario's sight rules (perception.ideal:
// incidence, size; occlusion by the scene's geometry, the robot's own
// included; with ArUco and a hand marker set, a member counts only within
// its gate in the set, memberGateDeg (markers.hpp), which the built-in
// detector applies)?  A draw that is not is no test of a controller: `report`
// counts it apart and computes the success rate over the feasible draws.
//
// First, whether the goal is one a hand can take at all: the simulation's
// distractors are never touched (no contacts), so a hand can converge
// through one; a goal at which the hand's geoms (those fixed to the hand
// marker's body) would pass through a distractor's shape is "obstructed",
// whatever the run does (points kObstructionSpacingM apart over each geom,
// tested against each box or cylinder; hard.yaml draws 1 in 30 such goals:
// seed 29's draw 17, the fingers 16 mm into a box; seed 31's draw 20, the
// palm 16 mm into a cylinder).  As the view, it is judged with the
// distractors where they stand at the run's end (a run stopped earlier, on
// convergence, may have met another scene: campaign draws keep theirs for the
// whole run), and for the hand only: the forearm's place depends on the
// configuration, which the search below may choose round a distractor.  The
// verdict leaves the reach unsearched (reach errors NaN, no configuration).
//
// Reach: damped least squares on the hand-marker site's pose (MuJoCo's site
// Jacobian), joints clipped into their box each step, from the scenario's
// start and from kRestarts configurations drawn in the box (seeded by the
// scenario's seed); reached when the residual is below kReachTranslationM and
// kReachRotationRad.  View: at each configuration reached, a grid over the
// neck's box (kNeckGridStepRad); the first neck pose that sees both markers.
// Both are sufficient tests of feasibility and necessary only up to the
// search: a goal reached by none of the starts is called unreachable, and a
// view that only a narrow set of torso configurations gives could be missed.
// report therefore counts a success as a success whatever the oracle said
// (hard.yaml, seed 29: its 4 infeasible draws, all unreachable, timed out
// 18-30 mm from the goal; no draw it called infeasible succeeded; seed 31's
// draw 3, called unreachable with 8 restarts, succeeded: kRestarts).
#include <string>

#include "reemvs/core/pose.hpp"
#include "reemvs/scenario/scenario.hpp"
#include "reemvs/sim/mujoco.hpp"

namespace reemvs {

// The reason of a goal no real hand could take (below): no success counts there.
inline constexpr const char* kReasonObstructed = "obstructed";

struct Feasibility {
  bool feasible = true;
  // "" when feasible; "obstructed" (the hand at the goal would pass through a
  // distractor: the simulation lets it, no real hand could), "unreachable" (no
  // configuration puts the hand at the goal) or "not_in_view" (one does, but
  // from no neck pose are both markers seen).
  std::string reason;
  std::string detail;                                 // a sentence
  double reach_error_t_m = 0, reach_error_r_rad = 0;  // the best configuration's residual
  VecX q;                                             // the configuration found (every joint; the neck's that sees both)
  // The hand at the goal would pass through a distractor: not even a run that converged is a success.
  bool obstructed() const { return !feasible && reason == kReasonObstructed; }
};

// Reached: within these of the goal (the IK converges to rounding where a goal is reachable).
inline constexpr double kReachTranslationM = 0.001;
inline constexpr double kReachRotationRad = 0.5 * M_PI / 180.0;
// Starts beyond the scenario's own, drawn uniformly in the joints' boxes:
// with 8, hard.yaml --seed 31's draw 3 was called unreachable (30 mm short)
// where the view plan's run converged; 32 find it, and leave seed 29's 4 and
// seed 31's other 5 unreachable (15-75 mm short, as with 64).
inline constexpr int kRestarts = 32;
// The hand's geoms are tested against the distractors at points about this
// far apart (m) over each: a distractor's edge or corner entering the hand by
// less than about this can be missed (a graze).
inline constexpr double kObstructionSpacingM = 0.005;
// The neck grid's step (rad): 1.1 deg, a few px of image motion at the markers' distances.
inline constexpr double kNeckGridStepRad = 0.02;
// Both markers' corners this far inside the image (px): the quiet zone of a
// marker 40 px wide, which ArUco needs to find its border.
inline constexpr double kViewMarginPx = 5.0;

// `compiled`: the scenario's compiled model (the true world is made from it
// as the run makes it: trueWorldModel).
Feasibility checkFeasibility(const Scenario& s, const mjModel& compiled);

}  // namespace reemvs
