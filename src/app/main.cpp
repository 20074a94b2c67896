// reemvs: the command-line front end.  Thin: parse, load, run, write.
//   reemvs run SCENARIO.yaml [--set KEY=VALUE ...] [--out DIR] [--video] [--perception aruco|ideal]
//              [--duration S] [--seed N] [--quiet] [--no-plots]
//   reemvs check SCENARIO.yaml
//   reemvs bench [SCENARIO.yaml] [--set KEY=VALUE ...] [--duration S] [--repeat N] [--json FILE] [--camera-effects]
//   reemvs sweep CAMPAIGN.yaml [--out DIR] [--jobs N] [--perception aruco|ideal] [--set KEY=VALUE ...] [--seed N]
//                [--emit-jobs]
//   reemvs report DIR [--no-plots] [--video-failures] [--against OTHER]
//   reemvs calibrate-ideal DIR [DIR ...] [--period S] [--out FILE]
//   reemvs compare DIR_A DIR_B [...] [--out DIR] [--no-plots]
//   reemvs columns [--markdown]
// Exit codes: 0 converged (run) / valid (check), 1 not converged (or converged_remembered) or fault, 2 bad input,
// 3 outputs incomplete (the run directory stays marked INCOMPLETE), 130 / 143 interrupted.
//
// Each subcommand: a struct of its arguments (the initialisers are the
// defaults), a declare function that binds the command line straight into
// it, and the command that runs on it.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <sstream>
#include <iostream>
#include <string>
#include <utility>
#include <vector>
#include <unistd.h>

#include "reemvs/campaign/ideal_calibration.hpp"
#include "reemvs/app/compare.hpp"
#include "reemvs/app/report.hpp"
#include "reemvs/app/sweep.hpp"
#include "reemvs/core/data_dir.hpp"
#include "reemvs/core/errors.hpp"
#include "reemvs/app/spawn.hpp"
#include "reemvs/core/version.hpp"
#include "reemvs/run/bench.hpp"
#include "reemvs/app/plugins.hpp"
#include "reemvs/run/outputs.hpp"
#include "reemvs/app/run_directory.hpp"
#include "reemvs/run/runner.hpp"
#include "reemvs/scenario/scenario.hpp"
#include "reemvs/sim/mujoco.hpp"

