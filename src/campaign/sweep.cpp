#include "reemvs/campaign/sweep.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "reemvs/campaign/report.hpp"
#include "reemvs/core/errors.hpp"
#include "reemvs/run/outputs.hpp"
#include "reemvs/run/run_directory.hpp"
#include "reemvs/run/runner.hpp"

namespace reemvs {

namespace fs = std::filesystem;

namespace {

using SteadyClock = std::chrono::steady_clock;
// How often the pool looks at its workers.
constexpr auto kPollPeriod = std::chrono::milliseconds(20);

std::string readFile(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  if (!f) return {};
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::string shellQuote(const std::string& s) {
  std::string out = "'";
  for (char ch : s) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

// A test hook, for fault-injection tests only: REEMVS_SWEEP_FAULT="crash=0003,hang=0005"
// makes the pool's worker for those runs abort, or never finish.
std::string injectedFault(const std::string& id) {
  const char* env = std::getenv("REEMVS_SWEEP_FAULT");
  if (!env) return {};
  std::stringstream ss(env);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto eq = item.find('=');
    if (eq != std::string::npos && item.substr(eq + 1) == id) return item.substr(0, eq);
  }
  return {};
}

// The worker: one run in a forked child, which inherits the compiled model
// (no compile, no exec per run) and writes the run directory as `reemvs run` does.
[[noreturn]] void workerMain(const ModelPtr& model, const fs::path& scenario, const fs::path& out, const std::string& id,
                             int raster_threads) {
  if (raster_threads > 0) setenv("LP_NUM_THREADS", std::to_string(raster_threads).c_str(), 1);
  const std::string fault = injectedFault(id);
  if (fault == "crash") std::abort();
  if (fault == "hang")
    for (;;) pause();
  int code = 3;
  try {
    const Scenario s = loadScenario(scenario);
    RunDirectoryOptions o;
    o.quiet = true;
    o.plots = false;
    code = runToDirectory(model, s, out, o);
  } catch (const InputError& e) {
    std::fprintf(stderr, "reemvs sweep: run %s: %s\n", id.c_str(), e.what());
    code = 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "reemvs sweep: run %s: error: %s\n", id.c_str(), e.what());
  }
  std::fflush(nullptr);
  _exit(code);
}

void writeOutcome(const fs::path& run, Outcome o, const std::string& detail) {
  nlohmann::ordered_json j;
  j["status"] = nameOf(o);
  j["detail"] = detail;
  writeFileAtomic(run / "outcome.json", j.dump(2) + "\n");
}

struct Pending {
  std::string id;
  fs::path dir, scenario;
  const ModelPtr* model;
};

// One self-contained command per run (every run, finished or not, so that
// line i is run i on any engine), and an array job over the lines.
void writeJobFiles(const Campaign& c, const std::vector<Draw>& draws, const SweepOptions& opt) {
  const fs::path exe = fs::absolute(opt.executable);
  const fs::path dir = fs::absolute(opt.out).lexically_normal();
  std::ostringstream jobs;
  for (const Draw& d : draws)
    jobs << shellQuote(exe.string()) << " run " << shellQuote((dir / "runs" / d.id / "scenario.yaml").string())
         << " --out " << shellQuote((dir / "runs" / d.id / "out").string()) << " --quiet --no-plots\n";
  writeFileAtomic(opt.out / "jobs.txt", jobs.str());
  std::ostringstream sb;
  sb << "#!/bin/bash\n"
     << "# Slurm array job for campaign " << c.name << ": task i runs line i+1 of jobs.txt.\n"
     << "# Submit from any directory: sbatch " << shellQuote((dir / "slurm_array.sh").string()) << "\n"
     << "# A run's own exit status (1: not converged) is its result, not a job failure.\n"
     << "#SBATCH --job-name=reemvs-" << c.name << "\n"
     << "#SBATCH --array=0-" << draws.size() - 1 << "\n"
     << "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n"
     << "#SBATCH --time=" << static_cast<long>(std::ceil(c.run_timeout_s / 60.0)) << "\n"
     << "#SBATCH --output=" << (dir / "slurm" / "%A_%a.out").string() << "\n"
     << "line=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" " << shellQuote((dir / "jobs.txt").string()) << ")\n"
     << "eval \"$line\"\nstatus=$?\n[ \"$status\" -le 1 ] && exit 0\nexit \"$status\"\n";
  fs::create_directories(opt.out / "slurm");
  writeFileAtomic(opt.out / "slurm_array.sh", sb.str());
  fs::permissions(opt.out / "slurm_array.sh", fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                  fs::perm_options::add);
}

// The local pool: `jobs` forked workers at a time, each run watched for its
// wall-time limit; counts into res.
void runPool(const Campaign& c, const std::vector<Pending>& pending, const SweepOptions& opt,
             SteadyClock::time_point t0, SweepResult& res) {
  const int jobs = std::max(1, opt.jobs);
  const int cores = static_cast<int>(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN)));
  const int raster = opt.raster_threads > 0 ? opt.raster_threads : (jobs > 1 ? std::max(1, cores / jobs) : 0);
  struct Running {
    Pending p;
    SteadyClock::time_point start;
    bool hung = false;  // killed by the pool for its time limit (outcome.json written)
  };
  std::map<pid_t, Running> running;
  size_t next = 0;
  const bool tty = isatty(STDERR_FILENO);
  int done = 0;
  const auto progress = [&] {
    if (!opt.progress) return;
    const double el = std::chrono::duration<double>(SteadyClock::now() - t0).count();
    const double eta = done ? el / done * (static_cast<double>(pending.size()) - done) : 0.0;
    std::fprintf(stderr, tty ? "\r%d / %zu runs  %d successes  %d crash  %d hung  ETA %.0f s   " : "%d / %zu runs  %d successes  %d crash  %d hung  ETA %.0f s\n",
                 done, pending.size(), res.successes, res.crashed, res.hung, eta);
  };
  std::fflush(nullptr);  // nothing buffered is written twice by the children
  while (next < pending.size() || !running.empty()) {
    while (next < pending.size() && static_cast<int>(running.size()) < jobs) {
      const Pending& p = pending[next++];
      const pid_t pid = fork();
      if (pid < 0) throw std::runtime_error("sweep: fork failed");
      if (pid == 0) workerMain(*p.model, p.scenario, p.dir / "out", p.id, raster);
      running.emplace(pid, Running{p, SteadyClock::now()});
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid > 0) {
      const Running r = running.at(pid);
      running.erase(pid);
      ++done;
      ++res.ran;
      if (r.hung) {
        // outcome.json says hung
      } else if (WIFSIGNALED(status)) {
        writeOutcome(r.p.dir, Outcome::Crash, std::string("killed by signal ") + std::to_string(WTERMSIG(status)));
        ++res.crashed;
      } else if (WEXITSTATUS(status) > 1) {
        writeOutcome(r.p.dir, Outcome::Crash, "exit code " + std::to_string(WEXITSTATUS(status)));
        ++res.crashed;
      } else if (readRun(opt.out, r.p.id, c.success).outcome == Outcome::Success) {
        ++res.successes;
      }
      progress();
      continue;
    }
    for (auto& [cpid, r] : running) {
      if (!r.hung && std::chrono::duration<double>(SteadyClock::now() - r.start).count() > c.run_timeout_s) {
        r.hung = true;
        writeOutcome(r.p.dir, Outcome::Hung, "past run_timeout_s " + std::to_string(c.run_timeout_s) + " s of wall time");
        ++res.hung;
        kill(cpid, SIGKILL);
      }
    }
    std::this_thread::sleep_for(kPollPeriod);
  }
  if (opt.progress && tty) std::fprintf(stderr, "\n");
}

}  // namespace

