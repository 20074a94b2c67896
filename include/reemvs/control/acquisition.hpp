#pragma once
// What the controller does beyond the paper's laws, each a
// scenario switch (`robust.*`), on by default; the paper's behaviour is every
// switch off:
//  - limit_guard: no joint of any task is driven past its limit less a margin
//    (limit_guard.hpp), the neck included;
//  - object_memory: the can is static, so when the object marker is not seen
//    its last detected pose, stored in the world frame through the kinematic
//    model at the image's encoder readings, stands in for it (carried through
//    the neck and torso motion);
//  - hand_memory: when no hand marker is seen (the hand turned so that every
//    marker is at a grazing angle, or covered), the hand task goes on with the
//    hand pose of the kinematic model, corrected by the offset between the
//    hand last seen and where the model put it at that image's readings (the
//    calibration error then measured, encoder bias included); it is exact
//    for a constant offset and drifts as the arm moves away from the pose
//    where it was measured, until a marker shows again;
//  - acquisition: while a marker is not seen (never, or lost beyond the hold
//    time) the hand task waits (zero command) and the gaze task looks for it:
//    at where the kinematic model puts the hand, and, for an object never
//    seen, over a bounded head scan (HeadScan); the run ends `lost` only when
//    the markers have not been acquired for acquisition_timeout_s; with
//    acquisition_reach, until the hand is first seen, the hand task servoes the
//    model's hand toward the goal (which brings it into view); with
//    acquisition_clear, an object the scan has not found along the table's
//    row while the model's hand is in the image is looked for with the arm
//    moved out of the view.
#include <map>
#include <optional>
#include <string>
#include <utility>

#include "reemvs/core/pose.hpp"
#include "reemvs/control/limit_guard.hpp"

