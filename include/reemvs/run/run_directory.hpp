#pragma once
// One run with its outputs: what `reemvs run` does, for the CLI and for the
// campaign workers alike (so that a run made by a sweep, by GNU parallel or by
// Slurm writes the same files from the same code).
#include <filesystem>

#include "reemvs/run/runner.hpp"

namespace reemvs {

struct RunDirectoryOptions {
  bool video = false;
  bool plots = true;      // tools/plot_run.py
  bool quiet = false;     // nothing on stdout / stderr
  bool progress = true;   // the progress bar (on a terminal) or lines (otherwise), unless quiet
};

// Runs s on `model` (compiled and checked against s) and writes `out`
// (README, "Reading the outputs").  Returns the exit code `reemvs run`
// promises: 0 converged, 1 otherwise.
int runToDirectory(const ModelPtr& model, const Scenario& s, const std::filesystem::path& out,
                   const RunDirectoryOptions& opt);

}  // namespace reemvs
