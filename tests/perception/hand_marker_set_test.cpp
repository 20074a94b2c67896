// The hand marker set (perception.hand_markers: set) on the real hand of the
// scene: poses of the arm that turn the hand about (the wrist over most of its
// range), rendered, detected with the set and with the paper's single plate.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <vector>

#include "reemvs/core/rng.hpp"
#include "reemvs/core/source_dir.hpp"
#include "reemvs/perception/aruco_perception.hpp"
#include "reemvs/perception/marker_layout.hpp"
#include "reemvs/scenario/scenario.hpp"
#include "reemvs/sim/camera.hpp"
#include "reemvs/sim/renderer.hpp"
#include "reemvs/sim/world.hpp"

using namespace reemvs;

namespace {
// The single-marker rig's thresholds (tests/perception/perception_test.cpp,
// Aruco.PoseAccuracyOverTheWorkspace: median translation 0.1 % of the
// distance, p95 1.2 %; rotation median 0.25 deg, p95 2 deg): the set must
// be as accurate as one marker, wherever its pose comes from.
constexpr double kMedianTranslationShare = 0.001;
constexpr double kP95TranslationShare = 0.012;
constexpr double kMedianRotationDeg = 0.25;
constexpr double kP95RotationDeg = 2.0;
constexpr int kPoses = 60;
// What the set's gate refuses is worse than what it keeps: the plate-only pose
// at the poses it refused has at least this many times the median translation
// and rotation errors of the set's (measured: 32x, 15x).
constexpr double kRefusedWorseFactor = 10.0;

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(p * static_cast<double>(v.size() - 1) + 0.5)];
}

struct Sample {
  int in_view = 0, plate_seen = 0, set_seen = 0, fused = 0, other_face_only = 0;
  std::vector<double> t_share, r_deg;
  // Poses where the plate alone is found and the set is not: the set's gate
  // refused the plate's detection (memberGateDeg,
  // kMaxSetReprojectionPx).  Per such pose: whether the gate explains it, and
  // the plate-only pose's errors there.
  int plate_only = 0, plate_only_gated = 0;
  std::vector<double> plate_only_t_share, plate_only_r_deg;
};

// The scene's model with the hand marker set shown (a copy: the compiled one hides it).
std::shared_ptr<mjModel> sceneWithTheSetShown() {
  const ModelPtr compiled = loadModel(std::filesystem::path(kSourceDir) / "models" / "scene_pregrasp.xml");
  std::shared_ptr<mjModel> m(mj_copyModel(nullptr, compiled.get()), MjModelDeleter{});
  showHandMarkerSet(*m);
  return m;
}

// The scene with the set shown, its head camera, and hand poses drawn about
// pregrasp's (the same draws for a given generator).
struct HandRig {
  std::shared_ptr<mjModel> m = sceneWithTheSetShown();
  World w{m};
  Scenario s;
  int cam = requireId(*m, mjOBJ_CAMERA, s.camera.name);
  CameraIntrinsics K = intrinsicsFromModel(*m, cam, s.camera.width, s.camera.height);
  HandMarkerSet set = handMarkers(*m, HandMarkers::Set);
  MarkerSpec object = objectMarkerSpec(*m);
  int hand_site = requireId(*m, mjOBJ_SITE, set.primary().site);
  OffscreenRenderer renderer{*m};

  // A pose of the arm drawn from rng, placed: the hand marker in the optical
  // frame when it is in view (0.2 m or more ahead, 60 px inside the image).
  std::optional<Pose> drawHandPose(Rng& rng) {
    const auto u = [&](double a, double b) { return a + (b - a) * rng.uniform(); };
    VecX q = s.initialQ();
    q[2] = -0.5, q[3] = 0.77;  // the head as in pregrasp, on the hand
    for (int j = 4; j <= 7; ++j) q[j] += u(-0.2, 0.2);  // arm_right_1..4: the hand about its start
    q[8] = u(-2.0, 2.0);                                 // arm_right_5: the forearm's roll turns every face about
    q[9] = u(-1.2, 1.2);
    q[10] = u(-1.5, 1.5);
    w.reset(q);
    w.setObjectPose(makePose(Mat3::Identity(), Vec3(3, 3, 0)));  // the can out of the way
    w.syncPositions();
    const Pose cMm = opticalCameraPose(w.data(), cam).inverse() * w.siteWorldPose(hand_site);
    const Vec2 px = K.project(cMm.translation());
    if (cMm.translation().z() < 0.2 || px.x() < 60 || px.y() < 60 || px.x() > K.width - 60 || px.y() > K.height - 60)
      return std::nullopt;
    return cMm;
  }
  const cv::Mat& render() { return renderer.render(*m, w.data(), cam, K.width, K.height, s.camera.render); }
};