namespace {

// Test hooks of the CLI (tests/run/check_faults.py, tests/campaign/check_campaign.py),
// injected into the library, which reads no environment for them:
//   REEMVS_OUTPUT_BYTE_LIMIT=N   outputs fail as a full disk after N bytes
//   REEMVS_SWEEP_FAULT="crash=0003,hang=0005"   those runs' workers abort, or never finish
void injectOutputFaults() {
  if (const char* e = std::getenv("REEMVS_OUTPUT_BYTE_LIMIT"); e && *e) reemvs::injectOutputByteLimit(std::atoll(e));
}
std::map<std::string, std::string> injectedSweepFaults() {
  std::map<std::string, std::string> faults;
  const char* env = std::getenv("REEMVS_SWEEP_FAULT");
  std::stringstream ss(env ? env : "");
  for (std::string item; std::getline(ss, item, ',');)
    if (const auto eq = item.find('='); eq != std::string::npos) faults[item.substr(eq + 1)] = item.substr(0, eq);
  return faults;
}

struct RunArgs {
  std::string file, out, perception, duration, seed, controller, detector;
  std::vector<std::string> sets;
  bool video = false, quiet = false, no_plots = false, force = false;
};

int runCommand(RunArgs a) {
  // --perception, --duration and --seed are overrides like --set, validated as the file is.
  if (!a.perception.empty()) a.sets.push_back("perception.mode=" + a.perception);
  if (!a.duration.empty()) a.sets.push_back("stop.duration_s=" + a.duration);
  if (!a.seed.empty()) a.sets.push_back("seed=" + a.seed);
  const reemvs::Scenario s = reemvs::loadScenario(a.file, a.sets);
  if (a.out.empty()) a.out = "runs/" + s.name;
  // Compiled and checked once, before anything is written.
  const reemvs::ModelPtr model = reemvs::loadScenarioModel(s);
  reemvs::checkScenarioAgainstModel(s, *model, a.video);
  reemvs::RunDirectoryOptions o;
  if (!a.controller.empty()) {
    const reemvs::LoadedController c = reemvs::loadControllerPlugin(a.controller);
    o.controller = c.factory;
    o.controller_name = c.name;
  }
  if (!a.detector.empty()) {
    const reemvs::LoadedDetector d = reemvs::loadDetectorPlugin(a.detector);
    o.detector = d.factory;
    o.detector_name = d.name;
  }
  o.force = a.force;
  o.video = a.video;
  o.quiet = a.quiet;
  o.plots = !a.no_plots;
  return reemvs::runToDirectory(model, s, a.out, o);
}

CLI::App* declareRun(CLI::App& app, RunArgs& a) {
  auto* run = app.add_subcommand("run", "run a scenario and write its outputs");
  run->footer("Exit status: 0 converged, 1 not converged (converged_remembered included) or fault, 2 bad input (nothing written), 3 outputs "
              "incomplete (a file could not be written: the directory stays marked INCOMPLETE), 130 / 143 interrupted "
              "by SIGINT / SIGTERM (the outputs of the time it ran are complete).");
  run->add_option("scenario", a.file, "scenario YAML file (keys: scenarios/reference.yaml)")->required();
  run->add_option("--set", a.sets,
                  "KEY=VALUE: override a scenario key with a YAML value, in order, e.g. --set hand.projector=classical "
                  "(repeatable; default: none)");
  run->add_option("--out", a.out, "output directory (default: runs/<scenario name>)");
  run->add_option("--controller", a.controller,
                  "PLUGIN.so: your own controller, a shared library with REEMVS_CONTROLLER_PLUGIN "
                  "(reemvs/control/controller_plugin.hpp; default: the built-in one)");
  run->add_option("--detector", a.detector,
                  "PLUGIN.so: your own marker detector, a shared library with REEMVS_DETECTOR_PLUGIN "
                  "(reemvs/perception/detector_plugin.hpp; default: ArUco)");
  run->add_flag("--video", a.video, "also write video.mp4: head camera beside an external view (default: off)");
  run->add_option("--perception", a.perception, "aruco | ideal: override perception.mode (default: the scenario's)")
      ->check(CLI::IsMember({"aruco", "ideal"}));
  run->add_option("--duration", a.duration,
                  "simulated seconds: override stop.duration_s, 0 < T <= 1e5 (default: the scenario's, 40 s)");
  run->add_option("--seed", a.seed, "integer 0..2^64-1: override the scenario's seed (default: the scenario's, 1)");
  run->add_flag("--force", a.force,
                "write into a non-empty --out that holds no earlier run, clearing it (default: refused; an earlier "
                "run's directory is always cleared first)");
  run->add_flag("--quiet", a.quiet, "print nothing (default: a progress bar on a terminal, lines otherwise)");
  run->add_flag("--no-plots", a.no_plots, "skip plots/ (tools/plot_run.py; default: plots written)");
  return run;
}

struct CheckArgs {
  std::string file;
  std::vector<std::string> sets;
};

int checkCommand(const CheckArgs& a) {
  const auto s = reemvs::loadScenario(a.file, a.sets);
  reemvs::checkScenarioAgainstModel(s, *reemvs::loadScenarioModel(s));
  std::cout << a.file << ": ok (" << s.name << ")\n";
  return 0;
}

CLI::App* declareCheck(CLI::App& app, CheckArgs& a) {
  auto* check = app.add_subcommand("check", "validate a scenario (with its overrides) against its model, and exit");
  check->footer("Exit status: 0 valid, 2 bad input (file:line: key 'a.b': what).");
  check->add_option("scenario", a.file, "scenario YAML file")->required();
  check->add_option("--set", a.sets, "KEY=VALUE: override a scenario key, as run does (repeatable; default: none)");
  return check;
}

struct BenchArgs {
  std::string file = (reemvs::dataDir() / "scenarios" / "pregrasp.yaml").string(), json;
  std::vector<std::string> sets;
  reemvs::BenchOptions opt;
};

int benchCommand(const BenchArgs& a) {
  const auto b = reemvs::runBenchmark(reemvs::loadScenario(a.file, a.sets), a.opt);
  std::cout << reemvs::benchTable(b);
  if (!a.json.empty()) reemvs::writeFileAtomic(a.json, b.dump(2) + "\n");
  return 0;
}

CLI::App* declareBench(CLI::App& app, BenchArgs& a) {
  auto* bench = app.add_subcommand("bench", "measure the pipeline's stages and real-time factors");
  bench->add_option("scenario", a.file, "scenario YAML file (default: the shipped scenarios/pregrasp.yaml)");
  bench->add_option("--duration", a.opt.duration_s, "simulated seconds per configuration (default: 10)")
      ->check(CLI::PositiveNumber);
  bench->add_option("--repeat", a.opt.repeat, "rounds of the configurations, interleaved; medians are reported (default: 3)")
      ->check(CLI::PositiveNumber);
  bench->add_option("--json", a.json, "also write the figures as JSON to this file (default: none)");
  bench->add_flag("--camera-effects", a.opt.camera_effects,
                  "also time each camera effect alone (noise, JPEG, lens, exposure, blur): ms per frame (default: off)");
  bench->add_option("--set", a.sets, "KEY=VALUE: override a scenario key (repeatable; default: none)");
  return bench;
}

struct SweepArgs {
  std::string file, out, perception, controller, detector;
  std::vector<std::string> sets;
  std::uint64_t seed = 0;
  bool seed_given = false;
  int jobs = static_cast<int>(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN)));
  int raster_threads = 0;
  bool emit = false, quiet = false, force = false, process_per_run = false;
};

