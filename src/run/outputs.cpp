#include "reemvs/run/outputs.hpp"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <cmath>
#include <fstream>
#include <sstream>

#include "reemvs/core/errors.hpp"
#include "reemvs/core/file_read.hpp"
#include "reemvs/core/joints.hpp"
#include "reemvs/core/version.hpp"
#include "reemvs/run/stop_rule.hpp"

namespace reemvs {

namespace {
// ||e|| counts as rising beyond noise when it grows by more than this share of its
// value between two control cycles (ArUco pose noise at 0.4-0.6 m is ~0.1 % of the
// distance, i.e. well under 1 % of the error norms that matter here).
constexpr double kNormRiseRelative = 0.01;
// ... and by more than this absolute amount (m-and-rad units of e): about 3.5x the
// cycle-to-cycle standard deviation of ||e|| with ArUco once converged (1.4e-4,
// measured on pregrasp.yaml).
constexpr double kNormRiseAbsolute = 5e-4;
// Error values below this are noise, not decay: they are left out of the decay fit.
constexpr double kDecayFitFloor = 2e-3;

// Least-squares slope of log(y) against t, as running sums over the samples
// with y > floor: rate() returns -slope (0 with fewer than 3 samples).
struct DecayFit {
  double n = 0, st = 0, sy = 0, stt = 0, sty = 0;
  void add(double t, double y, double floor) {
    if (!(y > floor)) return;
    const double ly = std::log(y);
    n += 1, st += t, sy += ly, stt += t * t, sty += t * ly;
  }
  double rate() const {
    if (n < 3) return 0.0;
    const double den = n * stt - st * st;
    if (std::abs(den) < 1e-12) return 0.0;
    return -(n * sty - st * sy) / den;
  }
};
// A manifest is a few hundred bytes per file listed; beyond this it is not one.
constexpr std::uintmax_t kMaxManifestBytes = 1 << 20;
}  // namespace

namespace {
// The output byte budget of injectOutputByteLimit (-1: none), and what was spent.
std::atomic<long long> g_output_limit{-1}, g_output_bytes{0};
bool spendOutputBytes(size_t n) {
  const long long limit = g_output_limit.load();
  return limit < 0 || (g_output_bytes += static_cast<long long>(n)) <= limit;
}
}  // namespace

void injectOutputByteLimit(long long bytes) {
  g_output_bytes.store(0);
  g_output_limit.store(bytes);
}

namespace {
// A row of the robot's size, to walk the columns without a run.
TraceRow columnsRow() {
  TraceRow row;
  const Eigen::Index n = static_cast<Eigen::Index>(kReemJointNames.size());
  row.q_true = row.q_meas = row.qdot_cmd = row.jla = VecX::Zero(n);
  return row;
}

// The header's names, in visitTraceRow's order.
struct HeaderWriter {
  std::string out;
  void add(std::string_view name, std::string_view suffix = {}) {
    if (!out.empty()) out += ',';
    out.append(name).append(suffix);
  }
  void number(const TraceColumn& c, double) { add(c.name); }
  void joint(const TraceColumn& c, std::string_view j, double) { add(c.name, j); }
  void text(const TraceColumn& c, const char*) { add(c.name); }
  void extra(size_t, double) {}
};

// trace.csv's text of a row: 9 significant digits; an empty field for a
// quantity not measured (NaN) and for a controller's column it did not set.
struct CsvRowWriter {
  std::ostringstream o;
  bool first = true;
  void sep() {
    if (!first) o << ',';
    first = false;
  }
  void number(const TraceColumn&, double x) {
    sep();
    if (!std::isnan(x)) o << x;
  }
  void joint(const TraceColumn& c, std::string_view, double x) { number(c, x); }
  void text(const TraceColumn&, const char* s) {
    sep();
    o << s;
  }
  void extra(size_t, double x) {
    sep();
    if (!std::isnan(x)) o << x;
  }
};

// The column table: each name once (a joint's columns as PREFIX<joint>).
struct DocWriter {
  std::vector<TraceColumnDoc> rows;
  void add(const TraceColumn& c, const std::string& name) {
    for (const auto& r : rows)
      if (r.name == name) return;
    rows.push_back({name, c.unit, c.meaning});
  }
  void number(const TraceColumn& c, double) { add(c, c.name); }
  void joint(const TraceColumn& c, std::string_view, double) { add(c, std::string(c.name) + "<joint>"); }
  void text(const TraceColumn& c, const char*) { add(c, c.name); }
  void extra(size_t, double) {}
};
}  // namespace

std::string traceCsvHeader(const std::vector<std::string>& extra_columns) {
  HeaderWriter h;
  const TraceRow row = columnsRow();
  visitTraceRow(row, h);
  for (const std::string& c : extra_columns) h.add(c);
  return h.out + '\n';
}

std::vector<TraceColumnDoc> traceColumnTable() {
  DocWriter d;
  const TraceRow row = columnsRow();
  visitTraceRow(row, d);
  return d.rows;
}

std::string traceColumnMarkdown() {
  std::string out = "| column | unit | meaning |\n|---|---|---|\n";
  for (const auto& r : traceColumnTable()) out += "| `" + r.name + "` | " + r.unit + " | " + r.meaning + " |\n";
  return out;
}

std::string traceCsvRow(const TraceRow& row) {
  CsvRowWriter w;
  w.o.precision(9);
  visitTraceRow(row, w);
  w.o << '\n';
  return w.o.str();
}

std::string traceCsv(const RunResult& r, const Scenario&) {
  std::string out = traceCsvHeader(r.extra_columns);
  for (const auto& row : r.trace) out += traceCsvRow(row);
  return out;
}

TraceWriter::TraceWriter(const std::filesystem::path& path, double flush_every_s)
    : path_(path), part_(path.string() + ".part"), flush_every_s_(flush_every_s) {
  f_ = std::fopen(part_.c_str(), "wb");
  if (!f_) throw OutputError("cannot write " + part_.string());
}

void TraceWriter::setExtraColumns(std::vector<std::string> names) {
  extra_ = std::move(names);
  if (f_ && !header_written_) writeHeader();  // at the loop's start: a run cut short then leaves a header
}

void TraceWriter::writeHeader() {
  header_written_ = true;
  const std::string h = traceCsvHeader(extra_);
  failed_ |= !spendOutputBytes(h.size()) || std::fwrite(h.data(), 1, h.size(), f_) != h.size();
}

void TraceWriter::add(const TraceRow& row) {
  if (!f_) return;
  if (!header_written_) writeHeader();
  if (failed_) return;
  const std::string line = traceCsvRow(row);
  failed_ |= !spendOutputBytes(line.size()) || std::fwrite(line.data(), 1, line.size(), f_) != line.size();
  if (row.t - last_flush_t_ >= flush_every_s_) {
    failed_ |= std::fflush(f_) != 0;
    last_flush_t_ = row.t;
  }
}

void TraceWriter::close() {
  if (!f_) return;
  if (!header_written_) writeHeader();
  failed_ |= std::fflush(f_) != 0;
  failed_ |= std::fclose(f_) != 0;
  f_ = nullptr;
  if (failed_) throw OutputError("write failed: " + part_.string() + " (disk full?)");
  std::filesystem::rename(part_, path_);
}

nlohmann::json stageTimesPerSimSecond(const StageTimes& st, double sim_time_s) {
  const double k = 1.0 / std::max(sim_time_s, 1e-9);
  return {{"physics", st.physics * k},     {"motors", st.motors * k},       {"render", st.render * k},
          {"readback", st.readback * k},   {"image_effects", st.image_effects * k}, {"detection", st.detection * k}, {"control", st.control * k},
          {"recording", st.recording * k}, {"video", st.video * k},         {"video_external", st.video_external * k},
          {"video_encode", st.video_encode * k}, {"camera_wait", st.camera_wait * k}};
}

struct MetricsAccumulator::Sums {
  double first_belief_offset_t = 0, last_true_err_t = 0, last_true_err_r = 0;
  bool have_hand = false;
  double last_hand_et = 0, last_hand_er = 0;
  double gaze_peak = 0, gaze_final = 0;
  int visible = 0, frames = 0;
  double jla_time = 0, prev_t = 0;
  bool prev_jla = false;
  VecX peak_qdot, min_q, max_q;
  int rises = 0, pairs = 0;
  double prev_norm = 0;
  DecayFit norm_fit, comp_fit[6];
  // Per marker (hand, object): losses (a cycle lost after one that was not),
  // the first one's time, and the time spent lost.
  // The cause of the first and of the latest loss: why the marker was
  // missed in the newest image that missed it when the loss began (noteMisses).
  struct Losses {
    bool was_lost = false;
    int count = 0;
    double first = -1, total = 0;
    double last = -1, last_end = -1;  // when the latest loss began, and ended
    std::optional<MarkerSight> first_cause, last_cause;  // none: no image had missed it
  } losses[2];
  VecX last_jla, last_q_meas;
  double last_t = 0;
  // The moving-mean stop rule's window (run/stop_rule.hpp), whatever rule
  // stopped the run: a time-out's noise told from a real residual.
  MeanErrorWindow mean_e;
  explicit Sums(const StopConfig& stop) : mean_e(stop) {}
};

MetricsAccumulator::MetricsAccumulator(const StopConfig& stop) : sums_(std::make_unique<Sums>(stop)) {}
MetricsAccumulator::~MetricsAccumulator() = default;

void MetricsAccumulator::add(const TraceRow& row) {
  Sums& a = *sums_;
  if (a.frames == 0) {
    a.first_belief_offset_t = row.belief_offset_t;
    a.peak_qdot = VecX::Zero(row.qdot_cmd.size());
    a.min_q = row.q_true;
    a.max_q = row.q_true;
  }
  a.last_true_err_t = row.true_err_t;
  a.last_true_err_r = row.true_err_r;
  if (row.gaze_active) {
    a.gaze_peak = std::max(a.gaze_peak, row.gaze_e_px.norm());
    a.gaze_final = row.gaze_e_px.norm();
  }
  // JLA's active time: each interval from a row with JLA acting to the next row.
  if (a.prev_jla) a.jla_time += row.t - a.prev_t;
  const MarkerStatus status[2] = {row.hand_status, row.object_status};
  for (int k = 0; k < 2; ++k) {
    Sums::Losses& l = a.losses[k];
    if (l.was_lost && a.frames > 0) l.total += row.t - a.prev_t;
    const bool lost = status[k] == MarkerStatus::Lost;
    const std::optional<MarkerSight>& miss = k == 0 ? row.hand_miss : row.object_miss;
    if (lost && !l.was_lost) {
      ++l.count;
      l.last = row.t;
      l.last_cause = miss;
      if (l.first < 0) l.first = row.t;
    }
    // A loss that began before any image had missed the marker (a camera
    // latency, the first cycles of a run) takes the cause of the first image
    // that does.
    if (lost && !l.last_cause) l.last_cause = miss;
    if (lost && l.count == 1) l.first_cause = l.last_cause;
    if (!lost && l.was_lost) l.last_end = row.t;
    l.was_lost = lost;
  }
  a.mean_e.add(row.t, row.e, row.hand_active);
  a.prev_jla = row.jla.size() && row.jla.maxCoeff() > 0;
  a.prev_t = row.t;
  a.last_jla = row.jla;
  a.last_q_meas = row.q_meas;
  a.last_t = row.t;
  ++a.frames;
  a.visible += row.both_visible ? 1 : 0;
  for (int q = 0; q < row.qdot_cmd.size(); ++q) a.peak_qdot[q] = std::max(a.peak_qdot[q], std::abs(row.qdot_cmd[q]));
  a.min_q = a.min_q.cwiseMin(row.q_true);
  a.max_q = a.max_q.cwiseMax(row.q_true);
  if (row.hand_active) {
    const double norm = row.e.norm();
    if (a.have_hand) {  // a pair of consecutive hand-task norms
      ++a.pairs;
      if (norm - a.prev_norm > std::max(kNormRiseAbsolute, kNormRiseRelative * a.prev_norm)) ++a.rises;
    }
    a.have_hand = true;
    a.last_hand_et = row.e.head<3>().norm();
    a.last_hand_er = row.e.tail<3>().norm();
    a.prev_norm = norm;
    a.norm_fit.add(row.t, norm, kDecayFitFloor);
    for (int c = 0; c < 6; ++c) a.comp_fit[c].add(row.t, std::abs(row.e[c]), kDecayFitFloor);
  }
}

namespace {
// A miss's cause as metrics.json holds it: {"cause", "occluder"}; null when no image was missed.
nlohmann::json sightJson(const std::optional<MarkerSight>& miss, const std::vector<std::string>& bodies) {
  if (!miss) return nullptr;
  const MarkerSight& m = *miss;
  nlohmann::json j = {{"cause", nameOf(m.cause)}, {"occluder", nullptr}};
  if (m.cause == SightCause::Occluded && m.occluder_body >= 0 && static_cast<size_t>(m.occluder_body) < bodies.size())
    j["occluder"] = bodies[static_cast<size_t>(m.occluder_body)];
  return j;
}

// The joints whose readings, at the end, were at their guard
// (robust.limit_guard): no farther from a limit than the guard's margin and
// the motor loop's overshoot past it (kGuardOvershootRad).
std::vector<std::string> jointsAtGuard(const VecX& q_meas, const RunResult& r, const Scenario& s) {
  std::vector<std::string> out;
  if (!s.robust.limit_guard.enabled) return out;
  const RobustParams robust = s.robustParams();
  for (int q = 0; q < q_meas.size() && q < r.lower.size(); ++q) {
    const double margin = robust.guardMargin(std::string(kReemJointNames[static_cast<size_t>(q)]), s.isGazeJoint(q));
    if (std::min(q_meas[q] - r.lower[q], r.upper[q] - q_meas[q]) <= margin + kGuardOvershootRad)
      out.emplace_back(kReemJointNames[static_cast<size_t>(q)]);
  }
  return out;
}

// A cause's words: "outside the image", "occluded by r_hand_link", ...
std::string sightWords(const nlohmann::json& c) {
  if (!c.is_object()) return "no image missed it (lost from the start)";
  const std::string cause = c["cause"].get<std::string>();
  if (cause == "occluded") return "occluded by " + (c["occluder"].is_string() ? c["occluder"].get<std::string>() : std::string("a body"));
  if (cause == "detection_failed_in_view") return "in view but not detected";
  if (cause == "outside_image") return "outside the image";
  if (cause == "behind_camera") return "behind the camera";
  if (cause == "beyond_incidence_limit") return "seen beyond the incidence limit";
  if (cause == "too_small") return "too small in the image";
  if (cause == "hidden_by_event") return "hidden by a scenario event";
  return cause;
}

// Why a run did not converge, as precisely as the loop can tell: its class
// (the status), a cause key report groups by, the marker and its loss, the
// joints at their avoidance zone, the fault; and a sentence saying all that.
// Null for a converged run (report judges its accuracy and margins).
nlohmann::json failureJson(const nlohmann::json& j, const RunResult& r, const Scenario& s, const VecX& last_jla,
                           const VecX& last_q_meas, bool have_hand, const std::optional<Vec6>& mean_e) {
  using nlohmann::json;
  if (r.status == RunStatus::Converged) return nullptr;
  json f;
  f["class"] = toString(r.status);
  char buf[320];
  if (r.status == RunStatus::Fault || r.status == RunStatus::Interrupted) {
    f["cause"] = toString(r.status);
    f["detail"] = r.message;
    return f;
  }
  if (r.status == RunStatus::ConvergedRemembered) {
    const std::string& m = r.converged_on_memory;
    f["cause"] = "converged_remembered:" + m;
    f["marker"] = m == "hand_and_object" ? json(nullptr) : json(m);
    std::snprintf(buf, sizeof buf,
                  "the stop rule held on an error computed from the %s marker's remembered pose, not a detection: "
                  "%.2f mm / %.3f deg from the goal in truth, which the robot cannot know",
                  m == "hand_and_object" ? "hand and object" : m.c_str(),
                  1e3 * j["final_true_error_t_m"].get<double>(), j["final_true_error_r_rad"].get<double>() * 180 / M_PI);
    f["detail"] = buf;
    return f;
  }
  // The marker lost at the end, the one lost the longest when both are.
  std::string marker;
  double since = 1e300;
  for (const char* k : {"hand", "object"}) {
    const json& e = j["marker_events"][k];
    if (e["lost_at_end"].get<bool>() && e["last_lost_s"].get<double>() < since) {
      marker = k;
      since = e["last_lost_s"].get<double>();
    }
  }
  std::vector<std::string> at_zone;
  for (int q = 0; q < last_jla.size(); ++q)
    if (last_jla[q] > 0) at_zone.emplace_back(kReemJointNames[static_cast<size_t>(q)]);
  f["joints_in_avoidance_zone_at_end"] = at_zone;
  const std::vector<std::string> at_guard = jointsAtGuard(last_q_meas, r, s);
  f["joints_at_guard_at_end"] = at_guard;
  f["joint_nearest_limit"] = j["min_joint_limit_margin_joint"];
  if (!marker.empty()) {
    const json& e = j["marker_events"][marker];
    const json& c = e["last_lost_cause"];
    f["cause"] = marker + "_lost:" + (c.is_object() ? c["cause"].get<std::string>() : std::string("never_seen"));
    f["marker"] = marker;
    f["lost_at_s"] = e["last_lost_s"];
    f["lost_for_s"] = e["last_lost_for_s"];
    f["sight"] = c;
    std::snprintf(buf, sizeof buf, "%s marker lost at %.2f s and not found again for %.2f s: %s", marker.c_str(),
                  e["last_lost_s"].get<double>(), e["last_lost_for_s"].get<double>(), sightWords(c).c_str());
    f["detail"] = std::string(buf) + (r.message.empty() ? "" : " (" + r.message + ")");
    return f;
  }
  // Noise: the error's resolved moving mean (the moving_mean rule's) below the
  // stop thresholds at the end, which the rule that ran did not stop on.
  const StopConfig& st = s.stop;
  const bool noise = r.status == RunStatus::Timeout && mean_e && mean_e->head<3>().norm() < st.converged_translation_m &&
                     mean_e->tail<3>().norm() < st.converged_rotation_rad;
  f["cause"] = noise               ? "not_converged:noise"
               : !at_zone.empty()  ? "not_converged:joint_limit_avoidance"
               : !at_guard.empty() ? "not_converged:limit_guard"
                                   : "not_converged";
  f["marker"] = nullptr;
  char vision[96] = "no hand error ever measured";
  if (have_hand)
    std::snprintf(vision, sizeof vision, "vision error %.2f mm / %.3f deg at the end",
                  1e3 * j["final_vision_error_t_m"].get<double>(), j["final_vision_error_r_rad"].get<double>() * 180 / M_PI);
  std::snprintf(buf, sizeof buf, "not converged in %.1f s: %s (converged below %.2f mm / %.3f deg), true %.2f mm / %.3f deg",
                s.stop.duration_s, vision, 1e3 * s.stop.converged_translation_m, s.stop.converged_rotation_rad * 180 / M_PI,
                1e3 * j["final_true_error_t_m"].get<double>(), j["final_true_error_r_rad"].get<double>() * 180 / M_PI);
  std::string d = buf;
  if (noise) {
    std::snprintf(buf, sizeof buf,
                  "; noise: the error's resolved moving mean was %.2f mm / %.3f deg at the end, below the thresholds "
                  "(stop.filter: moving_mean would have stopped the run)",
                  1e3 * mean_e->head<3>().norm(), mean_e->tail<3>().norm() * 180 / M_PI);
    d += buf;
  }
  if (!at_zone.empty()) {
    d += "; joint-limit avoidance acting on";
    for (const auto& q : at_zone) d.append(" ").append(q);
  }
  if (!at_guard.empty()) {
    d += "; at the limit guard:";
    for (const auto& q : at_guard) d.append(" ").append(q);
  }
  f["detail"] = d;
  return f;
}
}  // namespace

nlohmann::json MetricsAccumulator::finish(const RunResult& r, const Scenario& s) const {
  using nlohmann::json;
  const Sums& a = *sums_;
  json j;
  j["status"] = toString(r.status);
  j["message"] = r.message;
  j["scenario"] = s.name;
  j["perception"] = toString(s.perception.mode);
  // Each marker's losses (a cycle lost after one that was not), the first's
  // and the latest's time and cause, the time spent lost, lost at the end.
  for (int k = 0; k < 2; ++k) {
    const Sums::Losses& l = a.losses[k];
    json e = {{"lost_count", l.count},
              {"first_lost_s", l.first >= 0 ? json(l.first) : json(nullptr)},
              {"lost_s", l.total},
              {"lost_at_end", l.was_lost}};
    if (l.count > 0) {
      e["first_lost_cause"] = sightJson(l.first_cause, r.body_names);
      e["last_lost_s"] = l.last;
      e["last_lost_for_s"] = (l.was_lost ? a.last_t : l.last_end) - l.last;
      e["last_lost_cause"] = sightJson(l.last_cause, r.body_names);
    }
    j["marker_events"][k == 0 ? "hand" : "object"] = e;
  }
  j["seed"] = s.seed;
  j["time_to_converge_s"] = r.time_to_converge_s >= 0 ? json(r.time_to_converge_s) : json(nullptr);
  j["seeking_view_s"] = r.seeking_view_s;
  j["final_vision_error_t_m"] = a.have_hand ? a.last_hand_et : 0.0;
  j["final_vision_error_r_rad"] = a.have_hand ? a.last_hand_er : 0.0;
  j["final_true_error_t_m"] = a.last_true_err_t;  // 0 when no row was recorded
  j["final_true_error_r_rad"] = a.last_true_err_r;
  j["initial_belief_offset_m"] = a.first_belief_offset_t;
  // Joint margins over the run (true positions): 0 at a limit, 1 at mid-range.
  double min_margin = 1.0;
  std::string min_joint;
  double peak_ratio = 0;
  for (int q = 0; q < a.min_q.size(); ++q) {
    const double range = r.upper[q] - r.lower[q];
    const double mg = 2.0 * std::min(a.min_q[q] - r.lower[q], r.upper[q] - a.max_q[q]) / range;
    if (mg < min_margin) {
      min_margin = mg;
      min_joint = std::string(kReemJointNames[static_cast<size_t>(q)]);
    }
  }
  for (int q = 0; q < a.peak_qdot.size(); ++q)
    if (r.velocity_bounds[q] > 0) peak_ratio = std::max(peak_ratio, a.peak_qdot[q] / r.velocity_bounds[q]);
  j["min_joint_limit_margin"] = min_margin;
  j["min_joint_limit_margin_joint"] = min_joint;
  j["gaze_final_error_px"] = a.gaze_final;
  j["gaze_peak_error_px"] = a.gaze_peak;
  j["markers_visible_fraction"] = a.frames ? double(a.visible) / a.frames : 0.0;
  j["jla_active_time_s"] = a.jla_time;
  j["peak_velocity_ratio"] = peak_ratio;
  j["norm_rise_fraction"] = a.pairs ? double(a.rises) / a.pairs : 0.0;
  j["decay_rate_norm"] = a.norm_fit.rate();
  json dc = json::array();
  for (int c = 0; c < 6; ++c) dc.push_back(a.comp_fit[c].rate());
  j["decay_rate_components"] = dc;
  j["hand_lambda"] = s.hand.params.gain.lambda;
  j["velocity_bound_rad_s"] = s.hand.params.max_velocity;
  json limits = json::object();
  for (int q = 0; q < r.lower.size(); ++q)
    limits[std::string(kReemJointNames[static_cast<size_t>(q)])] = {r.lower[q], r.upper[q]};
  j["joint_limits"] = limits;
  // The feasibility oracle's verdict (null when stop.check_feasibility is false).
  if (r.feasibility) {
    const Feasibility& f = *r.feasibility;
    json q = json::object();
    for (int k = 0; k < f.q.size(); ++k) q[std::string(kReemJointNames[static_cast<size_t>(k)])] = f.q[k];
    j["feasibility"] = {{"feasible", f.feasible},
                        {"reason", f.feasible ? json(nullptr) : json(f.reason)},
                        {"detail", f.detail},
                        {"reach_error_t_m", f.reach_error_t_m},
                        {"reach_error_r_rad", f.reach_error_r_rad},
                        {"q", q},
                        {"time_s", r.feasibility_time_s}};
  } else {
    j["feasibility"] = nullptr;
  }
  j["wall_time_s"] = r.wall_time_s;
  j["setup_time_s"] = r.setup_time_s;
  j["loop_time_s"] = r.loop_time_s;
  j["sim_time_s"] = r.sim_time_s;
  j["real_time_factor"] = r.wall_time_s > 0 ? r.sim_time_s / r.wall_time_s : 0.0;
  j["frames"] = r.frames;
  j["camera_pipelined"] = r.camera_pipelined;
  j["camera_region_frames"] = r.camera_region_frames;
  j["camera_region_misses"] = r.camera_region_misses;
  j["camera_followed_frames"] = r.camera_followed_frames;
  j["stage_time_s"] = stageTimesPerSimSecond(r.stages, r.sim_time_s);
  j["stage_time_note"] = "seconds of wall time per simulated second, per stage";
  j["failure"] = failureJson(j, r, s, a.last_jla, a.last_q_meas, a.have_hand, a.mean_e.resolvedMean());
  return j;
}

nlohmann::json computeMetrics(const RunResult& r, const Scenario& s) {
  MetricsAccumulator a(s.stop);
  for (const TraceRow& row : r.trace) a.add(row);
  return a.finish(r, s);
}

void writeFileAtomic(const std::filesystem::path& path, const std::string& text) {
  const auto part = std::filesystem::path(path.string() + ".part");
  {
    std::ofstream f(part, std::ios::binary);
    if (!f) throw OutputError("cannot write " + part.string());
    if (!spendOutputBytes(text.size())) throw OutputError("write failed: " + part.string() + " (disk full)");
    f << text;
    f.flush();
    f.close();
    if (!f) throw OutputError("write failed: " + part.string() + " (disk full?)");
  }
  std::filesystem::rename(part, path);
}

nlohmann::json readJsonFile(const std::filesystem::path& path, std::uintmax_t max_bytes) {
  const FileRead r = readRegularFile(path, max_bytes);
  if (r.status != FileRead::Status::Ok) return nullptr;
  try {
    return nlohmann::json::parse(r.text);
  } catch (const nlohmann::json::exception&) {
    return nullptr;
  }
}

nlohmann::json readManifest(const std::filesystem::path& dir, const char* kind) {
  nlohmann::json j = readJsonFile(dir / kManifestFile, kMaxManifestBytes);
  if (!j.is_object() || j.value("tool", "") != "reemvs" || j.value("kind", "") != kind) return nullptr;
  return j;
}

bool isReemvsDirectory(const std::filesystem::path& dir, const char* kind) { return !readManifest(dir, kind).is_null(); }

void writeManifest(const std::filesystem::path& dir, const char* kind, bool complete) {
  namespace fs = std::filesystem;
  nlohmann::ordered_json j;
  j["tool"] = "reemvs";
  j["kind"] = kind;
  j["version"] = kVersion;
  if (std::string(kind) == kRunKind) j["complete"] = complete;
  if (complete && std::string(kind) == kRunKind) {
    nlohmann::ordered_json files = nlohmann::ordered_json::object();
    std::vector<std::pair<std::string, std::uintmax_t>> found;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
      if (!e.is_regular_file()) continue;
      const std::string rel = fs::relative(e.path(), dir).generic_string();
      if (rel == kManifestFile || rel == "INCOMPLETE") continue;
      found.emplace_back(rel, e.file_size());
    }
    std::sort(found.begin(), found.end());
    for (const auto& [rel, size] : found) files[rel] = size;
    j["files"] = files;
  }
  writeFileAtomic(dir / kManifestFile, j.dump(2) + "\n");
}

