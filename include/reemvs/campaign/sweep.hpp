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
// DIR/jobs.txt, DIR/slurm_array.sh   with --emit-jobs
#include <filesystem>
#include <string>
#include <vector>

#include "reemvs/campaign/campaign.hpp"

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
};

struct SweepResult {
  int runs = 0, skipped = 0, ran = 0, crashed = 0, hung = 0, successes = 0;
  double wall_s = 0;
};

// Writes the draws (validated first: nothing is written if one is invalid) and
// runs those without a result, or, with emit_jobs, writes the job files.  A
// draw whose scenario.yaml is unchanged and whose results exist is not run
// again (resume).  Throws InputError for bad input.
SweepResult runSweep(const Campaign& c, const SweepOptions& opt);

}  // namespace reemvs
