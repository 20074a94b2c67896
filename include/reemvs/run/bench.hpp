#pragma once
// `reemvs bench`: what the closed loop costs, measured side by side on one
// machine (a benchmark, never a test: nothing fails because a machine is slow).
//   rtf_aruco        the scenario as written (ArUco on rendered images), no video
//   rtf_aruco_video  the same with --video
//   rtf_ideal        ideal perception (no rendering)
//   rtf_physics_only bare World::step of the same model, zero torques
//                    (these two: the fastest of three, alternated, per round)
//   rtf_aruco_pipelined  ArUco with the camera latency at least one frame
//                    (camera_latency_pipelined_s), rendered on its own thread
//   (the rtf_* are simulated / wall time of the whole run, setup included)
//   overhead_ratio   loop wall time of the ArUco run / sum of its stages' times
//   irreducible_ratio  the same / (render + readback + detection + physics)
//   ideal_over_physics loop wall per simulated second, ideal run / bare stepping
//   setup_s          per configuration: model, GL context, video writer (s)
//   setup_s_first_round  the same in the first round, which pays the process's
//                    first GL context (driver start): what a single run pays
//   stage_time_s     seconds of wall time per simulated second, per stage (ArUco run;
//                    _video, _ideal for the others; video_external and video_encode
//                    are on the video's worker thread, concurrent with the loop)
//   per_call_ms      mean cost of one physics step, render, readback, detection, ...
//   video_over_aruco rtf_aruco_video / rtf_aruco
//   camera_effect_ms_per_frame  (with camera_effects) each camera effect alone
//                    (cameraEffects()): its ArUco run's render + readback per
//                    frame, where image formation is counted, less the plain
//                    ArUco run's of the same round
// Each figure is the median over `repeat` rounds, each round running the five
// configurations in turn; range gives the headline figures' min and max, rounds
// each round's.
#include <nlohmann/json.hpp>
#include <vector>

#include "reemvs/scenario/scenario.hpp"

namespace reemvs {

struct BenchOptions {
  double duration_s = 10.0;  // simulated seconds per configuration
  int repeat = 3;            // rounds of the five configurations, interleaved; figures are medians
  bool camera_effects = false;  // also time each camera effect alone
};

// The camera effects the benchmark times, each a change to the scenario: name and change.
struct CameraEffect {
  const char* name;
  void (*apply)(Scenario&);
};
const std::vector<CameraEffect>& cameraEffects();

nlohmann::json runBenchmark(const Scenario& s, const BenchOptions& opt);

// The table printed by `reemvs bench`.
std::string benchTable(const nlohmann::json& b);

}  // namespace reemvs
