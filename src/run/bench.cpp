#include "reemvs/run/bench.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <vector>
#include <filesystem>
#include <sstream>
#include <unistd.h>

#include "reemvs/run/outputs.hpp"
#include "reemvs/run/runner.hpp"
#include "reemvs/sim/mujoco.hpp"
#include "reemvs/sim/world.hpp"
#include "stopwatch.hpp"

namespace reemvs {

namespace {

// The figures whose spread over the rounds is reported.
constexpr const char* kHeadline[] = {"rtf_aruco", "rtf_aruco_video", "rtf_ideal", "rtf_physics_only",
                                     "overhead_ratio", "irreducible_ratio", "ideal_over_physics",
                                     "video_over_aruco", "rtf_aruco_pipelined", "rtf_aruco_whole_frames",
                                     "aruco_over_whole_frames", "aruco_over_physics", "rtf_aruco_searched",
                                     "aruco_over_searched"};

double stageSum(const StageTimes& st) {
  return st.physics + st.motors + st.render + st.readback + st.image_effects + st.detection + st.control + st.recording +
         st.video + st.camera_wait;
}

// A run that does not stop early: convergence would shorten it and skew the comparison.
RunResult timedRun(const ModelPtr& model, Scenario s, double duration, PerceptionMode mode, bool video,
                   bool region_render = true) {
  s.stop.duration_s = duration;
  s.stop.converged_hold_s = 1e9;
  s.perception.mode = mode;
  RunOptions opt;
  opt.video = video;
  opt.region_render = region_render;
  const auto path = std::filesystem::temp_directory_path() / ("reemvs_bench_" + std::to_string(::getpid()) + ".mp4");
  opt.video_path = path;
  RunResult r = runScenario(model, s, opt);
  std::filesystem::remove(path);
  return r;
}

// Bare physics: the true world's model (trueWorldModel, as the loop steps it) from the scenario's start, nothing
// else; wall seconds.
double barePhysicsWall(const ModelPtr& model, const Scenario& s, double duration) {
  World w(model);
  w.reset(s.initialQ());
  const long steps = std::lround(duration / s.timestep_s);
  const auto t0 = Clock::now();
  for (long k = 0; k < steps; ++k) w.step();
  return since(t0);
}

// Ideal perception and bare physics take under half a second each, and this
// VM's speed drifts within seconds (single pairs gave ideal / physics from 0.62
// to 1.51): each is run this many times, alternated, and the fastest of each kept.
constexpr int kShortRepeats = 3;

// One round: the configurations one after another, and the figures that
// compare them (side by side in time, so that a drifting machine moves them together).
nlohmann::json benchRound(const ModelPtr& model, const Scenario& s, const BenchOptions& opt, const ModelPtr& physics) {
  nlohmann::json b;
  const RunResult aruco = timedRun(model, s, opt.duration_s, PerceptionMode::Aruco, false);
  // The same with every frame rendered whole (RunOptions::region_render off): what the regions save.
  const RunResult whole = timedRun(model, s, opt.duration_s, PerceptionMode::Aruco, false, false);
  // The same with ArUco's search on every image (perception.follow_markers off): what following saves.
  Scenario searching = s;
  searching.perception.follow_markers = false;
  const RunResult searched = timedRun(model, searching, opt.duration_s, PerceptionMode::Aruco, false);
  const RunResult video = timedRun(model, s, opt.duration_s, PerceptionMode::Aruco, true);
  // The same with the camera's images a frame late (at least): rendered on a
  // thread of their own while the loop steps the physics (RunOptions::pipelined_camera).
  Scenario late = s;
  late.camera.latency_s = std::max(s.camera.latency_s, 1.0 / s.camera.rate_hz);
  const RunResult piped = timedRun(model, late, opt.duration_s, PerceptionMode::Aruco, false);
  RunResult ideal;
  double physics_wall = 0;
  for (int i = 0; i < kShortRepeats; ++i) {
    RunResult r = timedRun(model, s, opt.duration_s, PerceptionMode::Ideal, false);
    if (i == 0 || r.loop_time_s < ideal.loop_time_s) ideal = std::move(r);
    const double p = barePhysicsWall(physics, s, opt.duration_s);
    physics_wall = i == 0 ? p : std::min(physics_wall, p);
  }

  b["rtf_aruco"] = aruco.sim_time_s / aruco.wall_time_s;
  b["rtf_aruco_video"] = video.sim_time_s / video.wall_time_s;
  b["rtf_ideal"] = ideal.sim_time_s / ideal.wall_time_s;
  b["rtf_physics_only"] = opt.duration_s / physics_wall;
  b["rtf_aruco_pipelined"] = piped.sim_time_s / piped.wall_time_s;
  b["rtf_aruco_whole_frames"] = whole.sim_time_s / whole.wall_time_s;
  b["aruco_over_whole_frames"] = b["rtf_aruco"].get<double>() / b["rtf_aruco_whole_frames"].get<double>();
  b["aruco_over_physics"] = b["rtf_aruco"].get<double>() / b["rtf_physics_only"].get<double>();
  b["rtf_aruco_searched"] = searched.sim_time_s / searched.wall_time_s;
  b["aruco_over_searched"] = b["rtf_aruco"].get<double>() / b["rtf_aruco_searched"].get<double>();
  b["camera_latency_pipelined_s"] = late.camera.latency_s;
  b["video_over_aruco"] = b["rtf_aruco_video"].get<double>() / b["rtf_aruco"].get<double>();
  // The loop's ratios use the loop's own wall time: setup (model compile, GL
  // context, textures) is paid once per run, not per simulated second.
  b["overhead_ratio"] = aruco.loop_time_s / stageSum(aruco.stages);
  b["setup_s"] = {{"aruco", aruco.setup_time_s}, {"aruco_video", video.setup_time_s}, {"ideal", ideal.setup_time_s}};
  b["stage_time_s"] = stageTimesPerSimSecond(aruco.stages, aruco.sim_time_s);
  b["stage_time_s_video"] = stageTimesPerSimSecond(video.stages, video.sim_time_s);
  b["stage_time_s_ideal"] = stageTimesPerSimSecond(ideal.stages, ideal.sim_time_s);
  b["stage_time_s_pipelined"] = stageTimesPerSimSecond(piped.stages, piped.sim_time_s);
  const double frames = std::max(1, aruco.frames), physics_steps = std::max(1.0, aruco.sim_time_s / s.timestep_s);
  b["per_call_ms"] = {{"physics_step", 1e3 * aruco.stages.physics / physics_steps},
                      {"motor_loops", 1e3 * aruco.stages.motors / physics_steps},
                      {"render", 1e3 * aruco.stages.render / frames},
                      {"readback", 1e3 * aruco.stages.readback / frames},
                      {"render_whole_frames", 1e3 * whole.stages.render / std::max(1, whole.frames)},
                      {"readback_whole_frames", 1e3 * whole.stages.readback / std::max(1, whole.frames)},
                      {"detection_and_pose", 1e3 * aruco.stages.detection / frames},
                      {"detection_and_pose_searched", 1e3 * searched.stages.detection / std::max(1, searched.frames)},
                      {"control", 1e3 * aruco.stages.control / frames},
                      {"video_frame", 1e3 * video.stages.video / std::max(1, video.frames)},
                      {"video_external_frame", 1e3 * video.stages.video_external / std::max(1, video.frames)},
                      {"video_encode_frame", 1e3 * video.stages.video_encode / std::max(1, video.frames)}};
  // The loop's floor: the stages nothing can remove.
  const StageTimes& st = aruco.stages;
  b["irreducible_ratio"] = aruco.loop_time_s / (st.render + st.readback + st.detection + st.physics);
  // Loop against loop: bare stepping has no setup in its timing either.
  b["ideal_over_physics"] = (ideal.loop_time_s / ideal.sim_time_s) / (physics_wall / opt.duration_s);
  if (opt.camera_effects) {
    // Each effect's own stage per frame (timed around it), and what it adds
    // to the render and readback (the blur's further renders; about zero,
    // give or take the machine's drift, for the others).
    const auto perFrame = [](const RunResult& r, double stage_s) { return 1e3 * stage_s / std::max(1, r.frames); };
    const double plain = perFrame(aruco, aruco.stages.render + aruco.stages.readback);
    for (const CameraEffect& e : cameraEffects()) {
      Scenario with = s;
      e.apply(with);
      const RunResult r = timedRun(model, with, opt.duration_s, PerceptionMode::Aruco, false);
      b["camera_effect_ms_per_frame"][e.name] = perFrame(r, r.stages.image_effects);
      b["camera_effect_render_ms_per_frame"][e.name] = perFrame(r, r.stages.render + r.stages.readback) - plain;
    }
  }
  return b;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Key by key, the median over the rounds (objects key by key, recursively).
nlohmann::json medianOf(const std::vector<nlohmann::json>& rounds) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [key, first] : rounds.front().items()) {
    std::vector<nlohmann::json> values;
    for (const auto& r : rounds) values.push_back(r.at(key));
    if (first.is_object()) {
      out[key] = medianOf(values);
    } else {
      std::vector<double> v;
      for (const auto& e : values) v.push_back(e.get<double>());
      out[key] = median(v);
    }
  }
  return out;
}

}  // namespace

