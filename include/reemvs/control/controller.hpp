#pragma once
// What every controller of the loop is, the built-in one (servo_controller.hpp)
// and yours alike: one control cycle as data (shared/DESIGN.md, "One control
// cycle"), in the spirit of ruckig's per-cycle input and output structs.
//
// ControlInput holds only what a robot has: encoder readings and marker
// observations tracked over time.  A Controller holds the nominal model (the
// robot's belief of itself) and its parameters; step() returns the joint
// velocity commands, the few things the loop needs (the error it converges
// on, a fault, whether it is still looking for the markers), and named trace
// columns for the record.  Nothing here can reach the true world: readings
// are made only by the encoders, observations only by perception.
//
// This header includes only Eigen and reemvs's core and control-parameter
// headers (no MuJoCo, no OpenCV: tested by api.plugin_headers),
// so that a plugin of your own compiles against it alone; a controller that
// wants the robot's kinematics includes sim/kinematic_model.hpp too.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "reemvs/control/acquisition.hpp"
#include "reemvs/control/task_params.hpp"
#include "reemvs/core/camera_intrinsics.hpp"
#include "reemvs/core/measured_joints.hpp"
#include "reemvs/core/model_ptr.hpp"
#include "reemvs/core/observations.hpp"
#include "reemvs/core/pose.hpp"

namespace reemvs {

struct ControlInput {
  double t = 0;            // s, simulation time of this cycle
  MeasuredJoints joints;   // encoder readings, all joints
  Observations markers;    // tracked (MarkerTracker): fresh, held or lost
  bool fresh_image = false;  // a new image arrived for this cycle
};

// Named values of one cycle, for trace.csv: what a controller computed beyond
// its commands.  The built-in controller's diagnostics have the well-known
// names below, which trace.csv has columns for whatever the controller (0, or
// 1 for the scales, where a controller sets none); any other name a
// controller declares in Controller::columns() gets a column of its own after
// the loop's (empty in a cycle that does not set it).
class TraceColumns {
 public:
  // Sets `name` to `value` for this cycle (the last value set wins).
  void set(std::string_view name, double value) {
    for (auto& [n, v] : items_)
      if (n == name) {
        v = value;
        return;
      }
    items_.emplace_back(std::string(name), value);
  }
  std::optional<double> get(std::string_view name) const {
    for (const auto& [n, v] : items_)
      if (n == name) return v;
    return std::nullopt;
  }
  const std::vector<std::pair<std::string, double>>& items() const { return items_; }

 private:
  std::vector<std::pair<std::string, double>> items_;
};

// The well-known columns (trace.csv's names): the gaze error in normalised
// coordinates and in px; the hand task's lbar(||e||) of eq. 4 and its
// velocity-scaling factor, the gaze task's; JLA's activation per joint, as
// kColumnJlaPrefix + the joint's name ("jla_arm_right_4"); whether the gaze
// task commanded (1) and whether the controller acted on its memory of a
// marker rather than on the tracker's pose (1: trace.csv's hand_marker or
// object_marker then reads remembered).
inline constexpr std::string_view kColumnGazeX = "gaze_x", kColumnGazeY = "gaze_y", kColumnGazePxX = "gaze_px_x",
                                  kColumnGazePxY = "gaze_px_y", kColumnBlend = "blend", kColumnHandScale = "hand_scale",
                                  kColumnGazeScale = "gaze_scale", kColumnJlaPrefix = "jla_",
                                  kColumnGazeActive = "gaze_active", kColumnHandRemembered = "hand_remembered",
                                  kColumnObjectRemembered = "object_remembered";
// JLA's column of a joint: "jla_arm_right_4".
inline std::string jlaColumn(std::string_view joint) { return std::string(kColumnJlaPrefix).append(joint); }

struct ControlOutput {
  VecX qdot;                         // rad/s, all joints (zero where no task commands)
  std::optional<std::string> fault;  // something went wrong: the robot is stopped and the run ends with status fault
  // The error the run converges on: the hand-marker pose against the goal
  // (translation m, then rotation theta-u rad, as the paper's eq. 6), valid
  // when hand_active.  The run converges when hand_active and its
  // translation and rotation norms stay below the scenario's stop thresholds
  // for its hold time.
  bool hand_active = false;
  Vec6 e = Vec6::Zero();
  // The controller is looking for a marker: for longer than the run's
  // acquisition time-out (robust.acquisition_timeout_s, raised to a whole head
  // scan with acquisition_timeout_from_scan), the run ends lost.
  bool acquiring = false;
  // The controller is moving to see a marker whose remembered pose it acts
  // on: while it says so, a stop rule that holds on a remembered pose does
  // not end the run (converged_remembered), which goes on until the rule
  // holds on detections, the controller stops seeking, or the duration ends.
  bool seeking_view = false;
  TraceColumns columns;  // for the record
};

// What a controller is given: the scenario's controller sections and the
// goal, the nominal model's frame names, and the camera's intrinsics as the
// robot believes them (calibrated, with the scenario's calibration error:
// never the true ones).  No truth in them: the object's pose and the start
// configuration stay with the world.
struct ControlParams {
  HandConfig hand{};
  GazeConfig gaze{};
  Pose oMmstar = Pose::Identity();   // the goal: hand-marker pose in the object-marker frame
  CameraIntrinsics K{};              // believed intrinsics of the camera the observations come from
  // Frames of the nominal model (MJCF names): the camera the observations
  // come from, the hand frame {h} and the hand-marker frame {m}.
  std::string camera = "head_camera";
  std::string hand_frame = "arm_right_tool";
  std::string hand_marker_frame = "hand_marker";
  RobustParams robust{};             // beyond the paper; paperBehaviour() for the 2013 controller
  // Each hand marker's pose in {m}, as the nominal model places them (the
  // set's members, the plate first; the paper's plate alone: identity).
  std::vector<Pose> hand_faces{Pose::Identity()};
  // Their black squares' sides and the object marker's (m; 0: not given),
  // as the nominal model sizes them.
  std::vector<double> hand_face_sides_m{0.0};
  // Their gates (rad): the incidence beyond which the detector does not use
  // a member (markers.hpp's memberGateDeg; empty: the same for every face).
  std::vector<double> hand_face_gates_rad;
  double object_marker_side_m = 0.0;
};

class Controller {
 public:
  virtual ~Controller() = default;
  // One control cycle: a non-finite qdot, a qdot not one per joint, an
  // exception, or a fault ends the run with status fault and the robot stopped.
  virtual ControlOutput step(const ControlInput& in) = 0;
  // The names of the columns this controller adds to trace.csv (beyond the
  // well-known ones), asked once before the first cycle.
  virtual std::vector<std::string> columns() const { return {}; }
};

// Makes the controller of a run from the nominal model (build a
// KinematicModel on it for the robot's kinematics) and its parameters.
using ControllerFactory = std::function<std::unique_ptr<Controller>(ModelPtr nominal, const ControlParams& params)>;

}  // namespace reemvs
