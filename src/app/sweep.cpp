#include "reemvs/app/sweep.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "reemvs/app/report.hpp"
#include "reemvs/core/errors.hpp"
#include "reemvs/core/file_read.hpp"
#include "reemvs/app/interrupts.hpp"
#include "reemvs/run/outputs.hpp"
#include "reemvs/app/run_directory.hpp"
#include "reemvs/run/runner.hpp"
#include "reemvs/scenario/yaml_input.hpp"
#include "reemvs/sim/renderer.hpp"

namespace reemvs {

namespace fs = std::filesystem;

namespace {

using SteadyClock = std::chrono::steady_clock;
// How often the pool looks at its workers.
constexpr auto kPollPeriod = std::chrono::milliseconds(20);
// A sweep asked to stop gives its workers this long to write their
// directories (a run ends within one control cycle of SIGTERM, then closes its
// trace and video) before it kills them.
constexpr double kStopGraceS = 20.0;
// The lock a sweep holds on its campaign directory while it writes there.
constexpr const char* kLockFile = "sweep.lock";
// The names a sweep writes in a run's directory, and clears for a new draw.
constexpr const char* kRunEntries[] = {"scenario.yaml", "scenario.yaml.part", "outcome.json", "outcome.json.part", "out"};

// A draw's scenario.yaml as written before ("" when there is none to read).
std::string readFile(const fs::path& p) { return readRegularFile(p, kMaxInputFileBytes).text; }

std::string shellQuote(const std::string& s) {
  std::string out = "'";
  for (char ch : s) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

// A worker whose run ended with an error that is neither bad input nor an
// output it could not write (the message is on the sweep's stderr): a crash.
constexpr int kExitWorkerError = 4;

// One run in a worker: the exit code a process running it alone would have.
int runOne(const ModelPtr& model, const fs::path& scenario, const fs::path& out, const std::string& id,
           const SweepOptions& opt) {
  try {
    const Scenario s = loadScenario(scenario);
    RunDirectoryOptions o;
    o.quiet = true;
    o.plots = false;
    if (opt.controller) {
      o.controller = opt.controller->factory;
      o.controller_name = opt.controller->name;
    }
    if (opt.detector) {
      o.detector = opt.detector->factory;
      o.detector_name = opt.detector->name;
    }
    return runToDirectory(model, s, out, o);
  } catch (const InputError& e) {
    std::fprintf(stderr, "reemvs sweep: run %s: %s\n", id.c_str(), e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "reemvs sweep: run %s: error: %s\n", id.c_str(), e.what());
  }
  return kExitWorkerError;
}

// A test's injected fault for run `id`: the worker aborts, or never finishes.
void injectFault(const SweepOptions& opt, const std::string& id) {
  const auto f = opt.injected_faults.find(id);
  if (f == opt.injected_faults.end()) return;
  if (f->second == "crash") std::abort();
  if (f->second == "hang")
    for (;;) pause();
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
         << " --out " << shellQuote((dir / "runs" / d.id / "out").string()) << " --quiet --no-plots"
         << (opt.controller ? " --controller " + shellQuote(opt.controller->path.string()) : std::string())
         << (opt.detector ? " --detector " + shellQuote(opt.detector->path.string()) : std::string()) << "\n";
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

// A worker process of the pool, from the pool's side.  It runs draw after
// draw (SweepOptions::reuse_workers): the pool writes a draw's index on its
// task pipe; it answers with the run's exit code on its result pipe, or dies
// (a crash, a time-out's kill, an interrupt: the code a one-run process would
// exit with, which the pool reads from its status).  Without reuse it runs one
// draw and exits with its code.
struct Worker {
  pid_t pid = -1;
  int task_fd = -1, result_fd = -1;  // the pool's ends
  std::optional<size_t> run;         // the draw it runs, if any
  SteadyClock::time_point start;
  bool hung = false;                 // killed by the pool for its time limit (outcome.json written)
  bool killed = false;               // sent SIGKILL by the pool: never given another draw
};

// Reads or writes exactly n bytes (a pipe), retrying on EINTR; false at EOF or an error.
bool readAll(int fd, void* p, size_t n) {
  auto* b = static_cast<char*>(p);
  while (n > 0) {
    const ssize_t k = read(fd, b, n);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    b += k, n -= static_cast<size_t>(k);
  }
  return true;
}
bool writeAll(int fd, const void* p, size_t n) {
  const auto* b = static_cast<const char*>(p);
  while (n > 0) {
    const ssize_t k = write(fd, b, n);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    b += k, n -= static_cast<size_t>(k);
  }
  return true;
}

// The worker's side: the task pipe's indices until it closes.
[[noreturn]] void workerLoop(const std::vector<Pending>& pending, int task_fd, int result_fd, int raster,
                             const SweepOptions& opt) {
  if (raster > 0) setenv("LP_NUM_THREADS", std::to_string(raster).c_str(), 1);
  setRendererReuse(opt.reuse_workers);
  std::uint32_t index = 0;
  while (readAll(task_fd, &index, sizeof index)) {
    const Pending& p = pending.at(index);
    injectFault(opt, p.id);
    const std::int32_t code = runOne(*p.model, p.scenario, p.dir / "out", p.id, opt);
    std::fflush(nullptr);
    // Interrupted, or the last run of a one-run worker: exit with the code, as a process of its own would.
    if (!opt.reuse_workers || code == 128 + SIGINT || code == 128 + SIGTERM || !writeAll(result_fd, &code, sizeof code))
      _exit(code);
  }
  _exit(0);
}

// Starts a worker: its own process group (a signal to the sweep's group,
// Ctrl-C at a terminal, reaches the sweep alone, which stops the workers
// itself), killed by the kernel if the sweep dies first.  `others`: the
// pool's ends of the other workers' pipes, which the child closes (else a
// worker would hold another's task pipe open).
Worker startWorker(const std::vector<Pending>& pending, int raster, int lock_fd, const SweepOptions& opt,
                   const std::vector<int>& others) {
  int task[2], result[2];
  if (pipe2(task, O_CLOEXEC) != 0) throw std::runtime_error("sweep: pipe failed");
  if (pipe2(result, O_CLOEXEC) != 0) {
    close(task[0]), close(task[1]);
    throw std::runtime_error("sweep: pipe failed");
  }
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("sweep: fork failed");
  if (pid == 0) {
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(kExitOutputsIncomplete);  // the sweep died before the line above
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    signal(SIGPIPE, SIG_DFL);
    if (lock_fd >= 0) close(lock_fd);  // the lock is the sweep's alone
    for (int fd : others) close(fd);
    close(task[1]), close(result[0]);
    workerLoop(pending, task[0], result[1], raster, opt);
  }
  setpgid(pid, pid);  // also here, so that no signal can reach it before the child's own call
  close(task[0]), close(result[1]);
  fcntl(result[0], F_SETFL, fcntl(result[0], F_GETFL) | O_NONBLOCK);
  Worker w;
  w.pid = pid, w.task_fd = task[1], w.result_fd = result[0];
  return w;
}

// Closes the pool's ends of a worker's pipes.
void closeEnds(Worker& w) {
  if (w.task_fd >= 0) close(w.task_fd);
  if (w.result_fd >= 0) close(w.result_fd);
  w.task_fd = w.result_fd = -1;
}

// Waits for a worker's process to end.
void waitFor(pid_t pid) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
}

// A worker that died before its task pipe was written must not kill the
// sweep: the write fails with EPIPE instead (the previous disposition is
// restored on the way out; the workers restore the default).
class IgnoreSigpipe {
 public:
  IgnoreSigpipe() {
    struct sigaction ign {};
    ign.sa_handler = SIG_IGN;
    sigaction(SIGPIPE, &ign, &old_);
  }
  ~IgnoreSigpipe() { sigaction(SIGPIPE, &old_, nullptr); }
  IgnoreSigpipe(const IgnoreSigpipe&) = delete;
  IgnoreSigpipe& operator=(const IgnoreSigpipe&) = delete;

 private:
  struct sigaction old_ {};
};

// The local pool: `jobs` workers at a time, each run watched for its
// wall-time limit; counts into res.  A SIGINT or SIGTERM to the sweep stops
// it: no new run starts, each busy worker is sent SIGTERM (it writes its
// directory, status interrupted, which a resume runs again), those still
// alive after kStopGraceS are killed.
class Pool {
 public:
  Pool(const Campaign& c, const std::vector<Pending>& pending, const SweepOptions& opt, SteadyClock::time_point t0,
       int lock_fd, SweepResult& res)
      : c_(c), pending_(pending), opt_(opt), t0_(t0), lock_fd_(lock_fd), res_(res),
        jobs_(std::max(1, opt.jobs)), tty_(isatty(STDERR_FILENO)) {
    const int cores = static_cast<int>(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN)));
    raster_ = opt.raster_threads > 0 ? opt.raster_threads : (jobs_ > 1 ? std::max(1, cores / jobs_) : 0);
  }
  // Left by an exception (a fork or a file that failed): no worker outlives the pool.
  ~Pool() {
    for (Worker& w : workers_) {
      kill(-w.pid, SIGKILL);
      closeEnds(w);
      waitFor(w.pid);
    }
  }
  Pool(const Pool&) = delete;
  Pool& operator=(const Pool&) = delete;

