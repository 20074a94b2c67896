#pragma once
// The built-in controller of the loop (the default): the paper's laws with
// the robust switches beyond them, behind the same interface as yours
// (control/controller.hpp).
#include <deque>
#include <memory>
#include <optional>

#include "reemvs/control/acquisition.hpp"
#include "reemvs/control/controller.hpp"
#include "reemvs/control/view_plan.hpp"
#include "reemvs/sim/kinematic_model.hpp"

namespace reemvs {

// What the built-in controller computed in its last cycle, beyond
// ControlOutput: the same values as its trace columns, typed, for tests and
// programs that embed it.
struct ServoDiagnostics {
  double blend = 0;         // lbar(||e||) of eq. 4
  VecX jla;                 // activation per joint (0 outside the hand task)
  double hand_scale = 1;    // velocity-scaling factor
  bool gaze_active = false;  // the gaze task (or the head scan) commanded
  Vec2 gaze_e = Vec2::Zero();     // normalised image coordinates
  Vec2 gaze_e_px = Vec2::Zero();  // px, through the believed intrinsics
  double gaze_scale = 1;
  // What the robust switches did (control/acquisition.hpp).
  MarkerStatus object_source = MarkerStatus::Lost;  // the object pose acted on: the tracker's, or Remembered
  MarkerStatus hand_source = MarkerStatus::Lost;    // the hand pose acted on: the tracker's, or Remembered
  int saturated = 0;        // joints the limit guard held at their box's edge this cycle
  bool view_planned = false;  // a view plan (robust.view_plan) drives the hand task's null space
  bool clearing = false;      // robust.acquisition_clear moves the arm out of the camera's view
};

// The built-in controller (the default): the paper's laws, the hand task
// (PBVS, eq. 5-7, with JLA and velocity scaling) on the observed markers, or,
// with error_source kinematic, on the kinematic model and one look at the
// object (the open-loop baseline); the gaze task (IBVS, eq. 8-11) with the
// hand command fed forward; plus, switch by switch (params.robust), the
// limit guard, the object memory and marker acquisition.  With every switch
// off (paperBehaviour()) it is the 2013 controller: markers lost, no command.
class ServoController : public Controller {
 public:
  ServoController(ModelPtr nominal, ControlParams params);
  ControlOutput step(const ControlInput& in) override;
  // What the last step computed.
  const ServoDiagnostics& diagnostics() const { return d_; }
  const KinematicModel& belief() const { return belief_; }
  // The last view plan made (robust.view_plan), if any.
  const std::optional<ViewPlan>& viewPlan() const { return plan_; }
  // Planned views refuted so far at the goal (a marker stayed unseen from them).
  int viewsRefuted() const { return views_refuted_; }
  const ControlParams& params() const { return p_; }

