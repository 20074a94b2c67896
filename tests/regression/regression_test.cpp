// The convergence regression suite: the paper's results (and the testbed's own
// claims) as assertions on whole closed-loop runs of the shipped scenarios.
// Registered with ctest under the label `regression` (tools/test.sh runs it;
// `ctest -L unit` leaves it out).  Every threshold is a named constant saying
// where it comes from; the figures measured when the suite was written are in
// the comments and in README's table.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <nlohmann/json.hpp>
#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>

#include "reemvs/core/joints.hpp"
#include "reemvs/core/source_dir.hpp"
#include "reemvs/core/version.hpp"
#include "reemvs/perception/aruco_perception.hpp"
#include "reemvs/perception/marker_layout.hpp"
#include "reemvs/run/outputs.hpp"
#include "reemvs/run/runner.hpp"
#include "reemvs/scenario/scenario.hpp"

namespace reemvs {
namespace {

// --- thresholds --------------------------------------------------------------
// Issue "regression suite" / paper Sec. IV: the pre-grasp pose is reached to
// within 5 mm and 1 deg (measured with ArUco: 1.8 mm, 0.30 deg).
constexpr double kFinalTranslation = 0.005;
constexpr double kFinalRotation = 1.0 * M_PI / 180.0;
// Both markers detected and in view in at least 99 % of the frames (measured: 100 %).
constexpr double kMinVisibleFraction = 0.99;
// The fitted decay rate of ||e|| within 8 % of lambda (paper Fig. 9a: exponential
// decay at the gain).  Measured with ArUco on the seven shipped scenarios at
// lambda 0.2 that converge (pregrasp, encoder_bias, no_feedforward,
// realistic_camera, neck_limit, occlusion_by_hand, start_step1): 0.190-0.208,
// i.e. -5.0 % to +3.9 %; 8 % leaves room for that spread and still fails a
// loop gain 15 % off (tools/mutation_check.sh, "gain x0.85").
constexpr double kDecayRateTolerance = 0.08;
// Fig. 9a per component: each component that starts at least this large (m or
// rad; smaller ones are dominated by the coupling and the noise floor, and
// their log-fit says little: measured rates -0.06..0.28 on the same seven runs)
// decays at lambda within 10 % (measured on pregrasp, ArUco: e_0, e_3, e_4, e_5 at
// 0.202, 0.195, 0.212, 0.186, 7 % at most) ...
constexpr double kComponentDecayFloor = 0.1;
constexpr double kComponentRateTolerance = 0.10;
// ... and every component ends below 5 % of its initial magnitude (measured:
// 1.2 % at most, e_1: 13 mm to 0.15 mm).
constexpr double kComponentEndShare = 0.05;
// Fig. 9b: the gaze error peaks in the initial transient, within 3 s (measured
// 1.04 s on pregrasp, ArUco: the hand starts moving at once), and decays to at
// most 10 % of its peak by the end (measured 1.8 %: 11.9 px to 0.21 px).
constexpr double kGazeTransientS = 3.0;
constexpr double kGazeEndShare = 0.10;
// Fig. 11-12: the open-loop baseline misses by the calibration error it was
// given: its final true error is the initial belief offset within 15 % of it
// (measured with ArUco: 36.4 mm against 34.8 mm, 4.6 %).
constexpr double kOpenLoopMissShare = 0.15;
// Paper Fig. 9c: without feed-forward the gaze error grows at the start; the
// goal is a peak at least twice the one with feed-forward (measured
// 83 px against 12 px, ideal perception).
constexpr double kFeedForwardPeakRatio = 2.0;
// "Moving fastest": the hand command's norm at least this share of its largest.
constexpr double kHalf = 0.5;
// Paper Fig. 11-12: with the encoder biases the servo still ends within 5 mm
// (kFinalTranslation) while the open-loop baseline misses by at least 2 cm
// (measured 3.6 cm with ArUco) ...
constexpr double kOpenLoopMinMiss = 0.02;
// ... because the biases put the believed hand at least 3 cm off (measured 3.5 cm).
constexpr double kMinBeliefOffset = 0.03;
// "The joint reaches its limit": within 1e-3 rad.
constexpr double kAtLimit = 1e-3;
// ||e|| "keeps decreasing": the share of control cycles where it rose beyond
// noise (metrics norm_rise_fraction) stays below 5 % (measured with ArUco:
// 0.0 % on pregrasp and hand_only_joint_limit since the edge-refined corners;
// 2.1 % and 0.7 % before them).
constexpr double kMaxNormRiseFraction = 0.05;
// Two projectors "act alike" on a joint when its closest approach to the limit
// differs by less than this (rad).
constexpr double kAlikeMargin = 1e-3;
// Velocity scaling: |qdot| / bound never above 1 (plus rounding).
constexpr double kVelocityRatioSlack = 1e-9;

// --- helpers -----------------------------------------------------------------
struct RunRecord {
  Scenario s;
  RunResult r;
  nlohmann::json m;
};

std::filesystem::path scenarioFile(const std::string& name) {
  return std::filesystem::path(kSourceDir) / "scenarios" / (name + ".yaml");
}

// The shipped scenario, tweaked.
Scenario scenarioOf(const std::string& name, const std::function<void(Scenario&)>& tweak) {
  Scenario s = loadScenario(scenarioFile(name));
  if (tweak) tweak(s);
  return s;
}

RunRecord run(const std::string& name, const std::function<void(Scenario&)>& tweak = {}) {
  RunRecord x;
  x.s = scenarioOf(name, tweak);
  x.r = runScenario(x.s);
  x.m = computeMetrics(x.r, x.s);
  // Every run of the suite: velocity scaling holds and nothing non-finite reached a joint;
  // with the limit guard (every shipped scenario) every joint stays strictly inside its limits.
  EXPECT_LE(x.m["peak_velocity_ratio"].get<double>(), 1.0 + kVelocityRatioSlack) << name;
  EXPECT_NE(x.r.status, RunStatus::Fault) << name << ": " << x.r.message;
  if (x.s.robust.limit_guard.enabled) {
    EXPECT_GT(x.m["min_joint_limit_margin"].get<double>(), 0.0)
        << name << ": " << x.m["min_joint_limit_margin_joint"].get<std::string>() << " reached its limit";
  }
  return x;
}

void idealPerception(Scenario& s) { s.perception.mode = PerceptionMode::Ideal; }

double num(const RunRecord& x, const char* key) { return x.m[key].get<double>(); }

// Largest excursion of any joint beyond its range (0 when all stayed inside).
double worstLimitViolation(const RunResult& r) {
  double worst = 0;
  for (const auto& row : r.trace)
    for (int j = 0; j < row.q_true.size(); ++j)
      worst = std::max({worst, r.lower[j] - row.q_true[j], row.q_true[j] - r.upper[j]});
  return worst;
}

double closestApproachToLimit(const RunResult& r, int j) {
  double d = 1e300;
  for (const auto& row : r.trace) d = std::min({d, row.q_true[j] - r.lower[j], r.upper[j] - row.q_true[j]});
  return d;
}

double jlaTime(const RunResult& r, int j) {
  double t = 0;
  for (size_t i = 0; i + 1 < r.trace.size(); ++i)
    if (r.trace[i].jla.size() && r.trace[i].jla[j] > 0) t += r.trace[i + 1].t - r.trace[i].t;
  return t;
}

// --- Fig. 8-9: the full framework --------------------------------------------
TEST(Regression, PregraspConvergesWithArucoPerception) {
  const RunRecord x = run("pregrasp");
  EXPECT_EQ(x.r.status, RunStatus::Converged) << x.r.message;
  EXPECT_LE(num(x, "final_true_error_t_m"), kFinalTranslation);
  EXPECT_LE(num(x, "final_true_error_r_rad"), kFinalRotation);
  EXPECT_GE(num(x, "markers_visible_fraction"), kMinVisibleFraction);
  const double lambda = x.s.hand.params.gain.lambda;
  EXPECT_NEAR(num(x, "decay_rate_norm"), lambda, kDecayRateTolerance * lambda);
  EXPECT_LE(num(x, "norm_rise_fraction"), kMaxNormRiseFraction);
  // Fig. 9a: every component decays; the large ones at the gain.
  // The first and the last cycles with a hand error measured.
  const auto first_measured = std::find_if(x.r.trace.begin(), x.r.trace.end(), [](const TraceRow& r) { return r.hand_active; });
  const auto last_measured = std::find_if(x.r.trace.rbegin(), x.r.trace.rend(), [](const TraceRow& r) { return r.hand_active; });
  ASSERT_TRUE(first_measured != x.r.trace.end());
  const Vec6 e_start = first_measured->e, e_end = last_measured->e;
  int fitted = 0;
  for (int c = 0; c < 6; ++c) {
    EXPECT_LE(std::abs(e_end[c]), kComponentEndShare * std::abs(e_start[c])) << "component " << c << " did not decay";
    if (std::abs(e_start[c]) < kComponentDecayFloor) continue;
    ++fitted;
    EXPECT_NEAR(x.m["decay_rate_components"][c].get<double>(), lambda, kComponentRateTolerance * lambda) << "component " << c;
  }
  EXPECT_GE(fitted, 3);  // pregrasp: e_0, e_3, e_4, e_5
  // Fig. 9b: the gaze error peaks early, then decays.
  double peak = 0, peak_t = 0, last = 0;
  for (const auto& row : x.r.trace) {
    if (!row.gaze_active) continue;
    last = row.gaze_e_px.norm();
    if (last > peak) peak = last, peak_t = row.t;
  }
  EXPECT_GT(peak, 0.0);
  EXPECT_LE(peak_t, kGazeTransientS);
  EXPECT_LE(last, kGazeEndShare * peak);
}

// --- Fig. 6-7: joint-limit avoidance, hand task alone on the arm ----------------
// Measured (ideal perception): the elbow enters its avoidance zone at t = 14.9 s,
// when ||e|| = 0.052 < e0 (the switched operator is already the classical one);
// avoidance active on the elbow for 8.3 s; converged at 22.6 s; elbow peak 2.062
// rad against the 2.269 limit; no rise of any component beyond 4e-4.
TEST(Regression, HandOnlyJointLimitAvoidanceKeepsTheElbowInside) {
  const RunRecord x = run("hand_only_joint_limit");
  const int elbow = reemJointIndex("arm_right_4");
  EXPECT_EQ(x.r.status, RunStatus::Converged) << x.r.message;
  EXPECT_GT(jlaTime(x.r, elbow), 0.0) << "the elbow never entered its avoidance zone";
  EXPECT_LE(num(x, "norm_rise_fraction"), kMaxNormRiseFraction);
  // Without the limit guard head_2 went 1.6 mrad past its limit here (the gaze task has no avoidance); with it, none.
  EXPECT_EQ(worstLimitViolation(x.r), 0.0);
  for (int j : x.s.hand.params.joints.indices()) EXPECT_GT(closestApproachToLimit(x.r, j), 0.0) << kReemJointNames[j];
}

// Projector ablation on the same scenario (ideal perception: a control property).
// Expected from the paper: `none` reaching the limit or failing, and the large
// operator giving avoidance more room than the classical one (paper Sec. II).  Measured
// here: the elbow's path peaks 0.21 rad short of its limit whatever the
// projector, `none` converges too, and since the elbow enters the zone only
// after the switched operator has become the classical one, large and classical
// act alike (8.28 s against 8.56 s of avoidance on the elbow).  Asserted as
// measured; README says so.
TEST(Regression, ProjectorAblationOnTheJointLimitScenario) {
  auto with = [](ProjectorType t) {
    return [t](Scenario& s) {
      s.perception.mode = PerceptionMode::Ideal;
      s.hand.params.projector.type = t;
    };
  };
  const int elbow = reemJointIndex("arm_right_4");
  const RunRecord none = run("hand_only_joint_limit", with(ProjectorType::None));
  const RunRecord classical = run("hand_only_joint_limit", with(ProjectorType::Classical));
  const RunRecord large = run("hand_only_joint_limit", with(ProjectorType::Large));
  // Without avoidance the elbow does not reach its limit and the task converges (measured).
  EXPECT_GT(closestApproachToLimit(none.r, elbow), kAtLimit);
  EXPECT_EQ(none.r.status, RunStatus::Converged);
  EXPECT_EQ(jlaTime(none.r, elbow), 0.0);
  for (const RunRecord* x : {&classical, &large}) {
    EXPECT_EQ(x->r.status, RunStatus::Converged);
    EXPECT_GT(jlaTime(x->r, elbow), 0.0);
    // Avoidance keeps the elbow at least as far from its limit as no avoidance.
    EXPECT_GE(closestApproachToLimit(x->r, elbow), closestApproachToLimit(none.r, elbow));
  }
  // Large and classical act alike here: the elbow's closest approach to its
  // limit differs by 1.5e-5 rad (measured); asserted within 1 mrad.
  EXPECT_NEAR(closestApproachToLimit(large.r, elbow), closestApproachToLimit(classical.r, elbow), kAlikeMargin);
}

// The same scenario started with the elbow inside its avoidance zone (2.1 rad,
// head turned to see the hand; ideal perception).  Here the difference the
// paper claims shows, in a form it does not name: with the classical projector
// P_e leaves the elbow almost no freedom, the Marey-Chaumette gain
// b_i = |qdot1_i| / (P g_i)_i grows without bound, and velocity scaling then
// slows the whole command (measured: down to 0.0021 of the law's speed, 10 % of
// the cycles below half; converged at 26.1 s).  The large operator leaves the
// avoidance room: the command is never scaled below 0.64 and the task converges
// at 23.4 s, with the elbow in its zone 17.7 s against 3.5 s.
constexpr double kStalledScale = 0.1;    // classical measured 0.0021
constexpr double kFreeScale = 0.5;       // large measured 0.64
TEST(Regression, LargeOperatorLeavesTheAvoidanceRoomWhereClassicalStalls) {
  auto with = [](ProjectorType t) {
    return [t](Scenario& s) {
      s.perception.mode = PerceptionMode::Ideal;
      s.hand.params.projector.type = t;
      s.initial_q["arm_right_4"] = 2.1;
      s.initial_q["head_1"] = -0.5;
      s.initial_q["head_2"] = 0.7;
    };
  };
  auto minScale = [](const RunResult& r) {
    double m = 1.0;
    for (const auto& row : r.trace)
      if (row.hand_active) m = std::min(m, row.hand_scale);
    return m;
  };
  const RunRecord classical = run("hand_only_joint_limit", with(ProjectorType::Classical));
  const RunRecord large = run("hand_only_joint_limit", with(ProjectorType::Large));
  ASSERT_EQ(classical.r.status, RunStatus::Converged);
  ASSERT_EQ(large.r.status, RunStatus::Converged);
  EXPECT_LT(minScale(classical.r), kStalledScale);
  EXPECT_GE(minScale(large.r), kFreeScale);
  EXPECT_LT(large.r.time_to_converge_s, classical.r.time_to_converge_s);
  const int elbow = reemJointIndex("arm_right_4");
  EXPECT_GE(closestApproachToLimit(large.r, elbow), closestApproachToLimit(classical.r, elbow) - kAlikeMargin);
}

// --- Fig. 9c: feed-forward in the gaze task (ideal perception: the gaze
// feature's response to the hand's motion does not need images) -------------
TEST(Regression, GazeFeedForwardHalvesThePeakGazeError) {
  const RunRecord with = run("pregrasp", idealPerception);
  const RunRecord without = run("no_feedforward", idealPerception);
  EXPECT_EQ(with.r.status, RunStatus::Converged);
  EXPECT_EQ(without.r.status, RunStatus::Converged);
  EXPECT_GE(num(without, "gaze_peak_error_px"), kFeedForwardPeakRatio * num(with, "gaze_peak_error_px"))
      << "with " << num(with, "gaze_peak_error_px") << " px, without " << num(without, "gaze_peak_error_px") << " px";
  // Fig. 9c: without feed-forward the peak comes while the hand moves fastest,
  // before its command has fallen to half its largest norm (measured, ideal
  // perception: the peak at 3.72 s, the command below half from 4.80 s): the gaze
  // lags the hand's motion, which feed-forward would have anticipated.
  double peak = 0, peak_t = 0, fastest = 0, fastest_t = 0;
  for (const auto& row : without.r.trace) {
    if (row.qdot_cmd.norm() > fastest) fastest = row.qdot_cmd.norm(), fastest_t = row.t;
    if (row.gaze_active && row.gaze_e_px.norm() > peak) peak = row.gaze_e_px.norm(), peak_t = row.t;
  }
  double half_t = -1;  // after the fastest command, when it falls below half of it
  for (const auto& row : without.r.trace)
    if (row.t > fastest_t && row.qdot_cmd.norm() < kHalf * fastest) {
      half_t = row.t;
      break;
    }
  EXPECT_GT(peak_t, 0.0);
  EXPECT_LT(peak_t, half_t) << "peak at " << peak_t << " s, the hand's command below half from " << half_t << " s";
}

// --- Fig. 11-12: encoder bias, visual servoing against the open-loop baseline -
TEST(Regression, VisualServoingOvercomesEncoderBias) {
  const RunRecord vs = run("encoder_bias");
  EXPECT_GE(num(vs, "initial_belief_offset_m"), kMinBeliefOffset);
  EXPECT_EQ(vs.r.status, RunStatus::Converged) << vs.r.message;
  EXPECT_LE(num(vs, "final_true_error_t_m"), kFinalTranslation);
}

TEST(Regression, OpenLoopBaselineMissesByTheCalibrationError) {
  const RunRecord ol = run("open_loop_bias");
  EXPECT_GE(num(ol, "initial_belief_offset_m"), kMinBeliefOffset);
  // It converges in its own belief ...
  EXPECT_EQ(ol.r.status, RunStatus::Converged) << ol.r.message;
  // ... and misses in truth, by the calibration error it was given.
  EXPECT_GE(num(ol, "final_true_error_t_m"), kOpenLoopMinMiss);
  EXPECT_NEAR(num(ol, "final_true_error_t_m"), num(ol, "initial_belief_offset_m"),
              kOpenLoopMissShare * num(ol, "initial_belief_offset_m"));
}

// --- marker loss and recovery --------------------------------------------------
TEST(Regression, OcclusionStopsSafelyThenConverges) {
  const RunRecord x = run("occlusion");
  ASSERT_EQ(x.s.events.size(), 1u);
  const Event& ev = x.s.events[0];
  const double frame = 1.0 / x.s.camera.rate_hz;
  int rows_in_gap = 0;
  bool saw_lost = false;
  for (const auto& row : x.r.trace) {
    // After the hold time has run out (one frame of slack for the image clock)
    // and until the marker is shown again, every joint is commanded zero.
    if (row.t > ev.start_s + x.s.perception.hold_time_s + frame && row.t < ev.end_s) {
      ++rows_in_gap;
      EXPECT_EQ(row.qdot_cmd.cwiseAbs().maxCoeff(), 0.0) << "t = " << row.t;
      saw_lost |= row.hand_status == MarkerStatus::Lost;
    }
  }
  EXPECT_GT(rows_in_gap, 0);
  EXPECT_TRUE(saw_lost);
  EXPECT_EQ(x.r.status, RunStatus::Converged) << x.r.message;
  EXPECT_LE(num(x, "final_true_error_t_m"), kFinalTranslation);
}

// --- Fig. 7a: components rise while ||e|| decays --------------------------------
// fig7a_joint_limit: the elbow enters its zone with ||e|| = 0.20 > e0, and the
// avoidance, through the large operator's null space of ||e||, turns the
// error: e_4 rises by 0.011 rad (measured, ideal perception) while ||e||
// decays.  Asserted: some component rises by more than half that, in the
// cycles where the avoidance acts on the elbow and ||e|| > e0.
constexpr double kFig7aComponentRise = 0.005;
TEST(Regression, Fig7aComponentsRiseWhileTheNormDecays) {
  const RunRecord x = run("fig7a_joint_limit", idealPerception);
  EXPECT_EQ(x.r.status, RunStatus::Converged) << x.r.message;
  EXPECT_LE(num(x, "norm_rise_fraction"), kMaxNormRiseFraction);
  const int elbow = reemJointIndex("arm_right_4");
  const double e0 = x.s.hand.params.projector.e0;
  double rise = 0, entry_norm = -1;
  for (int c = 0; c < 6; ++c) {
    double low = 1e300;
    for (const auto& row : x.r.trace) {
      if (!row.hand_active || row.jla[elbow] <= 0 || row.e.norm() <= e0) continue;
      if (entry_norm < 0) entry_norm = row.e.norm();
      low = std::min(low, std::abs(row.e[c]));
      rise = std::max(rise, std::abs(row.e[c]) - low);
    }
  }
  EXPECT_GT(entry_norm, e0) << "the elbow entered its zone only below e0";
  EXPECT_GT(rise, kFig7aComponentRise);
  for (int j : x.s.hand.params.joints.indices()) EXPECT_GT(closestApproachToLimit(x.r, j), 0.0) << kReemJointNames[j];
}

// --- beyond the paper: each failure of the 2013 controller and its fix
void thePapersSwitches(Scenario& s) {
  s.robust.object_memory = false;
  s.robust.hand_memory = false;
  s.robust.acquisition = false;
  s.perception.hand_markers = HandMarkers::Plate;
}
bool converged(const RunRecord& x) {
  return x.r.status == RunStatus::Converged && num(x, "final_true_error_t_m") <= kFinalTranslation &&
         num(x, "final_true_error_r_rad") <= kFinalRotation;
}
// The hand over the lid marker: the 2013 controller stops for good 12.4 cm
// from the goal (measured, ArUco and ideal); asserted as more than 5 cm.
constexpr double kStoppedFarFromTheGoal = 0.05;

TEST(Regression, ObjectMemoryCarriesTheServoThroughTheHandsOcclusion) {
  const RunRecord fixed = run("occlusion_by_hand");
  EXPECT_TRUE(converged(fixed)) << fixed.r.message << " " << num(fixed, "final_true_error_t_m");
  int remembered = 0;
  for (const auto& row : fixed.r.trace) remembered += row.object_status == MarkerStatus::Remembered;
  EXPECT_GT(remembered, 0) << "the lid marker was never hidden: the scenario no longer shows the failure";
  const RunRecord paper = run("occlusion_by_hand", [](Scenario& s) {
    thePapersSwitches(s);
    idealPerception(s);
  });
  EXPECT_EQ(paper.r.status, RunStatus::Lost);
  EXPECT_GT(num(paper, "final_true_error_t_m"), kStoppedFarFromTheGoal);
}

TEST(Regression, AcquisitionFindsTheMarkersFromStep1) {
  const RunRecord fixed = run("start_step1");
  EXPECT_TRUE(converged(fixed)) << fixed.r.message << " " << num(fixed, "final_true_error_t_m");
  const RunRecord paper = run("start_step1", [](Scenario& s) {
    thePapersSwitches(s);
    idealPerception(s);
    s.stop.duration_s = 10;  // nothing happens: 10 s show it
  });
  EXPECT_EQ(paper.r.status, RunStatus::Lost);
  EXPECT_EQ(num(paper, "markers_visible_fraction"), 0.0);
}

TEST(Regression, AcquisitionGivesUpAfterItsTimeOut) {
  // The scan kept away from the can: never found, the run ends lost at the time-out, not at the end.
  const RunRecord x = run("start_step1", [](Scenario& s) {
    idealPerception(s);
    s.robust.scan_pan = Vec2(1.0, 1.2);
    s.robust.scan_tilt = Vec2(-0.2, -0.1);
    s.robust.acquisition_timeout_s = 3;
    s.robust.acquisition_timeout_from_scan = false;
  });
  EXPECT_EQ(x.r.status, RunStatus::Lost);
  // It ends at the first cycle past the time-out: within two frames of it.
  constexpr double kTimeOutSlackFrames = 2.0;
  EXPECT_LT(x.r.sim_time_s, x.s.robust.acquisition_timeout_s + kTimeOutSlackFrames / x.s.camera.rate_hz);
  EXPECT_GT(x.r.sim_time_s, x.s.robust.acquisition_timeout_s);
}

TEST(Regression, AcquisitionScansItsWholeBoxBeforeGivingUp) {
  // The can taken off the counter, behind the robot: it is never found, and
  // the run ends lost only once the scan has gone round its box from the start
  // and the hand's allowance has passed, later than the fixed time-out, which
  // would have given up with part of the box unseen.
  const RunRecord x = run("start_step1", [](Scenario& s) {
    idealPerception(s);
    s.object_position = Vec3(-1.5, 0.0, 0.8);
  });
  EXPECT_EQ(x.r.status, RunStatus::Lost);
  const VecX q0 = x.s.initialQ();
  const auto& neck = x.s.gaze.params.joints.indices();
  const Vec2 head(q0[neck[0]], q0[neck[1]]);
  const double scan_s = HeadScan(x.s.robust).coverageTime(head, x.s.gaze.params.max_velocity);
  EXPECT_GT(scan_s, x.s.robust.acquisition_timeout_s);
  constexpr double kTimeOutSlackFrames = 2.0;
  EXPECT_GT(x.r.sim_time_s, scan_s + kHandAfterScanS);
  EXPECT_LT(x.r.sim_time_s, scan_s + kHandAfterScanS + kTimeOutSlackFrames / x.s.camera.rate_hz);
  EXPECT_NE(x.r.message.find("a whole head scan"), std::string::npos) << x.r.message;
  // Independently of coverageTime: the true head went to each of the box's
  // four corners before the run gave up (the motor loop lags the command; a
  // corner counts within the scan's own kReached of it, in truth).
  constexpr double kCornerReachedRad = 2 * HeadScan::kReached;
  const Vec2 pan = x.s.robust.scan_pan, tilt = x.s.robust.scan_tilt;
  for (const Vec2& c : {Vec2(pan[0], tilt[1]), Vec2(pan[1], tilt[1]), Vec2(pan[1], tilt[0]), Vec2(pan[0], tilt[0])}) {
    double nearest = 1e9;
    for (const TraceRow& row : x.r.trace)
      nearest = std::min(nearest, (Vec2(row.q_true[neck[0]], row.q_true[neck[1]]) - c).norm());
    EXPECT_LT(nearest, kCornerReachedRad) << "corner (" << c.x() << ", " << c.y() << ") not reached";
  }
}

TEST(Regression, LimitGuardStopsTheNeckShortOfItsLimit) {
  const RunRecord fixed = run("neck_limit");
  EXPECT_TRUE(converged(fixed)) << fixed.r.message;
  // Without the guard head_1 ends past its limit (measured: 0.6 mrad past, ideal and ArUco).
  const RunRecord paper = run("neck_limit", [](Scenario& s) {
    s.robust.limit_guard.enabled = false;
    idealPerception(s);
  });
  EXPECT_LT(num(paper, "min_joint_limit_margin"), 0.0);
  EXPECT_EQ(paper.m["min_joint_limit_margin_joint"].get<std::string>(), "head_1");
}

// --- the limit guard under encoder bias, at the stated bound ---------------------
// A run without the suite's per-run checks (its joints may pass their limits).
RunResult runUnchecked(const std::string& name, const std::function<void(Scenario&)>& tweak) {
  return runScenario(scenarioOf(name, tweak));
}

// The worst case for the guard, which works on readings (q_meas = q_true + b):
// each joint's bias of size `size`, signed toward the limit the joint comes
// nearest in the unbiased run (negative toward its upper limit: the truth is
// then beyond what the guard sees).
std::map<std::string, double> worstCaseBias(const RunResult& unbiased, double size) {
  std::map<std::string, double> bias;
  for (int j = 0; j < unbiased.lower.size(); ++j) {
    double to_upper = 1e300, to_lower = 1e300;
    for (const auto& row : unbiased.trace) {
      to_upper = std::min(to_upper, unbiased.upper[j] - row.q_true[j]);
      to_lower = std::min(to_lower, row.q_true[j] - unbiased.lower[j]);
    }
    bias[std::string(kReemJointNames[static_cast<size_t>(j)])] = to_upper < to_lower ? -size : size;
  }
  return bias;
}

// The joint that came nearest its limit in truth, and how near (rad; < 0 past it).
std::pair<int, double> nearestToLimit(const RunResult& r) {
  std::pair<int, double> best{-1, 1e300};
  for (int j = 0; j < r.lower.size(); ++j)
    if (const double d = closestApproachToLimit(r, j); d < best.second) best = {j, d};
  return best;
}

// Issue "tests that catch a regression": biases at and above the guard's
// margins (0.06 rad on the hand's joints, 0.01 on the neck's) on every joint.
constexpr double kWorstCaseBias = 0.08;

// Each case brings a different guarded joint to its guard: the neck's head_2
// (hand_only_joint_limit), head_1 (neck_limit), and the elbow with a goal it
// cannot reach inside its margin (hand_only_joint_limit's goal 8 cm along +y
// with no avoidance: arm_right_4 held at its guard, the run times out 14 mm short).
struct GuardCase {
  const char* scenario;
  std::function<void(Scenario&)> tweak;
  const char* joint;  // the one that reaches its guard
};
void elbowPastItsGuard(Scenario& s) {
  idealPerception(s);
  s.goal_translation.y() += 0.08;
  s.hand.params.projector.type = ProjectorType::None;
  s.stop.duration_s = 30;
}

TEST(Regression, LimitGuardKeepsEveryJointInsideAtTheBiasBound) {
  const GuardCase cases[] = {{"hand_only_joint_limit", idealPerception, "head_2"},
                             {"neck_limit", idealPerception, "head_1"},
                             {"hand_only_joint_limit", elbowPastItsGuard, "arm_right_4"}};
  for (const GuardCase& c : cases) {
    SCOPED_TRACE(std::string(c.scenario) + ", " + c.joint);
    const RunResult unbiased = runUnchecked(c.scenario, c.tweak);
    const std::map<std::string, double> bias = worstCaseBias(unbiased, kWorstCaseBias);
    const auto biased = [&](double bound) {
      return runUnchecked(c.scenario, [&](Scenario& s) {
        c.tweak(s);
        s.encoders.bias = bias;
        s.encoders.bias_bound_rad = bound;
      });
    };
    // The bound stated: every joint strictly inside its limits in truth
    // (measured: head_2 3.0 mrad, head_1 8.9 mrad, arm_right_4 9.0 mrad inside).
    const RunResult within = biased(kWorstCaseBias);
    EXPECT_NE(within.status, RunStatus::Fault) << within.message;
    const auto [j, d] = nearestToLimit(within);
    EXPECT_GT(d, 0.0) << kReemJointNames[static_cast<size_t>(j)] << " reached its limit";
    // Not stated: the guard's own margin is below the bias and the joint is
    // carried onto its limit (measured: 1.6, 0.3 and 1.8 mrad past).
    const RunResult unstated = biased(0.0);
    EXPECT_LE(closestApproachToLimit(unstated, reemJointIndex(c.joint)), kAtLimit)
        << "the case no longer brings " << c.joint << " to its guard";
  }
}

// The shipped scenario of the failure (harder-world issue, failure 1): the
// robust controller with ArUco, both neck encoders 0.04 rad off toward their
// limits and the tolerance stated, converges with head_1 inside its limit
// (measured: 8.7 mrad); without the stated bound head_1 presses past it
// (measured: 0.8 mrad past), converged all the same.
TEST(Regression, NeckBiasWithItsBoundStatedStaysInside) {
  const RunRecord x = run("neck_bias");
  EXPECT_TRUE(converged(x)) << x.r.message << " " << num(x, "final_true_error_t_m");
  EXPECT_GT(closestApproachToLimit(x.r, reemJointIndex("head_1")), 0.0);
  const RunResult unstated = runUnchecked("neck_bias", [](Scenario& s) { s.encoders.bias_bound_rad = 0; });
  EXPECT_LE(closestApproachToLimit(unstated, reemJointIndex("head_1")), 0.0);
}

// --- honest verdicts: no convergence claimed on a memory, a stop rule for noise ---
// A run that holds its stop rule on a remembered pose ends converged_remembered,
// never converged (harder-world issue: a memory can be centimetres off, and
// the robot cannot know).  Pregrasp (ideal) with the robust controller's
// memories and one marker hidden by an event from 15 s to the end: the
// controller servoes on its memory and holds the rule on it.
void withMemories(Scenario& s) {
  idealPerception(s);
  s.robust.object_memory = s.robust.hand_memory = true;
}
TEST(Regression, NoRunClaimsConvergenceOnARememberedPose) {
  for (const EventMarker m : {EventMarker::Object, EventMarker::Hand}) {
    SCOPED_TRACE(nameOf(m));
    const RunRecord x = run("pregrasp", [m](Scenario& s) {
      withMemories(s);
      s.events = {Event{EventType::HideMarker, m, 15.0, 1e5}};
    });
    EXPECT_EQ(x.r.status, RunStatus::ConvergedRemembered) << x.r.message;
    EXPECT_EQ(x.r.converged_on_memory, nameOf(m));
    EXPECT_EQ(x.m["failure"]["cause"].get<std::string>(), std::string("converged_remembered:") + nameOf(m));
  }
  // Unhidden, the same run converges on detections.
  EXPECT_EQ(run("pregrasp", withMemories).r.status, RunStatus::Converged);
}

// The hand marker set's gate for its large plates before session 21 (every
// member's then; perception.set_plate_gate_deg, 70 deg since).
constexpr double kGateBeforeSession21Deg = 60.0;

// A harder-world fix's shipped scenario: with the fix the run converges on
// detections, both markers seen in at least `seen` of the frames; without it
// (`without` undoes it) the run ends converged_remembered on `memory`'s
// memory ("hand" or "object"), both seen in fewer.
void expectConvergesWhereWithoutItRemembers(const std::string& scenario, const std::function<void(Scenario&)>& without,
                                            const std::string& memory, double seen) {
  const RunRecord fixed = run(scenario);
  EXPECT_TRUE(converged(fixed)) << fixed.r.message << " " << num(fixed, "final_true_error_t_m");
  EXPECT_GE(num(fixed, "markers_visible_fraction"), seen);
  const RunRecord old = run(scenario, without);
  EXPECT_EQ(old.r.status, RunStatus::ConvergedRemembered) << old.r.message;
  EXPECT_EQ(old.r.converged_on_memory, memory);
  EXPECT_LT(num(old, "markers_visible_fraction"), seen);
}

// A goal at which the hand ends seen at a grazing angle (scenarios/hand_view.yaml,
// hard.yaml's draw 13): without robust.hand_view its best face ends 63 deg from
// its line of sight, beyond the large plates' gate as it was before session 21
// (60 deg, perception.set_plate_gate_deg), and the run converges on the hand's
// memory (measured: 2.7 mm in truth, both markers seen in 39 % of the frames;
// at the plates' 70 deg the plate is used and it converges, 1.66 mm, 92 %);
// with it the torso and arm turn the plate back toward the camera (45 deg at
// the end) and the run converges on detections (1.7 mm, 92 %).
constexpr double kHandViewSeenAtLeast = 0.8;  // both markers seen in at least this share of the frames (measured 0.93)
TEST(Regression, HandViewKeepsTheHandSeenAtAGrazingGoal) {
  const auto without = [](Scenario& s) {
    s.robust.hand_view = false;
    s.perception.set_plate_gate_deg = kGateBeforeSession21Deg;
  };
  expectConvergesWhereWithoutItRemembers("hand_view", without, "hand", kHandViewSeenAtLeast);
}

// The end configuration planned for the view (robust.view_plan,
// control/view_plan.hpp): hard.yaml's draw 17 (scenarios/view_plan.yaml), a
// goal from whose nearest configuration neither hand marker is ever found.
// Without the plan the hand is servoed on the kinematic model alone and the
// run ends converged_remembered (measured: 24.9 mm from the goal in truth,
// both markers seen in no frame); with it the hand is seen and the run
// converges on detections (measured: 1.51 mm / 0.16 deg at 35.6 s, both
// seen in 74 % of the frames).
constexpr double kViewPlanSeenAtLeast = 0.5;  // both markers seen in at least this share of the frames (measured 0.74)
TEST(Regression, ViewPlanBringsTheHandIntoSightAtItsGoal) {
  expectConvergesWhereWithoutItRemembers(
      "view_plan", [](Scenario& s) { s.robust.view_plan = false; }, "hand", kViewPlanSeenAtLeast);
}

// The gate of the hand set's large plates (perception.set_plate_gate_deg,
// markers.hpp's memberGateDeg): hard.yaml's draw 3 of seed 41
// (scenarios/plate_gate.yaml), whose plate is seen 60-68 deg from its normal
// as the hand arrives.  At 60 deg, every member's gate before session 21, the
// plate is refused from 29 s on and the run ends converged_remembered
// (measured: 4.29 mm / 0.62 deg from the goal in truth, both markers seen in
// 34 % of the frames); at the plates' measured 70 deg it converges on
// detections (measured: 1.63 mm / 0.15 deg at 37.1 s, both seen in 70 %).
constexpr double kPlateGateSeenAtLeast = 0.5;  // both markers seen in at least this share of the frames (measured 0.70)
TEST(Regression, ThePlatesGateConvergesOnDetectionsWhereTheOldGateRemembered) {
  expectConvergesWhereWithoutItRemembers(
      "plate_gate", [](Scenario& s) { s.perception.set_plate_gate_deg = kGateBeforeSession21Deg; }, "hand",
      kPlateGateSeenAtLeast);
}

// A view the null space does not reach (robust.view_plan_reconfigure,
// servo_controller.hpp's kReconfigureGain): hard.yaml's draw 27 of seed 31
// (scenarios/reconfigure.yaml), whose lid is hidden behind the hand and
// forearm from the configuration the hand task reaches, the plan's view 2-3
// rad away on another branch of the arm's solutions.  Without the
// reconfiguration the view is refuted unreached and the run ends
// converged_remembered on the lid's memory (measured: 15.4 mm / 1.6 deg from
// the goal in truth, both markers seen in 9 % of the frames); with it the
// hand joints go to the plan in joint space and the run converges on
// detections (measured: 2.13 mm / 0.64 deg at 54.0 s, both seen in 48 %).
constexpr double kReconfigureSeenAtLeast = 0.3;  // both markers seen in at least this share of the frames (measured 0.48 / 0.09)
TEST(Regression, AViewOnAnotherBranchIsReachedInJointSpace) {
  expectConvergesWhereWithoutItRemembers(
      "reconfigure", [](Scenario& s) { s.robust.view_plan_reconfigure = false; }, "object", kReconfigureSeenAtLeast);
}

// Noise on the pose estimate: the 2013 rule (each cycle's error below 2 mm /
// 0.01 rad for 0.5 s) does not hold on a converged hand; the moving mean over
// 1 s (stop.filter: moving_mean) does.  Pregrasp with ideal perception's noise
// drawn from the perception rig (measured: the 2013 rule times out 0.32 mm from
// the goal in truth; the mean converges, 2.1 mm / 0.37 deg).
TEST(Regression, MovingMeanStopsANoisyRunThatHasConverged) {
  const auto noisy = [](StopFilter f) {
    return run("pregrasp", [f](Scenario& s) {
      idealPerception(s);
      s.perception.ideal.noise = IdealNoise::FromRig;
      s.stop.filter = f;
    });
  };
  const RunRecord raw = noisy(StopFilter::None);
  EXPECT_EQ(raw.r.status, RunStatus::Timeout) << "the noise no longer defeats the 2013 rule: the case shows nothing";
  EXPECT_LE(num(raw, "final_true_error_t_m"), kFinalTranslation);
  const RunRecord mean = noisy(StopFilter::MovingMean);
  EXPECT_TRUE(converged(mean)) << mean.r.message << " " << num(mean, "final_true_error_t_m");
}

// The shipped scenario of the failure (harder-world issue, failure 5): the
// noisiest image_quality camera, ArUco.  Measured: the moving mean converges at
// 31.7 s, 2.3 mm / 0.33 deg in truth; the 2013 rule times out 3.1 mm / 0.51 deg
// from the goal in truth.
TEST(Regression, NoisyCameraStopsConvergedWithTheMovingMean) {
  const RunRecord x = run("noisy_camera");
  EXPECT_TRUE(converged(x)) << x.r.message << " " << num(x, "final_true_error_t_m");
  const RunRecord raw = run("noisy_camera", [](Scenario& s) { s.stop.filter = StopFilter::None; });
  EXPECT_EQ(raw.r.status, RunStatus::Timeout);
  EXPECT_LE(num(raw, "final_true_error_t_m"), kFinalTranslation) << "the 2013 rule's time-out is no longer a converged hand";
}

// --- a camera that behaves like a real one --------------------------
// realistic_camera: sensor noise on a Bayer mosaic, JPEG 80, a barrel lens,
// calibration errors and a mounting offset; measured 26.3 s, 1.9 mm / 0.26 deg.
TEST(Regression, RealisticCameraConverges) {
  const RunRecord x = run("realistic_camera");
  EXPECT_TRUE(converged(x)) << x.r.message << " " << num(x, "final_true_error_t_m") << " m "
                            << num(x, "final_true_error_r_rad") << " rad";
  EXPECT_GE(num(x, "markers_visible_fraction"), kMinVisibleFraction);
}

// --- determinism ---------------------------------------------------------------
TEST(Regression, SameSeedGivesByteIdenticalTrace) {
  auto shortRun = [](Scenario& s) { s.stop.duration_s = 3.0; };
  const RunRecord a = run("pregrasp", shortRun), b = run("pregrasp", shortRun);
  EXPECT_EQ(traceCsv(a.r, a.s), traceCsv(b.r, b.s));
}

TEST(Regression, NoiseFollowsTheSeed) {
  auto noisy = [](std::uint64_t seed) {
    return [seed](Scenario& s) {
      s.perception.mode = PerceptionMode::Ideal;
      s.perception.ideal.translation_noise_std = 0.001;
      s.perception.ideal.rotation_noise_std = 0.002;
      s.encoders.noise_std = 1e-4;
      s.stop.duration_s = 3.0;
      s.seed = seed;
    };
  };
  const RunRecord a = run("pregrasp", noisy(7)), b = run("pregrasp", noisy(7)), c = run("pregrasp", noisy(8));
  EXPECT_EQ(traceCsv(a.r, a.s), traceCsv(b.r, b.s));
  EXPECT_NE(traceCsv(a.r, a.s), traceCsv(c.r, c.s));
}


// --- Fig. 6-7: avoidance acts, not just activates -------------------------------
// On fig7a_joint_limit the elbow enters its zone with ||e|| large.  With
// avoidance (the large operator) its closest approach to its limit is at least
// 0.02 rad more than with the JLA term removed (projector none: no
// secondary task): measured with ideal perception 0.161 rad against 0.123 rad,
// and 0.066 against 0.104 rad into the zone.  A JLA command computed but not
// applied fails this (tools/mutation_check.sh, "JLA dropped").
constexpr double kJlaHoldsBackRad = 0.02;
TEST(Regression, JointLimitAvoidanceHoldsTheElbowBack) {
  const int elbow = reemJointIndex("arm_right_4");
  const RunRecord with = run("fig7a_joint_limit", idealPerception);
  const RunRecord without = run("fig7a_joint_limit", [](Scenario& s) {
    idealPerception(s);
    s.hand.params.projector.type = ProjectorType::None;
  });
  EXPECT_GT(jlaTime(with.r, elbow), 0.0);
  EXPECT_EQ(jlaTime(without.r, elbow), 0.0);
  EXPECT_GE(closestApproachToLimit(with.r, elbow), closestApproachToLimit(without.r, elbow) + kJlaHoldsBackRad);
  EXPECT_EQ(with.r.status, RunStatus::Converged) << with.r.message;
}

// --- the robust controller's memories, through the loop ---------------------------
// | ||e_t|| - the true translation error | over the cycles where the controller
// acted on a remembered marker (`which`: the hand or the object), and how many.
std::pair<double, int> rememberedDisagreement(const RunResult& r, bool hand) {
  double worst = 0;
  int n = 0;
  for (const auto& row : r.trace) {
    if ((hand ? row.hand_status : row.object_status) != MarkerStatus::Remembered || !row.hand_active) continue;
    ++n;
    worst = std::max(worst, std::abs(row.e.head<3>().norm() - row.true_err_t));
  }
  return {worst, n};
}

// Hand memory: the hand marker hidden from 6 to 10 s (occlusion.yaml's event,
// made longer), hand memory on.  The controller acts on the remembered hand
// from the first image without it (no hold: the memory is better than a stale
// detection), keeps the arm moving, and its error agrees with the truth: to
// 1e-6 mm unbiased, 0.62 mm with arm_right_2 biased 0.03 rad (ideal
// perception; the offset corrects the model's hand where it was last seen and
// drifts as the arm moves).  Asserted: 1 mm.  The detection takes over in the
// first image after the event.  An offset applied on the wrong side fails it.
constexpr double kRememberedHandAgreementM = 0.001;
// The memory acts through the event (6-10 s, 100 cycles at 25 Hz: measured
// 100 with and without the bias); a few cycles may move with the timing.
constexpr int kRememberedHandMinCycles = 95;
TEST(Regression, HandMemoryCarriesTheHandThroughAnOcclusion) {
  for (const double bias : {0.0, 0.03}) {
    const RunRecord x = run("occlusion", [bias](Scenario& s) {
      idealPerception(s);
      s.robust.hand_memory = true;
      s.events = {Event{EventType::HideMarker, EventMarker::Hand, 6.0, 10.0}};
      if (bias != 0) s.encoders.bias["arm_right_2"] = bias;
    });
    const auto [worst, n] = rememberedDisagreement(x.r, true);
    EXPECT_GE(n, kRememberedHandMinCycles) << "bias " << bias;
    EXPECT_LE(worst, kRememberedHandAgreementM) << "bias " << bias;
    const double frame = 1.0 / x.s.camera.rate_hz;
    bool moved = false;
    for (const auto& row : x.r.trace) {
      if (row.t > 6.0 + frame && row.t < 10.0) {
        EXPECT_EQ(row.hand_status, MarkerStatus::Remembered) << "t = " << row.t;
        moved |= row.qdot_cmd.cwiseAbs().maxCoeff() > 0;
      }
      if (row.t >= 10.0 + 2 * frame && row.t < 12.0) {
        EXPECT_EQ(row.hand_status, MarkerStatus::Fresh) << "t = " << row.t;
      }
    }
    EXPECT_TRUE(moved) << "the arm stopped while the hand was remembered";
    EXPECT_EQ(x.r.status, RunStatus::Converged) << x.r.message;
    EXPECT_LE(num(x, "final_true_error_t_m"), kFinalTranslation);
  }
}

// Object memory: the hand covers the lid on occlusion_by_hand (object memory
// on, the shipped default there), under encoder biases on the neck and the
// torso, which the store and the recall share, and with 60 ms of camera
// latency, which the store takes out by the camera pose at the image's
// readings.  While the lid is remembered the norm of the controller's
// translation error differs from the true one by (ideal perception): 1e-6 mm
// unbiased, 2.0 mm with head_2 biased 0.03 rad, 0.25 mm with torso_2, 2.0 mm
// with head_1, head_2 and torso_2; 0.89 mm with the latency, 2.6 mm with the
// latency and head_2.  Asserted: 3 mm.  Every run converges within 5 mm.
constexpr double kRememberedObjectAgreementM = 0.003;
// The lid is remembered while the hand covers it: measured 64-109 cycles over
// the six cases (the fewest with the latency); below 50 the case would no
// longer exercise the memory.
constexpr int kRememberedLidMinCycles = 50;
TEST(Regression, ObjectMemoryHoldsTheLidUnderBiasAndLatency) {
  struct Case {
    std::map<std::string, double> bias;
    double latency_s;
  };
  const Case cases[] = {{{}, 0.0},
                        {{{"head_2", 0.03}}, 0.0},
                        {{{"torso_2", 0.03}}, 0.0},
                        {{{"head_1", 0.03}, {"head_2", 0.03}, {"torso_2", 0.03}}, 0.0},
                        {{}, 0.06},
                        {{{"head_2", 0.03}}, 0.06}};
  for (const Case& c : cases) {
    const RunRecord x = run("occlusion_by_hand", [&c](Scenario& s) {
      idealPerception(s);
      s.encoders.bias = c.bias;
      s.camera.latency_s = c.latency_s;
    });
    const auto [worst, n] = rememberedDisagreement(x.r, false);
    EXPECT_GE(n, kRememberedLidMinCycles) << c.bias.size() << " biases, latency " << c.latency_s
                                          << ": the lid was hardly remembered";
    EXPECT_LE(worst, kRememberedObjectAgreementM) << c.bias.size() << " biases, latency " << c.latency_s;
    EXPECT_EQ(x.r.status, RunStatus::Converged) << x.r.message;
    EXPECT_LE(num(x, "final_true_error_t_m"), kFinalTranslation);
  }
}

// Acquisition from initial_grasp_pose_step1 (the arm out of view): both
// markers seen within 6 s (the harder-world issue's goal; measured 2.32 s with
// ideal perception and with ArUco: the scan finds the can at 0.48 s, the
// model's hand brought into view by acquisition_reach), then converged inside
// the default 40 s (measured 28.7 s).  Without the reach the hand waits for
// the head and both are seen later (measured 4.68 s).
constexpr double kStep1AcquiredWithinS = 6.0;
double firstBothVisible(const RunResult& r) {
  for (const auto& row : r.trace)
    if (row.both_visible) return row.t;
  return -1;
}
TEST(Regression, AcquisitionFromStepOneSeesBothMarkers) {
  const RunRecord x = run("start_step1", idealPerception);
  ASSERT_EQ(x.s.stop.duration_s, StopConfig{}.duration_s) << "the scenario is to run with the default duration";
  const double first = firstBothVisible(x.r);
  EXPECT_GE(first, 0.0) << "both markers never seen";
  EXPECT_LE(first, kStep1AcquiredWithinS);
  EXPECT_TRUE(converged(x)) << x.r.message;
  const RunRecord waiting = run("start_step1", [](Scenario& s) {
    idealPerception(s);
    s.robust.acquisition_reach = false;
  });
  EXPECT_GT(firstBothVisible(waiting.r), first) << "reaching no longer brings the hand into view sooner";
}

// The lid under the palm from the first image (scenarios/lid_under_palm.yaml,
// hard.yaml --seed 47 draw 2): the head's scan never finds the can while the
// hand stays in front of it, and without clearing the view the run ends lost
// at the acquisition time-out (24.3 s), no marker pair seen in any frame
// (measured, ArUco and ideal).  With robust.acquisition_clear the arm moves
// toward step1's configuration once the scan has gone along the table's row
// (7 s), the lid is seen as the scan comes back over the table (measured
// 18.2 s), within the time-out, and the run converges (measured 50.3 s,
// 1.61 mm / 0.13 deg, ArUco).
double firstObjectSeen(const RunResult& r) {
  for (const auto& row : r.trace)
    if (row.object_status == MarkerStatus::Fresh) return row.t;
  return -1;
}
TEST(Regression, ClearingTheViewFindsTheLidUnderThePalm) {
  const RunRecord fixed = run("lid_under_palm");
  EXPECT_TRUE(converged(fixed)) << fixed.r.message << " " << num(fixed, "final_true_error_t_m");
  const VecX q0 = fixed.s.initialQ();
  const auto& neck = fixed.s.gaze.params.joints.indices();
  const double timeout =
      acquisitionTimeout(fixed.s.robust, Vec2(q0[neck[0]], q0[neck[1]]), fixed.s.gaze.params.max_velocity);
  const double seen = firstObjectSeen(fixed.r);
  EXPECT_GE(seen, 0.0) << "the lid was never seen";
  EXPECT_LT(seen, timeout);
  const RunRecord held = run("lid_under_palm", [](Scenario& s) { s.robust.acquisition_clear = false; });
  EXPECT_EQ(held.r.status, RunStatus::Lost) << "the lid is no longer hidden from the start: the scenario no longer shows the failure";
  EXPECT_EQ(firstObjectSeen(held.r), -1.0);
}

// --- clutter: distractors on the table (the harder-world issue) ---------------
// A box set down between the head camera and the can at 5 s and left there
// (scenarios/distractor_hides_lid.yaml): it covers the lid's near corners.
// Measured (ArUco): with the object memory the servo goes on, on the lid's
// remembered pose for 2.3 s until the robot's motion shows the lid past the
// box, and converges at 26.3 s, 1.80 mm / 0.30 deg; the 2013 controller stops
// at the loss and ends lost 114 mm from the goal, the loss blamed on the box.
TEST(Regression, ObjectMemoryCarriesTheServoPastADistractorHidingTheLid) {
  const RunRecord fixed = run("distractor_hides_lid");
  EXPECT_TRUE(converged(fixed)) << fixed.r.message << " " << num(fixed, "final_true_error_t_m");
  int remembered = 0;
  for (const auto& row : fixed.r.trace) remembered += row.object_status == MarkerStatus::Remembered;
  EXPECT_GT(remembered, 0) << "the box never hid the lid: the scenario no longer shows the failure";
  const RunRecord paper = run("distractor_hides_lid", thePapersSwitches);
  EXPECT_EQ(paper.r.status, RunStatus::Lost) << paper.r.message;
  EXPECT_GT(num(paper, "final_true_error_t_m"), kStoppedFarFromTheGoal);
  ASSERT_TRUE(paper.m["failure"].is_object());
  EXPECT_EQ(paper.m["failure"]["cause"], "object_lost:occluded");
  EXPECT_EQ(paper.m["failure"]["sight"]["occluder"], "distractor_1") << "the loss is not blamed on the box";
}

// ArUco as the run uses it, that also decodes every marker of the whole image
// with OpenCV's own search and counts, by id, the frames each was found in:
// the proof, independent of the detector under test, that the other markers
// were in view and readable.
class ArucoCountingEveryId : public Detector {
 public:
  ArucoCountingEveryId(const DetectorParams& p, std::map<int, int>& frames_with, int& frames)
      : inner_(p.K, p.hand, p.object), frames_with_(frames_with), frames_(frames) {}
  Observations detect(const cv::Mat& bgr, double stamp) override {
    cv::Mat gray;
    cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
    std::vector<std::vector<cv::Point2f>> corners;
    std::vector<int> ids;
    cv::aruco::detectMarkers(gray, markerDictionary(), corners, ids);
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    for (int id : ids) ++frames_with_[id];
    ++frames_;
    return inner_.detect(bgr, stamp);
  }
  void reset() override { inner_.reset(); }

