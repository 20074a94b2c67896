// reemvs: the command-line front end.  Thin: parse, load, run, write.
//   reemvs run SCENARIO.yaml [--set KEY=VALUE ...] [--out DIR] [--video] [--perception aruco|ideal]
//              [--duration S] [--seed N] [--quiet] [--no-plots]
//   reemvs check SCENARIO.yaml
//   reemvs bench [SCENARIO.yaml] [--set KEY=VALUE ...] [--duration S] [--repeat N] [--json FILE]
// Exit codes: 0 converged (run) / valid (check), 1 not converged or fault, 2 bad input.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>
#include <unistd.h>

#include "reemvs/core/errors.hpp"
#include "reemvs/core/version.hpp"
#include "reemvs/run/bench.hpp"
#include "reemvs/run/outputs.hpp"
#include "reemvs/run/runner.hpp"
#include "reemvs/scenario/scenario.hpp"
#include "reemvs/sim/mujoco.hpp"

namespace {

int runCommand(const std::string& file, const std::vector<std::string>& sets, std::string out, bool video,
               const std::string& perception, double duration, long long seed, bool quiet, bool no_plots) {
  reemvs::Scenario s = reemvs::loadScenario(file, sets);
  if (!perception.empty()) s.perception.mode = *reemvs::enumFromName<reemvs::PerceptionMode>(perception);
  if (duration > 0) s.stop.duration_s = duration;
  if (seed >= 0) s.seed = static_cast<std::uint64_t>(seed);
  if (out.empty()) out = "runs/" + s.name;
  // Compiled and checked once, before anything is written.
  const reemvs::ModelPtr model = reemvs::loadModel(s.modelPath());
  reemvs::checkScenarioAgainstModel(s, *model);
  reemvs::RunDirectory dir(out);
  reemvs::writeFileAtomic(dir.path() / "scenario.resolved.yaml", reemvs::toYaml(s));
  reemvs::RunOptions opt;
  opt.video = video;
  opt.video_path = dir.path() / "video.mp4";
  const bool tty = isatty(STDERR_FILENO);
  if (!quiet) {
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
  const reemvs::RunResult r = reemvs::runScenario(model, s, opt);
  if (!quiet && tty) std::fprintf(stderr, "\n");
  reemvs::writeFileAtomic(dir.path() / "trace.csv", reemvs::traceCsv(r, s));
  const auto metrics = reemvs::computeMetrics(r, s);
  reemvs::writeFileAtomic(dir.path() / "metrics.json", metrics.dump(2) + "\n");
  if (!no_plots) {
    const std::string cmd = std::string("/usr/bin/python3 '") + reemvs::kSourceDir + "/tools/plot_run.py' '" + dir.path().string() +
                            "' > /dev/null 2>&1";
    if (std::system(cmd.c_str()) != 0 && !quiet) std::fprintf(stderr, "reemvs: plots failed (tools/plot_run.py)\n");
  }
  dir.commit();
  if (!quiet) {
    std::printf("status %s  true error %.2f mm %.3f deg  vision error %.2f mm  rtf %.2f\n",
                metrics["status"].get<std::string>().c_str(), 1000 * metrics["final_true_error_t_m"].get<double>(),
                metrics["final_true_error_r_rad"].get<double>() * 180 / M_PI,
                1000 * metrics["final_vision_error_t_m"].get<double>(), metrics["real_time_factor"].get<double>());
    if (!r.message.empty()) std::printf("%s\n", r.message.c_str());
    std::printf("outputs in %s\n", dir.path().string().c_str());
  }
  return r.status == reemvs::RunStatus::Converged ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"reemvs: closed-loop visual servoing of a simulated REEM upper body"};
  app.set_version_flag("--version", std::string("reemvs ") + reemvs::kVersion);
  app.require_subcommand(0, 1);

  std::string file, out, perception;
  bool video = false, quiet = false, no_plots = false;
  double duration = -1;
  long long seed = -1;
  auto* run = app.add_subcommand("run", "run a scenario and write its outputs");
  run->add_option("scenario", file, "scenario YAML file")->required();
  std::vector<std::string> sets;
  run->add_option("--set", sets, "override a scenario key, e.g. --set hand.projector=classical (repeatable)");
  run->add_option("--out", out, "output directory (default runs/<scenario name>)");
  run->add_flag("--video", video, "write video.mp4 (head camera + external view)");
  run->add_option("--perception", perception, "override perception mode")->check(CLI::IsMember({"aruco", "ideal"}));
  run->add_option("--duration", duration, "override the duration (s)")->check(CLI::PositiveNumber);
  run->add_option("--seed", seed, "override the seed")->check(CLI::NonNegativeNumber);
  run->add_flag("--quiet", quiet, "print nothing");
  run->add_flag("--no-plots", no_plots, "skip tools/plot_run.py");

  std::string check_file;
  auto* check = app.add_subcommand("check", "validate a scenario file and exit");
  check->add_option("scenario", check_file, "scenario YAML file")->required();

  std::string bench_file = std::string(reemvs::kSourceDir) + "/scenarios/pregrasp.yaml", bench_json;
  double bench_duration = 10.0;
  auto* bench = app.add_subcommand("bench", "measure the pipeline's stages and real-time factors");
  bench->add_option("scenario", bench_file, "scenario YAML file (default scenarios/pregrasp.yaml)");
  bench->add_option("--duration", bench_duration, "simulated seconds per configuration")->check(CLI::PositiveNumber);
  int bench_repeat = 3;
  bench->add_option("--repeat", bench_repeat, "rounds of the configurations, interleaved; medians are reported")
      ->check(CLI::PositiveNumber);
  bench->add_option("--json", bench_json, "also write the figures as JSON to this file");
  std::vector<std::string> bench_sets;
  bench->add_option("--set", bench_sets, "override a scenario key (repeatable)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "reemvs: " << e.what() << " (see --help)\n";
    return 2;
  }
  try {
    if (*check) {
      const auto s = reemvs::loadScenario(check_file);
      reemvs::checkScenarioAgainstModel(s, *reemvs::loadModel(s.modelPath()));
      std::cout << check_file << ": ok (" << s.name << ")\n";
      return 0;
    }
    if (*bench) {
      const auto s = reemvs::loadScenario(bench_file, bench_sets);
      reemvs::BenchOptions bo;
      bo.duration_s = bench_duration;
      bo.repeat = bench_repeat;
      const auto b = reemvs::runBenchmark(s, bo);
      std::cout << reemvs::benchTable(b);
      if (!bench_json.empty()) reemvs::writeFileAtomic(bench_json, b.dump(2) + "\n");
      return 0;
    }
    if (*run) return runCommand(file, sets, out, video, perception, duration, seed, quiet, no_plots);
    std::cout << app.help();
    return 0;
  } catch (const reemvs::InputError& e) {
    std::cerr << "reemvs: " << e.what() << "\n";
    return 2;
  } catch (const reemvs::ModelError& e) {
    std::cerr << "reemvs: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "reemvs: error: " << e.what() << "\n";
    return 1;
  }
}
