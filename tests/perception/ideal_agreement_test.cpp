// Ideal perception that predicts ArUco: the
// foreshortened image size below which ArUco stops detecting, measured on the
// rendered rig; occlusion by scene geometry; and the detected / missing
// decisions of both perceptions on the same rendered states.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "marker_rig.hpp"
#include "reemvs/perception/aruco_perception.hpp"
#include "reemvs/perception/ideal_perception.hpp"
#include "reemvs/perception/occlusion.hpp"
#include "reemvs/core/rng.hpp"
#include "reemvs/core/source_dir.hpp"
#include "reemvs/scenario/scenario.hpp"
#include "reemvs/sim/world.hpp"
#include <filesystem>
#include <tuple>

using namespace reemvs;
using reemvs::testing::facingPose;
using reemvs::testing::MarkerRig;

namespace {
double rad(double d) { return d * M_PI / 180; }

bool arucoSees(MarkerRig& rig, const std::string& body, const Pose& cMx) {
  rig.park(body == "hand" ? "object" : "hand");
  rig.place(body, cMx);
  ArucoPerception a(rig.intrinsics(), rig.handSpec(), rig.objectSpec());
  const Observations ob = a.detect(rig.render(), 0.0);
  return body == "hand" ? ob.hand.detected : ob.object.detected;
}
}  // namespace

// The rig's poses lie mostly in ArUco's transition (tilts 50-88 deg, widths
// 5-40 px), where detection comes and goes: the rule of ideal perception agreed
// on 0.916 of 1,494 (the best rule of that form, 12 px and 79 deg, on 0.921).  And the rule's
// constants are the best fit, within the search's resolution.
constexpr double kRigRuleAgreement = 0.90;
constexpr double kFitToleranceWidthPx = 1.5, kFitToleranceDeg = 2.0;

TEST(IdealAgreement, ArucoStopsWhereTheRulesSay) {
  MarkerRig rig;
  rig.park("occluder");
  rig.park("ball");
  struct Sample {
    double width, incidence;
    bool seen;
  };
  std::vector<Sample> samples;
  for (const char* body : {"hand", "object"}) {
    for (double z : {0.4, 0.6, 0.8, 1.0, 1.2, 1.4})
      for (double axis : {0.0, 30.0, 60.0, 90.0, 120.0, 150.0})
        for (int t = 50; t <= 88; t += 2) {
          const Pose p = facingPose(Vec3(0.02, -0.01, z), rad(t), rad(axis), 0.3);
          const double inc = incidenceDeg(p);
          samples.push_back({projectedMarkerWidth(rig.intrinsics(), p, 0.08), inc, arucoSees(rig, body, p)});
        }
    for (double z = 1.5; z <= 8.0; z += 0.25) {
      const Pose p = facingPose(Vec3(0.0, 0.0, z), rad(10), 0.0, 0.3);
      samples.push_back({projectedMarkerWidth(rig.intrinsics(), p, 0.08), 10.0, arucoSees(rig, body, p)});
    }
  }
  const auto agreement = [&](double W, double A) {
    int agree = 0;
    for (const Sample& x : samples) agree += (x.width >= W && x.incidence <= A) == x.seen;
    return double(agree) / samples.size();
  };
  double best = 0, best_w = 0, best_a = 0;
  for (double W = 8; W <= 20; W += 0.5)
    for (double A = 68; A <= 86; A += 1)
      if (agreement(W, A) > best) best = agreement(W, A), best_w = W, best_a = A;
  const double ours = agreement(kArucoMinWidthPx, kArucoMaxIncidenceDeg);
  std::printf("%zu rig poses: the rule agrees on %.3f; best fit %.1f px, %.0f deg: %.3f\n", samples.size(), ours, best_w,
              best_a, best);
  EXPECT_GE(ours, kRigRuleAgreement);
  EXPECT_NEAR(best_w, kArucoMinWidthPx, kFitToleranceWidthPx);
  EXPECT_NEAR(best_a, kArucoMaxIncidenceDeg, kFitToleranceDeg);
}

