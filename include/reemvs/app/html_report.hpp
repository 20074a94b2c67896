#pragma once
// Static HTML pages for a person to read, written beside the files they show:
// no server, no network, nothing fetched at view time (the style and the small
// script that sorts a table are inline; images and the video are the
// directory's own files, linked by relative path).  Open DIR/index.html in
// any browser.  tests/run/check_html.py loads both in Debian's chromium.
//
//   a run's index.html: what ran (the run header), how it ended and why,
//     the metrics, the plots, the video when there is one, trace.csv's columns
//   a campaign's index.html (reemvs report): the success rate with its
//     interval, counts by outcome, failures grouped by cause, the campaign
//     plots, and a sortable table of every draw linking the draw's own page
//
// Each page marks the images that did not load (a plot that is missing says
// so in place) and counts them on <body data-images-loaded data-images-broken>.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace reemvs {

// The page of the run directory `dir` (its metrics.json, plots/ and video.mp4
// as they are there now).
std::string runPageHtml(const std::filesystem::path& dir);
// The page of campaign directory `dir`, from its report's summary (summary.json).
std::string campaignPageHtml(const std::filesystem::path& dir, const nlohmann::ordered_json& summary);
// Text made safe inside HTML (& < > " ').
std::string htmlEscape(const std::string& s);

}  // namespace reemvs
