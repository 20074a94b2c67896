#pragma once
// One run with its outputs: what `reemvs run` does, for the CLI and for the
// campaign workers alike (so that a run made by a sweep, by GNU parallel or by
// Slurm writes the same files from the same code).
#include <filesystem>

#include "reemvs/run/runner.hpp"

namespace reemvs {

// The exit code of a run whose directory could not be completed (distinct
// from 1, not converged, and 2, bad input).
inline constexpr int kExitOutputsIncomplete = 3;
// The interpreter the plot scripts run with (Debian's, which has matplotlib).
inline constexpr const char* kPython = "/usr/bin/python3";

struct RunDirectoryOptions {
  bool video = false;
  bool plots = true;      // tools/plot_run.py
  bool quiet = false;     // nothing on stdout / stderr
  bool progress = true;   // the progress bar (on a terminal) or lines (otherwise), unless quiet
  bool force = false;     // clear a non-empty --out that holds no earlier run (RunDirectory)
  // The run's controller (--controller PLUGIN.so: control/controller_plugin.hpp); empty: the built-in one.
  ControllerFactory controller;
  std::string controller_name = "built-in";  // metrics.json "controller"
  // The run's detector (--detector PLUGIN.so: perception/detector_plugin.hpp); empty: ArUco.
  DetectorFactory detector;
  std::string detector_name = "aruco";       // metrics.json "detector"
};

// Runs s on `model` (compiled and checked against s) and writes `out`
// (README, "Reading the outputs"), trace.csv as the run goes.  SIGINT and
// SIGTERM end the run early: trace.csv and metrics.json (status interrupted)
// are written, the video is closed so that what was recorded plays, the
// plots drawn; INCOMPLETE stays only if that could not be done.  Returns the exit code `reemvs run` promises:
// 0 converged, 1 not converged or fault, kExitOutputsIncomplete when a
// promised file could not be written (a full disk, a plot that failed: the
// directory then stays marked INCOMPLETE), 128 + the signal when interrupted
// (130, 143).  Throws InputError before anything is written for a bad --out.
int runToDirectory(const ModelPtr& model, const Scenario& s, const std::filesystem::path& out,
                   const RunDirectoryOptions& opt);

}  // namespace reemvs