// reemvs sweep: the campaign's draws run (or written as jobs), a line of counts.
int sweepCommand(const SweepArgs& a) {
  reemvs::Campaign c = reemvs::loadCampaign(a.file);
  if (a.seed_given) c.seed = a.seed;
  reemvs::SweepOptions so;
  so.out = a.out.empty() ? std::filesystem::path("campaigns") / c.name : std::filesystem::path(a.out);
  so.jobs = a.jobs;
  so.sets = a.sets;
  if (!a.perception.empty()) so.sets.push_back("perception.mode=" + a.perception);
  so.emit_jobs = a.emit;
  so.progress = !a.quiet;
  so.raster_threads = a.raster_threads;
  so.force = a.force;
  so.reuse_workers = !a.process_per_run;
  so.injected_faults = injectedSweepFaults();
  if (!a.controller.empty()) so.controller = reemvs::loadControllerPlugin(a.controller);
  if (!a.detector.empty()) so.detector = reemvs::loadDetectorPlugin(a.detector);
  so.executable = std::filesystem::canonical("/proc/self/exe");
  const reemvs::SweepResult r = reemvs::runSweep(c, so);
  if (!a.quiet) {
    if (a.emit)
      std::printf("%d runs written; jobs in %s/jobs.txt and %s/slurm_array.sh\n", r.runs, so.out.c_str(), so.out.c_str());
    else
      std::printf("%d runs: %d run now (%d successes, %d crash, %d hung, %d unfinished), %d already done; %.1f s\n"
                  "report: reemvs report %s\n",
                  r.runs, r.ran, r.successes, r.crashed, r.hung, r.unfinished, r.skipped, r.wall_s, so.out.c_str());
    if (r.interrupted_by)
      std::printf("stopped by signal %d: run the same command again to resume\n", r.interrupted_by);
  }
  return r.interrupted_by ? 128 + r.interrupted_by : 0;
}

