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
//    model's hand toward the goal (which brings it into view).
#include <map>
#include <string>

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
  double acquisition_timeout_s = 15.0;  // s, markers not both seen for this long: the run ends lost
  // ... raised, when set, to the time the head scan takes to cover its box
  // once from the start (HeadScan::coverageTime) plus kHandAfterScanS: a run
  // does not give up before the scan has looked everywhere it would.
  bool acquisition_timeout_from_scan = true;
  // The head scan's box (rad): head_1 (pan) and head_2 (tilt, + looks down).
  // The default covers the counter in front of and to the right of REEM
  // from the 2013 poses (head_1 -0.3/-0.4, head_2 0.47).
  Vec2 scan_pan{-0.9, 0.3};
  Vec2 scan_tilt{0.25, 0.7};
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

// The paper's behaviour: every switch off.
RobustParams paperBehaviour();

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
  void reset() { started_ = false; }

  static constexpr double kReached = 0.02;  // rad: a corner counts as reached (a tenth of the 0.2 rad/s bound x 1 s)

  // How long this scan takes, from neck position `head` at the velocity
  // bound vmax, to reach its first corner and go round all four back to it:
  // its own law (velocity()) integrated at kCoverageStepS.  The scan itself is
  // not advanced.
  double coverageTime(const Vec2& head, double vmax) const;
  static constexpr double kCoverageStepS = 0.002;  // s: the control period of 500 Hz

 private:
  Vec2 corner(int k) const;
  Vec2 pan_, tilt_;
  bool started_ = false;
  int next_ = 0;
};

}  // namespace reemvs
