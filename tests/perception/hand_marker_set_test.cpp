// The hand marker set (perception.hand_markers: set) on the real hand of the
// scene: poses of the arm that turn the hand about (the wrist over most of its
// range), rendered, detected with the set and with the paper's single plate.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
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

Sample sampleHandPoses() {
  const ModelPtr compiled = loadModel(std::filesystem::path(kSourceDir) / "models" / "scene_pregrasp.xml");
  std::shared_ptr<mjModel> m(mj_copyModel(nullptr, compiled.get()), MjModelDeleter{});
  showHandMarkerSet(*m);
  World w(m);
  const Scenario s;
  const int cam = requireId(*m, mjOBJ_CAMERA, s.camera.name);
  const CameraIntrinsics K = intrinsicsFromModel(*m, cam, s.camera.width, s.camera.height);
  const HandMarkerSet set = handMarkers(*m, HandMarkers::Set), plate = handMarkers(*m, HandMarkers::Plate);
  const MarkerSpec object = objectMarkerSpec(*m);
  const int hand_site = requireId(*m, mjOBJ_SITE, set.primary().site);
  OffscreenRenderer renderer(*m);
  Rng rng(1606, 0);
  const auto u = [&](double a, double b) { return a + (b - a) * rng.uniform(); };
  Sample out;
  for (int i = 0; i < kPoses; ++i) {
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
    if (cMm.translation().z() < 0.2 || px.x() < 60 || px.y() < 60 || px.x() > K.width - 60 || px.y() > K.height - 60) continue;
    ++out.in_view;
    const cv::Mat& img = renderer.render(*m, w.data(), cam, K.width, K.height, s.camera.render);
    ArucoPerception with_set(K, set, object), with_plate(K, plate, object);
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
