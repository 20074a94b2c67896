#pragma once
// `reemvs compare A B [...]`: two or more runs (or campaigns) side by side.
// Runs: a table of their metrics, each with its difference from the first,
// and overlays of their error, gaze and joint plots (tools/plot_compare.py).
// Campaigns: their success rates with intervals, outcome agreement per draw
// when they ran the same draws (compareCampaigns), and their success per
// factor bin overlaid.  Everything goes into one directory (a "compare"
// directory: manifest.json, comparison.json, plots/), which must be absent,
// empty or an earlier comparison.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace reemvs {

struct Comparison {
  nlohmann::ordered_json json;  // comparison.json
  std::string table;            // what a user reads
  bool campaigns = false;
};
// Throws InputError naming the directory when one is not a complete run (or
// campaign) directory reemvs wrote, or when runs and campaigns are mixed.
Comparison compareDirectories(const std::vector<std::filesystem::path>& dirs);

}  // namespace reemvs
