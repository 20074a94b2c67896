#pragma once
// What a campaign's runs amount to (`reemvs report DIR`): each run's outcome
// class from its files alone, whichever engine ran it, and the campaign's
// success rate with its 95 % Wilson interval, counts by class, medians and
// p95, and the success rate per bin of each factor.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "reemvs/campaign/campaign.hpp"

namespace reemvs {

// One class per run.  Success is defined here and nowhere else (see classify).
// The last three are not results: a run not yet run, cut short by a signal,
// or whose directory does not hold a complete run; a sweep runs them again.
enum class Outcome {
  Success, Timeout, Lost, Fault, JointLimit, VelocityBound, Inaccurate, Remembered, Infeasible, Crash, Hung, Missing,
  Interrupted, Incomplete
};
inline constexpr EnumName<Outcome> kOutcomeNames[] = {
    {Outcome::Success, "success"},   {Outcome::Timeout, "timeout"},         {Outcome::Lost, "lost"},
    {Outcome::Fault, "fault"},       {Outcome::JointLimit, "joint_limit"},  {Outcome::VelocityBound, "velocity_bound"},
    {Outcome::Inaccurate, "inaccurate"}, {Outcome::Remembered, "converged_remembered"},
    {Outcome::Infeasible, "infeasible"},
    {Outcome::Crash, "crash"},       {Outcome::Hung, "hung"},
    {Outcome::Missing, "missing"},   {Outcome::Interrupted, "interrupted"}, {Outcome::Incomplete, "incomplete"}};
constexpr const auto& enumNames(Outcome) { return kOutcomeNames; }
// Whether the outcome is a run's result (a finished run, a crash or a hang).
constexpr bool isResult(Outcome o) {
  return o != Outcome::Missing && o != Outcome::Interrupted && o != Outcome::Incomplete;
}

// A run's class from its metrics.json: infeasible when the feasibility oracle
// said so and the run is not a success (a success proves the draw feasible;
// anything else is no test of a controller, left out of the success rate); a
// run that did not converge is its status (timeout, lost,
// fault, converged_remembered: never a success, as its error was not
// measured); a converged run is a success when every joint
// stayed strictly inside its limits (min_joint_limit_margin > 0), no command
// exceeded its velocity bound (peak_velocity_ratio <= 1) and the true final
// error is within the criteria, else the first of joint_limit,
// velocity_bound, inaccurate that it fails.
Outcome classify(const nlohmann::json& metrics, const SuccessCriteria& c);
std::string successDefinition(const SuccessCriteria& c);

// The outcome of run `id` under a campaign directory, from what its files
// hold: a complete run directory (out/manifest.json complete, no INCOMPLETE,
// every file it lists there at its size, metrics.json an object with a
// status) is classified from its metrics (`interrupted` when a signal cut it
// short); otherwise outcome.json (crash, hung: written by the local pool);
// otherwise `incomplete` when out/ exists (detail: what is wrong with it),
// `missing` when it does not.  Never throws: an unreadable directory is
// `incomplete` with the error as its detail.
struct RunRecord {
  std::string id;
  Outcome outcome = Outcome::Missing;
  nlohmann::json metrics;  // null unless the run finished
  std::string detail;      // crash: the signal or exit code; incomplete: what is wrong
};
RunRecord readRun(const std::filesystem::path& campaign_dir, const std::string& id, const SuccessCriteria& c);

// 95 % Wilson score interval of k successes in n trials ([0, 1] for n = 0).
std::pair<double, double> wilsonInterval(int k, int n);

struct CampaignReport {
  nlohmann::ordered_json summary;  // summary.json
  std::string csv;                 // summary.csv: one row per run, factors then metrics
  std::string table;               // what a user reads
  std::string failures_csv;        // failures.csv: one row per failed draw, with its cause
};
// A failed draw's entry in the failure table ({id, outcome, cause, detail,
// marker, lost_at_s, lost_for_s, occluder, joint}, the keys it has), or null
// for a success or a run that is not a result.  The cause is what report
// groups by: metrics.json's failure.cause for a run that did not converge
// ("object_lost:occluded", "not_converged", ...), joint_limit:<joint>,
// velocity_bound or inaccurate for a converged run that is not a success,
// crash or hung.
nlohmann::ordered_json failureOf(const RunRecord& r, const SuccessCriteria& c);
// Reads DIR/campaign.json (written by `reemvs sweep`) and whatever runs have
// finished; runs that are incomplete or unreadable are counted and named
// (summary.json "unfinished"), never fatal.  Throws InputError if DIR is not a
// campaign directory or campaign.json is malformed (file and key named).
CampaignReport reportCampaign(const std::filesystem::path& dir);

// `reemvs report DIR`'s files: summary.json, summary.csv, failures.csv; with
// plots, DIR/plots/ (tools/plot_campaign.py) and each failed draw's plots in
// DIR/failed/<id>/plots/ (tools/plot_run.py); with video_failures, each
// failed draw run again with video into DIR/failed/<id>/video/ (a run
// directory: the same scenario and seed, so the same trace, which is checked);
// last DIR/index.html (app/html_report.hpp).  What could not be drawn or
// rerun is said in `notes` (and on stderr unless quiet), never fatal.
struct ReportOptions {
  bool plots = true;
  bool video_failures = false;
  std::filesystem::path executable;  // reemvs itself, for the reruns
  bool quiet = false;
};
struct WrittenReport {
  CampaignReport report;
  std::vector<std::string> notes;
};
WrittenReport writeCampaignReport(const std::filesystem::path& dir, const ReportOptions& o);

// Two directories of the same campaign run two ways (ArUco and ideal
// perception, say): per draw finished in both, whether the outcome class
// agrees; the share, and the pairs that disagree by class.  Throws InputError
// if they are not runs of the same draws.
struct CampaignComparison {
  nlohmann::ordered_json json;
  std::string table;
};
CampaignComparison compareCampaigns(const std::filesystem::path& a, const std::filesystem::path& b);

}  // namespace reemvs