// ArUco's pose noise on the rig, per axis, against the from_rig constants:
// 40 poses per marker at 0.4-1.2 m with tilts up to 60 deg.  The constants
// must be within a factor of two of what is measured now.
constexpr double kNoiseFactor = 2.0;

TEST(IdealAgreement, RigNoiseIsArucosMeasuredNoise) {
  MarkerRig rig;
  rig.park("occluder");
  rig.park("ball");
  Rng rng(17, 0);
  double st = 0, sr = 0;
  int n = 0;
  for (const char* body : {"hand", "object"}) {
    for (int i = 0; i < 40; ++i) {
      const double z = 0.4 + 0.8 * rng.uniform();
      const Pose p = facingPose(Vec3(0.1 * (rng.uniform() - 0.5), 0.1 * (rng.uniform() - 0.5), z), rad(60 * rng.uniform()),
                                2 * M_PI * rng.uniform(), 2 * M_PI * rng.uniform());
      rig.park(std::string(body) == "hand" ? "object" : "hand");
      rig.place(body, p);
      ArucoPerception a(rig.intrinsics(), rig.handSpec(), rig.objectSpec());
      const Observations ob = a.detect(rig.render(), 0.0);
      const MarkerObservation& o = std::string(body) == "hand" ? ob.hand : ob.object;
      if (!o.detected) continue;
      const Pose truth = rig.truth(body);
      const Vec3 dt = (o.cMx.translation() - truth.translation()) / truth.translation().norm();
      const Vec3 dr = thetaU(truth.linear().transpose() * o.cMx.rotation());
      st += dt.squaredNorm() / 3, sr += dr.squaredNorm() / 3, ++n;
    }
  }
  ASSERT_GT(n, 60);
  const double t_std = std::sqrt(st / n), r_std = std::sqrt(sr / n);
  std::printf("ArUco on %d rig poses: translation %.6f of the distance per axis, rotation %.6f rad per axis (RMS)\n", n,
              t_std, r_std);
  EXPECT_LE(kRigTranslationStdPerMetre, kNoiseFactor * t_std);
  EXPECT_GE(kRigTranslationStdPerMetre, t_std / kNoiseFactor);
  EXPECT_LE(kRigRotationStdRad, kNoiseFactor * r_std);
  EXPECT_GE(kRigRotationStdRad, r_std / kNoiseFactor);
}