Sample sampleHandPoses() {
  HandRig rig;
  const HandMarkerSet& set = rig.set;
  const HandMarkerSet plate = handMarkers(*rig.m, HandMarkers::Plate);
  Rng rng(1606, 0);
  Sample out;
  for (int i = 0; i < kPoses; ++i) {
    const std::optional<Pose> drawn = rig.drawHandPose(rng);
    if (!drawn) continue;
    const Pose& cMm = *drawn;
    ++out.in_view;
    const cv::Mat& img = rig.render();
    ArucoPerception with_set(rig.K, set, rig.object), with_plate(rig.K, plate, rig.object);
    const MarkerObservation a = with_set.detect(img, 0.0).hand, b = with_plate.detect(img, 0.0).hand;
    out.plate_seen += b.detected;
    const double d = cMm.translation().norm();
    if (b.detected && !a.detected) {
      ++out.plate_only;
      out.plate_only_gated += incidenceDeg(b.cMx.cMx()) > memberGateDeg(set, 0) ||
                              b.reprojection_error > ArucoPerception::kMaxSetReprojectionPx;
      out.plate_only_t_share.push_back((b.cMx.translation() - cMm.translation()).norm() / d);
      out.plate_only_r_deg.push_back(rotationAngle(cMm.linear().transpose() * b.cMx.rotation()) * 180 / M_PI);
    }
    if (!a.detected) continue;
    ++out.set_seen;
    out.fused += a.markers_used > 1;
    out.other_face_only += !b.detected;
    out.t_share.push_back((a.cMx.translation() - cMm.translation()).norm() / d);
    out.r_deg.push_back(rotationAngle(cMm.linear().transpose() * a.cMx.rotation()) * 180 / M_PI);
  }
  return out;
}
}  // namespace

TEST(HandMarkerSet, IsReadFromTheModel) {
  const ModelPtr m = loadModel(std::filesystem::path(kSourceDir) / "models" / "scene_pregrasp.xml");
  const HandMarkerSet set = handMarkers(*m, HandMarkers::Set);
  ASSERT_EQ(set.members.size(), 3u);
  EXPECT_EQ(set.primary().id, kHandMarkerId);
  EXPECT_EQ(set.members[1].spec.id, kHandSetMarkerIds[0]);
  EXPECT_EQ(set.members[2].spec.id, kHandSetMarkerIds[1]);
  // The dorsal marker faces the palm's -y, the lower one its -z: in {m} (z out of the primary), -y and -z.
  EXPECT_NEAR(set.members[1].mMx.linear().col(2).dot(Vec3(0, -1, 0)), 1.0, 1e-9);
  EXPECT_NEAR(set.members[2].mMx.linear().col(2).dot(Vec3(0, 0, -1)), 1.0, 1e-9);
  EXPECT_EQ(handMarkers(*m, HandMarkers::Plate).members.size(), 1u);
  // The gates: the primary and the lower plate (8 cm) the plates' gate, as
  // the scenario sets it; the 6 cm dorsal marker its own; a plate alone none.
  EXPECT_EQ(memberGateDeg(set, 0, 65.0), 65.0);
  EXPECT_EQ(memberGateDeg(set, 1, 65.0), kSetMemberGateDeg);
  EXPECT_EQ(memberGateDeg(set, 2, 65.0), 65.0);
  EXPECT_EQ(memberGateDeg(handMarkers(*m, HandMarkers::Plate), 0, 65.0), 90.0);
  // Hidden from the camera until the set is shown.
  for (int g : extraHandPlates(*m)) EXPECT_GE(m->geom_group[g], 3);
}

TEST(HandMarkerSet, SeesTheHandFromMoreSidesAsAccuratelyAsOneMarker) {
  const Sample x = sampleHandPoses();
  ASSERT_GE(x.in_view, kPoses / 2);
  const double mt = percentile(x.t_share, 0.5), pt = percentile(x.t_share, 0.95);
  const double mr = percentile(x.r_deg, 0.5), pr = percentile(x.r_deg, 0.95);
  std::printf("hand in view in %d poses: plate detected in %d, set in %d (%d through another face only, %d fused); "
              "set: translation median %.3f %% p95 %.3f %% of distance, rotation median %.3f deg p95 %.3f deg\n",
              x.in_view, x.plate_seen, x.set_seen, x.other_face_only, x.fused, 100 * mt, 100 * pt, mr, pr);
  EXPECT_GT(x.set_seen, x.plate_seen);
  EXPECT_GT(x.other_face_only, 0);
  // The set's losses, accounted for: every pose the plate alone finds and the
  // set does not is one whose plate detection its gate refused.
  if (!x.plate_only_t_share.empty())
    std::printf("plate found, set not: %d poses (%d refused by the gate); the plate's pose there: translation "
                "median %.3f %% max %.3f %% of distance, rotation median %.3f deg max %.3f deg\n",
                x.plate_only, x.plate_only_gated, 100 * percentile(x.plate_only_t_share, 0.5),
                100 * percentile(x.plate_only_t_share, 1.0), percentile(x.plate_only_r_deg, 0.5),
                percentile(x.plate_only_r_deg, 1.0));
  EXPECT_EQ(x.plate_only_gated, x.plate_only) << "the set missed the hand where its gate does not explain it";
  if (!x.plate_only_t_share.empty()) {
    EXPECT_GE(percentile(x.plate_only_t_share, 0.5), kRefusedWorseFactor * mt);
    EXPECT_GE(percentile(x.plate_only_r_deg, 0.5), kRefusedWorseFactor * mr);
  }
  EXPECT_GT(x.fused, 0);
  EXPECT_LE(mt, kMedianTranslationShare);
  EXPECT_LE(pt, kP95TranslationShare);
  EXPECT_LE(mr, kMedianRotationDeg);
  EXPECT_LE(pr, kP95RotationDeg);
}