namespace reemvs {

// How far the motor loop carries a joint past the point the limit guard
// servoes it to (rad): the head's velocity loop sags 7 mrad toward head_2's
// limit while its integrator takes up the growing gravity torque as the head
// tilts down (hand_only_joint_limit, measured; the arm and torso loops, 40x
// and 75x stiffer, less than 1 mrad).  Added to a stated bias bound.
inline constexpr double kGuardOvershootRad = 0.01;

struct RobustParams {
  LimitGuardParams limit_guard{};  // its margin: the hand task's joints
  // The neck's margin (rad), smaller: the neck carries no encoder bias in the
  // shipped scenarios, and the pregrasp scene needs head_2 within 0.015 rad
  // of its limit to see both markers (pregrasp starts at 0.77 of 0.785).
  double neck_limit_margin = 0.01;
  bool object_memory = true;
  bool hand_memory = true;
  bool acquisition = true;
  // Acquisition that acts: until the hand is first seen, the hand task runs on
  // the kinematic model's hand (its status remembered), moving it toward its
  // goal next to the object, in view, instead of waiting for the head to find it.
  bool acquisition_reach = true;
  // Acquisition that clears the view: once the head's scan has gone along
  // the table's row without finding the object, while the object has never
  // been seen and the kinematic model puts the hand in the image (where it
  // can hide the can: hard.yaml --seed 47 draws 2 and 8 had the lid under the
  // palm from the first image, and the scan never found it), the arm moves in
  // joint space toward kClearArmPose (out of the head camera's view) until
  // the model's hand has left the image or the object is seen.  After the
  // row, not at once: a can the scan finds by itself (2-7 s on hard.yaml's
  // draws) is found with the arm where it was.
  bool acquisition_clear = true;
  double acquisition_timeout_s = 15.0;  // s, markers not both seen for this long: the run ends lost
  // ... raised, when set, to the time the head scan takes to cover its box
  // once from the start (HeadScan::coverageTime) plus kHandAfterScanS: a run
  // does not give up before the scan has looked everywhere it would.  It is
  // computed once, from the neck's start: a later search (a marker lost with
  // its memory off) that starts elsewhere may need up to a leg more (6 s with
  // the default box), and a controller of your own is given the same time.
  // (The trace's head readings show where the scan went.)
  bool acquisition_timeout_from_scan = true;
  // The head scan's box (rad): head_1 (pan) and head_2 (tilt, + looks down).
  // The default covers the counter in front of and to the right of REEM
  // from the 2013 poses (head_1 -0.3/-0.4, head_2 0.47).
  Vec2 scan_pan{-0.9, 0.3};
  Vec2 scan_tilt{0.25, 0.7};
  // The hand's markers kept facing the camera through the hand task's
  // redundancy (hand_view.hpp): when the best face is seen beyond
  // hand_view_deg from its normal, the torso and arm move in the hand task's
  // null space at hand_view_gain (1/s) to bring it back.  Off by default: it
  // changes the configuration every run converges to.  hand_view_deg: below
  // the set's gates (60 and 70 deg, markers.hpp) with room for the approach
  // (faces at 45-55 deg keep the rig's accuracy, aruco_perception.hpp).  The
  // gain: the null space keeps about a tenth of the gradient
  // (tests/control/hand_view_test.cpp), so it is
  // high; on hard.yaml's draw 13 (scenarios/hand_view.yaml) gain 2 converges
  // on detections (1.7 mm from the goal in truth) where without it the hand is
  // remembered, and gain 8 took 53 s instead of 28 s on draw 27 (an earlier
  // variant; docs/measurements.md).  The descent shares the velocity bound
  // with the hand's command (scaleToBounds scales them together), so a large
  // gain slows the hand task too.
  // A memory (object_memory, hand_memory) takes a detection only when it
  // agrees with what it holds (MarkerMemory); one that does not is taken once
  // kConfirmDetections in a row agree with each other.
  bool memory_gate = true;
  bool hand_view = false;
  double hand_view_deg = 45.0;
  double hand_view_gain = 2.0;
  // The end configuration chosen for the view (view_plan.hpp): from the
  // first look at the object while the hand task runs (and again when the
  // believed goal or the hand's measured offset moves by 3 cm or 10 deg), the torso and arm configuration
  // that puts the hand at the goal with a face and the object seen nearest
  // their normals, unhidden by the robot, is driven to in the hand task's
  // null space at view_plan_gain (1/s).  On hard.yaml 23 of 25 feasible
  // draws succeed with it (seed 29; 23 of 25 on seed 31) against 17 of 26
  // without, on robustness_robust.yaml 60 of 60 against 54
  // (docs/measurements.md, session 20); the robust campaigns turn it
  // on.  Off by default, as the hand view: on, every run converges to another
  // configuration, and the paper scenarios keep the defaults of the other
  // switches.
  bool view_plan = false;
  double view_plan_gain = 1.0;
  // With view_plan: a view judged at the goal before the configuration
  // reached it (the null space carried the posture along another branch of
  // the arm's solutions) is not refuted but gone to in joint space, once in a
  // run, the hand leaving the goal and servoed back to it there
  // (servo_controller.hpp's kReconfigureGain).
  bool view_plan_reconfigure = true;
  // The encoder calibration tolerance the robot is told (encoders.bias_bound_rad
  // and bias_bound_by_joint_rad; rad, by joint name, absent = none stated): a
  // specification, like the nominal model, not the true bias.
  std::map<std::string, double> bias_bound;

  // The guard's margin on a joint: the configured one (limit_guard.margin, or
  // neck_limit_margin on the neck), raised to the joint's bias bound plus
  // kGuardOvershootRad where a bound is stated.  With a bias |b| <= bound the
  // true joint then stays at least (margin - |b| - overshoot) >= 0 inside.
  double guardMargin(const std::string& joint, bool neck) const;
};

// A remembered pose (the object in the believed world frame, or the hand's
// offset from the model) updated from detections that can be trusted: one
// that disagrees with the memory by more than kAgreeM or kAgreeRad (a pose
// flipped by the planar ambiguity for one image, a marker half covered by the
// hand as it enters it: hard.yaml draw 23 kept a lid pose 61 deg off from one
// image and converged 89 mm from the goal in truth) is not taken; the memory
// stands in for it, until kConfirmDetections consecutive detections agree
// with each other (the marker did move, or the memory was the wrong one).
// After an occlusion under torso bias the first detections may be refused
// too (the lid's memory measured 24-34 mm off on hard.yaml): they are taken
// at the third, 0.12 s later.  Nothing ages a memory: a marker whose
// detections scatter beyond kAgreeM from image to image is held at the last
// one taken until three agree.
class MarkerMemory {
 public:
  // 3 cm and 10 deg: far above what the believed camera pose drifts between
  // two images (a few mm at the 0.2 rad/s bound), far below a flip (30-90 deg).
  static constexpr double kAgreeM = 0.03;
  static constexpr double kAgreeRad = 10.0 * M_PI / 180.0;
  static constexpr int kConfirmDetections = 3;  // 0.12 s at 25 Hz

