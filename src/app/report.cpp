#include "reemvs/app/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "reemvs/app/html_report.hpp"
#include "reemvs/app/json_fields.hpp"
#include "reemvs/app/run_directory.hpp"
#include "reemvs/app/spawn.hpp"
#include "reemvs/campaign/feasibility.hpp"
#include "reemvs/core/data_dir.hpp"
#include "reemvs/core/errors.hpp"
#include "reemvs/run/outputs.hpp"

namespace reemvs {

namespace {
constexpr double kZ95 = 1.959963984540054;  // two-sided 95 % normal quantile
// Numeric factors are reported in this many equal-width bins over their drawn range.
constexpr int kFactorBins = 4;
// The table names at most this many draws per cause, and lists at most this
// many failed draws (failures.csv and summary.json have them all).
constexpr size_t kIdsShown = 12, kFailuresShown = 20;

// A JSON file the project wrote is far smaller; beyond this it is not one.
constexpr std::uintmax_t kMaxJsonBytes = 64 << 20;

nlohmann::json readJson(const std::filesystem::path& p) { return readJsonFile(p, kMaxJsonBytes); }


std::string fmt(double v) {
  if (!std::isfinite(v)) return "";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const size_t i = static_cast<size_t>(std::floor(pos));
  const size_t k = std::min(i + 1, v.size() - 1);
  return v[i] + (pos - i) * (v[k] - v[i]);
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char ch : s) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return out + "\"";
}

std::string valueText(const nlohmann::json& v) {
  if (v.is_number()) return fmt(v.get<double>());
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}
}  // namespace

namespace {
// The outcome by the run's own figures.
Outcome byFigures(const nlohmann::json& m, const SuccessCriteria& c) {
  const std::string status = m.value("status", "");
  if (status == "timeout") return Outcome::Timeout;
  if (status == "lost") return Outcome::Lost;
  if (status == "converged_remembered") return Outcome::Remembered;
  if (status != "converged") return Outcome::Fault;
  if (!(numberAt(m, "min_joint_limit_margin") > 0)) return Outcome::JointLimit;
  if (!(numberAt(m, "peak_velocity_ratio") <= 1.0)) return Outcome::VelocityBound;
  if (!(numberAt(m, "final_true_error_t_m") <= c.true_error_t_m) ||
      !(numberAt(m, "final_true_error_r_rad") <= c.true_error_r_deg * M_PI / 180.0))
    return Outcome::Inaccurate;
  return Outcome::Success;
}
}  // namespace

Outcome classify(const nlohmann::json& m, const SuccessCriteria& c) {
  if (m.value("status", "") == "interrupted") return Outcome::Interrupted;  // stopped by a signal before its end: run again
  const Outcome o = byFigures(m, c);
  // A success proves the draw reachable and in view (the oracle's search can
  // miss a narrow way: feasibility.hpp); any other outcome of a draw it found
  // infeasible is no controller's failure.  An obstructed goal is no search's
  // verdict: the hand converged through a distractor the simulation lets it
  // pass, which no real hand could, so not even a success counts.
  const nlohmann::json& verdict = fieldAt(m, "feasibility");
  const nlohmann::json& feasible = fieldAt(verdict, "feasible");
  if (feasible.is_boolean() && !feasible.get<bool>()) {
    const nlohmann::json& reason = fieldAt(verdict, "reason");
    if (o != Outcome::Success || (reason.is_string() && reason.get_ref<const std::string&>() == kReasonObstructed))
      return Outcome::Infeasible;
  }
  return o;
}

std::string successDefinition(const SuccessCriteria& c) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "converged; true final error <= %g m and <= %g deg; every joint strictly inside its limits "
                "(min_joint_limit_margin > 0); peak_velocity_ratio <= 1",
                c.true_error_t_m, c.true_error_r_deg);
  return buf;
}