CLI::App* declareSweep(CLI::App& app, SweepArgs& a) {
  auto* sweep = app.add_subcommand("sweep", "run a campaign's draws (or write them as jobs for GNU parallel / Slurm)");
  sweep->footer("Rerunning the same command resumes: draws with results are not run again; interrupted or incomplete "
                "runs are. Exit status: 0 done, 2 bad input (or --out in use by another sweep), 130 / 143 stopped by "
                "SIGINT / SIGTERM (the workers stopped with it).");
  sweep->add_option("campaign", a.file, "campaign YAML file (keys: scenarios/campaigns/README.md)")->required();
  sweep->add_option("--out", a.out, "campaign directory (default: campaigns/<campaign name>)");
  sweep->add_option("--jobs,-j", a.jobs, "worker processes (default: the number of cores)")->check(CLI::PositiveNumber);
  sweep->add_option("--perception", a.perception, "aruco | ideal: perception.mode of every draw (default: the base scenario's)")
      ->check(CLI::IsMember({"aruco", "ideal"}));
  sweep->add_option("--set", a.sets, "KEY=VALUE: override a scenario key in every draw (repeatable; default: none)");
  sweep->add_option("--seed", a.seed,
                    "integer 0..2^64-1: override the campaign's seed, for other draws of the same design, e.g. "
                    "held-out ones (default: the file's)")
      ->each([&a](const std::string&) { a.seed_given = true; });
  sweep->add_flag("--emit-jobs", a.emit,
                  "write the draws, jobs.txt (GNU parallel) and slurm_array.sh (sbatch), and run nothing (default: run)");
  sweep->add_option("--raster-threads", a.raster_threads,
                    "llvmpipe threads per worker, LP_NUM_THREADS (default 0: cores / jobs with more than one job)")
      ->check(CLI::NonNegativeNumber);
  sweep->add_flag("--quiet", a.quiet, "no progress (default: a line per finished run on stderr)");
  sweep->add_flag("--process-per-run", a.process_per_run,
                  "each draw in a fresh process, for a plugin that keeps state from one run to the next (default: each "
                  "of the --jobs workers runs draw after draw and keeps its GL context; the traces are the same)");
  sweep->add_option("--controller", a.controller,
                    "PLUGIN.so: every draw's controller, as run --controller (default: the built-in one)");
  sweep->add_option("--detector", a.detector, "PLUGIN.so: every draw's detector, as run --detector (default: ArUco)");
  sweep->add_flag("--force", a.force,
                  "write into a non-empty --out that is not a campaign directory reemvs wrote, and replace runs/<id>/out "
                  "directories reemvs did not write; other files are kept (default: refused)");
  return sweep;
}

struct ReportArgs {
  std::string dir, against;
  bool no_plots = false, video_failures = false;
};

// reemvs report: summary files, the table, the comparison, the plots and the page.
int reportCommand(const ReportArgs& a) {
  reemvs::ReportOptions ro;
  ro.plots = !a.no_plots;
  ro.video_failures = a.video_failures;
  ro.executable = std::filesystem::canonical("/proc/self/exe");
  const reemvs::WrittenReport w = reemvs::writeCampaignReport(a.dir, ro);
  std::cout << w.report.table;
  if (!a.against.empty()) {
    const reemvs::CampaignComparison cmp = reemvs::compareCampaigns(a.dir, a.against);
    reemvs::writeFileAtomic(std::filesystem::path(a.dir) / "agreement.json", cmp.json.dump(2) + "\n");
    std::cout << "against " << a.against << ": " << cmp.table;
  }
  if (!a.no_plots) std::cout << "plots in " << a.dir << "/plots, failed draws' plots in " << a.dir << "/failed\n";
  std::cout << "page: " << (std::filesystem::path(a.dir) / "index.html").string() << "\n";
  return 0;
}

CLI::App* declareReport(CLI::App& app, ReportArgs& a) {
  auto* report = app.add_subcommand("report", "aggregate a campaign directory's finished runs");
  report->footer("Writes DIR/summary.json, DIR/summary.csv, DIR/failures.csv, DIR/plots/, DIR/failed/<id>/plots/ and "
                 "DIR/index.html (open it in a browser); prints the table.");
  report->add_option("dir", a.dir, "campaign directory (the --out of reemvs sweep)")->required();
  report->add_flag("--no-plots", a.no_plots,
                   "skip DIR/plots/ and the failed draws' plots (tools/plot_campaign.py, plot_run.py; default: drawn)");
  report->add_flag("--video-failures", a.video_failures,
                   "also run each failed draw again with video, into DIR/failed/<id>/video/ (default: off)");
  report->add_option("--against", a.against,
                     "OTHER: the same campaign run another way (e.g. --perception ideal): outcome agreement per draw, "
                     "written to DIR/agreement.json (default: none)");
  return report;
}

