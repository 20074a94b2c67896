#pragma once
// What a run records: one TraceRow per control cycle (trace.csv, README
// "Reading the outputs"), and the wall time of the loop's stages.
#include <optional>
#include <vector>

#include "reemvs/core/observations.hpp"
#include "reemvs/core/pose.hpp"

namespace reemvs {

// Why a marker was not detected, as the simulator tells it from the true world
// at the image's capture (perception/sight.hpp): behind the camera, a corner
// outside the image, seen beyond ArUco's incidence limit, too small, hidden by
// another body, hidden by a scenario event, or none of these (in view: the
// detector missed it).  The run's diagnostics (metrics.json's marker_events,
// the failure report), never a controller's input.
enum class SightCause { InView, BehindCamera, OutsideImage, BeyondIncidence, TooSmall, Occluded, HiddenByEvent };
inline constexpr EnumName<SightCause> kSightCauseNames[] = {
    {SightCause::InView, "detection_failed_in_view"},  // a miss nothing else explains
    {SightCause::BehindCamera, "behind_camera"},
    {SightCause::OutsideImage, "outside_image"},
    {SightCause::BeyondIncidence, "beyond_incidence_limit"},
    {SightCause::TooSmall, "too_small"},
    {SightCause::Occluded, "occluded"},
    {SightCause::HiddenByEvent, "hidden_by_event"}};
constexpr const auto& enumNames(SightCause) { return kSightCauseNames; }

struct MarkerSight {
  SightCause cause = SightCause::InView;
  int occluder_body = -1;  // the body in front of the marker (Occluded), an index of RunResult::body_names
};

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
  // Why each marker was missed in the first image of its latest run of
  // images without it (not a trace.csv column); none before any miss.
  std::optional<MarkerSight> hand_miss, object_miss;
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