  void run() {
    const InterruptScope interrupts;
    const IgnoreSigpipe ignore_sigpipe;
    std::fflush(nullptr);  // nothing buffered is written twice by the children
    while ((next_ < pending_.size() && !stop_since_) || busy()) {
      stopOnInterrupt();
      assignDraws();
      const bool progressed = collectResults();
      if (reapDead()) continue;
      killHung();
      if (!progressed) std::this_thread::sleep_for(kPollPeriod);
    }
    // Every draw done (or the sweep stopped): idle workers end at their task pipe's end.
    for (Worker& w : workers_) {
      closeEnds(w);
      waitFor(w.pid);
    }
    workers_.clear();  // nothing left for the destructor
    if (opt_.progress && tty_) std::fprintf(stderr, "\n");
  }

 private:
  bool busy() const {
    return std::any_of(workers_.begin(), workers_.end(), [](const Worker& w) { return w.run.has_value(); });
  }

  static void killWorker(Worker& w) {
    w.killed = true;
    kill(-w.pid, SIGKILL);
  }

  void progress() const {
    if (!opt_.progress) return;
    const double el = std::chrono::duration<double>(SteadyClock::now() - t0_).count();
    const double eta = done_ ? el / done_ * (static_cast<double>(pending_.size()) - done_) : 0.0;
    std::fprintf(stderr, tty_ ? "\r%d / %zu runs  %d successes  %d crash  %d hung  ETA %.0f s   " : "%d / %zu runs  %d successes  %d crash  %d hung  ETA %.0f s\n",
                 done_, pending_.size(), res_.successes, res_.crashed, res_.hung, eta);
  }