 private:
  // The object pose to act on (cMo, in this cycle's camera frame) and where it came from.
  MarkerStatus objectPose(const ControlInput& in, Pose& cMo);
  // The hand-marker pose to act on (cMm, in this cycle's camera frame) and where it came from.
  MarkerStatus handPose(const ControlInput& in, Pose& cMm);
  // The believed camera pose at the encoder readings of time t (interpolated
  // over the recent cycles); past_ is left at those readings.
  Pose cameraPoseAt(double t);
  // The gaze task (or the head scan) into out.qdot's neck joints.
  void runGaze(bool hand_ok, bool object_ok, const Pose& cMm, const Pose& cMo, const VecX& qdot_h, ControlOutput& out);
  // The diagnostics as the trace's well-known columns.
  void recordColumns(ControlOutput& out) const;
  // robust.view_plan: plans (again, when the believed goal or the hand's
  // measured offset has moved by kReplanM) from this cycle's poses, and returns the posture descent toward
  // the plan over the hand task's joints (empty without a plan).
  VecX viewPlanDescent(const ControlInput& in);
  // The believed goal (or the hand's offset) moved this far since the plan
  // was made: plan again.  The memory gate's agreement (MarkerMemory::kAgreeM,
  // kAgreeRad): less is the estimates' drift from image to image.
  static constexpr double kReplanM = MarkerMemory::kAgreeM;
  static constexpr double kReplanRad = MarkerMemory::kAgreeRad;
  // robust.view_plan at the goal: while the hand task's error is within
  // kSeekNearM / kSeekNearRad and a marker is acted on from memory (unseen,
  // or its detections not trusted by the memory's gate), the view is refuted
  // after kRefuteAfterS (the camera centres where it is and where it was
  // planned kept, and another view planned away from them) at most
  // kMaxRefutedViews times; until then the controller says it is seeking a
  // view (ControlOutput::seeking_view).
  void seekView(double t, const Vec6& e, ControlOutput& out);
  // Near: 5 times the shipped stop thresholds (2 mm, 0.57 deg), so the
  // controller seeks before any of them holds.
  static constexpr double kSeekNearM = 0.01;
  static constexpr double kSeekNearRad = 3.0 * M_PI / 180.0;
  // A view is judged once the configuration has arrived at its plan (every
  // planned joint within kArrivedRad of it) or kMaxTravelS after it was
  // planned (the hand task's priority can keep the posture short of it; at
  // view_plan_gain's 1 /s the way is 95 % gone in 3 s), and refuted when the
  // marker stays unseen kRefuteAfterS longer (a detection comes at 25 Hz; a
  // second covers the gaze's settling).
  static constexpr double kArrivedRad = 0.05;
  static constexpr double kMaxTravelS = 6.0;
  static constexpr double kRefuteAfterS = 1.5;
  // Views tried after the first: 3 (up to 4 x 7.5 s of seeking in a 60 s run).
  static constexpr int kMaxRefutedViews = 3;
  // A view judged at the goal before the configuration reached its plan (the
  // hand task's null space carries the posture along one branch of the arm's
  // solutions; the plan can be on another: hard.yaml --seed 37 draw 23, 2.5
  // rad away in one joint after 28 s) is not refuted: once in a run, the
  // hand joints go to the plan in joint space (at kReconfigureGain, within
  // the velocity bound and the limit guard), the hand leaving the goal and
  // coming back to it there, for at most kMaxReconfigureS; the view is judged
  // again after that.  The gain: 1/s, the view plan's own (view_plan_gain),
  // so that the move is at the velocity bound until the last 0.2 rad.  The
  // time: at the hand's 0.2 rad/s bound the leading joint covers 2.5 rad
  // (draw 23's) in 12.5 s, and the exponential tail from 0.2 rad to
  // kArrivedRad takes ln 4 = 1.4 s more; 20 s allows a way of up to 3.7 rad
  // in the leading joint, beyond which the view is judged short of it.
  static constexpr double kReconfigureGain = 1.0;
  static constexpr double kMaxReconfigureS = 20.0;
  // px: each marker's centre at least this far inside the image when the
  // gaze centres the two (half of a marker of 60-100 px, and ArUco's quiet zone).
  static constexpr double kPlanImageMarginPx = 60.0;
  // The limit guard's box over a task's joints at the believed configuration,
  // with the gaze task's (neck) margins or the hand task's.
  VelocityBox guardBox(const JointSet& joints, double vmax, bool neck) const;
  // The guard's margin at joint j (index into the robot): 0 with the guard off.
  double guardMarginAt(int j, bool neck) const;
  // The believed configuration less the view plan's, over the hand task's joints.
  VecX offPlan() const;
  // A move of the hand task's joints in joint space (the reconfiguration's,
  // the clearing's): `wanted` (rad/s, over those joints) scaled into the
  // velocity bound, then clipped to the limit guard's box.
  GuardedVelocity jointSpaceMove(const VecX& wanted) const;
  // robust.acquisition_clear: the model's hand (from its marker's centre to
  // its fingers' tips, kPalmHalfWidthM around) projects into the image, where
  // it could hide the object.
  bool handMayHideObject() const;
  // In the hand marker's frame (reem_upper_body.xml: the marker's site at
  // (0.063, -0.004, 0.05) in hand_right_palm_link, axes the link's; the
  // fingers' box ends at x = 0.225, y = 0.008, z = 0), and the palm box's
  // half-size (0.048 m).
  static constexpr double kFingertipsInMarkerM[3] = {0.162, 0.012, -0.05};
  static constexpr double kPalmHalfWidthM = 0.048;
  // The clearing move's gain toward kClearArmPose (1/s): at the velocity
  // bound until the last 0.2 rad, as the reconfiguration's.
  static constexpr double kClearGain = 1.0;

  bool hand_ever_seen_ = false;  // a hand detection has come (acquisition_reach until then)
  bool object_ever_seen_ = false;  // an object detection has come (acquisition_clear until then)
  ControlParams p_;
  ServoDiagnostics d_;
  std::vector<std::string> jla_columns_;  // kColumnJlaPrefix + each joint's name
  KinematicModel belief_;
  KinematicModel past_;  // the belief at an earlier image's readings (object memory)
  bool kinematic_goal_set_ = false;
  Pose wMmstar_believed_ = Pose::Identity();  // open loop: the goal, fixed at the first look at the object
  MarkerMemory object_memory_;  // the object, at its last detection taken, in the (believed) world frame
  MarkerMemory hand_offset_;    // the hand last seen, in the frame where the model put it then
  double past_t_ = -1;                  // s: the time past_ was last set to (-1: never)
  Pose past_wMc_ = Pose::Identity();    // the believed camera pose then
  std::deque<std::pair<double, VecX>> recent_q_;  // (t, encoder readings) of the recent cycles
  HeadScan scan_;
  KinematicModel plan_model_;      // the view planner's scratch model
  std::optional<ViewPlan> plan_;   // the last plan made (robust.view_plan)
  Pose plan_goal_ = Pose::Identity();    // the believed goal it was made for
  Pose plan_offset_ = Pose::Identity();  // and the hand's offset
  Pose plan_wMo_ = Pose::Identity();     // and the object marker's pose
  std::vector<Vec3> refuted_;            // camera centres of the views refuted at the goal (where it was, where planned)
  int views_refuted_ = 0;
  bool replan_ = false;                  // a view was refuted: plan again from plan_goal_
  bool views_exhausted_ = false;         // no other view to seek
  double unseen_since_ = -1;             // s: at the goal on a memory since (-1: not)
  double planned_at_ = -1;               // s: when the plan acted on was made
  double reconfigure_since_ = -1;        // s: moving in joint space to a plan the null space did not reach (-1: not)
  bool reconfigured_ = false;            // that was done once
};

}  // namespace reemvs