struct CalibrateArgs {
  std::vector<std::string> dirs;
  double period_s = 0.25;
  std::string out;
};

// reemvs calibrate-ideal: ArUco's detection rate per marker and degree of
// the view's angle on recorded states, the bands where it misses, the --set that applies them.
int calibrateCommand(const CalibrateArgs& a) {
  const std::vector<std::filesystem::path> runs = reemvs::findRecordedRuns({a.dirs.begin(), a.dirs.end()});
  const reemvs::IdealCalibration c = reemvs::calibrateIdeal(runs, a.period_s);
  const nlohmann::json j = c.toJson();
  std::printf("%d runs, %d states every %g s\n", c.runs, c.states, a.period_s);
  for (const auto& [id, angles] : j["markers"].items()) {
    std::printf("marker %s: ArUco's detections / states ideal perception's rules pass, by degree of the view's angle\n",
                id.c_str());
    for (const auto& [angle, counts] : angles.items()) {
      std::printf("  %-9s (the bands agree with ArUco on %.1f %% of states):", angle.c_str(),
                  100 * counts["agreement"].get<double>());
      for (const auto& r : counts["bins"])
        if (r["seen"] != r["total"]) std::printf(" %d:%d/%d", r["from_deg"].get<int>(), r["seen"].get<int>(), r["total"].get<int>());
      std::printf("\n");
    }
    std::printf("  (bins not listed: every state seen)\n");
  }
  std::printf("missed bands (rate below %.2f over at least %d states): %s\n", reemvs::IdealCalibration::kMissedBelowRate,
              reemvs::IdealCalibration::kMinStates, j["missed_bands"].empty() ? "none" : j["set"].get<std::string>().c_str());
  std::printf("bands where ArUco decides (rate below %.2f): %s\n", reemvs::IdealCalibration::kArucoDecidesBelowRate,
              j["aruco_bands"].empty() ? "none" : j["set_aruco_bands"].get<std::string>().c_str());
  if (!a.out.empty()) reemvs::writeFileAtomic(a.out, j.dump(2) + "\n");
  return 0;
}

CLI::App* declareCalibrate(CLI::App& app, CalibrateArgs& a) {
  auto* calibrate = app.add_subcommand("calibrate-ideal",
                                       "measure where ArUco misses markers that ideal perception's rules pass, on recorded runs");
  calibrate->footer("Renders the runs' states again (trace.csv, scenario.resolved.yaml); prints the rates and the "
                    "--set perception.ideal.missed_bands=... that makes ideal perception miss them too.");
  calibrate->add_option("dirs", a.dirs, "run or campaign directories (searched for recorded runs)")->required();
  calibrate->add_option("--period", a.period_s, "seconds of trace between states rendered (default: 0.25)")
      ->check(CLI::Range(1e-3, 1e3));
  calibrate->add_option("--out", a.out, "FILE: the counts, rates and bands as JSON (default: none)");
  return calibrate;
}

struct CompareArgs {
  std::vector<std::string> dirs;
  std::string out = "compare";
  bool no_plots = false;
};

