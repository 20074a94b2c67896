// Campaign files (campaign/campaign.hpp): strict reading, deterministic draws,
// samples that follow their distributions, derived factors; the report's
// classification and interval (app/report.hpp).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <set>

#include "reemvs/campaign/campaign.hpp"
#include "reemvs/app/report.hpp"
#include "reemvs/core/errors.hpp"
#include "reemvs/core/rng.hpp"
#include "reemvs/core/source_dir.hpp"
#include "reemvs/core/version.hpp"

using namespace reemvs;
namespace fs = std::filesystem;

namespace {
fs::path campaignFile() { return fs::path(kSourceDir) / "scenarios" / "campaigns" / "test_campaign.yaml"; }
// Base given relative to the campaign file, as shipped campaigns do.
const std::string kHead = "base: ../pregrasp.yaml\nseed: 3\ndraws: 4\n";

struct Bad {
  const char* name;
  std::string yaml;
  const char* key;
  int line;
};
class MalformedCampaign : public ::testing::TestWithParam<Bad> {};
}  // namespace

TEST_P(MalformedCampaign, IsRejectedWithFileKeyAndLine) {
  const Bad& b = GetParam();
  try {
    parseCampaign(b.yaml, campaignFile());
    FAIL() << b.name << ": accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), b.key) << e.what();
    EXPECT_EQ(e.line(), b.line) << e.what();
    EXPECT_EQ(e.file(), campaignFile().string()) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Kinds, MalformedCampaign,
    ::testing::Values(
        Bad{"unknown_key", kHead + "drawz: 3\n", "drawz", 4},
        Bad{"missing_base", "seed: 3\ndraws: 2\n", "", 1},
        Bad{"base_not_found", "base: nowhere.yaml\ndraws: 2\n", "base", 1},
        Bad{"unknown_distribution", kHead + "factors:\n  hand.lambda: {gaussian: [0.2, 0.01]}\n", "factors.hand.lambda.gaussian", 5},
        Bad{"two_distributions", kHead + "factors:\n  hand.lambda: {uniform: [0.1, 0.2], normal: [0.2, 0.1]}\n", "factors.hand.lambda", 5},
        Bad{"not_a_scenario_key", kHead + "factors:\n  hand.lamda: {uniform: [0.1, 0.2]}\n", "factors.hand.lamda", 5},
        Bad{"section_not_a_leaf", kHead + "factors:\n  camera: {choice: [1, 2]}\n", "factors.camera", 5},
        Bad{"lo_above_hi", kHead + "factors:\n  hand.lambda:\n    uniform: [0.3, 0.1]\n", "factors.hand.lambda.uniform", 6},
        Bad{"uniform_one_bound", kHead + "factors:\n  hand.lambda: {uniform: [0.3]}\n", "factors.hand.lambda.uniform", 5},
        Bad{"clip_on_uniform", kHead + "factors:\n  hand.lambda: {uniform: [0.1, 0.3], clip: [0, 1]}\n", "factors.hand.lambda.clip", 5},
        Bad{"negative_std", kHead + "factors:\n  hand.lambda: {normal: [0.2, -0.1]}\n", "factors.hand.lambda.normal", 5},
        Bad{"bias_joint", kHead + "factors:\n  encoder_bias: {joints: [knee], value: {uniform: [0, 0.01]}}\n",
            "factors.encoder_bias.joints[0]", 5},
        Bad{"bias_count", kHead + "factors:\n  encoder_bias: {joints: [torso_2], count: 2, value: {uniform: [0, 0.01]}}\n",
            "factors.encoder_bias.count", 5},
        Bad{"can_part", kHead + "factors:\n  can_on_table: {z: {uniform: [0, 1]}}\n", "factors.can_on_table.z", 5},
        Bad{"set_not_a_key", kHead + "set:\n  hand.lamda: 0.3\n", "set.hand.lamda", 5},
        Bad{"set_bad_value", kHead + "set:\n  hand.lambda: -1\n", "set.hand.lambda", 0},
        Bad{"draws_zero", "base: ../pregrasp.yaml\ndraws: 0\n", "draws", 2},
        Bad{"no_draws_no_grid", "base: ../pregrasp.yaml\n", "", 1}),
    [](const auto& info) { return std::string(info.param.name); });

namespace {
const std::string kDesign = kHead +
                            "factors:\n"
                            "  object.yaw_deg: {uniform: [20, 50]}\n"
                            "  hand.projector: {grid: [classical, large]}\n"
                            "  can_on_table: {x: {uniform: [0.34, 0.40]}, y: {normal: [-0.05, 0.01], clip: [-0.07, -0.03]}}\n"
                            "  goal_turn_deg: {uniform: [-30, 30]}\n"
                            "  start_perturbation: {joints: [arm_right_1, arm_right_4], delta: {uniform: [-0.1, 0.1]}}\n"
                            "  encoder_bias: {joints: [torso_2, arm_right_1, arm_right_2, arm_right_4], count: 3, value: {uniform: [-0.05, 0.05]}}\n";
std::vector<std::string> resolvedTexts(const std::string& yaml) {
  const Campaign c = parseCampaign(yaml, campaignFile());
  std::vector<std::string> out;
  for (const Draw& d : makeDraws(c)) out.push_back(toYaml(drawScenario(c, d)));
  return out;
}
}  // namespace

TEST(Campaign, DrawsAreDeterministicAndTheSeedMatters) {
  const auto a = resolvedTexts(kDesign), b = resolvedTexts(kDesign);
  ASSERT_EQ(a.size(), 8u);  // 2 grid cells x 4 draws
  EXPECT_EQ(a, b);
  std::string other = kDesign;
  other.replace(other.find("seed: 3"), 7, "seed: 4");
  const auto c = resolvedTexts(other);
  for (size_t i = 0; i < a.size(); ++i) EXPECT_NE(a[i], c[i]) << i;
  EXPECT_EQ(std::set<std::string>(a.begin(), a.end()).size(), a.size());  // every draw its own
}

TEST(Campaign, GridCellsComeFirstAndEachDrawIsOneCompleteScenario) {
  const Campaign c = parseCampaign(kDesign, campaignFile());
  const auto draws = makeDraws(c);
  const Scenario base = loadScenario(c.base);
  for (const Draw& d : draws) {
    const Scenario s = drawScenario(c, d);
    EXPECT_EQ(s.name, c.name + "_" + d.id);
    EXPECT_EQ(nameOf(s.hand.params.projector.type), d.values["hand.projector"].get<std::string>());
    EXPECT_EQ(d.values["hand.projector"].get<std::string>(), d.index < 4 ? "classical" : "large");
    // The can on the table: x, y drawn, height kept; yaw from its own factor (later in the file wins).
    EXPECT_EQ(s.object_position.x(), d.values["can_on_table.x"].get<double>());
    EXPECT_EQ(s.object_position.z(), base.object_position.z());
    // Goal turned about the object marker's z: same distance, same height, turned by the angle.
    const Pose g0 = base.goal(), g = s.goal();
    EXPECT_NEAR(g.translation().norm(), g0.translation().norm(), 1e-12);
    EXPECT_NEAR(g.translation().z(), g0.translation().z(), 1e-12);
    const double turn = std::atan2(g.translation().y(), g.translation().x()) -
                        std::atan2(g0.translation().y(), g0.translation().x());
    EXPECT_NEAR(std::remainder(turn, 2 * M_PI), d.values["goal_turn_deg"].get<double>() * M_PI / 180, 1e-9);
    // The start perturbed joint by joint around the base.
    EXPECT_NEAR(s.initial_q.at("arm_right_4"), base.initial_q.at("arm_right_4") + d.values["start.arm_right_4"].get<double>(), 1e-12);
    // Encoder bias on exactly 3 of the 4 listed joints.
    EXPECT_EQ(s.encoders.bias.size(), 3u);
    for (const auto& [j, v] : s.encoders.bias) {
      EXPECT_LE(std::abs(v), 0.05);
      EXPECT_EQ(v, d.values["bias." + j].get<double>());
    }
  }
}

// 1,000 samples: the mean within 5 standard errors, every sample in range.
TEST(Campaign, SamplesFollowTheirDistributions) {
  constexpr int kN = 1000;
  constexpr double kSigmas = 5.0;
  Rng rng(11, 0);
  Distribution u;
  u.a = 2, u.b = 5;
  Distribution n;
  n.kind = Distribution::Kind::Normal, n.a = 1, n.b = 0.5;
  Distribution clipped = n;
  clipped.clipped = true, clipped.lo = 0.5, clipped.hi = 1.2;
  double su = 0, lo = 1e9, hi = -1e9, sn = 0, snn = 0;
  int at_clip = 0;
  for (int i = 0; i < kN; ++i) {
    const double x = sampleNumber(u, rng);
    su += x, lo = std::min(lo, x), hi = std::max(hi, x);
    const double y = sampleNumber(n, rng);
    sn += y, snn += y * y;
    const double z = sampleNumber(clipped, rng);
    EXPECT_GE(z, 0.5);
    EXPECT_LE(z, 1.2);
    at_clip += (z == 0.5 || z == 1.2) ? 1 : 0;
  }
  EXPECT_NEAR(su / kN, 3.5, kSigmas * 3.0 / std::sqrt(12.0 * kN));
  EXPECT_GE(lo, 2.0);
  EXPECT_LT(hi, 5.0);
  EXPECT_LT(lo, 2.05);  // the range is covered
  EXPECT_GT(hi, 4.95);
  const double mean = sn / kN, sd = std::sqrt(snn / kN - mean * mean);
  EXPECT_NEAR(mean, 1.0, kSigmas * 0.5 / std::sqrt(kN));
  EXPECT_NEAR(sd, 0.5, kSigmas * 0.5 / std::sqrt(2.0 * kN));
  // P(outside [0.5, 1.2]) = P(z < -1) + P(z > 0.4) = 0.159 + 0.345 = 0.504.
  EXPECT_NEAR(double(at_clip) / kN, 0.504, kSigmas * std::sqrt(0.25 / kN));
}

TEST(Campaign, ChoiceDrawsEveryValueAboutEquallyOften) {
  const Campaign c = parseCampaign(
      "base: ../pregrasp.yaml\nseed: 9\ndraws: 600\nfactors:\n  gaze.feed_forward: {choice: [none, torso, torso_arm]}\n",
      campaignFile());
  std::map<std::string, int> count;
  for (const Draw& d : makeDraws(c)) ++count[d.values["gaze.feed_forward"].get<std::string>()];
  ASSERT_EQ(count.size(), 3u);
  for (const auto& [v, k] : count) EXPECT_NEAR(k, 200, 5.0 * std::sqrt(600 * (1 / 3.0) * (2 / 3.0))) << v;
}

TEST(CampaignReport, WilsonIntervalsAgreeWithPublishedValues) {
  // Wilson (1927) score interval, z = 1.96; values as tabulated by Newcombe (1998), Table I.
  auto [a, b] = wilsonInterval(0, 10);
  EXPECT_NEAR(a, 0.0, 1e-4);
  EXPECT_NEAR(b, 0.2775, 1e-4);
  std::tie(a, b) = wilsonInterval(81, 263);
  EXPECT_NEAR(a, 0.2553, 1e-4);
  EXPECT_NEAR(b, 0.3662, 1e-4);
  std::tie(a, b) = wilsonInterval(15, 148);
  EXPECT_NEAR(a, 0.0624, 1e-4);
  EXPECT_NEAR(b, 0.1605, 1e-4);
}

TEST(CampaignReport, SuccessIsConvergedAccurateInsideLimitsAndWithinBounds) {
  const SuccessCriteria c;
  nlohmann::json m = {{"status", "converged"},       {"min_joint_limit_margin", 0.2},
                      {"peak_velocity_ratio", 0.8},  {"final_true_error_t_m", 0.002},
                      {"final_true_error_r_rad", 0.005}};
  EXPECT_EQ(classify(m, c), Outcome::Success);
  auto with = [&](const char* k, nlohmann::json v) {
    nlohmann::json x = m;
    x[k] = v;
    return classify(x, c);
  };
  EXPECT_EQ(with("status", "timeout"), Outcome::Timeout);
  EXPECT_EQ(with("status", "lost"), Outcome::Lost);
  EXPECT_EQ(with("status", "fault"), Outcome::Fault);
  EXPECT_EQ(with("min_joint_limit_margin", 0.0), Outcome::JointLimit);  // at the limit is not strictly inside
  EXPECT_EQ(with("min_joint_limit_margin", -0.003), Outcome::JointLimit);
  EXPECT_EQ(with("peak_velocity_ratio", 1.02), Outcome::VelocityBound);
  EXPECT_EQ(with("final_true_error_t_m", 0.0051), Outcome::Inaccurate);
  EXPECT_EQ(with("final_true_error_r_rad", 1.01 * M_PI / 180), Outcome::Inaccurate);
  // Never a success: converged on a memory; infeasible by the oracle, whatever the run did.
  EXPECT_EQ(with("status", "converged_remembered"), Outcome::Remembered);
  // A success proves the draw feasible, whatever the oracle's search found.
  EXPECT_EQ(with("feasibility", {{"feasible", false}, {"reason", "not_in_view"}}), Outcome::Success);
  // ... but not one through a distractor: no real hand could be there.
  EXPECT_EQ(with("feasibility", {{"feasible", false}, {"reason", "obstructed"}}), Outcome::Infeasible);
  nlohmann::json timed_out = m;
  timed_out["status"] = "timeout";
  timed_out["feasibility"] = {{"feasible", false}, {"reason", "unreachable"}};
  EXPECT_EQ(classify(timed_out, c), Outcome::Infeasible);
  EXPECT_EQ(with("feasibility", {{"feasible", true}}), Outcome::Success);
  EXPECT_EQ(with("feasibility", nullptr), Outcome::Success);  // not checked
}

// The shipped campaigns read, and every one of their draws is a valid scenario.
TEST(Campaign, ShippedCampaignsAreValidInEveryDraw) {
  int files = 0;
  for (const auto& e : fs::directory_iterator(fs::path(kSourceDir) / "scenarios" / "campaigns")) {
    if (e.path().extension() != ".yaml") continue;
    ++files;
    const Campaign c = loadCampaign(e.path());
    const auto draws = makeDraws(c);
    EXPECT_GE(draws.size(), 20u) << e.path();
    for (const Draw& d : draws) EXPECT_NO_THROW(drawScenario(c, d)) << e.path() << " draw " << d.id;
  }
  EXPECT_GE(files, 2);
}

// A campaign copied out of the tree keeps naming its base relatively
// (base: ../pregrasp.yaml): the shipped scenario of that name is used; one
// that exists nowhere is reported at base with both places looked in.
TEST(Campaign, ARelativeBaseOutOfTheTreeIsTheShippedScenario) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("reemvs_base_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir / "mine");
  const Campaign c = parseCampaign("name: copied\nbase: ../pregrasp.yaml\ndraws: 2\nfactors:\n  object.yaw_deg: {uniform: [0, 10]}\n",
                                   dir / "mine" / "c.yaml");
  EXPECT_EQ(c.base.filename(), "pregrasp.yaml");
  EXPECT_TRUE(std::filesystem::is_regular_file(c.base)) << c.base;
  EXPECT_NE(c.base.parent_path(), (dir / "mine" / "..").lexically_normal());
  try {
    (void)parseCampaign("name: copied\nbase: ../nothing_like_it.yaml\ndraws: 2\n", dir / "mine" / "c.yaml");
    FAIL() << "a base that exists nowhere was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "base");
    EXPECT_NE(std::string(e.what()).find("shipped scenario"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(Campaign, AStartPerturbationAroundSeveralConfigurationsDrawsOneOfThemEachTime) {
  const std::string yaml = "base: ../pregrasp.yaml\nseed: 3\ndraws: 40\n"
                           "factors:\n"
                           "  start_perturbation: {around: [initial_grasp_pose_step1, initial_grasp_pose_step2],"
                           " joints: [arm_right_4], delta: {uniform: [-0.01, 0.01]}}\n";
  const Campaign c = parseCampaign(yaml, campaignFile());
  int drawn[2] = {0, 0};
  std::map<int, std::set<double>> shoulder;  // arm_right_1 (not perturbed) by configuration drawn
  for (const Draw& d : makeDraws(c)) {
    const Scenario s = drawScenario(c, d);
    const int k = static_cast<int>(d.values["start.around"].get<double>());
    ASSERT_TRUE(k == 0 || k == 1);
    ++drawn[k];
    shoulder[k].insert(s.initial_q.at("arm_right_1"));
  }
  // Each index is one configuration, and the two differ (step1 holds the arm down, step2 over the table).
  ASSERT_EQ(shoulder[0].size(), 1u);
  ASSERT_EQ(shoulder[1].size(), 1u);
  EXPECT_NE(*shoulder[0].begin(), *shoulder[1].begin());
  // Both drawn (40 fair draws: each at least 10 times, a bound missed with probability below 1e-3).
  EXPECT_GE(drawn[0], 10);
  EXPECT_GE(drawn[1], 10);
  // Step1's arm_right_1 is 0.035 rad above its lower limit (-pi/4): moved down
  // by 0.1-0.15 rad it is folded back inside from the limit, and the move
  // recorded is the one applied.
  const std::string fold = "base: ../pregrasp.yaml\nseed: 3\ndraws: 10\nfactors:\n"
                           "  start_perturbation: {around: initial_grasp_pose_step1, joints: [arm_right_1],"
                           " delta: {uniform: [-0.15, -0.1]}}\n";
  const Campaign cf = parseCampaign(fold, campaignFile());
  for (const Draw& d : makeDraws(cf)) {
    const Scenario s = drawScenario(cf, d);
    const double q = s.initial_q.at("arm_right_1"), lower = -M_PI / 4;
    EXPECT_GT(q, lower);
    EXPECT_LT(q, lower + 0.15 - 0.035 + 1e-9);  // folded: at most the overshoot above the limit
    EXPECT_NEAR(q, -0.75 + d.values["start.arm_right_1"].get<double>(), 1e-12);
  }
  // A name listed twice, or not a configuration: the file, key and line.
  for (const char* bad : {"[initial_grasp_pose_step1, initial_grasp_pose_step1]", "[initial_grasp_pose_step3]"}) {
    const std::string y = kHead + "factors:\n  start_perturbation: {around: " + bad +
                          ", joints: [arm_right_4], delta: {uniform: [-0.01, 0.01]}}\n";
    try {
      parseCampaign(y, campaignFile());
      ADD_FAILURE() << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("factors.start_perturbation.around["), std::string::npos) << e.what();
    }
  }
}

TEST(Campaign, DistractorsAreDrawnOnTheTableClearOfTheCanAndOfEachOther) {
  const std::string yaml = "base: ../pregrasp.yaml\nseed: 5\ndraws: 30\n"
                           "factors:\n"
                           "  can_on_table: {x: {uniform: [0.3, 0.45]}, y: {uniform: [-0.2, 0.05]}}\n"
                           "  distractors: {count: {choice: [0, 2, 4]}, x: {uniform: [0.2, 0.55]},"
                           " y: {uniform: [-0.4, 0.15]}, shapes: [box, cylinder], marker_ids: [100, 213],"
                           " marker_share: 0.5}\n";
  const Campaign c = parseCampaign(yaml, campaignFile());
  const std::vector<Draw> draws = makeDraws(c);
  std::set<int> counts, ids;
  int cylinders = 0, boxes = 0;
  for (const Draw& d : draws) {
    const Scenario s = drawScenario(c, d);
    const int n = static_cast<int>(s.distractors.size());
    EXPECT_EQ(n, static_cast<int>(d.values["distractors.count"].get<double>()));
    counts.insert(n);
    int with_marker = 0;
    for (size_t i = 0; i < s.distractors.size(); ++i) {
      const Distractor& a = s.distractors[i];
      EXPECT_GE(a.position.x(), 0.2);
      EXPECT_LE(a.position.x(), 0.55);
      EXPECT_GE(a.position.y(), -0.4);
      EXPECT_LE(a.position.y(), 0.15);
      EXPECT_DOUBLE_EQ(a.position.z(), 0.85) << "on the table's top";
      const double ra = std::hypot(a.size_m.x(), a.size_m.y()) / 2;
      // Clear of the can (where this draw put it: 0.0375 m across its body) and of the others.
      const Vec2 can(s.object_position.x(), s.object_position.y());
      EXPECT_GE((Vec2(a.position.x(), a.position.y()) - can).norm(), ra + 0.0375);
      for (size_t j = 0; j < i; ++j) {
        const Distractor& b = s.distractors[j];
        const double rb = std::hypot(b.size_m.x(), b.size_m.y()) / 2;
        EXPECT_GE((a.position - b.position).norm(), ra + rb);
      }
      if (a.shape == DistractorShape::Cylinder) {
        EXPECT_EQ(a.size_m.x(), a.size_m.y());
      }
      (a.shape == DistractorShape::Cylinder ? cylinders : boxes)++;
      if (a.marker_id >= 0) ids.insert(a.marker_id), ++with_marker;
    }
    EXPECT_EQ(with_marker, static_cast<int>(d.values["distractors.with_marker"].get<double>()));
  }
  EXPECT_EQ(counts, (std::set<int>{0, 2, 4})) << "each count drawn, every distractor placed";
  EXPECT_EQ(ids, (std::set<int>{100, 213}));
  EXPECT_GT(cylinders, 0);
  EXPECT_GT(boxes, 0);
  // The same campaign draws the same scenes.
  const std::vector<Draw> again = makeDraws(c);
  for (size_t i = 0; i < draws.size(); ++i) EXPECT_EQ(draws[i].overrides, again[i].overrides);
  // A bad part: the file, key and line, before any draw is made.
  const std::pair<const char*, const char*> bad[] = {
      {"{count: 1, shapes: [sphere]}", "factors.distractors.shapes[0]"},
      {"{count: 1, marker_ids: [100, 26]}", "factors.distractors.marker_ids[1]"},
      {"{count: {uniform: [0, 1e10]}}", "factors.distractors.count"},
      {"{count: 5}", "the base model's 4 slots"},
      {"{count: 1, height_m: {normal: [0.1, 0.05]}}", "clip it"},
      {"{count: 1, marker_share: 1.5, marker_ids: [100]}", "factors.distractors.marker_share"}};
  for (const auto& [factor, expected] : bad) {
    try {
      parseCampaign(kHead + "factors:\n  distractors: " + factor + "\n", campaignFile());
      ADD_FAILURE() << factor << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << factor << ": " << e.what();
    }
  }
}