namespace {
// Detected / missing, ArUco against ideal perception, on rendered states of the
// full scene where the hand passes in front of the object marker and turns its
// own marker away.  Measured: see IdealAgreement.DecisionsAgreeOnRenderedStates.
struct AgreementCount {
  int cases = 0, agree = 0, aruco_missing = 0, agree_without_rules = 0, occluded = 0, limits = 0;
};

AgreementCount scoreRenderedStates(int samples, std::uint64_t seed) {
  const ModelPtr m = loadModel(std::filesystem::path(kSourceDir) / "models" / "scene_pregrasp.xml");
  World w(m);
  const Scenario s;
  const int cam = requireId(*m, mjOBJ_CAMERA, s.camera.name);
  const CameraIntrinsics K = intrinsicsFromModel(*m, cam, s.camera.width, s.camera.height);
  const MarkerSpec hs = handMarkerSpec(*m), os = objectMarkerSpec(*m);
  const int hand_site = requireId(*m, mjOBJ_SITE, hs.site), object_site = requireId(*m, mjOBJ_SITE, os.site);
  const OcclusionTest hand_occ(*m, hs), object_occ(*m, os);
  OffscreenRenderer renderer(*m);
  IdealPerceptionParams old_rules;  // before: corners in the image and facing the camera (< 84 deg) only
  old_rules.occlusion = false, old_rules.max_incidence_deg = 84.26, old_rules.min_width_px = 0;
  Rng rng(seed, 0);
  const auto u = [&](double a, double b) { return a + (b - a) * rng.uniform(); };
  AgreementCount c;
  for (int i = 0; i < samples; ++i) {
    VecX q = s.initialQ();
    for (int j = 4; j <= 7; ++j) q[j] += u(-0.35, 0.35);   // arm_right_1..4: the hand moves about
    for (int j = 8; j <= 10; ++j) q[j] += u(-1.0, 1.0);    // the wrist turns the hand marker, to grazing
    w.reset(q);
    w.syncPositions();
    // The can behind the hand along the line of sight half the time (hand over the lid marker), else on the table.
    const Vec3 wPc = opticalCameraPose(w.data(), cam).translation();
    const Vec3 wPm = w.siteWorldPose(hand_site).translation();
    Vec3 p = i % 2 ? Vec3(u(0.33, 0.43), u(-0.10, 0.0), 1.08) : Vec3(wPc + u(1.15, 1.6) * (wPm - wPc) + Vec3(u(-0.05, 0.05), u(-0.05, 0.05), 0));
    w.setObjectPose(makePose(Eigen::AngleAxisd(u(0, 2 * M_PI), Vec3::UnitZ()).toRotationMatrix(), p));
    w.syncPositions();
    const Pose wMc = opticalCameraPose(w.data(), cam), cMw = wMc.inverse();
    const Pose wMm = w.siteWorldPose(hand_site), wMo = w.siteWorldPose(object_site);
    ArucoPerception aruco(K, hs, os);
    const Observations a = aruco.detect(renderer.render(*m, w.data(), cam, K.width, K.height, s.camera.render), 0.0);
    IdealPerception ideal(K, hs, os, IdealPerceptionParams{}, 1), before(K, hs, os, old_rules, 1);
    const Occlusion hidden{{hand_occ.hidden(*m, w.data(), wMc.translation(), wMm)},
                           object_occ.hidden(*m, w.data(), wMc.translation(), wMo)};
    const Observations b = ideal.observe(cMw * wMm, cMw * wMo, 0.0, hidden);
    const Observations o = before.observe(cMw * wMm, cMw * wMo, 0.0);
    for (auto [x, y, z] : {std::tuple{&a.hand, &b.hand, &o.hand}, std::tuple{&a.object, &b.object, &o.object}}) {
      ++c.cases;
      c.agree += x->detected == y->detected;
      c.agree_without_rules += x->detected == z->detected;
      c.aruco_missing += !x->detected;
      c.limits += z->detected && !y->detected;  // missing by the new rules alone
    }
    c.occluded += hidden.hand[0] + hidden.object;
  }
  return c;
}
}  // namespace

// Detected / missing agree on 200 rendered states (400 decisions) of the full
// scene: measured 0.993 (0.922 with the rules before: corners in the image
// and facing the camera).  The named share is the goal set for outcome agreement.
constexpr double kDecisionAgreement = 0.95;

TEST(IdealAgreement, DecisionsAgreeOnRenderedStates) {
  const AgreementCount c = scoreRenderedStates(200, 5);
  std::printf("%d decisions: ArUco missing in %d, %d occluded, %d by incidence or width; ideal agrees in %d (%.3f); "
              "with the rules before %d (%.3f)\n",
              c.cases, c.aruco_missing, c.occluded, c.limits, c.agree, double(c.agree) / c.cases, c.agree_without_rules,
              double(c.agree_without_rules) / c.cases);
  EXPECT_GE(double(c.agree) / c.cases, kDecisionAgreement);
  EXPECT_GT(c.agree, c.agree_without_rules);  // the rules are what makes the difference
  EXPECT_GE(c.occluded, 20);                  // the set does hold occlusions ...
  EXPECT_GE(c.limits, 10);                    // ... and markers past ArUco's limits
}
