#include "reemvs/app/run_directory.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>

#include "reemvs/core/data_dir.hpp"
#include "reemvs/core/errors.hpp"
#include "reemvs/app/interrupts.hpp"
#include "reemvs/app/spawn.hpp"
#include "reemvs/run/outputs.hpp"

namespace reemvs {

namespace {

// The run and its files, into a directory already marked INCOMPLETE.
int runInto(RunDirectory& dir, const ModelPtr& model, const Scenario& s, const RunDirectoryOptions& o) {
  writeFileAtomic(dir.path() / "scenario.resolved.yaml", toYaml(s));
  const InterruptScope interrupts;
  TraceWriter trace(dir.path() / "trace.csv");
  RunOptions opt;
  opt.interrupt = interruptFlag();
  MetricsAccumulator metrics_of_rows;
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
  // No detector looks at an image with ideal perception unless ArUco decides in its bands.
  const bool detects = s.perception.mode == PerceptionMode::Aruco || !s.perception.ideal.aruco_bands.empty();
  metrics["detector"] = detects ? o.detector_name : "none";
  writeFileAtomic(dir.path() / "metrics.json", metrics.dump(2) + "\n");
  if (o.plots) {
    if (runProgram({kPython, (dataDir() / "tools" / "plot_run.py").string(), dir.path().string()}) != 0) {
      // A promised file is missing: the directory stays marked INCOMPLETE.
      std::filesystem::remove_all(dir.path() / "plots");
      if (!o.quiet) std::fprintf(stderr, "reemvs: plots failed (tools/plot_run.py): %s stays INCOMPLETE\n", dir.path().c_str());
      return kExitOutputsIncomplete;
    }
  }
  dir.commit();  // every promised file is complete (an interrupted run's, for the time it ran)
  if (!o.quiet) {
    std::printf("status %s  true error %.2f mm %.3f deg  vision error %.2f mm  rtf %.2f\n",
                metrics["status"].get<std::string>().c_str(), 1000 * metrics["final_true_error_t_m"].get<double>(),
                metrics["final_true_error_r_rad"].get<double>() * 180 / M_PI,
                1000 * metrics["final_vision_error_t_m"].get<double>(), metrics["real_time_factor"].get<double>());
    if (!r.message.empty()) std::printf("%s\n", r.message.c_str());
    std::printf("outputs in %s\n", dir.path().string().c_str());
  }
  if (r.status == RunStatus::Interrupted) return 128 + interruptSignal();
  return r.status == RunStatus::Converged ? 0 : 1;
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