const std::vector<CameraEffect>& cameraEffects() {
  // Levels of scenarios/realistic_camera.yaml, each alone.
  static const std::vector<CameraEffect> effects = {
      {"sensor_noise", [](Scenario& s) { s.camera.effects.noise.read_std_dn = 1.0, s.camera.effects.noise.gain_e_per_dn = 25; }},
      {"jpeg_80", [](Scenario& s) { s.camera.effects.noise.jpeg_quality = 80; }},
      {"lens_and_rectification", [](Scenario& s) { s.camera.effects.distortion << -0.25, 0.08, 0.001, -0.0005, 0; }},
      {"lens_and_noise",
       [](Scenario& s) {
         s.camera.effects.distortion << -0.25, 0.08, 0.001, -0.0005, 0;
         s.camera.effects.noise.read_std_dn = 1.0, s.camera.effects.noise.gain_e_per_dn = 25;
       }},
      {"bayer", [](Scenario& s) { s.camera.effects.bayer = BayerPattern::RGGB; }},
      {"bayer_lens_and_noise",
       [](Scenario& s) {
         s.camera.effects.distortion << -0.25, 0.08, 0.001, -0.0005, 0;
         s.camera.effects.noise.read_std_dn = 1.0, s.camera.effects.noise.gain_e_per_dn = 25;
         s.camera.effects.bayer = BayerPattern::RGGB;
       }},
      {"auto_exposure", [](Scenario& s) { s.camera.effects.auto_exposure_target_dn = 110; }},
      {"blur_30ms_4_renders", [](Scenario& s) { s.camera.exposure_s = 0.03, s.camera.blur_subframes = 4; }},
  };
  return effects;
}