  // The sweep asked to stop: SIGTERM to the busy workers, SIGKILL after the grace.
  void stopOnInterrupt() {
    if (!stop_since_ && interruptSignal() != 0) {
      stop_since_ = SteadyClock::now();
      res_.interrupted_by = interruptSignal();
      for (const Worker& w : workers_)
        if (w.run) kill(-w.pid, SIGTERM);
    }
    if (stop_since_ && std::chrono::duration<double>(SteadyClock::now() - *stop_since_).count() > kStopGraceS)
      for (Worker& w : workers_)
        if (w.run) killWorker(w);
  }

  // Idle workers (new ones up to `jobs`) take the next draws.
  void assignDraws() {
    while (!stop_since_ && next_ < pending_.size()) {
      auto idle = std::find_if(workers_.begin(), workers_.end(),
                               [](const Worker& w) { return !w.run && !w.killed && w.task_fd >= 0; });
      if (idle == workers_.end()) {
        if (static_cast<int>(workers_.size()) >= jobs_) break;
        std::vector<int> others;
        for (const Worker& w : workers_) others.insert(others.end(), {w.task_fd, w.result_fd});
        workers_.push_back(startWorker(pending_, raster_, lock_fd_, opt_, others));
        idle = workers_.end() - 1;
      }
      const auto index = static_cast<std::uint32_t>(next_);
      if (!writeAll(idle->task_fd, &index, sizeof index)) {  // it died idle: reaped later, the draw goes to another
        closeEnds(*idle);
        continue;
      }
      idle->run = next_++;
      idle->start = SteadyClock::now();
      idle->hung = false;
    }
  }