 private:
  ArucoPerception inner_;
  std::map<int, int>& frames_with_;
  int& frames_;
};

// Markers of other ids in every image: at least this share of the frames
// shows each (measured: 213 in 671 of 671 frames, 444 in 654).
constexpr double kForeignMarkersInViewShare = 0.9;

// Another can bearing id 213 beside the real one and a box bearing id 444
// (scenarios/foreign_markers.yaml).  Perception identifies markers by id
// (aruco_perception.cpp), so no change was needed; this guards it: a detector
// that took another id's marker for the lid or the hand would send the hand
// to the wrong can or the wrong pose, and the run would miss in truth.
// Measured: converged at 26.3 s, 1.80 mm / 0.30 deg.  A mutation of
// aruco_perception.cpp that takes id 213 for the lid fails it (not converged
// in the 60 s).
TEST(Regression, MarkersOfOtherIdsInViewAreIgnored) {
  std::map<int, int> frames_with;
  int frames = 0;
  RunRecord x;
  x.s = scenarioOf("foreign_markers", {});
  RunOptions opt;
  opt.detector = [&](const DetectorParams& p) { return std::make_unique<ArucoCountingEveryId>(p, frames_with, frames); };
  x.r = runScenario(x.s, opt);
  x.m = computeMetrics(x.r, x.s);
  EXPECT_TRUE(converged(x)) << x.r.message << " " << num(x, "final_true_error_t_m");
  ASSERT_GT(frames, 0);
  std::set<int> foreign;
  for (const Distractor& d : x.s.distractors)
    if (d.marker_id >= 0) foreign.insert(d.marker_id);
  ASSERT_EQ(foreign.size(), 2u) << "the scenario no longer shows two markers of other ids";
  for (int id : foreign) {
    const double share = static_cast<double>(frames_with[id]) / frames;
    std::printf("marker %d decoded in %d of %d frames (%.3f)\n", id, frames_with[id], frames, share);
    EXPECT_GE(share, kForeignMarkersInViewShare) << "marker " << id << " was not in view: the test would pass vacuously";
  }
}

}  // namespace
}  // namespace reemvs
