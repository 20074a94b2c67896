#pragma once
// Beyond the paper (robust.view_plan): the configuration the hand task ends
// in, chosen for the camera's view before the approach.
//
// The hand task (eq. 5-7) fixes the hand marker's pose at the goal, six of
// the nine torso and arm joints' freedoms; the other three decide where the
// torso carries the head, so from where the camera sees the hand's markers
// at the goal.  Left to the pseudo-inverse, the configuration the run ends
// in is whichever the path from the start reaches, and on hard.yaml it was
// often one from which every hand marker is seen beyond the set's gate (60
// deg for every member then, aruco_perception.hpp): the run then converges
// on the hand's memory, while the feasibility oracle found, for the same
// goals, configurations with a face at 48-60 deg (docs/measurements.md).
//
// The plan: once the goal is known (the object seen while the hand task
// runs), the nominal model's configurations that put the hand marker at the
// believed goal are sought by damped least squares from deterministic starts
// (the current configuration; the torso's joints over a grid of their box,
// the arm as it is; a Halton sequence over the box of every hand-task
// joint), inside the limit guard's box; of those that reach it, the one from
// whose camera centre the hand's best face and the object marker are seen
// closest to their normals (both markers' centres inside the image, neither
// hidden by the robot's own body) is kept.  The hand task then drives its null space toward it (a
// posture term, in the same exact null space as the hand view's descent,
// hand_task.hpp), so the path and the end configuration are the planned ones
// wherever the primary task allows.  At the goal, a planned view from which
// a marker stays unseen is refuted and another planned away from it
// (ServoController::seekView, ViewPlanQuery::refuted_cameras).  Only the nominal model, the encoder
// readings and the detections are used (DESIGN.md's rule).
#include <optional>
#include <vector>

#include "reemvs/control/joint_limit_avoidance.hpp"
#include "reemvs/core/camera_intrinsics.hpp"
#include "reemvs/core/joints.hpp"
#include "reemvs/core/pose.hpp"
#include "reemvs/sim/kinematic_model.hpp"