  // A detection's pose; true when the memory took it.  With gate false every
  // detection is taken (the memory is the last detection).
  bool offer(const Pose& x, bool gate);
  const std::optional<Pose>& value() const { return value_; }

 private:
  std::optional<Pose> value_, candidate_;
  int candidate_count_ = 0;
};

// The paper's behaviour: every switch off.
RobustParams paperBehaviour();

// The arm's configuration that acquisition_clear moves toward: the 2013
// initial_grasp_pose_step1's (reem13_parameters.md), the arm lowered beside
// the torso, out of the head camera's view (start_step1.yaml: no marker in
// view).  Joints not listed (the torso) are held.  arm_right_1's -0.75 lies
// inside the guard's margin (its limit -0.785 + 0.06): the guard holds it
// at -0.725, and the move ends sooner anyway, once the hand has left the image.
inline constexpr std::pair<const char*, double> kClearArmPose[] = {
    {"arm_right_1", -0.75}, {"arm_right_2", 0.7}, {"arm_right_3", 0.8}, {"arm_right_4", 1.8},
    {"arm_right_5", 0.0},   {"arm_right_6", 0.0}, {"arm_right_7", 0.0}};

// After the scan has found the object, the time allowed to see the hand too
// (s): from the step1 start the hand is seen 1.84 s after the can
// (Regression.AcquisitionFromStepOneSeesBothMarkers: 0.48 s, then 2.32 s),
// allowed 2.5 times that, rounded up.
inline constexpr double kHandAfterScanS = 5.0;

// The acquisition time-out a run is given (s): robust.acquisition_timeout_s,
// raised with acquisition_timeout_from_scan to a whole scan from the neck's
// start `head` (head_1, head_2) at the gaze's velocity bound plus kHandAfterScanS.
double acquisitionTimeout(const RobustParams& p, const Vec2& head, double vmax);

// A bounded head scan, in a coverage order that starts where a can is likely:
// the box's lower row first (tilt max: the table in front of the robot), from
// its pan-min end (REEM's right, the working arm's side, where the 2013
// counter is), across to pan max; then the row above, back; and round again.
// Corner to corner at the velocity bound.
class HeadScan {
 public:
  explicit HeadScan(const RobustParams& p) : pan_(p.scan_pan), tilt_(p.scan_tilt) {}
  // The neck velocity (head_1, head_2) toward the current corner at neck
  // position `head` (rad), at most vmax per joint; moves on to the next
  // corner when within kReached of it.
  Vec2 velocity(const Vec2& head, double vmax);
  void reset() { started_ = false, next_ = 0, corners_reached_ = 0; }
  // The lower row (the table, where a can is likely) has been gone along
  // once: its two corners reached since the scan started.
  bool tableRowCovered() const { return corners_reached_ >= 2; }

  static constexpr double kReached = 0.02;  // rad: a corner counts as reached (a tenth of the 0.2 rad/s bound x 1 s)

  // How long this scan takes, from neck position `head` at the velocity
  // bound vmax, to reach its first corner and go round all four back to it:
  // its own law (velocity()) integrated at kCoverageStepS.  The scan itself is
  // not advanced.
  double coverageTime(const Vec2& head, double vmax) const;
  // s: 2 ms, twice the default physics step; a corner counts within kReached
  // (0.02 rad, 0.1 s of travel at the 0.2 rad/s bound), far above a step's
  // 0.4 mrad.
  static constexpr double kCoverageStepS = 0.002;
  static constexpr double kCoverageSlackS = 60.0;  // s: the bound's room for the corners' approach (4 x 0.8 s at most)

 private:
  Vec2 corner(int k) const;
  Vec2 pan_, tilt_;
  bool started_ = false;
  int next_ = 0;
  int corners_reached_ = 0;
};

}  // namespace reemvs