SweepResult runSweep(const Campaign& c, const SweepOptions& opt) {
  const auto t0 = SteadyClock::now();
  SweepResult res;
  const std::vector<Draw> draws = makeDraws(c);
  res.runs = static_cast<int>(draws.size());

  // Every draw made and checked before anything is written.
  std::map<fs::path, ModelPtr> models;
  std::vector<std::string> texts;
  std::vector<fs::path> model_of;
  for (const Draw& d : draws) {
    const Scenario s = drawScenario(c, d, opt.sets);
    auto it = models.find(s.modelPath());
    if (it == models.end()) it = models.emplace(s.modelPath(), loadModel(s.modelPath())).first;
    checkScenarioAgainstModel(s, *it->second);
    texts.push_back(toYaml(s));
    model_of.push_back(s.modelPath());
  }

  fs::create_directories(opt.out / "runs");
  nlohmann::ordered_json cj;
  cj["name"] = c.name;
  cj["file"] = fs::absolute(c.file).lexically_normal().string();
  cj["base"] = c.base.string();
  cj["seed"] = c.seed;
  cj["draws"] = c.draws;
  cj["set"] = c.set;
  cj["extra_set"] = opt.sets;
  cj["success"] = {{"true_error_t_m", c.success.true_error_t_m}, {"true_error_r_deg", c.success.true_error_r_deg},
                   {"definition", successDefinition(c.success)}};
  cj["runs"] = nlohmann::ordered_json::array();
  for (const Draw& d : draws) cj["runs"].push_back({{"id", d.id}, {"values", d.values}});

  std::vector<Pending> pending;
  for (size_t i = 0; i < draws.size(); ++i) {
    const fs::path run = opt.out / "runs" / draws[i].id;
    const fs::path yaml = run / "scenario.yaml";
    const bool same = readFile(yaml) == texts[i];
    // A run cut short by a signal (a sweep stopped with Ctrl-C) has a result
    // of sorts; resuming runs it again, as it does a run left INCOMPLETE.
    const RunRecord done = readRun(opt.out, draws[i].id, c.success);
    const bool interrupted = done.metrics.is_object() && done.metrics.value("status", "") == "interrupted";
    if (same && done.outcome != Outcome::Missing && !fs::exists(run / "out" / "INCOMPLETE") && !interrupted) {
      ++res.skipped;  // resume: this draw has its result
      continue;
    }
    if (!same) {
      fs::remove_all(run);  // another draw lived here: its results are not this one's
      fs::create_directories(run);
      writeFileAtomic(yaml, texts[i]);
    }
    fs::remove_all(run / "out");
    fs::remove(run / "outcome.json");
    pending.push_back({draws[i].id, run, yaml, &models.at(model_of[i])});
  }
  writeFileAtomic(opt.out / "campaign.json", cj.dump(2) + "\n");

  if (opt.emit_jobs)
    writeJobFiles(c, draws, opt);
  else
    runPool(c, pending, opt, t0, res);
  res.wall_s = std::chrono::duration<double>(SteadyClock::now() - t0).count();
  return res;
}

}  // namespace reemvs
