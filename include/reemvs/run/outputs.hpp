#pragma once
// What a run leaves behind (see README, "Reading the outputs"):
//   DIR/scenario.resolved.yaml, DIR/trace.csv, DIR/metrics.json (+ plots, video).
// Written atomically: each file goes to NAME.part and is renamed when complete;
// DIR/INCOMPLETE exists from the start of the run until every file is in place.
#include <nlohmann/json.hpp>

#include <cstdio>
#include <memory>

#include "reemvs/run/runner.hpp"

namespace reemvs {

// Header and rows of trace.csv: the loop's columns, then the controller's own
// (Controller::columns(), RunResult::extra_columns), an empty field where a
// row has no value for one.
std::string traceCsv(const RunResult& r, const Scenario& s);
std::string traceCsvHeader(const std::vector<std::string>& extra_columns = {});
std::string traceCsvRow(const TraceRow& row);

// The values of one trace row in trace.csv's column order (traceCsvHeader),
// the one definition of that order: v.number(x) for a number, v.text(s) for
// a marker status, v.optional(x) for a controller's own column (NaN: not set).  trace.csv and the Python package's arrays both walk it.
template <class V>
void visitTraceRow(const TraceRow& row, V& v) {
  v.number(row.t);
  for (int i = 0; i < 6; ++i) v.number(row.e[i]);
  v.number(row.e.norm());
  v.number(row.gaze_e.x());
  v.number(row.gaze_e.y());
  v.number(row.gaze_e_px.x());
  v.number(row.gaze_e_px.y());
  for (int j = 0; j < row.q_true.size(); ++j) {
    v.number(row.q_true[j]);
    v.number(row.q_meas[j]);
    v.number(row.qdot_cmd[j]);
  }
  v.number(row.blend);
  for (int j = 0; j < row.jla.size(); ++j) v.number(row.jla[j]);
  v.number(row.hand_scale);
  v.number(row.gaze_scale);
  v.text(toString(row.hand_status));
  v.text(toString(row.object_status));
  v.number(row.true_err_t);
  v.number(row.true_err_r);
  v.number(row.belief_offset_t);
  v.number(row.hand_margin_px);
  v.number(row.object_margin_px);
  v.number(row.both_visible ? 1.0 : 0.0);
  for (const double x : row.extra) v.optional(x);
}

// trace.csv written as the run goes: rows to trace.csv.part, flushed at least
// every `flush_every_s` of simulated time, renamed to trace.csv by close().
// What a run cut short by a signal recorded is on disk.
class TraceWriter {
 public:
  TraceWriter(const std::filesystem::path& path, double flush_every_s = 1.0);
  // The controller's own columns (RunOptions::on_columns), before the first row.
  void setExtraColumns(std::vector<std::string> names);
  void add(const TraceRow& row);
  void close();  // throws if writing failed (a full disk)

 private:
  std::filesystem::path path_, part_;
  std::FILE* f_ = nullptr;
  double flush_every_s_, last_flush_t_ = -1e300;
  bool failed_ = false;
  std::vector<std::string> extra_;
  bool header_written_ = false;
  void writeHeader();
};

// Wall seconds per simulated second, per stage: metrics.json's and bench's stage_time_s.
nlohmann::json stageTimesPerSimSecond(const StageTimes& st, double sim_time_s);

// metrics.json (keys documented in README), computed in one pass over the
// trace rows as they come: memory does not grow with the run.
class MetricsAccumulator {
 public:
  MetricsAccumulator();
  ~MetricsAccumulator();
  void add(const TraceRow& row);
  // The metrics of the rows added, with the run's result (its trace not read).
  nlohmann::json finish(const RunResult& r, const Scenario& s) const;

 private:
  struct Sums;
  std::unique_ptr<Sums> sums_;
};
// The same over r.trace (a run that kept its trace).
nlohmann::json computeMetrics(const RunResult& r, const Scenario& s);

// Fault injection, for tests: from now on the output layer (trace, every
// atomic file, the manifest, the video's PNGs) fails as a full disk would once
// `bytes` more bytes of outputs have been written by this process; -1 (the
// default) never.  The CLI sets it from REEMVS_OUTPUT_BYTE_LIMIT.
void injectOutputByteLimit(long long bytes);

// Write text to path atomically (path.part, then rename).
void writeFileAtomic(const std::filesystem::path& path, const std::string& text);

// The file by which reemvs knows a directory as its own: written first into
// every run directory and campaign directory it creates, as
//   {"tool": "reemvs", "kind": "run" | "campaign", "version": ...,
//    "complete": bool, "files": {relative path: bytes, ...}}   (a run's: "files" once complete)
// Only a directory holding one (or --force) is ever cleared; a run is
// finished only when its manifest is complete and every file it lists is
// there at its size.
inline constexpr const char* kManifestFile = "manifest.json";
inline constexpr const char* kRunKind = "run";
inline constexpr const char* kCampaignKind = "campaign";
// A JSON file's value, or null (no such file, not a regular file, larger than
// max_bytes, not JSON): read through readRegularFile, so never blocking.
nlohmann::json readJsonFile(const std::filesystem::path& path, std::uintmax_t max_bytes);
// DIR's manifest, or null when it has none that reemvs wrote (of that kind).
nlohmann::json readManifest(const std::filesystem::path& dir, const char* kind);
bool isReemvsDirectory(const std::filesystem::path& dir, const char* kind);
// Writes DIR's manifest atomically.  A run's is incomplete, or complete with
// the size of every regular file under DIR (the manifest and INCOMPLETE left
// out); a campaign's says only whose it is (its runs have their own).
void writeManifest(const std::filesystem::path& dir, const char* kind, bool complete);
// The text of the INCOMPLETE mark reemvs writes.
inline constexpr const char* kIncompleteText = "this run has not finished writing its outputs\n";
// Whether DIR holds only what a run that died before its first file leaves:
// INCOMPLETE with reemvs's text, and a run manifest reemvs wrote.  (A
// user's file of either name is not a mark.)
bool holdsOnlyDeadRunMarks(const std::filesystem::path& dir);
// A run directory reemvs may clear without --force: one it wrote (its
// manifest), or one holding only a dead run's marks.
bool isClearableRunDirectory(const std::filesystem::path& dir);
// Whether DIR holds nothing, or only the named entries.
bool holdsOnly(const std::filesystem::path& dir, const std::vector<std::string>& names);

// Marks DIR incomplete on construction (INCOMPLETE and an incomplete
// manifest), and complete on commit() (the manifest with every file's size,
// INCOMPLETE removed).  DIR must be absent, empty or a run directory reemvs
// wrote (its manifest), which is cleared first so that no file of that run
// stays beside this one's; anything else is refused (InputError naming
// --out) unless `force`, which clears it too.
class RunDirectory {
 public:
  explicit RunDirectory(std::filesystem::path dir, bool force = false);
  const std::filesystem::path& path() const { return dir_; }
  void commit();

 private:
  std::filesystem::path dir_;
};

}  // namespace reemvs
