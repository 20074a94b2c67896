#pragma once
// One control cycle as data (shared/DESIGN.md, "One control cycle"), in the
// spirit of ruckig's per-cycle input and output structs: ControlInput holds
// only what a robot has (encoder readings, marker observations tracked over
// time); a Controller (PaperController, or yours) holds the nominal
// kinematic model and its parameters, and step() returns the joint velocity
// commands with what it computed, for the record.  Nothing here can reach the true
// world: the input's types (MeasuredJoints, ObservedPose) are made only by
// the encoders and by perception, and the nominal model is a compiled
// mjModel the cycle owns its own data for.
#include <functional>
#include <memory>
#include <optional>
#include <string>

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
};

// The controllers' parameters: no truth in them (the scenario's object pose
// and start configuration stay with the world).
struct ControlParams {
  HandConfig hand{};
  GazeConfig gaze{};
  Pose oMmstar = Pose::Identity();   // the goal: hand-marker pose in the object-marker frame
  std::string camera = "head_camera";  // the camera the observations come from, in the nominal model
  CameraIntrinsics K{};              // its intrinsics (gaze error in px)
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

// The paper's controllers (the default): the hand task (PBVS, eq. 5-7, with
// JLA and velocity scaling) on the observed markers, or, with error_source
// kinematic, on the kinematic model and one look at the object (the
// open-loop baseline); the gaze task (IBVS, eq. 8-11) with the hand command
// fed forward.  Markers lost: no command.
class PaperController : public Controller {
 public:
  PaperController(ModelPtr nominal, ControlParams params);
  ControlOutput step(const ControlInput& in) override;
  const KinematicModel& belief() const { return belief_; }
  const ControlParams& params() const { return p_; }

 private:
  ControlParams p_;
  KinematicModel belief_;
  bool kinematic_goal_set_ = false;
  Pose wMmstar_believed_ = Pose::Identity();  // open loop: the goal, fixed at the first look at the object
};

}  // namespace reemvs
