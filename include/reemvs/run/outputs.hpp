#pragma once
// What a run leaves behind (see README, "Reading the outputs"):
//   DIR/scenario.resolved.yaml, DIR/trace.csv, DIR/metrics.json (+ plots, video).
// Written atomically: each file goes to NAME.part and is renamed when complete;
// DIR/INCOMPLETE exists from the start of the run until every file is in place.
#include <nlohmann/json.hpp>

#include "reemvs/run/runner.hpp"

namespace reemvs {

// Header and rows of trace.csv.
std::string traceCsv(const RunResult& r, const Scenario& s);

// Wall seconds per simulated second, per stage: metrics.json's and bench's stage_time_s.
nlohmann::json stageTimesPerSimSecond(const StageTimes& st, double sim_time_s);

// metrics.json (keys documented in README).
nlohmann::json computeMetrics(const RunResult& r, const Scenario& s);

// Write text to path atomically (path.part, then rename).
void writeFileAtomic(const std::filesystem::path& path, const std::string& text);

// Marks DIR incomplete on construction, removes the mark on commit().
class RunDirectory {
 public:
  explicit RunDirectory(std::filesystem::path dir);
  const std::filesystem::path& path() const { return dir_; }
  void commit();

 private:
  std::filesystem::path dir_;
};

}  // namespace reemvs