// reemvs compare: runs (or campaigns) side by side, a table and overlays.
int compareCommand(const CompareArgs& a) {
  std::vector<std::filesystem::path> dirs(a.dirs.begin(), a.dirs.end());
  const reemvs::Comparison c = reemvs::compareDirectories(dirs);
  reemvs::RunDirectory out(a.out, false, reemvs::kCompareKind);
  reemvs::writeFileAtomic(out.path() / "comparison.json", c.json.dump(2) + "\n");
  reemvs::writeFileAtomic(out.path() / "comparison.txt", c.table);
  std::cout << c.table;
  if (!a.no_plots) {
    std::vector<std::string> argv{reemvs::kPython, (reemvs::dataDir() / "tools" / "plot_compare.py").string(),
                                  (out.path() / "plots").string(), (out.path() / "comparison.json").string()};
    argv.insert(argv.end(), a.dirs.begin(), a.dirs.end());
    if (reemvs::runProgram(argv) != 0) {
      std::fprintf(stderr, "reemvs: plots failed (tools/plot_compare.py): %s stays INCOMPLETE\n", out.path().c_str());
      return reemvs::kExitOutputsIncomplete;
    }
  }
  out.commit();
  std::cout << "comparison in " << out.path().string() << (a.no_plots ? "" : " (plots/)") << "\n";
  return 0;
}

CLI::App* declareCompare(CLI::App& app, CompareArgs& a) {
  auto* compare = app.add_subcommand("compare", "put two or more runs (or campaigns) side by side");
  compare->footer("Runs: their metrics with the differences from the first, and their error, gaze and joint plots "
                  "overlaid. Campaigns: success rates, outcome agreement per draw, success per factor overlaid. Exit "
                  "status: 0 written, 2 bad input, 3 plots failed (DIR stays INCOMPLETE).");
  compare->add_option("dirs", a.dirs, "run directories (or campaign directories), the first the reference")
      ->required()
      ->expected(2, 26);
  compare->add_option("--out", a.out,
                      "DIR for comparison.json, comparison.txt and plots/: absent, empty or an earlier comparison "
                      "(default: compare)");
  compare->add_flag("--no-plots", a.no_plots, "skip plots/ (tools/plot_compare.py; default: plots written)");
  return compare;
}

struct ColumnsArgs {
  bool markdown = false;
};

// reemvs columns: trace.csv's columns, from their one definition (visitTraceRow).
int columnsCommand(const ColumnsArgs& a) {
  if (a.markdown) {
    std::cout << reemvs::traceColumnMarkdown();
    return 0;
  }
  for (const auto& c : reemvs::traceColumnTable())
    std::printf("%-18s %-7s %s\n", c.name.c_str(), c.unit.c_str(), c.meaning.c_str());
  std::printf("(then a controller's own columns, when it declares some: empty where it set none)\n");
  return 0;
}

CLI::App* declareColumns(CLI::App& app, ColumnsArgs& a) {
  auto* columns = app.add_subcommand("columns", "list trace.csv's columns: name, unit, meaning");
  columns->footer("An empty field in trace.csv is a quantity that cycle did not measure.");
  columns->add_flag("--markdown", a.markdown, "as a Markdown table, as the README holds it (default: plain text)");
  return columns;
}

}  // namespace

int main(int argc, char** argv) {
  injectOutputFaults();
  CLI::App app{"reemvs: closed-loop visual servoing of a simulated REEM upper body"};
  app.set_version_flag("--version", std::string("reemvs ") + reemvs::kVersion);
  app.require_subcommand(0, 1);
  RunArgs run;
  CheckArgs check;
  BenchArgs bench;
  SweepArgs sweep;
  ReportArgs report;
  CalibrateArgs calibrate;
  ColumnsArgs columns;
  CompareArgs compare;
  // Each subcommand and what it does; the one parsed runs.
  const std::pair<CLI::App*, std::function<int()>> commands[] = {
      {declareRun(app, run), [&] { return runCommand(run); }},
      {declareCheck(app, check), [&] { return checkCommand(check); }},
      {declareBench(app, bench), [&] { return benchCommand(bench); }},
      {declareSweep(app, sweep), [&] { return sweepCommand(sweep); }},
      {declareReport(app, report), [&] { return reportCommand(report); }},
      {declareCalibrate(app, calibrate), [&] { return calibrateCommand(calibrate); }},
      {declareCompare(app, compare), [&] { return compareCommand(compare); }},
      {declareColumns(app, columns), [&] { return columnsCommand(columns); }},
  };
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
    for (const auto& [sub, execute] : commands)
      if (*sub) return execute();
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