namespace {
// Why `out` does not hold a complete run ("" when it does); metrics set when it does.
std::string whyIncomplete(const std::filesystem::path& out, nlohmann::json& metrics) {
  namespace fs = std::filesystem;
  const nlohmann::json manifest = readManifest(out, kRunKind);
  if (manifest.is_null()) return std::string("no ") + kManifestFile + " written by reemvs";
  if (fs::exists(out / "INCOMPLETE")) return "marked INCOMPLETE (the run did not finish writing its outputs)";
  if (manifest.value("complete", false) != true || !manifest.contains("files") || !manifest["files"].is_object())
    return std::string(kManifestFile) + " is not complete";
  const auto& files = manifest["files"];
  for (const char* required : {"scenario.resolved.yaml", "trace.csv", "metrics.json"})
    if (!files.contains(required)) return std::string(kManifestFile) + " does not list " + required;
  for (const auto& [rel, size] : files.items()) {
    std::error_code ec;
    const fs::path f = out / rel;
    if (!fs::is_regular_file(f, ec)) return rel + " is missing";
    const auto actual = fs::file_size(f, ec);
    if (ec || !size.is_number_unsigned() || actual != size.get<std::uintmax_t>())
      return rel + " is " + std::to_string(actual) + " bytes, " + kManifestFile + " says " + size.dump();
  }
  metrics = readJson(out / "metrics.json");
  if (!metrics.is_object() || !metrics.contains("status") || !metrics["status"].is_string()) {
    metrics = nullptr;
    return "metrics.json is not a metrics object";
  }
  return "";
}
}  // namespace

RunRecord readRun(const std::filesystem::path& dir, const std::string& id, const SuccessCriteria& c) {
  RunRecord r;
  r.id = id;
  const auto run = dir / "runs" / id;
  try {
    const auto out = run / "out";
    const bool has_out = std::filesystem::exists(std::filesystem::symlink_status(out));
    nlohmann::json m;
    const std::string why = has_out ? whyIncomplete(out, m) : "not run";
    if (why.empty()) {
      r.metrics = m;
      r.outcome = classify(m, c);
      return r;
    }
    const nlohmann::json outcome = readJson(run / "outcome.json");
    if (outcome.is_object()) {
      const auto o = enumFromName<Outcome>(outcome.value("status", ""));
      if (o == Outcome::Crash || o == Outcome::Hung) {
        r.outcome = *o;
        r.detail = outcome.value("detail", "");
        return r;
      }
    }
    if (has_out) {
      r.outcome = Outcome::Incomplete;
      r.detail = why;
    }
  } catch (const std::exception& e) {
    r.outcome = Outcome::Incomplete;
    r.metrics = nullptr;
    r.detail = std::string("unreadable: ") + e.what();
  }
  return r;
}