  // Results of runs that ended with their worker alive; true if any came.
  bool collectResults() {
    bool any = false;
    for (Worker& w : workers_) {
      std::int32_t code = 0;
      if (!w.run || w.result_fd < 0 || read(w.result_fd, &code, sizeof code) != static_cast<ssize_t>(sizeof code)) continue;
      finished(w, code, 0);
      w.run.reset();
      any = true;
    }
    return any;
  }

  // Workers that died (each reaped by its own pid: the process may have
  // other children, a Python caller's): the run they held ended with them,
  // unless its result came first.  True if any was reaped.
  bool reapDead() {
    bool reaped = false;
    for (auto it = workers_.begin(); it != workers_.end();) {
      int status = 0;
      if (waitpid(it->pid, &status, WNOHANG) != it->pid) {
        ++it;
        continue;
      }
      std::int32_t code = 0;
      if (it->run && it->result_fd >= 0 && read(it->result_fd, &code, sizeof code) == static_cast<ssize_t>(sizeof code))
        finished(*it, code, 0);
      else if (it->run)
        finished(*it, WIFEXITED(status) ? WEXITSTATUS(status) : -1, WIFSIGNALED(status) ? WTERMSIG(status) : 0);
      closeEnds(*it);
      it = workers_.erase(it);
      reaped = true;
    }
    return reaped;
  }

  // Runs past run_timeout_s of wall time: recorded hung, their workers killed.
  void killHung() {
    for (Worker& w : workers_) {
      if (w.run && !w.hung && std::chrono::duration<double>(SteadyClock::now() - w.start).count() > c_.run_timeout_s) {
        w.hung = true;
        writeOutcome(pending_[*w.run].dir, Outcome::Hung,
                     "past run_timeout_s " + std::to_string(c_.run_timeout_s) + " s of wall time");
        ++res_.hung;
        killWorker(w);
      }
    }
  }

  // A run ended: with its exit code, or (signal_number != 0) by the signal that killed its worker.
  void finished(const Worker& w, int code, int signal_number) {
    const Pending& p = pending_[*w.run];
    ++done_;
    ++res_.ran;
    if (w.hung) {
      // outcome.json says hung
    } else if (signal_number != 0) {
      if (!stop_since_) {
        writeOutcome(p.dir, Outcome::Crash, std::string("killed by signal ") + std::to_string(signal_number));
        ++res_.crashed;
      }
    } else if (code == 128 + SIGINT || code == 128 + SIGTERM || code == kExitOutputsIncomplete) {
      // Cut short by a signal, or its files could not be completed: what its
      // directory holds says so (interrupted, incomplete), and a resume runs it again.
      ++res_.unfinished;
    } else if (code == kExitWorkerError) {
      writeOutcome(p.dir, Outcome::Crash, "the run failed with an error (its message is on the sweep's stderr)");
      ++res_.crashed;
    } else if (code > 1) {
      writeOutcome(p.dir, Outcome::Crash, "exit code " + std::to_string(code));
      ++res_.crashed;
    } else if (readRun(opt_.out, p.id, c_.success).outcome == Outcome::Success) {
      ++res_.successes;
    }
    progress();
  }

