#include "reemvs/app/compare.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "reemvs/app/json_fields.hpp"
#include "reemvs/app/report.hpp"
#include "reemvs/core/errors.hpp"
#include "reemvs/run/outputs.hpp"

namespace reemvs {

namespace fs = std::filesystem;

namespace {
// The metrics compared, with the factor and unit they are printed in.
struct Row {
  const char* key;
  const char* label;
  double scale;
  const char* format;
};
constexpr Row kRows[] = {{"time_to_converge_s", "time to converge (s)", 1, "%.2f"},
                         {"final_true_error_t_m", "true error (mm)", 1e3, "%.2f"},
                         {"final_true_error_r_rad", "true error (deg)", 180 / M_PI, "%.3f"},
                         {"final_vision_error_t_m", "vision error (mm)", 1e3, "%.2f"},
                         {"markers_visible_fraction", "both markers seen (%)", 100, "%.1f"},
                         {"min_joint_limit_margin", "nearest joint margin", 1, "%.3f"},
                         {"peak_velocity_ratio", "peak velocity / bound", 1, "%.3f"},
                         {"gaze_peak_error_px", "gaze peak error (px)", 1, "%.1f"},
                         {"jla_active_time_s", "JLA active (s)", 1, "%.2f"},
                         {"decay_rate_norm", "decay rate of ||e|| (1/s)", 1, "%.3f"},
                         {"real_time_factor", "real-time factor", 1, "%.2f"}};

std::string cell(double v, const char* format) {
  if (!std::isfinite(v)) return "-";
  char buf[48];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}


Comparison compareRuns(const std::vector<fs::path>& dirs, const std::vector<nlohmann::json>& metrics) {
  Comparison c;
  std::ostringstream t;
  char line[256];
  std::snprintf(line, sizeof line, "%-26s", "");
  t << line;
  for (size_t i = 0; i < dirs.size(); ++i) {
    std::snprintf(line, sizeof line, " %18s", (std::string(1, static_cast<char>('A' + i))).c_str());
    t << line;
  }
  t << "\n";
  for (size_t i = 0; i < dirs.size(); ++i)
    t << "  " << static_cast<char>('A' + i) << ": " << dirs[i].string() << " ("
      << textAt(metrics[i], "scenario", "?") << ")\n";
  const auto text_row = [&](const char* label, const auto& get) {
    std::snprintf(line, sizeof line, "%-26s", label);
    t << line;
    for (const auto& m : metrics) {
      std::snprintf(line, sizeof line, " %18s", get(m).c_str());
      t << line;
    }
    t << "\n";
  };
  text_row("status", [](const nlohmann::json& m) { return textAt(m, "status", "?"); });
  text_row("failure", [](const nlohmann::json& m) { return textAt(fieldAt(m, "failure"), "cause", "-"); });
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const Row& r : kRows) {
    std::snprintf(line, sizeof line, "%-26s", r.label);
    t << line;
    nlohmann::ordered_json jr = {{"metric", r.key}, {"values", nlohmann::ordered_json::array()},
                                 {"minus_first", nlohmann::ordered_json::array()}};
    const double first = numberAt(metrics[0], r.key);
    for (size_t i = 0; i < metrics.size(); ++i) {
      const double v = numberAt(metrics[i], r.key);
      std::string s = cell(r.scale * v, r.format);
      if (i > 0 && std::isfinite(v) && std::isfinite(first)) {
        const std::string d = cell(r.scale * (v - first), r.format);
        s += " (" + (v >= first ? "+" + d : d) + ")";
      }
      std::snprintf(line, sizeof line, " %18s", s.c_str());
      t << line;
      jr["values"].push_back(std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr));
      jr["minus_first"].push_back(std::isfinite(v) && std::isfinite(first) ? nlohmann::ordered_json(v - first) : nlohmann::ordered_json(nullptr));
    }
    t << "\n";
    rows.push_back(jr);
  }
  t << "(in brackets: the difference from A)\n";
  c.json["kind"] = "runs";
  c.json["dirs"] = nlohmann::ordered_json::array();
  for (const auto& d : dirs) c.json["dirs"].push_back(d.string());
  c.json["status"] = nlohmann::ordered_json::array();
  for (const auto& m : metrics) c.json["status"].push_back(textAt(m, "status"));
  c.json["metrics"] = rows;
  c.table = t.str();
  return c;
}

Comparison compareCampaignDirs(const std::vector<fs::path>& dirs) {
  Comparison c;
  c.campaigns = true;
  std::ostringstream t;
  char line[256];
  c.json["kind"] = "campaigns";
  c.json["campaigns"] = nlohmann::ordered_json::array();
  for (size_t i = 0; i < dirs.size(); ++i) {
    const CampaignReport r = reportCampaign(dirs[i]);
    const auto& s = r.summary;
    std::snprintf(line, sizeof line, ": success %d / %d = %.1f %% (95 %% Wilson %.1f - %.1f %%)\n", s["successes"].get<int>(),
                  s["finished"].get<int>(), 100 * s["success_rate"].get<double>(),
                  100 * s["success_rate_wilson95"][0].get<double>(), 100 * s["success_rate_wilson95"][1].get<double>());
    t << static_cast<char>('A' + i) << ": " << dirs[i].string() << line;
    c.json["campaigns"].push_back({{"dir", dirs[i].string()}, {"success_rate", s["success_rate"]},
                                   {"wilson95", s["success_rate_wilson95"]}, {"per_factor", s["per_factor"]},
                                   {"failures_by_cause", s["failures_by_cause"]}});
  }
  for (size_t i = 1; i < dirs.size(); ++i) {
    try {
      const CampaignComparison cmp = compareCampaigns(dirs[0], dirs[i]);
      t << "A against " << static_cast<char>('A' + i) << ": " << cmp.table;
      c.json["agreement"].push_back(cmp.json);
    } catch (const InputError& e) {
      t << "A against " << static_cast<char>('A' + i) << ": not the same draws, no per-draw agreement\n";
    }
  }
  c.table = t.str();
  return c;
}
}  // namespace

Comparison compareDirectories(const std::vector<fs::path>& dirs) {
  if (dirs.size() < 2) throw InputError("compare", "", 0, "give two directories or more");
  std::vector<nlohmann::json> metrics;
  int campaigns = 0;
  for (const auto& d : dirs) {
    if (isReemvsDirectory(d, kCampaignKind)) {
      ++campaigns;
      continue;
    }
    const nlohmann::json manifest = readManifest(d, kRunKind);
    if (manifest.is_null() || fieldAt(manifest, "complete") != true)
      throw InputError(d.string(), "", 0, "not a complete run or campaign directory written by reemvs");
    const nlohmann::json m = readJsonFile(d / "metrics.json", kMaxMetricsBytes);
    if (!m.is_object()) throw InputError((d / "metrics.json").string(), "", 0, "not a metrics object");
    metrics.push_back(m);
  }
  if (campaigns > 0 && campaigns != static_cast<int>(dirs.size()))
    throw InputError("compare", "", 0, "runs and campaigns cannot be compared together");
  return campaigns ? compareCampaignDirs(dirs) : compareRuns(dirs, metrics);
}

}  // namespace reemvs