std::pair<double, double> wilsonInterval(int k, int n) {
  if (n <= 0) return {0.0, 1.0};
  const double p = double(k) / n, z2 = kZ95 * kZ95;
  const double centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
  const double half = kZ95 * std::sqrt(p * (1 - p) / n + z2 / (4.0 * n * n)) / (1.0 + z2 / n);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

// Success rate per bin of each factor column, over finished runs: numeric
// factors in kFactorBins equal-width bins over their drawn range (when they
// took more values than that), others per value.
static nlohmann::ordered_json perFactorBins(const nlohmann::json& c, const std::vector<RunRecord>& records,
                                     const std::vector<std::string>& columns) {
  nlohmann::ordered_json per;
  for (const auto& k : columns) {
    std::vector<std::pair<nlohmann::json, bool>> vals;
    for (size_t i = 0; i < records.size(); ++i)
      if (isResult(records[i].outcome) && records[i].outcome != Outcome::Infeasible && c["runs"][i]["values"].contains(k))
        vals.emplace_back(c["runs"][i]["values"][k], records[i].outcome == Outcome::Success);
    nlohmann::ordered_json bins = nlohmann::ordered_json::array();
    const bool numeric = !vals.empty() && std::all_of(vals.begin(), vals.end(), [](const auto& v) { return v.first.is_number(); });
    std::set<double> distinct;
    if (numeric)
      for (const auto& v : vals) distinct.insert(v.first.get<double>());
    if (numeric && distinct.size() > static_cast<size_t>(kFactorBins)) {
      const double a = *distinct.begin(), b = *distinct.rbegin();
      std::vector<int> n(kFactorBins, 0), ok(kFactorBins, 0);
      for (const auto& [v, good] : vals) {
        const int i = std::min(kFactorBins - 1, static_cast<int>((v.get<double>() - a) / (b - a) * kFactorBins));
        ++n[static_cast<size_t>(i)];
        ok[static_cast<size_t>(i)] += good ? 1 : 0;
      }
      for (int i = 0; i < kFactorBins; ++i) {
        const auto [wl, wh] = wilsonInterval(ok[static_cast<size_t>(i)], n[static_cast<size_t>(i)]);
        bins.push_back({{"lo", a + (b - a) * i / kFactorBins}, {"hi", a + (b - a) * (i + 1) / kFactorBins},
                        {"runs", n[static_cast<size_t>(i)]}, {"successes", ok[static_cast<size_t>(i)]},
                        {"rate", n[static_cast<size_t>(i)] ? double(ok[static_cast<size_t>(i)]) / n[static_cast<size_t>(i)] : 0.0},
                        {"wilson95", {wl, wh}}});
      }
    } else {
      std::map<std::string, std::pair<int, int>> cat;
      for (const auto& [v, good] : vals) {
        auto& e = cat[valueText(v)];
        ++e.first;
        e.second += good ? 1 : 0;
      }
      for (const auto& [v, e] : cat) {
        const auto [wl, wh] = wilsonInterval(e.second, e.first);
        bins.push_back({{"value", v}, {"runs", e.first}, {"successes", e.second},
                        {"rate", double(e.second) / e.first}, {"wilson95", {wl, wh}}});
      }
    }
    per[k] = bins;
  }
  return per;
}

// The summary as the table `reemvs report` prints, from its JSON alone.
static std::string summaryTable(const nlohmann::ordered_json& s) {
  const int finished = s["finished"].get<int>(), successes = s["successes"].get<int>(), missing = s["missing"].get<int>();
  std::ostringstream t;
  char line[256];
  std::snprintf(line, sizeof line, "campaign %s: %d of %zu runs finished", s["campaign"].get<std::string>().c_str(), finished,
                s["runs"].get<size_t>());
  t << line;
  if (missing) t << " (" << missing << " missing: not run yet, or still running)";
  t << "\n";
  if (!s["unfinished"].empty()) {
    t << s["unfinished"].size() << " runs unfinished (run again by `reemvs sweep` on this directory):\n";
    for (const auto& u : s["unfinished"])
      t << "  " << u["id"].get<std::string>() << " " << u["outcome"].get<std::string>() << ": "
        << u["detail"].get<std::string>() << "\n";
  }
  const int feasible = s.contains("feasible") ? s["feasible"].get<int>() : finished;  // summaries before the oracle
  std::snprintf(line, sizeof line, "success %d / %d%s = %.1f %%  (95 %% Wilson interval %.1f - %.1f %%)\n", successes,
                feasible, feasible < finished ? " feasible" : "", feasible ? 100.0 * successes / feasible : 0.0,
                100 * s["success_rate_wilson95"][0].get<double>(), 100 * s["success_rate_wilson95"][1].get<double>());
  t << line << "  success: " << s["success_definition"].get<std::string>() << "\n";
  t << "by outcome:";
  for (const auto& n : kOutcomeNames)
    if (const int k = s["by_outcome"].value(n.name, 0)) t << "  " << n.name << " " << k;
  t << "\n";
  if (s.contains("infeasible") && !s["infeasible"].empty()) {
    t << s["infeasible"].size() << " infeasible draws, not in the rate (the feasibility oracle, stop.check_feasibility):\n";
    for (const auto& u : s["infeasible"])
      t << "  " << u["id"].get<std::string>() << " " << u["reason"].get<std::string>() << ": "
        << u["detail"].get<std::string>() << "\n";
  }
  const nlohmann::ordered_json &ttc = s["time_to_converge_s"], &et = s["final_true_error_t_m"], &er = s["final_true_error_r_rad"];
  if (ttc["n"].get<size_t>() > 0) {
    std::snprintf(line, sizeof line, "time to converge: median %.2f s, p95 %.2f s (%zu converged runs)\n",
                  ttc["median"].get<double>(), ttc["p95"].get<double>(), ttc["n"].get<size_t>());
    t << line;
  }
  if (!et["median"].is_null()) {
    std::snprintf(line, sizeof line, "true final error: median %.2f mm / %.3f deg, p95 %.2f mm / %.3f deg\n",
                  1e3 * et["median"].get<double>(), er["median"].get<double>() * 180 / M_PI, 1e3 * et["p95"].get<double>(),
                  er["p95"].get<double>() * 180 / M_PI);
    t << line;
  }
  if (!s["failures_by_cause"].empty()) {
    t << "failures by cause (failures.csv has every failed draw):\n";
    for (const auto& g : s["failures_by_cause"]) {
      std::string ids;
      size_t shown = 0;
      for (const auto& id : g["ids"]) {
        if (shown) ids.push_back(' ');
        if (shown++ == kIdsShown) {
          ids.append("...");
          break;
        }
        ids.append(id.get<std::string>());
      }
      std::snprintf(line, sizeof line, "  %-40s %3d  (%s)\n", g["cause"].get<std::string>().c_str(), g["count"].get<int>(),
                    ids.c_str());
      t << line;
    }
    size_t shown = 0;
    for (const auto& f : s["failures"]) {
      if (shown++ == kFailuresShown) {
        t << "  ... (" << s["failures"].size() - kFailuresShown << " more in failures.csv)\n";
        break;
      }
      t << "  " << f["id"].get<std::string>() << " " << f["outcome"].get<std::string>() << ": "
        << f["detail"].get<std::string>() << "\n";
    }
  }
  t << "success rate per factor bin (successes / finished runs):\n";
  for (const auto& [k, bins] : s["per_factor"].items()) {
    t << "  " << k << ":";
    for (const auto& b : bins) {
      if (b.contains("value"))
        std::snprintf(line, sizeof line, "  %s %d/%d", b["value"].get<std::string>().c_str(), b["successes"].get<int>(),
                      b["runs"].get<int>());
      else
        std::snprintf(line, sizeof line, "  [%.4g, %.4g] %d/%d", b["lo"].get<double>(), b["hi"].get<double>(),
                      b["successes"].get<int>(), b["runs"].get<int>());
      t << line;
    }
    t << "\n";
  }
  return t.str();
}

namespace {
// DIR/campaign.json, checked for everything report and compare read from it:
// InputError naming the file and the key otherwise.
nlohmann::json readCampaignJson(const std::filesystem::path& dir, SuccessCriteria& crit) {
  const std::string file = (dir / "campaign.json").string();
  const nlohmann::json c = readJson(dir / "campaign.json");
  if (!c.is_object() || !c.contains("runs"))
    throw InputError(file, "", 0, "not a campaign directory (no readable campaign.json: run `reemvs sweep` first)");
  if (!c.contains("name") || !c["name"].is_string()) throw InputError(file, "name", 0, "expected the campaign's name");
  if (!c["runs"].is_array()) throw InputError(file, "runs", 0, "expected a list of runs");
  for (size_t i = 0; i < c["runs"].size(); ++i) {
    const auto& r = c["runs"][i];
    const std::string key = "runs[" + std::to_string(i) + "]";
    if (!r.is_object() || !r.contains("id") || !r["id"].is_string() || !r.contains("values") || !r["values"].is_object())
      throw InputError(file, key, 0, "expected {id: string, values: mapping}");
    const std::string id = r["id"].get<std::string>();
    if (id.empty() || id.size() > 16 || !std::all_of(id.begin(), id.end(), [](char ch) { return ch >= '0' && ch <= '9'; }))
      throw InputError(file, key + ".id", 0, "'" + id + "' is not a run id (digits)");
  }
  const nlohmann::json success = c.contains("success") ? c["success"] : nlohmann::json();
  for (const char* k : {"true_error_t_m", "true_error_r_deg"})
    if (!success.is_object() || !success.contains(k) || !success[k].is_number() || !(success[k].get<double>() > 0))
      throw InputError(file, std::string("success.") + k, 0, "expected a number > 0 (the accuracy a success needs)");
  crit.true_error_t_m = success["true_error_t_m"].get<double>();
  crit.true_error_r_deg = success["true_error_r_deg"].get<double>();
  return c;
}
}  // namespace

nlohmann::ordered_json failureOf(const RunRecord& r, const SuccessCriteria& c) {
  nlohmann::ordered_json f;
  f["id"] = r.id;
  f["outcome"] = nameOf(r.outcome);
  const nlohmann::json& m = r.metrics;
  const nlohmann::json& failure = fieldAt(m, "failure");
  char buf[320];
  switch (r.outcome) {
    case Outcome::Success:
    case Outcome::Missing:
    case Outcome::Interrupted:
    case Outcome::Incomplete:
    case Outcome::Infeasible:  // no controller's failure: listed apart (summary.json "infeasible")
      return nullptr;
    case Outcome::Crash:
    case Outcome::Hung:
      f["cause"] = nameOf(r.outcome);
      f["detail"] = r.detail;
      break;
    case Outcome::JointLimit: {
      const std::string joint = textAt(m, "min_joint_limit_margin_joint", "?");
      f["cause"] = "joint_limit:" + joint;
      f["joint"] = joint;
      std::snprintf(buf, sizeof buf, "converged, but %s reached its limit in truth (margin %.4f of its half-range)",
                    joint.c_str(), numberAt(m, "min_joint_limit_margin"));
      f["detail"] = buf;
      break;
    }
    case Outcome::VelocityBound:
      f["cause"] = "velocity_bound";
      std::snprintf(buf, sizeof buf, "converged, but a command exceeded its velocity bound (peak ratio %.3f)",
                    numberAt(m, "peak_velocity_ratio"));
      f["detail"] = buf;
      break;
    case Outcome::Inaccurate:
      f["cause"] = "inaccurate";
      std::snprintf(buf, sizeof buf,
                    "converged on its own error, %.2f mm / %.3f deg from the goal in truth (a success needs %g mm / %g deg)",
                    1e3 * numberAt(m, "final_true_error_t_m"), numberAt(m, "final_true_error_r_rad") * 180 / M_PI,
                    1e3 * c.true_error_t_m, c.true_error_r_deg);
      f["detail"] = buf;
      break;
    case Outcome::Timeout:
    case Outcome::Lost:
    case Outcome::Fault:
    case Outcome::Remembered:
      if (failure.is_object()) {
        f["cause"] = textAt(failure, "cause", nameOf(r.outcome));
        f["detail"] = textAt(failure, "detail");
        if (fieldAt(failure, "marker").is_string()) f["marker"] = fieldAt(failure, "marker");
        for (const char* k : {"lost_at_s", "lost_for_s"})
          if (fieldAt(failure, k).is_number()) f[k] = fieldAt(failure, k);
        if (fieldAt(fieldAt(failure, "sight"), "occluder").is_string()) f["occluder"] = fieldAt(fieldAt(failure, "sight"), "occluder");
        const auto& zone = fieldAt(failure, "joints_in_avoidance_zone_at_end");
        if (zone.is_array() && !zone.empty() && zone[0].is_string()) f["joint"] = zone[0];
      } else {  // metrics written before failures were named
        f["cause"] = nameOf(r.outcome);
        f["detail"] = textAt(m, "message");
      }
      break;
  }
  return f;
}

CampaignReport reportCampaign(const std::filesystem::path& dir) {
  SuccessCriteria crit;
  const nlohmann::json c = readCampaignJson(dir, crit);

  // Factor columns, in the order the draws list them.
  std::vector<std::string> columns;
  for (const auto& run : c["runs"])
    for (const auto& [k, v] : run["values"].items())
      if (std::find(columns.begin(), columns.end(), k) == columns.end()) columns.push_back(k);
  const char* metric_keys[] = {"time_to_converge_s",      "final_true_error_t_m",  "final_true_error_r_rad",
                               "final_vision_error_t_m",  "min_joint_limit_margin", "peak_velocity_ratio",
                               "markers_visible_fraction", "gaze_peak_error_px",    "sim_time_s"};

  std::vector<RunRecord> records;
  nlohmann::ordered_json failures = nlohmann::ordered_json::array(), draws = nlohmann::ordered_json::array();
  std::map<std::string, std::vector<std::string>> by_cause;  // cause -> ids
  std::ostringstream fcsv;
  fcsv << "id,outcome,cause,marker,lost_at_s,lost_for_s,occluder,joint,detail\n";
  std::map<Outcome, int> counts;
  int finished = 0, successes = 0;
  nlohmann::ordered_json unfinished = nlohmann::ordered_json::array(), infeasible = nlohmann::ordered_json::array();
  std::vector<double> ttc, err_t, err_r;
  double wall = 0, setup = 0;
  std::ostringstream csv;
  csv << "id,outcome,success";
  for (const auto& k : columns) csv << ',' << csvField(k);
  for (const char* k : metric_keys) csv << ',' << k;
  csv << ",min_joint_limit_margin_joint\n";
  for (const auto& run : c["runs"]) {
    RunRecord r = readRun(dir, run["id"].get<std::string>(), crit);
    ++counts[r.outcome];
    if (isResult(r.outcome)) ++finished;
    if (r.outcome == Outcome::Interrupted || r.outcome == Outcome::Incomplete)
      unfinished.push_back({{"id", r.id}, {"outcome", nameOf(r.outcome)},
                            {"detail", r.outcome == Outcome::Interrupted ? "cut short by a signal" : r.detail}});
    if (r.outcome == Outcome::Success) ++successes;
    if (r.outcome == Outcome::Infeasible) {
      const nlohmann::json& f = fieldAt(r.metrics, "feasibility");
      infeasible.push_back({{"id", r.id}, {"reason", textAt(f, "reason")}, {"detail", textAt(f, "detail")}});
    }
    if (r.metrics.is_object() && isResult(r.outcome)) {  // an interrupted run's figures are not a result's
      if (fieldAt(r.metrics, "time_to_converge_s").is_number()) ttc.push_back(numberAt(r.metrics, "time_to_converge_s"));
      err_t.push_back(numberAt(r.metrics, "final_true_error_t_m"));
      err_r.push_back(numberAt(r.metrics, "final_true_error_r_rad"));
      wall += numberAt(r.metrics, "wall_time_s", 0);
      setup += numberAt(r.metrics, "setup_time_s", 0);
    }
    csv << r.id << ',' << nameOf(r.outcome) << ',' << (r.outcome == Outcome::Success ? 1 : 0);
    for (const auto& k : columns) csv << ',' << (run["values"].contains(k) ? csvField(valueText(run["values"][k])) : "");
    for (const char* k : metric_keys) csv << ',' << (r.metrics.is_object() ? fmt(numberAt(r.metrics, k)) : "");
    csv << ',' << csvField(textAt(r.metrics, "min_joint_limit_margin_joint")) << '\n';
    nlohmann::ordered_json draw = {{"id", r.id}, {"outcome", nameOf(r.outcome)}, {"values", run["values"]}};
    for (const char* k : {"time_to_converge_s", "final_true_error_t_m", "final_true_error_r_rad"})
      draw[k] = fieldAt(r.metrics, k).is_number() ? fieldAt(r.metrics, k) : nlohmann::json(nullptr);
    if (nlohmann::ordered_json f = failureOf(r, crit); !f.is_null()) {
      draw["cause"] = f["cause"];
      const auto text = [&f](const char* k) { return f.contains(k) ? csvField(valueText(f[k])) : std::string(); };
      fcsv << r.id << ',' << text("outcome") << ',' << text("cause") << ',' << text("marker") << ',' << text("lost_at_s")
           << ',' << text("lost_for_s") << ',' << text("occluder") << ',' << text("joint") << ',' << text("detail") << '\n';
      by_cause[f["cause"].get<std::string>()].push_back(r.id);
      f["values"] = run["values"];
      failures.push_back(std::move(f));
    }
    draws.push_back(std::move(draw));
    records.push_back(std::move(r));
  }

  nlohmann::ordered_json s;
  s["campaign"] = c["name"];
  s["runs"] = c["runs"].size();
  s["finished"] = finished;
  s["missing"] = counts[Outcome::Missing];
  s["unfinished"] = unfinished;  // interrupted or incomplete runs, each with what is wrong (run again by sweep)
  // The rate is over the feasible draws: an infeasible one tests no controller.
  const int feasible = finished - counts[Outcome::Infeasible];
  s["infeasible"] = infeasible;  // each with the oracle's reason and sentence
  s["feasible"] = feasible;
  s["successes"] = successes;
  s["success_rate"] = feasible ? double(successes) / feasible : 0.0;
  const auto [lo, hi] = wilsonInterval(successes, feasible);
  s["success_rate_wilson95"] = {lo, hi};
  s["success_definition"] = successDefinition(crit);
  nlohmann::ordered_json by;
  for (const auto& n : kOutcomeNames) by[n.name] = counts[n.value];
  s["by_outcome"] = by;
  const auto stat = [](double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr); };
  s["time_to_converge_s"] = {{"median", stat(quantile(ttc, 0.5))}, {"p95", stat(quantile(ttc, 0.95))}, {"n", ttc.size()}};
  s["final_true_error_t_m"] = {{"median", stat(quantile(err_t, 0.5))}, {"p95", stat(quantile(err_t, 0.95))}};
  s["final_true_error_r_rad"] = {{"median", stat(quantile(err_r, 0.5))}, {"p95", stat(quantile(err_r, 0.95))}};
  s["run_wall_time_s"] = {{"sum", wall}, {"setup_sum", setup}, {"setup_share", wall > 0 ? setup / wall : 0.0}};

  s["per_factor"] = perFactorBins(c, records, columns);
  // Every failed draw with its cause, and the causes by count (most first).
  std::vector<std::pair<std::string, std::vector<std::string>>> causes(by_cause.begin(), by_cause.end());
  std::stable_sort(causes.begin(), causes.end(), [](const auto& x, const auto& y) { return x.second.size() > y.second.size(); });
  nlohmann::ordered_json grouped = nlohmann::ordered_json::array();
  for (const auto& [cause, ids] : causes) grouped.push_back({{"cause", cause}, {"count", ids.size()}, {"ids", ids}});
  s["failures_by_cause"] = grouped;
  s["failures"] = failures;
  s["draws"] = draws;  // every draw: its outcome, failure cause, factor values and final figures

  return {s, csv.str(), summaryTable(s), fcsv.str()};
}