namespace reemvs {

// Reached: within these of the goal.  The plan is a posture for the null
// space, not the end pose (the hand task servoes that): a few mm and a degree
// move the camera centre by as little, a fraction of a degree of incidence.
inline constexpr double kPlanReachM = 0.002;
inline constexpr double kPlanReachRad = 1.0 * M_PI / 180.0;
// The torso grid of the starts: this many values per torso joint across its
// box (5 x 5: torso_1's 2 rad in 0.4 rad steps, where the view changes by
// tens of degrees from one end to the other).
inline constexpr int kPlanTorsoSteps = 5;
// Starts spread over the whole box of the hand task's joints (a Halton
// sequence), for the arm's other branches: on hard.yaml's draw 17 the best
// face found went from 67 to 52 deg with them (docs/measurements.md).
inline constexpr int kPlanSpreadStarts = 32;
// Above this incidence of the object marker the plan's cost grows with it
// (the lid's detection, like the hand's, worsens with the angle: the hand
// view's threshold, acquisition.hpp's hand_view_deg).
inline constexpr double kPlanObjectFreeRad = 45.0 * M_PI / 180.0;
// The room the plan leaves between the robot's own body and the object
// marker's square (its quiet zone included), for the nominal model's error
// at the arm: hard.yaml's encoder biases (up to 0.04 rad, bias_bound_rad)
// over the 0.3-0.4 m from the shoulder and elbow to the forearm that passes
// by the lid put the true forearm 12-16 mm from the model's.  The hand's
// faces get none: the hand marker's measured offset carries the hand's
// own error, and the fingers are rigid with the faces.
inline constexpr double kPlanClearanceM = 0.015;
// A marker clear of the robot only at OcclusionTest's inset points (its
// centre and corners: the detector may find it, cut) costs this much more
// than one clear as a whole: more than any difference of incidence between
// two views that both see it (under 90 deg), so a whole view loses to a
// partly hidden one only where the rest of the cost (the lid's incidence
// beyond kPlanObjectFreeRad, JLA, the distance) is 90 deg worse.
inline constexpr double kPlanPartlyHiddenRad = M_PI / 2;
// How far a view must move the camera centre from a refuted one (m).  The
// lateral move that takes the line of sight round an occluder 3-4 cm wide
// standing 15-20 cm before a marker 0.6 m from the camera (a can or box
// beside the hand, hard.yaml's distractors) is about 0.1 m; but the camera
// centres that reach a goal span a few tenths of a metre (torso and neck),
// and a view is refuted at two centres (where the camera is, where it was
// planned): with 0.1 m, hard.yaml seed 29's draw 6 had no view left within
// the set's gate after two refutations; with 0.05 m its third view, 60 deg
// on the model, saw the hand and the run converged (measured, session 20).
inline constexpr double kPlanRefutedRadiusM = 0.05;
// A planned joint inside joint-limit avoidance's zone is pushed away from
// its limit by JLA while the posture pulls it there, and the hand's
// convergence stalls (hard.yaml --seed 31 draws 8, 27, 28: time-outs with
// JLA acting at the planned configuration): each unit of activation costs as
// much as this much more incidence.  Measured on hard.yaml's seeds 29 and 31
// (docs/measurements.md, session 19): 46 / 51 with 5 deg, 45 / 51 with 10
// deg and without the term.
inline constexpr double kPlanJlaRad = 5.0 * M_PI / 180.0;

struct ViewPlanQuery {
  Pose wMm_goal;  // the believed goal of the hand marker seen (world frame)
  // The hand marker seen in the frame where the model puts it (the measured
  // calibration error): the model's marker is planned to wMm_goal * offset^-1.
  Pose offset = Pose::Identity();
  Pose wMo;       // the believed object-marker pose (world frame)
  std::vector<Pose> faces{Pose::Identity()};  // the hand's markers in the hand-marker frame
  std::vector<double> face_sides_m{0.0};      // their black squares' sides (0: the centre alone is tested)
  // Their gates (rad; empty: the same for every face): a face counts its
  // incidence plus how much narrower its gate is than the widest
  // (hand_view.hpp's gateShortfallRad), so that a view is ranked by how far
  // inside its own gate its best face is seen.
  std::vector<double> face_gates_rad;
  double object_side_m = 0.0;                 // the object marker's
  JointSet joints;                            // the hand task's joints, planned over
  JointSet neck;                              // the gaze task's (pan, tilt): pointed as the gaze would
  Vec2 gaze_desired = Vec2::Zero();           // where the gaze puts the markers' midpoint (normalised; eq. 8's s*)
  VecX lo, hi;                                // every joint's box (rad): the planned ones' and the neck's
  CameraIntrinsics K;                         // the believed intrinsics
  double margin_px = 60;                      // both markers' centres this far inside the image
  // Camera centres (world frame) of views tried at the goal from which a
  // marker the plan expected stayed unseen (something the robot has no model
  // of hides it, or the model's error does): no configuration whose camera
  // centre is within refuted_radius_m of one is planned.
  std::vector<Vec3> refuted_cameras;
  double refuted_radius_m = kPlanRefutedRadiusM;
  // The hand task's joint-limit avoidance (eq. 7's secondary task), when it
  // runs: a plan with joints in its zones costs kPlanJlaRad per unit of activation.
  std::optional<JlaParams> jla;
};

struct ViewPlan {
  bool found = false;
  VecX q;                          // the configuration (every joint: the planned ones changed)
  double hand_incidence_rad = 0;   // the incidence of the face ranked first (furthest inside its own gate)
  int hand_face = -1;              // which face that is (index into the query's faces)
  double object_incidence_rad = 0;
  int reached = 0;                 // starts that reached the goal
  Vec3 camera = Vec3::Zero();      // its camera centre (world frame), the neck pointed
};

// `scratch`: a kinematic model of the robot's own (its configuration is
// overwritten); `q_now`: the believed configuration.  At each configuration
// reached the neck is pointed, as the gaze task points it, at the midpoint
// of the two markers (eq. 8-11's fixed point, inside the neck's box), and
// the view judged from the camera there: both markers' centres inside the
// image by margin_px; then, of the hand's faces not hidden by the robot's own
// body (rays from the camera centre to a grid over each face and its quiet
// zone against the nominal model's primitive geoms: the arm across the lid
// or the hand's fingers over a face; a face clear only at its centre and
// inset corners counts kPlanPartlyHiddenRad worse), the best one's
// incidence, and the object marker's, itself not hidden by the robot (its
// grid grown by kPlanClearanceM), and no camera centre within
// refuted_radius_m of a refuted one.
ViewPlan planView(KinematicModel& scratch, const VecX& q_now, const ViewPlanQuery& query);

// The damped least squares the plan runs from each start: q's planned joints
// moved, inside their box, until the model's hand marker is at the goal
// (wMm_goal * offset^-1) within kPlanReachM and kPlanReachRad; true when it is.
bool reachGoal(KinematicModel& model, VecX& q, const ViewPlanQuery& query);

}  // namespace reemvs
