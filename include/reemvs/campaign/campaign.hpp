#pragma once
// A campaign: many variants of one scenario, drawn from a seeded design
// (shared/DESIGN.md, "Campaigns, above one run").  Each draw is a complete
// scenario, written resolved, so that `reemvs run` of that one file repeats
// it exactly; a campaign reads runs only through their files.
//
// The file (YAML, strict: file, key and line in every error, exit 2):
//   name: robustness            # default: the file name without .yaml
//   base: ../pregrasp.yaml      # the scenario every draw starts from (relative to this file)
//   seed: 2013                  # every draw derives from it
//   draws: 60                   # random draws (per grid cell when there is a grid)
//   run_timeout_s: 600          # wall seconds a run may take before it counts as hung
//   set: {stop.duration_s: 40}  # overrides for every draw (scenario key paths)
//   success: {true_error_t_m: 0.005, true_error_r_deg: 1.0}
//   factors:                    # in order; each a scenario key path or a derived factor
//     object.yaw_deg: {uniform: [20, 50]}
//     encoders.noise_std: {normal: [0.0005, 0.0002], clip: [0, 0.001]}
//     hand.projector: {grid: [classical, large]}
//     gaze.feed_forward: {choice: [torso, torso_arm]}
//     can_on_table: {x: {uniform: [0.3, 0.4]}, y: {...}, yaw_deg: {...}}
//     goal_turn_deg: {uniform: [-30, 30]}
//     start_perturbation: {around: base, joints: [arm_right_1, ...], delta: {uniform: [-0.1, 0.1]}}
//     encoder_bias: {joints: [torso_2, arm_right_1, ...], count: 3, value: {uniform: [-0.05, 0.05]}}
// scenarios/campaigns/README.md documents every key.
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "reemvs/scenario/scenario.hpp"

namespace reemvs {

// A distribution of one value: numbers (uniform, normal with optional clip)
// or a list of YAML values (choice: drawn; grid: every one, crossed with the
// other grids).
struct Distribution {
  enum class Kind { Uniform, Normal, Choice, Grid };
  Kind kind = Kind::Uniform;
  double a = 0, b = 0;          // uniform [a, b]; normal mean a, std b
  bool clipped = false;
  double lo = 0, hi = 0;        // normal's clip
  std::vector<std::string> values;  // choice / grid: YAML texts
  bool numeric() const { return kind == Kind::Uniform || kind == Kind::Normal; }
};

struct Factor {
  enum class Kind { Key, CanOnTable, GoalTurn, StartPerturbation, EncoderBias, Distractors };
  Kind kind = Kind::Key;
  std::string name;            // the key as written: a scenario key path or a derived factor's name
  Distribution dist;           // Key, GoalTurn
  // CanOnTable: x, y, yaw_deg (each optional; absent keeps the base value).
  std::map<std::string, Distribution> parts;
  // StartPerturbation / EncoderBias.
  std::vector<std::string> joints;
  // StartPerturbation: base | initial_grasp_pose_step2 | initial_grasp_pose_step1, or several (one drawn per draw)
  std::vector<std::string> around{"base"};
  int count = 0;                // EncoderBias: joints drawn from the list (0: all)
  // Distractors: parts count, x, y, yaw_deg, width_m, depth_m, height_m,
  // marker_share (numeric); the shapes and marker ids drawn from.
  std::vector<std::string> shapes{"box", "cylinder"};
  std::vector<int> marker_ids;
  int line = 0;
};

// What a run must achieve to count as a success (one definition, written into
// the summary): converged; true final error within these; every joint
// strictly inside its limits; peak velocity ratio at most 1.
struct SuccessCriteria {
  // 5 mm / 1 deg: the regression suite's accuracy thresholds (tests/regression)
  // and the robust controller's accuracy goal.
  double true_error_t_m = 0.005;
  double true_error_r_deg = 1.0;
};

// The most runs one campaign directory holds (grid cells x draws), checked
// before a draw is made: each run keeps its trace (about 1 MB for 40 s) and a
// sweep holds every draw's values in memory (about 1 kB each), so 1e5 runs
// are about 100 GB on disk and 100 MB in memory; more is split into
// campaigns (`reemvs sweep --seed N` draws another set of the same design).
inline constexpr long kMaxCampaignRuns = 100000;
// Run ids have at least 4 digits, and at most those of kMaxCampaignRuns - 1.
constexpr size_t decimalDigits(long n) { return n < 10 ? 1 : 1 + decimalDigits(n / 10); }
inline constexpr size_t kMaxRunIdDigits = std::max<size_t>(4, decimalDigits(kMaxCampaignRuns - 1));

struct Campaign {
  std::filesystem::path file;
  std::string name;
  std::filesystem::path base;  // absolute
  std::uint64_t seed = 1;
  int draws = 1;
  double run_timeout_s = 600;
  std::vector<std::string> set;  // "key=value" for every draw
  SuccessCriteria success{};
  std::vector<Factor> factors;
};

// One draw: its id ("0007"), the overrides that make it, and the values drawn
// (factor column -> JSON value: a number, or the YAML text of a choice).
struct Draw {
  int index = 0;
  std::string id;
  std::vector<std::string> overrides;
  nlohmann::ordered_json values;
};

// Read and validate; factor key paths are checked against the scenario schema
// and the base scenario is loaded once.  Throws InputError (file, key, line).
Campaign loadCampaign(const std::filesystem::path& file);
Campaign parseCampaign(const std::string& yaml, const std::filesystem::path& file);

// Every draw, in order: the grid's cells crossed with `draws` random draws
// each.  Draw i's numbers come from a generator of its own (campaign seed, i),
// so a draw does not change when the campaign grows.
std::vector<Draw> makeDraws(const Campaign& c);

// The complete scenario of a draw: the base scenario, the campaign's `set`,
// then `extra` (the sweep's --set), then the draw's overrides; named
// "<campaign>_<id>" with a seed of its own.  An override a scenario refuses is
// reported against the campaign file.
Scenario drawScenario(const Campaign& c, const Draw& d, const std::vector<std::string>& extra = {});

// Seeded samples of a distribution (numbers only), for tests and for draws.
double sampleNumber(const Distribution& d, class Rng& rng);

}  // namespace reemvs