namespace {
bool sameBytes(const std::filesystem::path& a, const std::filesystem::path& b) {
  std::ifstream fa(a, std::ios::binary), fb(b, std::ios::binary);
  if (!fa || !fb) return false;
  std::istreambuf_iterator<char> ea, eb;
  return std::equal(std::istreambuf_iterator<char>(fa), ea, std::istreambuf_iterator<char>(fb), eb);
}
}  // namespace

WrittenReport writeCampaignReport(const std::filesystem::path& dir, const ReportOptions& o) {
  namespace fs = std::filesystem;
  WrittenReport w{reportCampaign(dir), {}};
  const CampaignReport& rep = w.report;
  writeFileAtomic(dir / "summary.json", rep.summary.dump(2) + "\n");
  writeFileAtomic(dir / "summary.csv", rep.csv);
  writeFileAtomic(dir / "failures.csv", rep.failures_csv);
  const auto note = [&](const std::string& n) {
    w.notes.push_back(n);
    if (!o.quiet) std::fprintf(stderr, "reemvs report: %s\n", n.c_str());
  };
  const std::string python = kPython;
  // Failure plots and reruns of an earlier report whose draws no longer fail
  // (a resumed sweep, other success criteria) go: the page must not link them.
  {
    std::set<std::string> failing;
    for (const auto& f : rep.summary["failures"]) failing.insert(f["id"].get<std::string>());
    std::error_code ec;
    const fs::path failed = dir / "failed";
    if (fs::is_directory(fs::symlink_status(failed, ec)))
      for (const auto& e : fs::directory_iterator(failed, ec)) {
        const std::string name = e.path().filename().string();
        const bool id = !name.empty() && std::all_of(name.begin(), name.end(), [](char ch) { return ch >= '0' && ch <= '9'; });
        if (id && !failing.count(name)) fs::remove_all(e.path(), ec);
      }
  }
  if (o.plots && runProgram({python, (dataDir() / "tools" / "plot_campaign.py").string(), dir.string()}) != 0)
    note("plots failed (tools/plot_campaign.py)");
  for (const auto& f : rep.summary["failures"]) {
    const std::string id = f["id"].get<std::string>();
    const fs::path run = dir / "runs" / id / "out", failed = dir / "failed" / id;
    std::error_code ec;
    if (!fs::is_regular_file(run / "trace.csv", ec)) continue;  // a crash or a hang: no trace to draw
    if (o.plots) {
      fs::create_directories(failed, ec);
      if (runProgram({python, (dataDir() / "tools" / "plot_run.py").string(), run.string(), "--out", (failed / "plots").string()}) != 0)
        note("draw " + id + ": plots failed (tools/plot_run.py)");
    }
    if (!o.video_failures) continue;
    const nlohmann::json m = readJson(run / "metrics.json");
    const std::string controller = textAt(m, "controller"), detector = textAt(m, "detector");
    if (controller != "built-in" || (detector != "aruco" && detector != "none")) {
      note("draw " + id + ": not rerun with video (it ran a plugin: " + controller + ", " + detector + ")");
      continue;
    }
    const int rc = runProgram({o.executable.string(), "run", (run / "scenario.resolved.yaml").string(), "--video", "--out",
                               (failed / "video").string(), "--quiet"});
    if (rc != 0 && rc != 1) {
      note("draw " + id + ": the rerun with video failed (exit " + std::to_string(rc) + ")");
    } else if (!sameBytes(run / "trace.csv", failed / "video" / "trace.csv")) {
      note("draw " + id + ": the rerun's trace differs from the draw's (the video's run is not the same run)");
    }
  }
  writeFileAtomic(dir / "index.html", campaignPageHtml(dir, rep.summary));
  return w;
}