nlohmann::json runBenchmark(const Scenario& s, const BenchOptions& opt) {
  if (opt.repeat < 1) throw std::invalid_argument("bench: repeat must be at least 1");
  // Compiled and checked once: every run of the benchmark reuses it.
  const ModelPtr model = loadModel(s.modelPath());
  checkScenarioAgainstModel(s, *model);
  const ModelPtr physics = trueWorldModel(*model, s);  // the world the loop steps, copied once
  std::vector<nlohmann::json> rounds;
  for (int i = 0; i < opt.repeat; ++i) rounds.push_back(benchRound(model, s, opt, physics));
  nlohmann::json b = medianOf(rounds);
  b["scenario"] = s.name;
  b["duration_s"] = opt.duration_s;
  b["repeat"] = opt.repeat;
  b["camera"] = {{"width", s.camera.width}, {"height", s.camera.height}, {"rate_hz", s.camera.rate_hz}};
  // The spread of the headline figures over the rounds.
  for (const char* key : kHeadline) {
    double lo = 1e300, hi = -1e300;
    for (const auto& r : rounds) lo = std::min(lo, r[key].get<double>()), hi = std::max(hi, r[key].get<double>());
    b["range"][key] = {lo, hi};
  }
  // The first round pays what a process pays once (the GL driver's start, its
  // shader compiler): what a single `reemvs run` pays.
  b["setup_s_first_round"] = rounds.front()["setup_s"];
  b["rounds"] = nlohmann::json::array();
  for (const auto& r : rounds) {
    nlohmann::json brief;
    for (const char* key : kHeadline) brief[key] = r[key];
    b["rounds"].push_back(brief);
  }
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  b["machine"] = {{"host", host}, {"cpus", static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN))}};
  return b;
}

