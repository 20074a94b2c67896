#pragma once
// What a run records: one TraceRow per control cycle (trace.csv, README
// "Reading the outputs"), and the wall time of the loop's stages.
#include <vector>

#include "reemvs/core/observations.hpp"
#include "reemvs/core/pose.hpp"

namespace reemvs {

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
  // Whether each marker was detected in the last image, and then its corners'
  // nearest distance to the image border (px).
  bool hand_seen = false, object_seen = false;
  double hand_margin_px = 0, object_margin_px = 0;
  bool both_visible = false;      // both markers detected in this cycle's image
  // The controller's own columns (Controller::columns()), in its order; NaN
  // where it set none this cycle.
  std::vector<double> extra;
};

struct StageTimes {
  double physics = 0, motors = 0, render = 0, readback = 0, detection = 0, control = 0, recording = 0, video = 0;
  // The camera effects between the render and the detector (lens, exposure,
  // noise, JPEG, rectification; camera.*): zero for the ideal camera.
  double image_effects = 0;
  // On the video's worker thread, concurrent with the loop, not part of the
  // loop's sum: the external view (render, trail) and the H.264 encoder.
  double video_external = 0, video_encode = 0;
  // A pipelined camera (RunOptions::pipelined_camera): render and readback
  // above are then on the camera's thread, concurrent with the loop, and this
  // is the loop's wait for images not yet rendered when due.
  double camera_wait = 0;
};

}  // namespace reemvs
