#include "reemvs/app/run_directory.hpp"

#include <unistd.h>

#include <cmath>
#include <string>
#include <vector>
#include <cstdio>
#include <cstdlib>
#include <optional>

#include "reemvs/core/data_dir.hpp"
#include "reemvs/core/errors.hpp"
#include "reemvs/app/html_report.hpp"
#include "reemvs/app/interrupts.hpp"
#include "reemvs/app/spawn.hpp"
#include "reemvs/run/outputs.hpp"

namespace reemvs {

namespace {

// The robust switches a scenario runs, in words: the defaults, the paper's
// (every robust switch off), or the switches that differ.
std::string switchesNamed(const Scenario& s) {
  const RobustParams d{}, paper = paperBehaviour(), &r = s.robust;
  const auto switches = [](const RobustParams& p) {
    return std::vector<bool>{p.limit_guard.enabled, p.object_memory, p.hand_memory, p.acquisition,
                             p.acquisition && p.acquisition_reach};
  };
  if (switches(r) == switches(d))
    return "robust (the defaults: limit guard, object and hand memory, acquisition that reaches)";
  if (switches(r) == switches(paper)) return "the paper's (2013: every robust switch off)";
  std::string out = "robust with";
  const char* names[] = {"limit guard", "object memory", "hand memory", "acquisition", "acquisition reach"};
  const auto on = switches(r);
  for (size_t i = 0; i < on.size(); ++i) {
    if (i == 4 && !on[3]) break;  // the reach is acquisition's: not named when acquisition is off
    out += std::string(i ? ", " : " ") + names[i] + (on[i] ? " on" : " off");
  }
  return out;
}

// Which controller behaviour a scenario runs: those switches and, named only
// where they differ from their defaults, the harder-world ones (the memory
// gate, the hand view, the view plan's reconfiguration, the view cleared by
// the arm).
std::string behaviour(const Scenario& s) {
  const RobustParams d{};
  std::string out = switchesNamed(s);
  if (s.robust.memory_gate != d.memory_gate) out += std::string("; memory gate ") + (s.robust.memory_gate ? "on" : "off");
  if (s.robust.hand_view != d.hand_view) out += std::string("; hand view ") + (s.robust.hand_view ? "on" : "off");
  if (s.robust.view_plan && s.robust.view_plan_reconfigure != d.view_plan_reconfigure)
    out += std::string("; view plan's reconfiguration ") + (s.robust.view_plan_reconfigure ? "on" : "off");
  if (s.robust.acquisition && s.robust.acquisition_clear != d.acquisition_clear)
    out += std::string("; acquisition clear ") + (s.robust.acquisition_clear ? "on" : "off");
  return out;
}

// The camera effects a scenario turns on (camera.*, perception.calibration).
std::string cameraEffects(const Scenario& s) {
  const CameraConfig& c = s.camera;
  std::vector<std::string> on;
  if (c.effects.distortion.norm() > 0) on.emplace_back("lens distortion");
  if (c.effects.bayer != BayerPattern::None) on.emplace_back(std::string("Bayer ") + nameOf(c.effects.bayer));
  if (c.effects.noise.read_std_dn > 0 || c.effects.noise.gain_e_per_dn > 0) on.emplace_back("sensor noise");
  if (c.effects.noise.jpeg_quality > 0) on.emplace_back("JPEG " + std::to_string(c.effects.noise.jpeg_quality));
  if (c.effects.auto_exposure_target_dn > 0) on.emplace_back("auto-exposure");
  if (c.exposure_s > 0) on.emplace_back("motion blur");
  if (c.latency_s > 0) on.emplace_back("latency " + std::to_string(static_cast<int>(std::lround(1000 * c.latency_s))) + " ms");
  const CalibrationError& k = s.perception.calibration;
  if (k.focal_scale != 1 || k.principal_offset_px.norm() > 0 || k.distortion_offset.norm() > 0) on.emplace_back("calibration error");
  if (c.mount_offset_m.norm() > 0 || c.mount_offset_deg.norm() > 0) on.emplace_back("mounting offset");
  if (on.empty()) return "none (an ideal pinhole)";
  std::string out;
  for (const auto& e : on) out += (out.empty() ? "" : ", ") + e;
  return out;
}

// What ran, before it runs: the header of `reemvs run` (and metrics.json's "header").
std::vector<std::string> headerLines(const Scenario& s, const RunDirectoryOptions& o) {
  std::vector<std::string> lines;
  char buf[1024];
  std::snprintf(buf, sizeof buf, "reemvs run: scenario %s (%s), model %s", s.name.c_str(), s.file.string().c_str(),
                s.modelPath().lexically_normal().string().c_str());
  lines.emplace_back(buf);
  std::snprintf(buf, sizeof buf, "  perception %s, detector %s; controller %s, %s", toString(s.perception.mode),
                s.perception.looksAtImages() ? o.detector_name.c_str() : "none (ideal perception)",
                o.controller_name.c_str(), o.controller_name == "built-in" ? behaviour(s).c_str() : "(a plugin)");
  lines.emplace_back(buf);
  std::snprintf(buf, sizeof buf, "  camera effects: %s; seed %llu, %g s at most", cameraEffects(s).c_str(),
                static_cast<unsigned long long>(s.seed), s.stop.duration_s);
  lines.emplace_back(buf);
  return lines;
}

// The markers' losses, for the last line: "hand lost twice (first at 7.20 s, 1.3 s in all)".
std::string markerEvents(const nlohmann::json& m) {
  std::string out;
  for (const char* k : {"hand", "object"}) {
    const nlohmann::json& e = m["marker_events"][k];
    const int n = e["lost_count"].get<int>();
    if (n == 0) continue;
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s%s marker lost %d time%s (first at %.2f s, %.2f s in all)", out.empty() ? "" : "; ",
                  k, n, n == 1 ? "" : "s", e["first_lost_s"].get<double>(), e["lost_s"].get<double>());
    out += buf;
  }
  return out.empty() ? "no marker lost" : out;
}

// The run and its files, into a directory already marked INCOMPLETE.
int runInto(RunDirectory& dir, const ModelPtr& model, const Scenario& s, const RunDirectoryOptions& o) {
  writeFileAtomic(dir.path() / "scenario.resolved.yaml", toYaml(s));
  const InterruptScope interrupts;
  TraceWriter trace(dir.path() / "trace.csv");
  RunOptions opt;
  opt.interrupt = interruptFlag();
  MetricsAccumulator metrics_of_rows(s.stop);
  opt.on_row = [&trace, &metrics_of_rows](const TraceRow& row) {
    trace.add(row);
    metrics_of_rows.add(row);
  };
  opt.on_columns = [&trace](const std::vector<std::string>& names) { trace.setExtraColumns(names); };
  opt.keep_trace = false;  // rows go to the file and the metrics as they come
  opt.controller = o.controller;
  opt.detector = o.detector;
  opt.video = o.video;
  opt.video_path = dir.path() / "video.mp4";
  const bool tty = isatty(STDERR_FILENO);
  const std::vector<std::string> header = headerLines(s, o);
  if (!o.quiet) {
    for (const auto& line : header) std::printf("%s\n", line.c_str());
    std::fflush(stdout);
  }
  if (!o.quiet && o.progress) {
    opt.progress = [tty](double t, double T, double en, double rtf) {
      if (tty) {
        const int w = 30, f = static_cast<int>(w * t / T);
        std::fprintf(stderr, "\r[%-*.*s] %6.2f / %.1f s  rtf %5.2f  |e| %.4f", w, f, "##############################", t, T,
                     rtf, en);
      } else {
        std::fprintf(stderr, "t %.2f / %.1f s  rtf %.2f  |e| %.4f\n", t, T, rtf, en);
      }
    };
  }
  const RunResult r = runScenario(model, s, opt);
  if (!o.quiet && o.progress && tty) std::fprintf(stderr, "\n");
  trace.close();
  auto metrics = metrics_of_rows.finish(r, s);
  metrics["controller"] = o.controller_name;
  metrics["detector"] = s.perception.looksAtImages() ? o.detector_name : "none";
  metrics["header"] = header;
  writeFileAtomic(dir.path() / "metrics.json", metrics.dump(2) + "\n");
  if (o.plots) {
    if (runProgram({kPython, (dataDir() / "tools" / "plot_run.py").string(), dir.path().string()}) != 0) {
      // A promised file is missing: the directory stays marked INCOMPLETE.
      std::filesystem::remove_all(dir.path() / "plots");
      if (!o.quiet) std::fprintf(stderr, "reemvs: plots failed (tools/plot_run.py): %s stays INCOMPLETE\n", dir.path().c_str());
      return kExitOutputsIncomplete;
    }
  }
  writeFileAtomic(dir.path() / "index.html", runPageHtml(dir.path()));
  dir.commit();  // every promised file is complete (an interrupted run's, for the time it ran)
  if (!o.quiet) {
    const nlohmann::json& ttc = metrics["time_to_converge_s"];
    char when[32] = "";
    if (ttc.is_number()) std::snprintf(when, sizeof when, " at %.2f s", ttc.get<double>());
    std::printf("status %s%s  true error %.2f mm %.3f deg  vision error %.2f mm  rtf %.2f\n",
                metrics["status"].get<std::string>().c_str(), when, 1000 * metrics["final_true_error_t_m"].get<double>(),
                metrics["final_true_error_r_rad"].get<double>() * 180 / M_PI,
                1000 * metrics["final_vision_error_t_m"].get<double>(), metrics["real_time_factor"].get<double>());
    std::printf("%s\n", markerEvents(metrics).c_str());
    if (metrics["feasibility"].is_object() && !metrics["feasibility"]["feasible"].get<bool>())
      std::printf("infeasible (%s): %s\n", metrics["feasibility"]["reason"].get<std::string>().c_str(),
                  metrics["feasibility"]["detail"].get<std::string>().c_str());
    if (metrics["failure"].is_object())
      std::printf("why: %s\n", metrics["failure"]["detail"].get<std::string>().c_str());
    else if (!r.message.empty())
      std::printf("%s\n", r.message.c_str());
    std::printf("outputs in %s\n", dir.path().string().c_str());
  }
  if (r.status == RunStatus::Interrupted) return 128 + interruptSignal();
  // Converged through a distractor (the feasibility oracle's "obstructed"):
  // no real hand could have, so no success either (as report counts it).
  const bool obstructed = r.feasibility && r.feasibility->obstructed();
  return r.status == RunStatus::Converged && !obstructed ? 0 : 1;
}
// Says why the directory stays INCOMPLETE; the exit code that says so.
int outputsIncomplete(const std::exception& e, const std::filesystem::path& out, const RunDirectoryOptions& o) {
  if (!o.quiet) std::fprintf(stderr, "reemvs: outputs incomplete: %s (%s stays marked INCOMPLETE)\n", e.what(), out.c_str());
  return kExitOutputsIncomplete;
}
}  // namespace

int runToDirectory(const ModelPtr& model, const Scenario& s, const std::filesystem::path& out,
                   const RunDirectoryOptions& o) {
  // Once the directory is marked INCOMPLETE, a failure to write a promised
  // file ends with kExitOutputsIncomplete (the mark stays); bad input before
  // that is an InputError, with nothing written (bad input found once the
  // run is set up, a plugin's bad trace column, say, takes back what was
  // written: the directory held nothing else); any other error (a controller
  // plugin's constructor that throws, say) propagates, the mark left.
  std::optional<RunDirectory> dir;
  try {
    dir.emplace(out, o.force);
    return runInto(*dir, model, s, o);
  } catch (const InputError&) {
    if (dir) {
      std::error_code ec;
      for (const auto& entry : std::filesystem::directory_iterator(out, ec)) std::filesystem::remove_all(entry.path(), ec);
    }
    throw;
  } catch (const OutputError& e) {
    if (!std::filesystem::exists(out / "INCOMPLETE")) throw;
    return outputsIncomplete(e, out, o);
  } catch (const std::filesystem::filesystem_error& e) {
    if (!std::filesystem::exists(out / "INCOMPLETE")) throw;
    return outputsIncomplete(e, out, o);
  }
}

}  // namespace reemvs
