#pragma once
// The closed loop (shared/DESIGN.md, "One control cycle"): physics and motor
// loops at the physics rate; the head camera rendered at its rate (with an
// optional latency); perception; the hand and gaze controllers on each new
// image (or at their own rate with a zero-order hold); commands back to the
// motors.  Time is simulation time.  Controllers receive only encoder
// readings, observations and the nominal kinematic model.
#include <functional>
#include <string>
#include <vector>

#include "reemvs/perception/observation.hpp"
#include "reemvs/scenario/scenario.hpp"

namespace reemvs {

enum class RunStatus { Converged, Timeout, Lost, Fault };
const char* toString(RunStatus s);

// One control cycle, as recorded in trace.csv.
struct TraceRow {
  double t = 0;
  Vec6 e = Vec6::Zero();     // hand error (controller's)
  bool hand_active = false;  // the hand controller produced a command this cycle
  Vec2 gaze_e = Vec2::Zero();    // normalised
  Vec2 gaze_e_px = Vec2::Zero(); // px
  bool gaze_active = false;
  VecX q_true, q_meas, qdot_cmd;  // all joints
  double blend = 0;
  VecX jla;                       // per joint (0 for joints outside the hand task)
  double hand_scale = 1, gaze_scale = 1;
  MarkerStatus hand_status = MarkerStatus::Lost, object_status = MarkerStatus::Lost;
  double true_err_t = 0, true_err_r = 0;  // ground truth hand error against the goal
  double belief_offset_t = 0;     // m, |believed - true| hand-marker position (calibration error seen by the robot)
  double hand_margin_px = 0, object_margin_px = 0;  // from the last detection (negative: not seen)
  bool both_visible = false;      // both markers detected in this cycle's image
};

struct StageTimes {
  double physics = 0, motors = 0, render = 0, readback = 0, detection = 0, control = 0, recording = 0, video = 0;
  // On the video's worker thread, concurrent with the loop, not part of the
  // loop's sum: the external view (render, trail) and the H.264 encoder.
  double video_external = 0, video_encode = 0;
  // A pipelined camera (RunOptions::pipelined_camera): render and readback
  // above are then on the camera's thread, concurrent with the loop, and this
  // is the loop's wait for images not yet rendered when due.
  double camera_wait = 0;
};

struct RunResult {
  RunStatus status = RunStatus::Timeout;
  std::string message;
  double sim_time_s = 0, wall_time_s = 0;
  // wall_time_s = setup_time_s (model, renderer, video writer) + loop_time_s
  // (the stepping loop) + closing the video.
  double setup_time_s = 0, loop_time_s = 0;
  double time_to_converge_s = -1;
  std::vector<TraceRow> trace;
  StageTimes stages;
  VecX velocity_bounds;  // per joint: the bound of the controller that owns it (0: none)
  VecX lower, upper;     // joint limits (rad), from the model
  int frames = 0;
  bool camera_pipelined = false;  // the head camera was rendered on its own thread
};

struct RunOptions {
  // With a camera latency of at least one physics step and ArUco perception
  // (no video), render the head camera on a thread of its own while the loop
  // steps the physics of that latency; false renders in the loop.  The trace
  // is the same either way (tested); only the speed differs.
  bool pipelined_camera = true;
  bool video = false;
  std::filesystem::path video_path;  // required with video
  // Called about every 0.5 s of simulated time: (t, duration, |e|, rtf).
  std::function<void(double, double, double, double)> progress;
};

RunResult runScenario(const Scenario& s, const RunOptions& opt = {});

// What a scenario asks of its model, checked before anything runs or is
// written: the camera exists and fits the model's off-screen buffer, the
// markers' sites and plates exist.  Throws InputError (file, key, line).
void checkScenarioAgainstModel(const Scenario& s, const mjModel& m);

}  // namespace reemvs