bool holdsOnlyDeadRunMarks(const std::filesystem::path& dir) {
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name == "INCOMPLETE") {
      const FileRead r = readRegularFile(e.path(), 4096);
      if (r.status != FileRead::Status::Ok || r.text != kIncompleteText) return false;
    } else if (name != kManifestFile || !isReemvsDirectory(dir, kRunKind)) {
      return false;
    }
  }
  return !ec;
}

bool isClearableRunDirectory(const std::filesystem::path& dir) {
  return isReemvsDirectory(dir, kRunKind) || holdsOnlyDeadRunMarks(dir);
}

bool holdsOnly(const std::filesystem::path& dir, const std::vector<std::string>& names) {
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (std::find(names.begin(), names.end(), e.path().filename().string()) == names.end()) return false;
  return !ec;
}

RunDirectory::RunDirectory(std::filesystem::path dir, bool force, const char* kind) : dir_(std::move(dir)), kind_(kind) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const auto st = fs::symlink_status(dir_, ec);
  if (fs::is_symlink(st) && !fs::exists(dir_, ec))
    throw InputError("--out", "", 0, dir_.string() + " is a symbolic link to nothing: refusing to write through it");
  if (fs::exists(dir_, ec)) {
    if (!fs::is_directory(dir_, ec)) throw InputError("--out", "", 0, dir_.string() + " exists and is not a directory");
    const bool empty = fs::is_empty(dir_, ec);
    const bool ours = kind_ == std::string(kRunKind) ? isClearableRunDirectory(dir_) : isReemvsDirectory(dir_, kind_);
    if (!empty && !ours && !force)
      throw InputError("--out", "", 0,
                       dir_.string() + " is not empty and is not a " + kind_ + " directory reemvs wrote (no " +
                           kManifestFile + "): refusing to write into it (--force clears it)");
    if (!empty) {
      // Every file of the earlier run goes, so none can pass for this run's;
      // the manifest last, so that a clearing cut short is still known as ours.
      for (const auto& e : fs::directory_iterator(dir_))
        if (e.path().filename() != kManifestFile) fs::remove_all(e.path());
      fs::remove(dir_ / kManifestFile);
    }
  }
  fs::create_directories(dir_);
  {
    std::ofstream mark(dir_ / "INCOMPLETE");
    mark << kIncompleteText;
    mark.close();
    if (!mark) throw OutputError("cannot write " + (dir_ / "INCOMPLETE").string());
  }
  writeManifest(dir_, kind_, false);
}

void RunDirectory::commit() {
  writeManifest(dir_, kind_, true);
  std::filesystem::remove(dir_ / "INCOMPLETE");
}

}  // namespace reemvs
