#pragma once
// What a run leaves behind (see README, "Reading the outputs"):
//   DIR/scenario.resolved.yaml, DIR/trace.csv, DIR/metrics.json (+ plots, video).
// Written atomically: each file goes to NAME.part and is renamed when complete;
// DIR/INCOMPLETE exists from the start of the run until every file is in place.
#include <nlohmann/json.hpp>

#include <cstdio>
#include <limits>
#include <memory>

#include "reemvs/core/joints.hpp"
#include "reemvs/run/runner.hpp"

namespace reemvs {

// Header and rows of trace.csv: the loop's columns, then the controller's own
// (Controller::columns(), RunResult::extra_columns), an empty field where a
// row has no value for one.
std::string traceCsv(const RunResult& r, const Scenario& s);
std::string traceCsvHeader(const std::vector<std::string>& extra_columns = {});
std::string traceCsvRow(const TraceRow& row);

// One column of trace.csv: its name (a joint's columns: this prefix and the
// joint's name, "q_true_arm_right_4"), its unit and what it holds.  The table
// of columns in the README and the HTML report is made from these
// (traceColumnTable, `reemvs columns`).
struct TraceColumn {
  const char* name;
  const char* unit;
  const char* meaning;
};

// A quantity a cycle did not measure (the hand error when the hand task did
// not run, the gaze error when the gaze task did not, a marker's margin when
// it was not detected) is NaN: an empty field in trace.csv, a gap in a plot.
inline constexpr double kNotMeasured = std::numeric_limits<double>::quiet_NaN();

// The values of one trace row in trace.csv's column order, the one definition
// of that order and of each column's name, unit and meaning:
//   v.number(column, x)            a number (NaN: not measured this cycle)
//   v.joint(column, joint, x)      a joint's number (column.name is a prefix)
//   v.text(column, s)              a marker status
//   v.extra(name, x)               a controller's own column (NaN: not set)
// trace.csv, its header, the column table and the Python package's arrays all walk it.
template <class V>
void visitTraceRow(const TraceRow& row, V& v) {
  static constexpr TraceColumn kE[6] = {
      {"e_0", "m", "hand error of the controller (eq. 6): translation x; empty where the hand task did not run"},
      {"e_1", "m", "hand error: translation y"},
      {"e_2", "m", "hand error: translation z"},
      {"e_3", "rad", "hand error: rotation theta-u x"},
      {"e_4", "rad", "hand error: rotation theta-u y"},
      {"e_5", "rad", "hand error: rotation theta-u z"}};
  const bool hand = row.hand_active, gaze = row.gaze_active;
  v.number({"time", "s", "simulated time of the control cycle"}, row.t);
  for (int i = 0; i < 6; ++i) v.number(kE[i], hand ? row.e[i] : kNotMeasured);
  v.number({"e_norm", "m, rad", "||e|| over its six components (metres and radians together, as eq. 4 takes it)"},
           hand ? row.e.norm() : kNotMeasured);
  v.number({"gaze_x", "1", "gaze error (eq. 11): the hand-object midpoint in normalised image coordinates, x; empty where the gaze task did not run"},
           gaze ? row.gaze_e.x() : kNotMeasured);
  v.number({"gaze_y", "1", "gaze error, normalised: y"}, gaze ? row.gaze_e.y() : kNotMeasured);
  v.number({"gaze_px_x", "px", "gaze error in pixels: x"}, gaze ? row.gaze_e_px.x() : kNotMeasured);
  v.number({"gaze_px_y", "px", "gaze error in pixels: y"}, gaze ? row.gaze_e_px.y() : kNotMeasured);
  for (int j = 0; j < row.q_true.size(); ++j) {
    const std::string_view name = kReemJointNames[static_cast<size_t>(j)];
    v.joint({"q_true_", "rad", "the joint's true position (the simulator's; the controller never reads it)"}, name,
            row.q_true[j]);
    v.joint({"q_meas_", "rad", "the joint's encoder reading (with its bias and quantisation)"}, name, row.q_meas[j]);
    v.joint({"qdot_cmd_", "rad/s", "the joint velocity commanded"}, name, row.qdot_cmd[j]);
  }
  v.number({"blend", "1", "lbar(||e||) of eq. 4: the hand task's gain blend, 0-1"}, row.blend);
  for (int j = 0; j < row.jla.size(); ++j)
    v.joint({"jla_", "1", "joint-limit avoidance's activation lambda_l on the joint (the paper's ref. [14]): 0 in "
                          "the safe zone, rising through the transition zone, 1 in the critical zone"},
            kReemJointNames[static_cast<size_t>(j)], row.jla[j]);
  v.number({"hand_scale", "1", "the hand command's velocity-scaling factor (1: not scaled)"}, row.hand_scale);
  v.number({"gaze_scale", "1", "the gaze command's velocity-scaling factor (1: not scaled)"}, row.gaze_scale);
  v.text({"hand_marker", "status", "the hand marker: fresh (detected in the latest image), held (the last detection, "
                                   "within the hold time), remembered (the controller acts on its memory), lost"},
         toString(row.hand_status));
  v.text({"object_marker", "status", "the object marker, the same four states"}, toString(row.object_status));
  v.number({"true_err_t", "m", "the hand's true distance from its goal (ground truth, never read by the controller)"},
           row.true_err_t);
  v.number({"true_err_r", "rad", "the hand's true rotation from its goal"}, row.true_err_r);
  v.number({"belief_offset_t", "m", "|believed - true| hand-marker position: the calibration error the robot sees"},
           row.belief_offset_t);
  v.number({"hand_margin_px", "px", "the detected hand marker's nearest corner to the image border; empty: not "
                                    "detected in the last image"},
           row.hand_seen ? row.hand_margin_px : kNotMeasured);
  v.number({"object_margin_px", "px", "the same for the object marker"},
           row.object_seen ? row.object_margin_px : kNotMeasured);
  v.number({"both_visible", "0/1", "both markers detected in this cycle's image"}, row.both_visible ? 1.0 : 0.0);
  for (size_t k = 0; k < row.extra.size(); ++k) v.extra(k, row.extra[k]);
}

// trace.csv's columns as a table: a joint's columns once, as "q_true_<joint>";
// the controller's own columns are not in it (they are the controller's).
struct TraceColumnDoc {
  std::string name, unit, meaning;
};
std::vector<TraceColumnDoc> traceColumnTable();
// The table as Markdown (name | unit | meaning), as the README holds it.
std::string traceColumnMarkdown();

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
  // The run's stop rule: the metrics judge its error as the moving-mean rule would.
  explicit MetricsAccumulator(const StopConfig& stop);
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
inline constexpr const char* kCompareKind = "compare";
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
// --out) unless `force`, which clears it too.  `kind`: the manifest's (a
// run's by default; reemvs compare writes a "compare" directory the same way).
class RunDirectory {
 public:
  explicit RunDirectory(std::filesystem::path dir, bool force = false, const char* kind = kRunKind);
  const std::filesystem::path& path() const { return dir_; }
  void commit();

 private:
  std::filesystem::path dir_;
  const char* kind_;
};

}  // namespace reemvs
