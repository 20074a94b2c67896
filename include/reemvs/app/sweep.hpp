#pragma once
// `reemvs sweep`: a campaign's draws written as resolved scenarios under
// DIR/runs/<id>/scenario.yaml, then run by a local pool of worker processes,
// or written out for other engines (--emit-jobs: jobs.txt for GNU parallel,
// slurm_array.sh for sbatch --array).  A campaign reads runs only through
// their files: any engine that can start `reemvs run` on a shared directory
// executes one, and `reemvs report` reads what they left.
//
// DIR/campaign.json       the campaign: name, seed, success criteria, and per
//                         run its id and drawn values (what report reads)
// DIR/runs/<id>/scenario.yaml   the complete scenario of the draw
// DIR/runs/<id>/out/            its run directory (`reemvs run` outputs)
// DIR/runs/<id>/outcome.json    crash or hung, when the local pool saw it
// DIR/manifest.json       whose directory this is (outputs.hpp); DIR/sweep.lock
// DIR/jobs.txt, DIR/slurm_array.sh   with --emit-jobs
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "reemvs/campaign/campaign.hpp"
#include "reemvs/app/plugins.hpp"

namespace reemvs {

struct SweepOptions {
  std::filesystem::path out;
  int jobs = 1;                      // worker processes
  std::vector<std::string> sets;     // --set for every draw (after the campaign's own)
  bool emit_jobs = false;            // write jobs.txt and slurm_array.sh instead of running
  bool progress = true;              // on stderr: a bar on a terminal, lines otherwise
  std::filesystem::path executable;  // the reemvs binary jobs.txt names
  // Software rasteriser threads per worker (LP_NUM_THREADS): 0 = cores / jobs
  // when jobs > 1, the driver's default otherwise.
  int raster_threads = 0;
  // Write into a non-empty directory that is not a campaign's reemvs wrote,
  // and replace what stands where a sweep writes (runs/<id>/scenario.yaml,
  // outcome.json, out/ even when reemvs did not write it, links); every
  // other file is kept.
  bool force = false;
  // Every draw's controller (--controller PLUGIN.so), loaded once here; the
  // workers inherit it, and jobs.txt names the plugin's path.  Empty: built-in.
  std::optional<LoadedController> controller;
  std::optional<LoadedDetector> detector;  // the same for --detector PLUGIN.so; empty: ArUco
  // Fault injection, for tests: run id -> "crash" (the worker aborts) or
  // "hang" (it never finishes).  The CLI fills it from REEMVS_SWEEP_FAULT.
  std::map<std::string, std::string> injected_faults;
  // Each worker process runs draw after draw and keeps its renderers (GL
  // context, the model's textures and meshes) from one run to the next
  // (setRendererReuse): a run's setup is then mostly its own.  false: a
  // fresh process per run, which a controller or detector that keeps state
  // from run to run in its own object needs (a Python one: reemvs.sweep sets
  // it).  The traces are the same either way
  // (RendererLease.RunsOnKeptRenderersGiveTheTracesOfFreshOnes; measured on
  // robustness.yaml's 60 ArUco draws: docs/measurements.md).
  bool reuse_workers = true;
};

struct SweepResult {
  int runs = 0, skipped = 0, ran = 0, crashed = 0, hung = 0, successes = 0;
  int unfinished = 0;      // cut short by a signal, or outputs incomplete: run again by a resume
  int interrupted_by = 0;  // the signal that stopped the sweep (SIGINT, SIGTERM), 0 if none did
  double wall_s = 0;
};

// Writes the draws (validated first: nothing is written if one is invalid) and
// runs those without a result, or, with emit_jobs, writes the job files.  A
// draw whose scenario.yaml is unchanged and whose directory holds its result
// (report.hpp, readRun) is not run again (resume).  The directory must be
// absent, empty or a campaign's that reemvs wrote (DIR/manifest.json) unless
// opt.force; the sweep holds DIR/sweep.lock while it writes, and a second
// sweep into DIR is refused.  Workers run in their own process groups and die
// with the sweep; SIGINT or SIGTERM stops it cleanly (interrupted_by).
// Throws InputError for bad input.
SweepResult runSweep(const Campaign& c, const SweepOptions& opt);

}  // namespace reemvs
