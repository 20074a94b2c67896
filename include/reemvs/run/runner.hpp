#pragma once
// The closed loop (shared/DESIGN.md, "One control cycle"): physics and motor
// loops at the physics rate; the head camera rendered at its rate (with an
// optional latency); perception; the hand and gaze controllers on each new
// image (or at their own rate with a zero-order hold); commands back to the
// motors.  Time is simulation time.  Controllers receive only encoder
// readings, observations and the nominal kinematic model.
#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "reemvs/perception/detector.hpp"
#include "reemvs/perception/observation.hpp"
#include "reemvs/campaign/feasibility.hpp"
#include "reemvs/control/controller.hpp"
#include "reemvs/run/trace.hpp"
#include "reemvs/scenario/scenario.hpp"
#include "reemvs/sim/mujoco.hpp"

namespace reemvs {

// converged_remembered: the stop rule held, but on an error computed, in some
// cycle of its hold, from a marker's remembered pose (robust.object_memory,
// hand_memory) rather than a detection: the robot cannot know it is there.
enum class RunStatus { Converged, ConvergedRemembered, Timeout, Lost, Fault, Interrupted };
inline constexpr EnumName<RunStatus> kRunStatusNames[] = {{RunStatus::Converged, "converged"},
                                                          {RunStatus::ConvergedRemembered, "converged_remembered"},
                                                          {RunStatus::Timeout, "timeout"},
                                                          {RunStatus::Lost, "lost"},
                                                          {RunStatus::Fault, "fault"},
                                                          {RunStatus::Interrupted, "interrupted"}};
constexpr const auto& enumNames(RunStatus) { return kRunStatusNames; }
inline const char* toString(RunStatus s) { return nameOf(s); }

struct RunResult {
  RunStatus status = RunStatus::Timeout;
  std::string message;
  double sim_time_s = 0, wall_time_s = 0;
  // wall_time_s = setup_time_s (the rig: world, GL contexts, video writer; not
  // compiling the model, which runScenario(model, ...) is given) +
  // feasibility_time_s + loop_time_s (the stepping loop) + closing the video.
  double setup_time_s = 0, loop_time_s = 0;
  double time_to_converge_s = -1;
  // s of the run in which the controller sought a view of a marker it acted
  // on from memory (ControlOutput::seeking_view), no stop on memory allowed.
  double seeking_view_s = 0;
  // converged_remembered: the marker(s) whose remembered pose the stop rule's
  // hold used ("hand", "object", "hand_and_object"); else empty.
  std::string converged_on_memory;
  // The feasibility oracle's verdict (stop.check_feasibility), made before the run.
  std::optional<Feasibility> feasibility;
  double feasibility_time_s = 0;  // s of wall time it took (not in setup_time_s)
  std::vector<TraceRow> trace;  // every row, or the last one (RunOptions::keep_trace)
  std::vector<std::string> extra_columns;  // the controller's own trace columns (Controller::columns())
  StageTimes stages;
  VecX velocity_bounds;  // per joint: the bound of the controller that owns it (0: none)
  VecX lower, upper;     // joint limits (rad), from the model
  int frames = 0;
  bool camera_pipelined = false;  // the head camera was rendered on its own thread
  // Frames rendered only in ArUco's search region (RunOptions::region_render),
  // and of those, the ones rendered whole again because a marker was not found there.
  int camera_region_frames = 0, camera_region_misses = 0;
  // Frames in which the built-in ArUco followed the markers from the frame
  // before instead of searching (perception.follow_markers).
  int camera_followed_frames = 0;
  std::vector<std::string> body_names;  // the true world's bodies by index (MarkerSight::occluder_body)
};

struct RunOptions {
  // With a camera latency of at least one physics step and ArUco perception
  // (no video), render the head camera on a thread of its own while the loop
  // steps the physics of that latency; false renders in the loop.  The trace
  // is the same either way (tested); only the speed differs.
  bool pipelined_camera = true;
  // In the loop, render only where the built-in ArUco searches first
  // (HeadCamera::regionFrames, run/head_camera.hpp); false renders every frame whole.  The
  // trace is the same either way (tested); only the speed differs.  A Python
  // session, which may ask for the image, renders whole frames.
  bool region_render = true;
  bool video = false;
  std::filesystem::path video_path;  // required with video
  // The controller of the run; empty: the built-in one (ServoController).
  ControllerFactory controller;
  // The detector wherever an image is looked at; empty: ArUco (ArucoPerception).
  DetectorFactory detector;
  // Each trace row as it is recorded (trace.csv streamed to disk), after
  // on_columns with the controller's own column names, once before the first row.
  std::function<void(const TraceRow&)> on_row;
  std::function<void(const std::vector<std::string>&)> on_columns;
  // Keep every row in RunResult::trace; false keeps only the latest row, so
  // that a long run's memory stays flat (rows reach on_row either way).
  bool keep_trace = true;
  // When it holds a non-zero value (a signal number), the run ends after the
  // current step with status interrupted.
  const std::atomic<int>* interrupt = nullptr;
  // Called about every 0.5 s of simulated time: (t, duration, |e|, rtf).
  std::function<void(double, double, double, double)> progress;
};

// A controller's parameters from the scenario: its controller sections, the
// goal, the camera's name and `believed` intrinsics (HeadCamera's, with the
// scenario's calibration error), the hand-marker frame of the model's marker
// layout (marker_layout.hpp) in the nominal model `m`.
ControlParams controlParams(const Scenario& s, const CameraIntrinsics& believed, const mjModel& m);

// The closed loop one control cycle at a time, for a caller that owns the
// controller's side (a Python session, a bridge to another middleware, a
// learning loop): runScenario is this with a Controller, so the same inputs
// and commands give the same trace byte for byte.
//
//   Session session(model, s);
//   ControlInput in;
//   while (session.next(in)) session.apply(myLaw(in, session.params()));
//   RunResult r = session.finish();
class Session {
 public:
  // The rig of s on `model` (compiled and checked against s), the world at
  // its start.  opt.controller is not used: the caller is the controller.
  Session(const ModelPtr& model, const Scenario& s, const RunOptions& opt = {});
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  // What a controller of this run is given (the believed intrinsics, ...).
  const ControlParams& params() const;
  // The controller's own trace columns, before the first next().
  void setExtraColumns(std::vector<std::string> names);
  // Steps the world to the next control cycle and gives its input; false
  // once the run has ended (converged, lost, a fault, the duration, a signal).
  bool next(ControlInput& in);
  // The output for the cycle next() gave: checked (a fault or a command
  // that is not finite or not one per joint ends the run, the robot
  // stopped), recorded, the stop rules applied, sent to the motors; the
  // world then steps on.
  void apply(const ControlOutput& out);
  bool ended() const;
  // The newest head-camera image made in the loop (HeadCamera::lastImage), or null.
  const cv::Mat* lastImage() const;
  // Ends the run (status timeout when cut short before its end) and gives its result; once.
  RunResult finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Runs s on `model`, compiled from s.modelPath() and checked against s
// (checkScenarioAgainstModel) by the caller: a sweep or a benchmark compiles
// it once for many runs.  The world steps its own copy at s.timestep_s; the
// controllers' nominal model is `model` as compiled.
RunResult runScenario(const ModelPtr& model, const Scenario& s, const RunOptions& opt = {});
// The same, compiling and checking the model first.
RunResult runScenario(const Scenario& s, const RunOptions& opt = {});

// What a scenario asks of its model, checked before anything runs or is
// written (by `reemvs check` and `run` alike): every joint with its actuator,
// range and velocity limit; the can's mocap body; the start inside the joint
// ranges; the camera exists and fits the model's off-screen buffer; the
// markers' sites and plates exist and each plate's texture shows its marker;
// with video, the external camera.  Throws InputError (file, key, line).
// check_textures false leaves out the plates' textures (they depend on the
// model and the hand-marker choice alone: a sweep decodes them once).
void checkScenarioAgainstModel(const Scenario& s, const mjModel& m, bool video = false, bool check_textures = true);

// The scenario's model, compiled.  A model that cannot be read or compiled
// is an InputError at the scenario's `model` key, with the resolved path and
// how to name another.
ModelPtr loadScenarioModel(const Scenario& s);

// The true world's model of a run: a copy of the compiled one at the
// scenario's timestep, with the hand marker set shown in set mode and the
// head camera moved by camera.mount_offset_m / mount_offset_deg (the robot's
// nominal model keeps the camera where the MJCF puts it), its lights scaled
// and coloured by the scenario's lighting.
ModelPtr trueWorldModel(const mjModel& compiled, const Scenario& s);

}  // namespace reemvs