  const Campaign& c_;
  const std::vector<Pending>& pending_;
  const SweepOptions& opt_;
  SteadyClock::time_point t0_;
  int lock_fd_;
  SweepResult& res_;
  int jobs_, raster_ = 0;
  bool tty_;
  std::vector<Worker> workers_;
  size_t next_ = 0;
  int done_ = 0;
  std::optional<SteadyClock::time_point> stop_since_;
};

// Whether `p` is a real directory (not a link to one), and not some other file.
bool realDirectory(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(fs::symlink_status(p, ec));
}

// The campaign directory is a campaign's that reemvs wrote, or empty, or
// absent: anything else is refused (unless force) before anything is written.
void checkCampaignDirectory(const fs::path& out, bool force) {
  std::error_code ec;
  const auto st = fs::symlink_status(out, ec);
  if (!fs::exists(st)) return;
  if (fs::is_symlink(st) && !fs::exists(out, ec))
    throw InputError("--out", "", 0, out.string() + " is a symbolic link to nothing: refusing to write through it");
  if (!fs::is_directory(out, ec)) throw InputError("--out", "", 0, out.string() + " exists and is not a directory");
  if (force || isReemvsDirectory(out, kCampaignKind) || holdsOnly(out, {kLockFile})) return;
  throw InputError("--out", "", 0,
                   out.string() + " is not empty and is not a campaign directory reemvs wrote (no " + kManifestFile +
                       "): refusing to write into it (--force writes into it, replacing only what a sweep writes)");
}

// Takes the campaign directory's lock, or refuses: two sweeps writing one
// directory would run and record the same draws twice.  Returns the lock's fd
// (held until the process exits).
int lockCampaignDirectory(const fs::path& out) {
  const fs::path lock = out / kLockFile;
  const int fd = open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot open " + lock.string());
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    close(fd);
    throw InputError("--out", "", 0,
                     out.string() + " is in use by another sweep (" + lock.string() +
                         " is locked): wait for it to finish, or stop it, then run this again to resume");
  }
  return fd;
}

// Clears what a sweep wrote in run directory `run` (for another draw, or to run
// it again), and nothing else (checkRunDirectories made sure `out` is a run's).
void clearRunEntries(const fs::path& run, bool keep_scenario) {
  for (const char* name : kRunEntries) {
    if (keep_scenario && std::string(name).rfind("scenario.yaml", 0) == 0) continue;
    fs::remove_all(run / name);
  }
}

// The draws' run directories hold nothing a sweep did not write where it
// would clear: runs/<id> a real directory, runs/<id>/out a run directory
// reemvs wrote (or one that died before its first file).
void checkRunDirectories(const fs::path& out, const std::vector<Draw>& draws, bool force) {
  if (force) return;
  std::error_code ec;
  if (fs::exists(fs::symlink_status(out / "runs", ec)) && !realDirectory(out / "runs"))
    throw InputError("--out", "", 0, (out / "runs").string() + " is not a directory reemvs wrote (--force replaces it)");
  for (const Draw& d : draws) {
    const fs::path run = out / "runs" / d.id, o = run / "out";
    if (!fs::exists(fs::symlink_status(run, ec))) continue;
    if (!realDirectory(run))
      throw InputError("--out", "", 0, run.string() + " is not a directory reemvs wrote (--force replaces it)");
    if (fs::exists(fs::symlink_status(o, ec)) && !(realDirectory(o) && isClearableRunDirectory(o)))
      throw InputError("--out", "", 0,
                       o.string() + " is not a run directory reemvs wrote (no " + kManifestFile +
                           "): refusing to clear it (--force does)");
  }
}

// A path that goes into a job script must not carry a control character (a
// newline would end a #SBATCH line and start a command).
void checkScriptPath(const fs::path& p, const char* what) {
  for (const char ch : p.string())
    if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f)
      throw InputError(what, "", 0, "'" + p.string() + "' holds a control character: it cannot be written into jobs.txt");
}

// The campaign directory also goes unquoted into #SBATCH --output=, where a
// blank ends the option and '%' is one of Slurm's file-name patterns.
void checkSbatchPath(const fs::path& p) {
  for (const char ch : p.string())
    if (ch == ' ' || ch == '\t' || ch == '%' || ch == '"' || ch == '\'' || ch == '\\')
      throw InputError("--out", "", 0,
                       "'" + p.string() + "' holds a blank, a quote, a backslash or '%', which #SBATCH lines cannot carry: "
                       "choose another --out for --emit-jobs");
}

}  // namespace

