#include "reemvs/run/run_directory.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "reemvs/core/data_dir.hpp"
#include "reemvs/run/outputs.hpp"

namespace reemvs {

namespace {
// The signal that asked the run to stop (SIGINT, SIGTERM), 0 while none did.
std::atomic<int> g_interrupt{0};
extern "C" void onInterrupt(int sig) { g_interrupt.store(sig); }

// SIGINT and SIGTERM end the loop (the run then writes what it has) for as
// long as this lives; the previous handlers come back after.
class InterruptScope {
 public:
  InterruptScope() {
    g_interrupt.store(0);
    struct sigaction sa {};
    sa.sa_handler = onInterrupt;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~InterruptScope() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }

 private:
  struct sigaction old_int_ {}, old_term_ {};
};
}  // namespace

int runToDirectory(const ModelPtr& model, const Scenario& s, const std::filesystem::path& out,
                   const RunDirectoryOptions& o) {
  RunDirectory dir(out, o.force);
  writeFileAtomic(dir.path() / "scenario.resolved.yaml", toYaml(s));
  const InterruptScope interrupts;
  TraceWriter trace(dir.path() / "trace.csv");
  RunOptions opt;
  opt.interrupt = &g_interrupt;
  opt.on_row = [&trace](const TraceRow& row) { trace.add(row); };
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
  const auto metrics = computeMetrics(r, s);
  writeFileAtomic(dir.path() / "metrics.json", metrics.dump(2) + "\n");
  if (o.plots) {
    const std::string cmd = std::string("/usr/bin/python3 '") + (dataDir() / "tools" / "plot_run.py").string() + "' '" +
                            dir.path().string() + "' > /dev/null 2>&1";
    if (std::system(cmd.c_str()) != 0) {
      // A promised file is missing: the directory stays marked INCOMPLETE.
      std::filesystem::remove_all(dir.path() / "plots");
      if (!o.quiet) std::fprintf(stderr, "reemvs: plots failed (tools/plot_run.py): %s stays INCOMPLETE\n", dir.path().c_str());
      return 1;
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
  if (r.status == RunStatus::Interrupted) return 128 + g_interrupt.load();
  return r.status == RunStatus::Converged ? 0 : 1;
}

}  // namespace reemvs
