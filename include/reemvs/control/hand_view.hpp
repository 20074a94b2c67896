#pragma once
// Beyond the paper (robust.hand_view): the hand's markers kept facing the
// camera through the hand task's redundancy.  The hand task fixes the hand's
// pose (6 of the 9 torso + arm joints); the 3 left over also move the head,
// and so the camera, around the hand.  Where the goal leaves every marker of
// the hand at a grazing view from one configuration, another one of the same
// hand pose may see a face squarely: on hard.yaml the feasibility oracle found
// faces at 48-60 deg where the controller converged with its best at 61-81
// deg, beyond the set's gate (then 60 deg for every member), and ended on its
// memory of the hand.
//
// Cost h(q) = 1/2 max(0, theta(q) - theta0)^2, theta the smallest incidence
// (the angle between a face's normal and its line of sight to the camera) over
// the hand's faces, at the hand pose detected (the controller applies it only
// while both markers are seen) and the camera of the kinematic model.  Within the hand task's null space the hand
// and its faces do not move, so theta changes only with the camera's position
// c:  d cos(theta) = n^T (I - d d^T) dc / r  (n the face's normal, d the unit
// vector from the face to the camera, r their distance; the camera's rotation
// changes nothing), hence
//     grad theta = -(1 / (r sin theta)) J_v^T (I - d d^T) n,
// J_v the camera origin's linear-velocity Jacobian in {c}.  The hand task
// adds -gain (I - J^+ J) grad h to its command (hand_task.hpp): the classical
// projector's exact null space, so the hand's error decays as without it, as
// long as velocity scaling (which scales both together) does not act.
#include <vector>

#include "reemvs/core/joints.hpp"
#include "reemvs/core/pose.hpp"
#include "reemvs/sim/kinematic_model.hpp"

namespace reemvs {

struct HandView {
  VecX gradient;             // grad h over the joints (zero when theta <= theta0)
  double incidence_rad = 0;  // theta: the best face's incidence
  int face = -1;             // which face (index into the faces given) is ranked first; -1: none given
};

// Each face's incidence as counted against its own gate (the detector's: a
// face beyond it is not used, markers.hpp's memberGateDeg): the face's
// incidence plus how much narrower its gate is than the widest given.  The
// faces are ranked by it, and the one ranked first is descended until it is
// below the threshold: a face whose gate is 10 deg narrower than the plates'
// is taken only when it is seen more than 10 deg more squarely, and kept 10
// deg further inside.  gates_rad shorter than faces (empty: the same gate for
// every face): the missing faces take the widest gate given.
double gateShortfallRad(const std::vector<double>& gates_rad, size_t k);

// cMm: the hand marker {m} in the camera's optical frame; faces: each hand
// marker's pose in {m} (the set's members; the paper's plate alone: identity);
// gates_rad: their gates (gateShortfallRad).
HandView handViewGradient(const Pose& cMm, const std::vector<Pose>& faces, const KinematicModel& model,
                          const JointSet& joints, double threshold_rad, const std::vector<double>& gates_rad = {});

// The same cost for one marker at cMx (the object's lid): the camera moved so
// that the lid, which the hand's turn must not lose, stays in front of it.
VecX markerViewGradient(const Pose& cMx, const KinematicModel& model, const JointSet& joints, double threshold_rad);

}  // namespace reemvs