SweepResult runSweep(const Campaign& c, const SweepOptions& opt) {
  const auto t0 = SteadyClock::now();
  SweepResult res;
  const std::vector<Draw> draws = makeDraws(c);
  res.runs = static_cast<int>(draws.size());

  // Every draw made and checked before anything is written.  The model's own
  // checks (its marker textures) once per model and hand-marker choice.
  std::map<fs::path, ModelPtr> models;
  std::set<std::pair<fs::path, int>> textures_checked;
  std::vector<fs::path> model_of;
  const bool tty = isatty(STDERR_FILENO);
  auto last_line = SteadyClock::now();
  for (size_t i = 0; i < draws.size(); ++i) {
    const Scenario s = drawScenario(c, draws[i], opt.sets);
    auto it = models.find(s.modelPath());
    if (it == models.end()) it = models.emplace(s.modelPath(), loadScenarioModel(s)).first;
    const bool textures = textures_checked.emplace(s.modelPath(), static_cast<int>(s.perception.hand_markers)).second;
    checkScenarioAgainstModel(s, *it->second, false, textures);
    model_of.push_back(s.modelPath());
    if (opt.progress && (SteadyClock::now() - last_line > std::chrono::seconds(1) || i + 1 == draws.size())) {
      std::fprintf(stderr, tty ? "\rchecking draws: %zu / %zu   " : "checking draws: %zu / %zu\n", i + 1, draws.size());
      if (tty && i + 1 == draws.size()) std::fprintf(stderr, "\n");
      last_line = SteadyClock::now();
    }
  }
  if (opt.emit_jobs) {
    checkScriptPath(fs::absolute(opt.out), "--out");
    checkSbatchPath(fs::absolute(opt.out).lexically_normal());
    checkScriptPath(fs::absolute(opt.executable), "the reemvs executable");
    if (opt.controller) checkScriptPath(opt.controller->path, "--controller");
    if (opt.detector) checkScriptPath(opt.detector->path, "--detector");
  }
  checkCampaignDirectory(opt.out, opt.force);
  checkRunDirectories(opt.out, draws, opt.force);

  fs::create_directories(opt.out);
  const int lock_fd = lockCampaignDirectory(opt.out);
  writeManifest(opt.out, kCampaignKind, false);  // from now on the directory is known as a campaign's
  if (opt.force && fs::exists(fs::symlink_status(opt.out / "runs")) && !realDirectory(opt.out / "runs"))
    fs::remove(opt.out / "runs");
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
    // Resolved again rather than kept from the check above: about 1 ms a draw,
    // against 8 kB of YAML per draw held for up to kMaxCampaignRuns draws.
    const std::string text = toYaml(drawScenario(c, draws[i], opt.sets));
    const bool same = readFile(yaml) == text;
    // A draw whose directory holds its result is done (resume); one cut short
    // by a signal, half-written or with a file gone is run again.
    if (same && isResult(readRun(opt.out, draws[i].id, c.success).outcome)) {
      ++res.skipped;
      continue;
    }
    if (opt.force && fs::exists(fs::symlink_status(run)) && !realDirectory(run)) fs::remove(run);
    fs::create_directories(run);
    clearRunEntries(run, same);
    if (!same) writeFileAtomic(yaml, text);
    pending.push_back({draws[i].id, run, yaml, &models.at(model_of[i])});
  }
  writeFileAtomic(opt.out / "campaign.json", cj.dump(2) + "\n");

  if (opt.emit_jobs)
    writeJobFiles(c, draws, opt);
  else
    Pool(c, pending, opt, t0, lock_fd, res).run();
  close(lock_fd);
  res.wall_s = std::chrono::duration<double>(SteadyClock::now() - t0).count();
  return res;
}

}  // namespace reemvs
