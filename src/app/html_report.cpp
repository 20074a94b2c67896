#include "reemvs/app/html_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "reemvs/app/json_fields.hpp"
#include "reemvs/run/outputs.hpp"

namespace reemvs {

namespace fs = std::filesystem;

std::string htmlEscape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

namespace {
// The page's style and script, inline: nothing is fetched at view time.  The
// script replaces an image that did not load by a line saying so, counts the
// images on <body data-images-loaded / data-images-broken / data-ready>, and
// sorts a table.sortable by the column whose header is clicked (numbers as
// numbers, an empty cell last).
constexpr const char* kHead = R"(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>%TITLE%</title>
<style>
body{font-family:system-ui,sans-serif;margin:1.5em auto;max-width:1100px;padding:0 1em;color:#222}
h1{font-size:1.5em}h2{font-size:1.15em;margin-top:1.6em;border-bottom:1px solid #ccc}
table{border-collapse:collapse;font-size:.9em}td,th{border:1px solid #ccc;padding:.2em .5em;text-align:left;vertical-align:top}
td{overflow-wrap:anywhere}th{background:#f2f2f2}table.sortable th{cursor:pointer}pre{background:#f7f7f7;padding:.6em;overflow-x:auto}
figure{margin:1em 0}img,video{max-width:100%}.missing{color:#b00;font-weight:bold}
.success,.converged{color:#1a7f37}.converged_remembered{color:#9a6700}.timeout,.lost,.fault,.joint_limit,.velocity_bound,.inaccurate,.crash,.hung{color:#b00}
code{background:#f2f2f2;padding:0 .2em}
</style></head>
<body>
)";
constexpr const char* kTail = R"(<script>
(function () {
  var imgs = Array.prototype.slice.call(document.images), ok = 0, bad = 0, left = imgs.length;
  function finish() {
    document.body.dataset.imagesLoaded = ok;
    document.body.dataset.imagesBroken = bad;
    document.body.dataset.ready = "1";
  }
  function settle(img) {
    if (img.naturalWidth > 0) { ok++; } else {
      bad++;
      var p = document.createElement("p");
      p.className = "missing";
      p.textContent = "missing: " + img.getAttribute("src");
      img.replaceWith(p);
    }
    if (--left === 0) finish();
  }
  imgs.forEach(function (img) {
    if (img.complete) { settle(img); return; }
    img.addEventListener("load", function () { settle(img); });
    img.addEventListener("error", function () { settle(img); });
  });
  if (imgs.length === 0) finish();
  document.querySelectorAll("table.sortable").forEach(function (table) {
    table.querySelectorAll("th").forEach(function (th, col) {
      th.addEventListener("click", function () {
        var body = table.tBodies[0], rows = Array.prototype.slice.call(body.rows);
        var up = th.dataset.dir !== "up";
        th.dataset.dir = up ? "up" : "down";
        function key(r) { var c = r.cells[col]; return c ? (c.dataset.sort !== undefined ? c.dataset.sort : c.textContent) : ""; }
        rows.sort(function (a, b) {
          var x = key(a), y = key(b);
          if (x === "" || y === "") return (x === "") - (y === "");
          var nx = Number(x), ny = Number(y), r;
          r = (!isNaN(nx) && !isNaN(ny)) ? nx - ny : x.localeCompare(y);
          return up ? r : -r;
        });
        rows.forEach(function (r) { body.appendChild(r); });
      });
    });
  });
})();
</script>
</body></html>
)";

// Whether `p` is a file (or directory) there, never throwing: a directory a
// page describes may hold anything (a link that loops, a file not readable).
bool there(const fs::path& p) {
  std::error_code ec;
  return fs::exists(p, ec);
}

std::string page(const std::string& title, const std::string& body) {
  std::string head = kHead;
  head.replace(head.find("%TITLE%"), 7, htmlEscape(title));
  return head + body + kTail;
}

std::string num(double v, const char* format) {
  if (!std::isfinite(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}


std::string text(const nlohmann::json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_null()) return "";
  return v.dump();
}

// A figure of the directory's image `rel`, whether or not it is there (the
// page's script says so in place when it does not load).
std::string figure(const std::string& rel, const std::string& caption) {
  return "<figure><img src=\"" + htmlEscape(rel) + "\" alt=\"" + htmlEscape(caption) + "\"><figcaption>" +
         htmlEscape(caption) + "</figcaption></figure>\n";
}

std::string row(std::initializer_list<std::string> cells, const char* tag = "td") {
  std::string out = "<tr>";
  for (const auto& c : cells) out += std::string("<") + tag + ">" + c + "</" + tag + ">";
  return out + "</tr>\n";
}

std::string markerLine(const nlohmann::json& events) {
  std::string out;
  for (const char* k : {"hand", "object"}) {
    const nlohmann::json& e = fieldAt(events, k);
    const int n = static_cast<int>(numberAt(e, "lost_count", 0));
    if (n == 0) continue;
    out += std::string(out.empty() ? "" : "; ") + k + " marker lost " + std::to_string(n) + " time" + (n == 1 ? "" : "s") +
           " (first at " + num(numberAt(e, "first_lost_s"), "%.2f") + " s, " + num(numberAt(e, "lost_s"), "%.2f") +
           " s in all" +
           (fieldAt(e, "first_lost_cause").is_object()
                ? ", first cause " + textAt(fieldAt(e, "first_lost_cause"), "cause") +
                      (fieldAt(fieldAt(e, "first_lost_cause"), "occluder").is_string()
                           ? " by " + textAt(fieldAt(e, "first_lost_cause"), "occluder")
                           : "")
                : std::string()) +
           ")";
  }
  return out.empty() ? "no marker lost" : out;
}
}  // namespace

std::string runPageHtml(const fs::path& dir) {
  const nlohmann::json m = readJsonFile(dir / "metrics.json", kMaxMetricsBytes);
  const std::string name = textAt(m, "scenario", dir.filename().string());
  std::ostringstream b;
  b << "<h1>reemvs run: " << htmlEscape(name) << "</h1>\n";
  if (!m.is_object()) {
    b << "<p class=\"missing\">metrics.json is missing or unreadable: the run did not finish.</p>\n";
    return page("reemvs run " + name, b.str());
  }
  if (fieldAt(m, "header").is_array()) {
    b << "<h2>What ran</h2>\n<pre>";
    for (const auto& line : fieldAt(m, "header")) b << htmlEscape(text(line)) << "\n";
    b << "</pre>\n";
  }
  const std::string status = textAt(m, "status");
  b << "<h2>How it ended</h2>\n<table>\n";
  b << row({"status", "<span class=\"" + htmlEscape(status) + "\">" + htmlEscape(status) + "</span>"});
  b << row({"time to converge", fieldAt(m, "time_to_converge_s").is_number() ? num(numberAt(m, "time_to_converge_s"), "%.2f s") : "not converged"});
  b << row({"true final error (ground truth)", num(1e3 * numberAt(m, "final_true_error_t_m"), "%.2f mm") + " / " +
                                                   num(numberAt(m, "final_true_error_r_rad") * 180 / M_PI, "%.3f deg")});
  b << row({"vision final error (the controller's)", num(1e3 * numberAt(m, "final_vision_error_t_m"), "%.2f mm") + " / " +
                                                         num(numberAt(m, "final_vision_error_r_rad") * 180 / M_PI, "%.3f deg")});
  b << row({"both markers seen", num(100 * numberAt(m, "markers_visible_fraction"), "%.1f %% of the images")});
  b << row({"nearest any joint came to its limit",
            htmlEscape(textAt(m, "min_joint_limit_margin_joint")) + ", margin " +
                num(numberAt(m, "min_joint_limit_margin"), "%.3f") + " (0 at the limit, 1 mid-range)"});
  b << row({"markers", htmlEscape(markerLine(fieldAt(m, "marker_events")))});
  if (fieldAt(m, "failure").is_object())
    b << row({"why", "<b>" + htmlEscape(textAt(fieldAt(m, "failure"), "detail")) + "</b>"});
  else if (!textAt(m, "message").empty())
    b << row({"message", htmlEscape(textAt(m, "message"))});
  b << "</table>\n";

  b << "<h2>Plots</h2>\n";
  const std::pair<const char*, const char*> plots[] = {
      {"plots/hand_error.png", "hand error: components (vision) and norms with the thresholds, vision and truth; the bands: each marker fresh, held, remembered or lost (paper Fig. 7, 9a)"},
      {"plots/gaze_error.png", "gaze error in pixels (paper Fig. 9b)"},
      {"plots/joints.png", "joint positions in their ranges, with joint-limit avoidance's zones (paper Fig. 6)"},
      {"plots/velocities.png", "commanded joint velocities against their bounds"}};
  if (there(dir / "plots")) {
    for (const auto& [rel, caption] : plots) b << figure(rel, caption);
  } else {
    b << "<p>No plots (the run was made with --no-plots: <code>tools/plot_run.py DIR</code> draws them).</p>\n";
  }
  if (there(dir / "video.mp4")) {
    b << "<h2>Video</h2>\n<p>Left: the head camera's image as the detector saw it, the detected markers drawn; right: an "
         "external view with the hand's trail.</p>\n<video controls preload=\"metadata\" src=\"video.mp4\"></video>\n";
  }

  b << "<h2>Metrics</h2>\n<table>\n" << row({"key", "value"}, "th");
  for (const auto& [k, v] : m.items()) {
    if (k == "header") continue;
    b << row({"<code>" + htmlEscape(k) + "</code>", htmlEscape(v.is_string() ? v.get<std::string>() : v.dump())});
  }
  b << "</table>\n";

  b << "<h2>Files</h2>\n<ul>\n";
  for (const char* f : {"trace.csv", "metrics.json", "scenario.resolved.yaml", "video.mp4"})
    if (there(dir / f)) b << "<li><a href=\"" << f << "\">" << f << "</a></li>\n";
  b << "</ul>\n<h2>trace.csv's columns</h2>\n<p>An empty field is a quantity that cycle did not measure.</p>\n<table>\n"
    << row({"column", "unit", "meaning"}, "th");
  for (const auto& c : traceColumnTable())
    b << row({"<code>" + htmlEscape(c.name) + "</code>", htmlEscape(c.unit), htmlEscape(c.meaning)});
  b << "</table>\n";
  return page("reemvs run " + name, b.str());
}

std::string campaignPageHtml(const fs::path& dir, const nlohmann::ordered_json& s) {
  const std::string name = s.value("campaign", std::string("campaign"));
  std::ostringstream b;
  b << "<h1>reemvs campaign: " << htmlEscape(name) << "</h1>\n";
  const int finished = s.value("finished", 0), successes = s.value("successes", 0);
  b << "<p><b>success " << successes << " / " << finished << " = " << num(finished ? 100.0 * successes / finished : 0.0, "%.1f")
    << " %</b> (95 % Wilson interval " << num(100 * s["success_rate_wilson95"][0].get<double>(), "%.1f") << " - "
    << num(100 * s["success_rate_wilson95"][1].get<double>(), "%.1f") << " %) of " << finished << " finished runs ("
    << s.value("runs", 0) << " draws)</p>\n<p>A success: " << htmlEscape(s.value("success_definition", std::string()))
    << ".</p>\n";
  b << "<h2>By outcome</h2>\n<table>\n" << row({"outcome", "runs"}, "th");
  for (const auto& [k, v] : s["by_outcome"].items())
    if (v.get<int>() > 0) b << row({"<span class=\"" + htmlEscape(k) + "\">" + htmlEscape(k) + "</span>", std::to_string(v.get<int>())});
  b << "</table>\n";
  b << "<h2>Failures by cause</h2>\n";
  if (s["failures_by_cause"].empty()) {
    b << "<p>None.</p>\n";
  } else {
    b << "<table>\n" << row({"cause", "draws", "which"}, "th");
    for (const auto& g : s["failures_by_cause"]) {
      std::string ids;
      for (const auto& id : g["ids"])
        ids += "<a href=\"#draw-" + htmlEscape(text(id)) + "\">" + htmlEscape(text(id)) + "</a> ";
      b << row({"<code>" + htmlEscape(text(g["cause"])) + "</code>", std::to_string(g["count"].get<int>()), ids});
    }
    b << "</table>\n";
  }
  b << "<h2>Plots</h2>\n";
  const std::pair<const char*, const char*> plots[] = {
      {"plots/per_factor.png", "success rate per bin of each factor, 95 % Wilson intervals; grey: too few draws to say"},
      {"plots/can_position.png", "outcome of each draw over the can's position"},
      {"plots/true_error.png", "true final error of the finished runs"},
      {"plots/time_to_converge.png", "time to converge of the converged runs"}};
  if (there(dir / "plots"))
    for (const auto& [rel, caption] : plots) b << figure(rel, caption);
  else
    b << "<p>No plots (reported with --no-plots).</p>\n";

  b << "<h2>Every draw</h2>\n<p>Click a column's header to sort by it. A draw's id opens its run's page; a failed "
       "draw's plots are under <code>failed/</code>.</p>\n";
  const auto& draws = s["draws"];
  std::vector<std::string> factors;
  for (const auto& d : draws)
    for (const auto& [k, v] : d["values"].items())
      if (std::find(factors.begin(), factors.end(), k) == factors.end()) factors.push_back(k);
  b << "<table class=\"sortable\" id=\"draws\">\n<thead><tr><th>id</th><th>outcome</th><th>cause</th>";
  for (const auto& f : factors) b << "<th>" << htmlEscape(f) << "</th>";
  b << "<th>time to converge (s)</th><th>true error (mm)</th><th>true error (deg)</th><th>failure plots</th></tr></thead>\n<tbody>\n";
  for (const auto& d : draws) {
    const std::string id = text(d["id"]), outcome = text(d["outcome"]);
    const std::string run_page = "runs/" + id + "/out/index.html";
    b << "<tr id=\"draw-" << htmlEscape(id) << "\"><td>"
      << (there(dir / run_page) ? "<a href=\"" + htmlEscape(run_page) + "\">" + htmlEscape(id) + "</a>" : htmlEscape(id))
      << "</td><td class=\"" << htmlEscape(outcome) << "\">" << htmlEscape(outcome) << "</td><td>"
      << htmlEscape(text(d.value("cause", nlohmann::json()))) << "</td>";
    for (const auto& f : factors) b << "<td>" << htmlEscape(d["values"].contains(f) ? text(d["values"][f]) : "") << "</td>";
    b << "<td>" << num(numberAt(d, "time_to_converge_s"), "%.2f") << "</td><td>"
      << num(1e3 * numberAt(d, "final_true_error_t_m"), "%.2f") << "</td><td>"
      << num(numberAt(d, "final_true_error_r_rad") * 180 / M_PI, "%.3f") << "</td><td>";
    const std::string fig = "failed/" + id + "/plots/hand_error.png";
    if (there(dir / fig)) b << "<a href=\"" << htmlEscape(fig) << "\">hand error</a>";
    const std::string video = "failed/" + id + "/video/index.html";
    if (there(dir / video)) b << " <a href=\"" << htmlEscape(video) << "\">rerun with video</a>";
    b << "</td></tr>\n";
  }
  b << "</tbody></table>\n";
  b << "<h2>Files</h2>\n<ul>\n";
  for (const char* f : {"summary.json", "summary.csv", "failures.csv", "campaign.json"})
    if (there(dir / f)) b << "<li><a href=\"" << f << "\">" << f << "</a></li>\n";
  b << "</ul>\n";
  return page("reemvs campaign " + name, b.str());
}

}  // namespace reemvs