CampaignComparison compareCampaigns(const std::filesystem::path& a, const std::filesystem::path& b) {
  SuccessCriteria crit, crit_b;
  const nlohmann::json ca = readCampaignJson(a, crit), cb = readCampaignJson(b, crit_b);
  if (ca["runs"].size() != cb["runs"].size() || ca.value("seed", nlohmann::json()) != cb.value("seed", nlohmann::json()))
    throw InputError((b / "campaign.json").string(), "runs", 0, "not the same draws as " + (a / "campaign.json").string());
  int both = 0, agree = 0;
  std::map<std::string, int> pairs;
  nlohmann::ordered_json per = nlohmann::ordered_json::array();
  for (size_t i = 0; i < ca["runs"].size(); ++i) {
    const std::string id = ca["runs"][i]["id"].get<std::string>();
    if (cb["runs"][i]["id"] != id || ca["runs"][i]["values"] != cb["runs"][i]["values"])
      throw InputError((b / "campaign.json").string(), "runs", 0, "draw " + id + " differs from " + a.string() + "'s");
    const Outcome oa = readRun(a, id, crit).outcome, ob = readRun(b, id, crit).outcome;
    if (!isResult(oa) || !isResult(ob)) continue;
    ++both;
    agree += oa == ob;
    if (oa != ob) ++pairs[std::string(nameOf(oa)) + " / " + nameOf(ob)];
    per.push_back({{"id", id}, {"a", nameOf(oa)}, {"b", nameOf(ob)}});
  }
  CampaignComparison out;
  out.json["a"] = a.string();
  out.json["b"] = b.string();
  out.json["draws_in_both"] = both;
  out.json["outcome_agrees"] = agree;
  out.json["agreement"] = both ? double(agree) / both : 0.0;
  out.json["disagreements"] = pairs;
  out.json["per_draw"] = per;
  std::ostringstream t;
  char line[200];
  std::snprintf(line, sizeof line, "outcome class agrees in %d of %d draws (%.1f %%)\n", agree, both, both ? 100.0 * agree / both : 0.0);
  t << line;
  for (const auto& [k, n] : pairs) t << "  " << k << ": " << n << "\n";
  out.table = t.str();
  return out;
}

}  // namespace reemvs
