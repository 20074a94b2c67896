#pragma once
// One control cycle as data (shared/DESIGN.md, "One control cycle"), in the
// spirit of ruckig's per-cycle input and output structs: ControlInput holds
// only what a robot has (encoder readings, marker observations tracked over
// time); a Controller (ServoController, or yours) holds the nominal
// kinematic model and its parameters, and step() returns the joint velocity
// commands with what it computed, for the record.  Nothing here can reach the true
// world: the input's types (MeasuredJoints, ObservedPose) are made only by
// the encoders and by perception, and the nominal model is a compiled
// mjModel the cycle owns its own data for.
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "reemvs/control/acquisition.hpp"

#include "reemvs/perception/observation.hpp"
#include "reemvs/scenario/scenario.hpp"
#include "reemvs/sim/camera.hpp"
#include "reemvs/sim/encoder.hpp"
#include "reemvs/sim/kinematic_model.hpp"

namespace reemvs {

struct ControlInput {
  double t = 0;                    // s, simulation time of this cycle
  const MeasuredJoints& joints;    // encoder readings, all joints
  Observations markers;            // tracked (MarkerTracker): fresh, held or lost
  bool fresh_image = false;        // a new image arrived for this cycle
};

struct ControlOutput {
  VecX qdot;                         // rad/s, all joints (zero where no task commands)
  std::optional<std::string> fault;  // a non-finite value appeared: qdot is zero, stop the robot
  // What the hand task computed (hand_active: it commanded this cycle).
  bool hand_active = false;
  Vec6 e = Vec6::Zero();    // PBVS error (eq. 6)
  double blend = 0;         // lbar(||e||) of eq. 4
  VecX jla;                 // activation per joint (0 outside the hand task)
  double hand_scale = 1;    // velocity-scaling factor
  // What the gaze task computed.
  bool gaze_active = false;
  Vec2 gaze_e = Vec2::Zero();     // normalised image coordinates
  Vec2 gaze_e_px = Vec2::Zero();  // px
  double gaze_scale = 1;
  // What the robust switches did (control/acquisition.hpp).
  MarkerStatus object_source = MarkerStatus::Lost;  // the object pose acted on: the tracker's, or Remembered
  MarkerStatus hand_source = MarkerStatus::Lost;    // the hand pose acted on: the tracker's, or Remembered
  bool acquiring = false;   // a marker is being looked for; the hand task waits
  int saturated = 0;        // joints the limit guard held at their box's edge this cycle
};

// The controllers' parameters: no truth in them (the scenario's object pose
// and start configuration stay with the world).
struct ControlParams {
  HandConfig hand{};
  GazeConfig gaze{};
  Pose oMmstar = Pose::Identity();   // the goal: hand-marker pose in the object-marker frame
  std::string camera = "head_camera";  // the camera the observations come from, in the nominal model
  CameraIntrinsics K{};              // its intrinsics as the robot believes them (calibrated, not true; gaze error in px)
  RobustParams robust{};             // beyond the paper; paperBehaviour() for the 2013 controller
};
ControlParams controlParams(const Scenario& s, const CameraIntrinsics& K);

// What every controller of the loop is, the built-in one included: one call
// per control cycle with only what a robot has, the commands (and what to
// record) back.  To bring your own: implement step(), and pass a factory in
// RunOptions::controller; the loop (rendering, perception, motors, recording,
// metrics) is the same.  Fill hand_active and e: the run converges when
// hand_active and e's translation and rotation norms stay below the
// scenario's stop thresholds for its hold time.  A non-finite qdot, or a
// fault, ends the run with status fault and the robot stopped.
class Controller {
 public:
  virtual ~Controller() = default;
  virtual ControlOutput step(const ControlInput& in) = 0;
};

// Makes the controller of a run from the nominal model (the robot's belief
// of itself: build a KinematicModel on it) and the scenario's controller
// parameters.
using ControllerFactory = std::function<std::unique_ptr<Controller>(ModelPtr nominal, const ControlParams& params)>;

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
  const KinematicModel& belief() const { return belief_; }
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
  // The limit guard's box over a joint set at the believed configuration.
  VelocityBox guardBox(const JointSet& joints, double vmax, double margin) const;

  ControlParams p_;
  KinematicModel belief_;
  KinematicModel past_;  // the belief at an earlier image's readings (object memory)
  bool kinematic_goal_set_ = false;
  Pose wMmstar_believed_ = Pose::Identity();  // open loop: the goal, fixed at the first look at the object
  std::optional<Pose> wMo_remembered_;  // the object, at its last detection, in the (believed) world frame
  std::optional<Pose> hand_offset_;     // the hand last seen, in the frame where the model put it then
  double past_t_ = -1;                  // s: the time past_ was last set to (-1: never)
  Pose past_wMc_ = Pose::Identity();    // the believed camera pose then
  std::deque<std::pair<double, VecX>> recent_q_;  // (t, encoder readings) of the recent cycles
  HeadScan scan_;
};

}  // namespace reemvs