std::string benchTable(const nlohmann::json& b) {
  std::ostringstream o;
  char line[160];
  auto row = [&](const char* name, double v, const char* unit) {
    std::snprintf(line, sizeof line, "  %-28s %10.3f %s\n", name, v, unit);
    o << line;
  };
  // A headline figure: its median and its range over the rounds.
  auto headline = [&](const char* name, const char* key, const char* unit) {
    const auto& r = b["range"][key];
    std::snprintf(line, sizeof line, "  %-32s %8.3f %-2s [%.3f - %.3f]\n", name, b[key].get<double>(), unit,
                  r[0].get<double>(), r[1].get<double>());
    o << line;
  };
  o << "reemvs bench: " << b["scenario"].get<std::string>() << ", " << b["duration_s"].get<double>()
    << " s simulated per configuration, " << b["repeat"].get<int>()
    << " interleaved rounds: medians [min - max]; the rest are medians\n";
  o << "real-time factor (simulated / wall)\n";
  headline("aruco", "rtf_aruco", "x");
  headline("aruco + video", "rtf_aruco_video", "x");
  headline("ideal perception", "rtf_ideal", "x");
  headline("physics only", "rtf_physics_only", "x");
  headline("aruco, whole frames", "rtf_aruco_whole_frames", "x");
  o << "    (every frame rendered whole: RunOptions::region_render off)\n";
  headline("aruco, searched every image", "rtf_aruco_searched", "x");
  o << "    (ArUco's search on every image: perception.follow_markers off)\n";
  headline("aruco, pipelined camera", "rtf_aruco_pipelined", "x");
  std::snprintf(line, sizeof line, "    (images %.0f ms late, rendered while the loop steps)\n",
                1e3 * b["camera_latency_pipelined_s"].get<double>());
  o << line;
  o << "ratios (each round's, side by side)\n";
  headline("aruco / physics only", "aruco_over_physics", "");
  headline("aruco / aruco whole frames", "aruco_over_whole_frames", "");
  headline("aruco / aruco searched", "aruco_over_searched", "");
  headline("aruco + video / aruco", "video_over_aruco", "");
  headline("loop wall / sum of stages", "overhead_ratio", "");
  headline("loop wall / irreducible stages", "irreducible_ratio", "");
  o << "    (irreducible: render, readback, detection, physics)\n";
  headline("ideal / physics only", "ideal_over_physics", "");
  o << "    (loop wall per simulated second)\n";
  o << "setup per run (model, GL context, video writer; in the real-time factors, not in the loop ratios)\n";
  for (const auto& [k, v] : b["setup_s"].items()) row(k.c_str(), v.get<double>(), "s");
  o << "setup in the first round (the process's first GL context: what one `reemvs run` pays)\n";
  for (const auto& [k, v] : b["setup_s_first_round"].items()) row(k.c_str(), v.get<double>(), "s");
  o << "cost per call (aruco run; video frame from the video run)\n";
  for (const auto& [k, v] : b["per_call_ms"].items()) row(k.c_str(), v.get<double>(), "ms");
  o << "stage time per simulated second (aruco run)\n";
  for (const auto& [k, v] : b["stage_time_s"].items()) row(k.c_str(), v.get<double>(), "s/s");
  if (b.contains("camera_effect_ms_per_frame")) {
    o << "camera effects, each alone: the effects' stage per frame, and (after the slash) what the render and readback\n"
         "take over the plain camera's (the blur's further renders; else the machine's drift)\n";
    for (const auto& [k, v] : b["camera_effect_ms_per_frame"].items()) {
      std::snprintf(line, sizeof line, "  %-28s %10.3f ms / %+.3f ms\n", k.c_str(), v.get<double>(),
                    b["camera_effect_render_ms_per_frame"][k].get<double>());
      o << line;
    }
  }
  return o.str();
}

}  // namespace reemvs