// The gates (markers.hpp's memberGateDeg) where the members' accuracy puts
// them: each member detected alone (its corners within the set's
// kMaxSetReprojectionPx) on rendered hand poses, the hand frame's translation
// error binned by the member's true incidence.  The two large plates keep
// their accuracy to their 70 deg gate and lose it beyond (measured on 6,000
// poses: p95 0.12-0.14 % of the distance at 65-70 deg, 0.79-0.85 % at 70-75
// deg, 0.03-0.04 % below 60 deg; docs/measurements.md, session 21); the
// smaller dorsal marker, seen past the primary plate's edge, is worse than
// they are even inside its 60 deg gate (p95 2.0-2.5 % at 45-60 deg).
constexpr double kPlateWithinGateP95Share = 0.002;  // the plates' p95 from 60 deg to their gate (measured 0.0012, 0.0009)
constexpr double kPlateBeyondGateP95Share = 0.004;  // ... exceeded in the 5 deg beyond it (measured 0.0069, 0.0079)
TEST(HandMarkerSet, EachMembersGateIsWhereItsAccuracyEnds) {
  HandRig rig;
  const HandMarkerSet& set = rig.set;
  ASSERT_EQ(set.members.size(), 3u);
  ASSERT_EQ(memberGateDeg(set, 0), kSetPlateGateDeg);
  ASSERT_EQ(memberGateDeg(set, 2), kSetPlateGateDeg);
  ASSERT_EQ(memberGateDeg(set, 1), kSetMemberGateDeg);
  constexpr int kSamples = 3000;
  Rng rng(77, 0);
  // errors[member][bin]: bin 0 below 60 deg (from 45), 1 from 60 deg to the member's gate, 2 the 5 deg beyond it.
  std::vector<std::array<std::vector<double>, 3>> errors(set.members.size());
  for (int i = 0; i < kSamples; ++i) {
    const std::optional<Pose> drawn = rig.drawHandPose(rng);
    if (!drawn) continue;
    const Pose& cMm = *drawn;
    std::vector<std::pair<size_t, int>> wanted;  // (member, bin)
    for (size_t k = 0; k < set.members.size(); ++k) {
      const double inc = incidenceDeg(cMm * set.members[k].mMx), gate = memberGateDeg(set, k);
      const int bin = inc < 45 ? -1 : inc < 60 ? 0 : inc < gate ? 1 : inc < gate + 5 ? 2 : -1;
      if (bin >= 0) wanted.emplace_back(k, bin);
    }
    if (wanted.empty()) continue;
    const cv::Mat& img = rig.render();
    for (const auto& [k, bin] : wanted) {
      ArucoPerception alone(rig.K, HandMarkerSet(std::vector<HandMarker>{set.members[k]}), rig.object);
      const MarkerObservation b = alone.detect(img, 0.0).hand;
      if (!b.detected || b.reprojection_error > ArucoPerception::kMaxSetReprojectionPx) continue;
      // The hand frame's pose, through the member's place in it (the set of one does that).
      errors[k][static_cast<size_t>(bin)].push_back((b.cMx.translation() - cMm.translation()).norm() /
                                                    cMm.translation().norm());
    }
  }
  double p95[3][3] = {};
  for (size_t k = 0; k < 3; ++k)
    for (size_t bin = 0; bin < 3; ++bin) {
      if (errors[k][bin].empty()) continue;  // the dorsal marker's 60 deg to its 60 deg gate
      p95[k][bin] = percentile(errors[k][bin], 0.95);
      std::printf("member %zu (gate %.0f deg), %s: %zu detections, translation p95 %.3f %% of the distance\n", k,
                  memberGateDeg(set, k), bin == 0 ? "45-60 deg" : bin == 1 ? "60 deg to the gate" : "5 deg beyond the gate",
                  errors[k][bin].size(), 100 * p95[k][bin]);
    }
  constexpr size_t kEnough = 20;  // detections per bin tested (measured: 52-363 at these 3,000 poses)
  for (size_t k : {size_t{0}, size_t{2}}) {
    ASSERT_GE(errors[k][1].size(), kEnough) << "member " << k;
    ASSERT_GE(errors[k][2].size(), kEnough) << "member " << k;
    EXPECT_LE(p95[k][1], kPlateWithinGateP95Share) << "member " << k;
    EXPECT_GT(p95[k][2], kPlateBeyondGateP95Share) << "member " << k;
  }
  // The dorsal marker inside its gate, worse than either plate beyond 60 deg inside theirs.
  ASSERT_GE(errors[1][0].size(), kEnough);
  EXPECT_GT(p95[1][0], std::max(p95[0][1], p95[2][1]));
}
