// Marker perception on rendered images against ground truth,
// and the renderer's geometry.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <functional>
#include <map>
#include <unistd.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "marker_rig.hpp"
#include "reemvs/core/rng.hpp"
#include "reemvs/core/source_dir.hpp"
#include "reemvs/core/version.hpp"
#include "reemvs/perception/aruco_perception.hpp"
#include "reemvs/perception/edge_refine.hpp"
#include "reemvs/perception/ideal_perception.hpp"
#include "reemvs/perception/marker_follow.hpp"

using namespace reemvs;
using reemvs::testing::facingPose;
using reemvs::testing::MarkerRig;
using reemvs::testing::RigOptions;

namespace {

// --- thresholds ----------------------------------------------------------------
// Accuracy over 50 poses per marker, distances 0.4-1.2 m, tilts up to 60 deg.
// The perception goal: median translation <= 0.5 % of the distance, median
// rotation <= 1 deg.  Measured (656 x 492): with ArUco's SUBPIX corners alone,
// translation median 0.47 % (hand) / 0.58 % (object), p95 1.7 % / 1.3 %,
// rotation median 0.44 / 0.47 deg, p95 1.7 / 1.7 deg; with the corners refined
// from the sides' edges (edge_refine.hpp), translation median 0.008 % /
// 0.016 %, p95 0.27 % / 0.68 %, rotation median 0.034 / 0.056 deg, p95 0.43 /
// 1.16 deg.  The thresholds are the refined measurement with margin, below
// what SUBPIX alone gives for the medians, so that losing the refinement fails.
constexpr double kMedianTranslationShare = 0.001;
constexpr double kP95TranslationShare = 0.012;
constexpr double kMedianRotationDeg = 0.25;
constexpr double kP95RotationDeg = 2.0;
// The renderer against the camera model: a sphere's image centroid within
// 0.5 px of the projection of its centre.
constexpr double kCentroidTolerancePx = 0.5;
// A texture-mapping mistake (plate turned or mirrored against its site) gives
// an orientation error of tens of degrees; a correct model stays within a few
// degrees (kP95RotationDeg).  10 deg separates the two cases with room on both sides.
constexpr double kMappingMistakeDeg = 10.0;
// Flip test: a marker seen nearly face-on moving slowly; the estimate never
// jumps between frames by more than this.  The true motion is 0.05 deg per
// frame and corner jitter gives up to 0.21 deg (measured; 0.82 deg before the
// edge refinement); an IPPE flip is
// about twice the tilt, here at least 4 deg.
constexpr double kMaxFrameToFrameJumpDeg = 2.0;

double deg(double rad) { return rad * 180.0 / M_PI; }

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const double idx = p * (v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(idx));
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (idx - lo) * (v[hi] - v[lo]);
}

struct PoseError {
  double t = 0, r = 0;  // m, rad
};
PoseError poseError(const Pose& estimate, const Pose& truth) {
  return {(estimate.translation() - truth.translation()).norm(), rotationAngle(truth.linear().transpose() * estimate.linear())};
}

}  // namespace

TEST(Renderer, SphereCentroidMatchesTheCameraModel) {
  unsetenv("DISPLAY");  // off-screen only: no X server may be involved
  MarkerRig rig;
  rig.park("hand");
  rig.park("object");
  rig.park("occluder");
  const CameraIntrinsics& K = rig.intrinsics();
  for (const Vec3& p : {Vec3(0, 0, 0.5), Vec3(0.12, -0.08, 0.6), Vec3(-0.2, 0.15, 0.7), Vec3(0.25, 0.2, 0.8)}) {
    rig.place("ball", makePose(Mat3::Identity(), p));
    cv::Mat gray;
    cv::cvtColor(rig.render(), gray, cv::COLOR_BGR2GRAY);
    const cv::Moments mo = cv::moments(gray, false);  // intensity-weighted
    ASSERT_GT(mo.m00, 0.0) << "sphere not rendered at " << p.transpose();
    const Vec2 centroid(mo.m10 / mo.m00, mo.m01 / mo.m00);
    const Vec2 expected = K.project(p);
    EXPECT_LT((centroid - expected).norm(), kCentroidTolerancePx)
        << "at " << p.transpose() << ": centroid " << centroid.transpose() << ", projection " << expected.transpose();
  }
}

TEST(Renderer, SameStateRendersPixelIdentical) {
  MarkerRig rig;
  rig.place("hand", facingPose(Vec3(0.05, 0.02, 0.6), 0.3, 0.5, 0.2));
  rig.place("object", facingPose(Vec3(-0.1, 0.05, 0.8), 0.5, 1.0, -0.4));
  const cv::Mat a = rig.render().clone();
  rig.place("ball", makePose(Mat3::Identity(), Vec3(0.1, 0.1, 0.5)));  // render something else in between
  rig.render();
  rig.park("ball");
  const cv::Mat b = rig.render().clone();
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
}

TEST(Renderer, RowsAreTopDown) {
  // A sphere above the optical axis (y < 0 in the optical frame) appears in the upper half.
  MarkerRig rig;
  rig.park("hand");
  rig.park("object");
  rig.park("occluder");
  rig.place("ball", makePose(Mat3::Identity(), Vec3(0, -0.1, 0.5)));
  cv::Mat gray;
  cv::cvtColor(rig.render(), gray, cv::COLOR_BGR2GRAY);
  const cv::Moments mo = cv::moments(gray, false);
  ASSERT_GT(mo.m00, 0.0);
  EXPECT_LT(mo.m01 / mo.m00, MarkerRig::kHeight / 2.0);
}

TEST(Aruco, CommittedTexturesAreTheGeneratedOnes) {
  for (int id : {kHandMarkerId, kObjectMarkerId, kHandSetMarkerIds[0], kHandSetMarkerIds[1], kDistractorMarkerIds[0],
                 kDistractorMarkerIds[1], kDistractorMarkerIds[2]}) {
    const cv::Mat file = cv::imread(std::string(kSourceDir) + "/models/markers/" + markerTextureFile(id), cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(file.empty()) << markerTextureFile(id);
    const cv::Mat made = makeMarkerTexture(id);
    ASSERT_EQ(file.size(), made.size());
    EXPECT_EQ(cv::norm(file, made, cv::NORM_INF), 0.0) << "models/markers is stale: run reemvs_make_markers";
  }
}

// Median translation error (share of the distance) and rotation error (deg)
// of one marker over 50 poses of the workspace, and the poses it missed.
struct AccuracySample {
  std::vector<double> t_share, r_deg;
  int missed = 0;
};

AccuracySample accuracyOver50Poses(MarkerRig& rig, ArucoPerception& aruco, const char* body, Rng& rng) {
  rig.park("occluder");
  rig.park("ball");
  rig.park("hand");
  rig.park("object");
  AccuracySample out;
  for (int i = 0; i < 50; ++i) {
    const double z = 0.4 + 0.8 * rng.uniform();
    // Keep the whole plate inside the image: centre within the middle 60 %.
    const double x = (rng.uniform() - 0.5) * 0.6 * MarkerRig::kWidth / rig.intrinsics().fx * z;
    const double y = (rng.uniform() - 0.5) * 0.6 * MarkerRig::kHeight / rig.intrinsics().fy * z;
    const double tilt = (M_PI / 3.0) * rng.uniform();
    const Pose cMm = facingPose(Vec3(x, y, z), tilt, 2 * M_PI * rng.uniform(), 2 * M_PI * rng.uniform());
    rig.place(body, cMm);
    aruco.reset();  // each pose on its own: no memory of the previous one
    const Observations ob = aruco.detect(rig.render(), 0.0);
    const MarkerObservation& o = std::string(body) == "hand" ? ob.hand : ob.object;
    if (!o.detected) {
      ++out.missed;
      continue;
    }
    const PoseError e = poseError(o.cMx.cMx(), rig.truth(body));
    out.t_share.push_back(e.t / z);
    out.r_deg.push_back(deg(e.r));
  }
  return out;
}

// Why ArucoPerception keeps OpenCV's classic candidate search (issue 33
// asked for ArUco3 where the rig's accuracy holds): on the rig's 50 poses
// per marker, OpenCV 4.6's ArUco3 search (useAruco3Detection, SUBPIX as
// ours) finds far fewer markers, whatever its minimum marker length.
// Measured: the classic search finds 99 of the 100; ArUco3 65 at ratio 0
// (no down-scaling) and 30 at 0.02 (the full pipeline, edge refinement
// included, missed 17 + 18 of 50 at 0, 27 + 31 at 0.01, 33 + 37 at 0.02).  If an OpenCV update closes
// the gap, this fails: measure its accuracy and speed then.
TEST(Aruco, Aruco3SearchMissesRigPosesTheClassicSearchFinds) {
  MarkerRig rig;
  const cv::Ptr<cv::aruco::Dictionary> dict = markerDictionary();
  const auto found = [&](bool aruco3, float ratio, int* classic_found) {
    Rng rng(2013, 0);
    int n = 0, c = 0;
    for (const char* body : {"hand", "object"}) {
      rig.park("occluder");
      rig.park("ball");
      rig.park("hand");
      rig.park("object");
      const int id = std::string(body) == "hand" ? rig.handSpec().id : rig.objectSpec().id;
      for (int i = 0; i < 50; ++i) {  // the poses of accuracyOver50Poses
        const double z = 0.4 + 0.8 * rng.uniform();
        const double x = (rng.uniform() - 0.5) * 0.6 * MarkerRig::kWidth / rig.intrinsics().fx * z;
        const double y = (rng.uniform() - 0.5) * 0.6 * MarkerRig::kHeight / rig.intrinsics().fy * z;
        const double tilt = (M_PI / 3.0) * rng.uniform();
        rig.place(body, facingPose(Vec3(x, y, z), tilt, 2 * M_PI * rng.uniform(), 2 * M_PI * rng.uniform()));
        cv::Mat gray;
        cv::cvtColor(rig.render(), gray, cv::COLOR_BGR2GRAY);
        for (const bool a3 : {false, aruco3}) {
          cv::Ptr<cv::aruco::DetectorParameters> p = cv::aruco::DetectorParameters::create();
          p->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
          p->cornerRefinementWinSize = 2;  // ArucoPerception's
          p->useAruco3Detection = a3;
          p->minMarkerLengthRatioOriginalImg = ratio;
          std::vector<std::vector<cv::Point2f>> corners, rejected;
          std::vector<int> ids;
          cv::aruco::detectMarkers(gray, dict, corners, ids, p, rejected);
          const bool hit = std::find(ids.begin(), ids.end(), id) != ids.end();
          (a3 ? n : c) += hit ? 1 : 0;
        }
      }
    }
    *classic_found = c;
    return n;
  };
  for (const float ratio : {0.0f, 0.02f}) {
    int classic = 0;
    const int aruco3 = found(true, ratio, &classic);
    std::printf("ArUco3 (minMarkerLengthRatioOriginalImg %.2f) found %d of 100 rig markers, the classic search %d\n",
                ratio, aruco3, classic);
    EXPECT_GE(classic, 98);
    EXPECT_LT(aruco3, classic - 10) << "ArUco3 now finds (nearly) what the classic search finds: measure it";
  }
}

TEST(Aruco, EdgeRefinementAtLeastHalvesTheMedianPoseError) {
  // What the refinement is for, side by side on the same 50 poses (measured:
  // 0.47 -> 0.008 % and 0.44 -> 0.034 deg on the hand marker).
  MarkerRig rig;
  ArucoPerception refined(rig.intrinsics(), rig.handSpec(), rig.objectSpec());
  ArucoPerception plain(rig.intrinsics(), rig.handSpec(), rig.objectSpec());
  plain.setEdgeRefinement(false);
  Rng rng_a(2013, 0), rng_b(2013, 0);  // the same poses for both
  for (const char* body : {"hand", "object"}) {
    const AccuracySample a = accuracyOver50Poses(rig, refined, body, rng_a);
    const AccuracySample b = accuracyOver50Poses(rig, plain, body, rng_b);
    EXPECT_LT(percentile(a.t_share, 0.5), 0.5 * percentile(b.t_share, 0.5)) << body;
    EXPECT_LT(percentile(a.r_deg, 0.5), 0.5 * percentile(b.r_deg, 0.5)) << body;
    EXPECT_LE(a.missed, b.missed + 1) << body;  // and it loses (almost) nothing
  }
}

// 50 poses per marker over the workspace of the scenarios.
TEST(Aruco, PoseAccuracyOverTheWorkspace) {
  MarkerRig rig;
  ArucoPerception aruco(rig.intrinsics(), rig.handSpec(), rig.objectSpec());
  Rng rng(2013, 0);  // one stream: the object's poses follow the hand's
  for (const char* body : {"hand", "object"}) {
    const AccuracySample sample = accuracyOver50Poses(rig, aruco, body, rng);
    const std::vector<double>& t_share = sample.t_share;
    const std::vector<double>& r_deg = sample.r_deg;
    const int missed = sample.missed;
    ASSERT_GE(t_share.size(), 48u) << body << ": " << missed << " of 50 poses not detected";
    const double mt = percentile(t_share, 0.5), pt = percentile(t_share, 0.95);
    const double mr = percentile(r_deg, 0.5), pr = percentile(r_deg, 0.95);
    std::printf("%s marker, %zu poses: translation median %.3f %% p95 %.3f %% of distance; rotation median %.3f deg p95 %.3f deg\n",
                body, t_share.size(), 100 * mt, 100 * pt, mr, pr);
    EXPECT_LE(mt, kMedianTranslationShare) << body;
    EXPECT_LE(pt, kP95TranslationShare) << body;
    EXPECT_LE(mr, kMedianRotationDeg) << body;
    EXPECT_LE(pr, kP95RotationDeg) << body;
  }
}

// Orientation error of the hand marker seen at a few poses, for a rig whose
// plate may be mounted wrongly against its site.
double worstOrientationError(const RigOptions& opt, bool* all_detected) {
  MarkerRig rig(opt);
  rig.park("object");
  rig.park("occluder");
  rig.park("ball");
  ArucoPerception aruco(rig.intrinsics(), rig.handSpec(), rig.objectSpec());
  double worst = 0;
  *all_detected = true;
  for (const Pose& cMm : {facingPose(Vec3(0, 0, 0.6), 0.3, 0.0, 0.0), facingPose(Vec3(0.05, -0.03, 0.7), 0.5, 1.2, 0.7)}) {
    rig.place("hand", cMm);
    aruco.reset();
    const Observations ob = aruco.detect(rig.render(), 0.0);
    if (!ob.hand.detected) {
      *all_detected = false;
      continue;
    }
    worst = std::max(worst, deg(poseError(ob.hand.cMx.cMx(), rig.truth("hand")).r));
  }
  return worst;
}

TEST(Aruco, CorrectTextureMappingPassesTheOrientationCheck) {
  bool detected = false;
  EXPECT_LT(worstOrientationError({}, &detected), kMappingMistakeDeg);
  EXPECT_TRUE(detected);
}

TEST(Aruco, PlateTurnedAgainstItsSiteFailsTheOrientationCheck) {
  RigOptions opt;
  opt.hand_plate_euler = "0 0 1.5707963";  // texture turned 90 deg about the normal
  bool detected = false;
  EXPECT_GT(worstOrientationError(opt, &detected), kMappingMistakeDeg);
  EXPECT_TRUE(detected);
}

TEST(Aruco, MirroredTextureIsNotTakenForTheMarker) {
  // A texture mirrored left-right (a flipped image file, or a plate seen from
  // its back face): the id does not decode as 582, or the pose is far off.
  const auto dir = std::filesystem::temp_directory_path() / ("reemvs_mirror_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  for (int id : {kHandMarkerId, kObjectMarkerId}) {
    cv::Mat tex = makeMarkerTexture(id);
    if (id == kHandMarkerId) cv::flip(tex, tex, 1);
    cv::imwrite((dir / markerTextureFile(id)).string(), tex);
  }
  RigOptions opt;
  opt.texture_dir = dir.string();
  bool detected = false;
  const double worst = worstOrientationError(opt, &detected);
  std::filesystem::remove_all(dir);
  EXPECT_TRUE(!detected || worst > kMappingMistakeDeg) << "worst orientation error " << worst << " deg";
}

TEST(Aruco, OccludedOrOutOfViewMarkerIsMissing) {
  MarkerRig rig;
  rig.park("ball");
  ArucoPerception aruco(rig.intrinsics(), rig.handSpec(), rig.objectSpec());
  // Half hidden behind a bar just in front of it.
  rig.place("hand", facingPose(Vec3(0, 0, 0.7), 0.2, 0.0, 0.0));
  rig.place("object", facingPose(Vec3(0.15, 0.0, 0.8), 0.2, 0.0, 0.0));
  rig.place("occluder", makePose(Mat3::Identity(), Vec3(0.0, 0.0, 0.6)));
  Observations ob = aruco.detect(rig.render(), 1.0);
  EXPECT_FALSE(ob.hand.detected);
  EXPECT_EQ(ob.hand.status, MarkerStatus::Lost);
  EXPECT_TRUE(ob.object.detected);  // the other marker is still reported
  EXPECT_EQ(ob.object.status, MarkerStatus::Fresh);
  EXPECT_EQ(ob.object.stamp, 1.0);
  // Half outside the image.
  rig.park("occluder");
  const double x_edge = (MarkerRig::kWidth / 2.0) / rig.intrinsics().fx * 0.7;
  rig.place("hand", facingPose(Vec3(x_edge, 0, 0.7), 0.0, 0.0, 0.0));
  ob = aruco.detect(rig.render(), 2.0);
  EXPECT_FALSE(ob.hand.detected);
  EXPECT_EQ(ob.hand.status, MarkerStatus::Lost);
  // Entirely out of view: nothing, no exception.
  rig.park("hand");
  rig.park("object");
  ob = aruco.detect(rig.render(), 3.0);
  EXPECT_FALSE(ob.hand.detected);
  EXPECT_FALSE(ob.object.detected);
}

// With the hand marker set (the harder world's perception) the lid is held to
// the set's corner fit (ArucoPerception::kMaxSetReprojectionPx): a lid with
// one corner under an occluder's tip is still found by ArUco with that corner
// displaced, and its pose is then centimetres off (hard.yaml --seed 43 draw
// 18: the chest over the lid's corner, 1.5-1.6 px, a run converged on
// detections 23 mm from the goal in truth).  The occluder, turned 45 deg so
// that its tip covers a corner, swept over the lid's corners: where the plate
// alone reports the lid with corners that fit the square worse than the gate,
// the set refuses it; seen whole, both report it.
TEST(Aruco, WithTheSetALidWhoseCornersFitBadlyIsRefused) {
  MarkerRig rig;
  rig.park("ball");
  rig.park("hand");
  // A set: the rig's plate and a member of an id the scene does not show.
  MarkerSpec absent = rig.handSpec();
  absent.id = kHandSetMarkerIds[0];
  const HandMarkerSet set(std::vector<HandMarker>{{rig.handSpec(), Pose::Identity()}, {absent, Pose::Identity()}});
  ArucoPerception plate(rig.intrinsics(), rig.handSpec(), rig.objectSpec());
  ArucoPerception with_set(rig.intrinsics(), set, rig.objectSpec());
  const Vec3 lid(0.0, 0.0, 0.8);
  rig.place("object", facingPose(lid, 0.2, 0.1, 0.0));
  const Observations whole = plate.detect(rig.render(), 0.0);
  ASSERT_TRUE(whole.object.detected);
  ASSERT_LT(whole.object.reprojection_error, ArucoPerception::kMaxSetReprojectionPx);
  EXPECT_TRUE(with_set.detect(rig.render(), 0.0).object.detected);
  const Mat3 tip = Eigen::AngleAxisd(M_PI / 4, Vec3::UnitZ()).toRotationMatrix();
  const double h = rig.objectSpec().side / 2 * 0.6 / 0.8;  // the lid's half side at the occluder's depth
  int displaced = 0;
  for (double dx = -0.012; dx <= 0.012; dx += 0.003)
    for (double dy = -0.012; dy <= 0.012; dy += 0.003)
      for (const Vec2 corner : {Vec2(h, h), Vec2(-h, h), Vec2(h, -h), Vec2(-h, -h)}) {
        // The box's half diagonal (0.03, 0.1 half sides turned 45 deg) beyond the corner, along its diagonal.
        const Vec2 out = corner.normalized() * (0.03 * std::sqrt(2.0)) + Vec2(dx, dy);
        rig.place("occluder", makePose(tip, Vec3(corner.x() + out.x(), corner.y() + out.y(), 0.6)));
        const cv::Mat img = rig.render();
        const MarkerObservation alone = plate.detect(img, 0.0).object;
        if (!alone.detected || alone.reprojection_error <= ArucoPerception::kMaxSetReprojectionPx) continue;
        ++displaced;
        EXPECT_FALSE(with_set.detect(img, 0.0).object.detected) << "reprojection " << alone.reprojection_error << " px";
      }
  // The sweep must have made such a lid for the test to say anything.
  EXPECT_GT(displaced, 0);
}

// The planar-pose ambiguity: 200 frames of a marker nearly face-on (tilt 2-7
// deg), slowly turning, at 1 m where the ambiguity is worst for an 8 cm marker.
TEST(Aruco, NoPoseFlipOverASlowSequence) {
  MarkerRig rig;
  rig.park("object");
  rig.park("occluder");
  rig.park("ball");
  ArucoPerception aruco(rig.intrinsics(), rig.handSpec(), rig.objectSpec());
  Pose previous;
  bool have_previous = false;
  double worst_jump = 0, worst_error = 0;
  int detected = 0;
  for (int k = 0; k < 200; ++k) {
    const double s = k / 199.0;
    const Pose cMm = facingPose(Vec3(0.02, -0.01, 1.0), (2.0 + 5.0 * s) * M_PI / 180.0, 2 * M_PI * s * 0.5, 0.1);
    rig.place("hand", cMm);
    const Observations ob = aruco.detect(rig.render(), k * 0.04);
    if (!ob.hand.detected) continue;
    ++detected;
    worst_error = std::max(worst_error, deg(poseError(ob.hand.cMx.cMx(), rig.truth("hand")).r));
    if (have_previous) worst_jump = std::max(worst_jump, deg(rotationAngle(previous.linear().transpose() * ob.hand.cMx.rotation())));
    previous = ob.hand.cMx.cMx();
    have_previous = true;
  }
  std::printf("flip test: %d of 200 detected, worst frame-to-frame change %.3f deg, worst error %.3f deg\n", detected,
              worst_jump, worst_error);
  EXPECT_EQ(detected, 200);
  EXPECT_LT(worst_jump, kMaxFrameToFrameJumpDeg);
}

TEST(IdealPerception, NoiseFollowsTheSeedAndZeroNoiseIsExact) {
  MarkerRig rig;
  const Pose cMm = facingPose(Vec3(0.05, 0.0, 0.6), 0.3, 0.2, 0.1);
  const Pose cMo = facingPose(Vec3(-0.1, 0.05, 0.8), 0.4, 1.0, 0.3);
  IdealPerceptionParams exact;
  IdealPerception a(rig.intrinsics(), rig.handSpec(), rig.objectSpec(), exact, 5);
  const Observations oa = a.observe(cMm, cMo, 0.0);
  ASSERT_TRUE(oa.hand.detected);
  EXPECT_LT(poseError(oa.hand.cMx.cMx(), cMm).t, 1e-12);
  EXPECT_EQ(oa.hand.source, PerceptionMode::Ideal);
  IdealPerceptionParams noisy;
  noisy.translation_noise_std = 0.002;
  noisy.rotation_noise_std = 0.01;
  IdealPerception b(rig.intrinsics(), rig.handSpec(), rig.objectSpec(), noisy, 5);
  IdealPerception c(rig.intrinsics(), rig.handSpec(), rig.objectSpec(), noisy, 5);
  IdealPerception d(rig.intrinsics(), rig.handSpec(), rig.objectSpec(), noisy, 6);
  const Observations ob = b.observe(cMm, cMo, 0.0), oc = c.observe(cMm, cMo, 0.0), od = d.observe(cMm, cMo, 0.0);
  EXPECT_TRUE(ob.hand.cMx.cMx().isApprox(oc.hand.cMx.cMx(), 0.0));
  EXPECT_FALSE(ob.hand.cMx.cMx().isApprox(od.hand.cMx.cMx(), 1e-9));
  EXPECT_GT(poseError(ob.hand.cMx.cMx(), cMm).t, 0.0);
}

// A missed band hides its marker at the incidences it covers, and no other marker.
TEST(IdealPerception, AMissedBandHidesItsMarkerInItsBandOnly) {
  MarkerRig rig;
  IdealPerceptionParams p;
  p.missed_bands = {{kHandMarkerId, 56.0, 61.0}};
  IdealPerception ideal(rig.intrinsics(), rig.handSpec(), rig.objectSpec(), p, 5);
  for (double tilt_deg : {40.0, 55.5, 56.0, 58.0, 60.9, 61.0, 65.0}) {
    const Pose at = facingPose(Vec3(0.0, 0.0, 0.5), tilt_deg * M_PI / 180, 0.3, 0.0);
    const bool in_band = incidenceDeg(at) >= 56.0 && incidenceDeg(at) < 61.0;
    const Observations ob = ideal.observe(at, at, 0.0);
    EXPECT_EQ(ob.hand.detected, !in_band) << tilt_deg << " deg";
    EXPECT_TRUE(ob.object.detected) << tilt_deg << " deg";  // the object marker has no band
  }
}

// ArUco follows a marker it found in the previous image through the views
// where its search misses it (marker_follow.hpp): ideal perception keeps a
// followed marker through its missed bands, and applies every other rule.
TEST(IdealPerception, AFollowedMarkerIsKeptThroughItsMissedBandOnly) {
  MarkerRig rig;
  IdealPerceptionParams p;
  p.missed_bands = {{kHandMarkerId, 56.0, 61.0}};
  p.max_incidence_deg = 70.0;
  IdealPerception ideal(rig.intrinsics(), rig.handSpec(), rig.objectSpec(), p, 5);
  for (double tilt_deg : {40.0, 58.0, 60.9, 65.0, 75.0}) {
    const Pose at = facingPose(Vec3(0.0, 0.0, 0.5), tilt_deg * M_PI / 180, 0.3, 0.0);
    const bool in_band = incidenceDeg(at) >= 56.0 && incidenceDeg(at) < 61.0;
    const bool beyond = incidenceDeg(at) > p.max_incidence_deg;
    EXPECT_EQ(ideal.observe(at, at, 0.0).hand.detected, !in_band && !beyond) << tilt_deg << " deg, found anew";
    EXPECT_EQ(ideal.observe(at, at, 0.0, {}, true).hand.detected, !beyond) << tilt_deg << " deg, followed";
  }
  // Occlusion still hides a followed marker.
  const Pose at = facingPose(Vec3(0.0, 0.0, 0.5), 58.0 * M_PI / 180, 0.3, 0.0);
  Occlusion hidden;
  hidden.hand = {true};
  EXPECT_FALSE(ideal.observe(at, at, 0.0, hidden, true).hand.detected);
}

// The view's angle along each marker axis: a tilt about the marker's x axis
// slants the view within its y-z plane only, a tilt about y within x-z, a
// diagonal tilt both alike, each by less than the incidence.
TEST(ViewAngle, MeasuresTheSlantAlongEachAxis) {
  constexpr double kDeg = M_PI / 180, kTolDeg = 1e-9;
  const Pose about_x = facingPose(Vec3(0.0, 0.0, 0.5), 30 * kDeg, 0.0, 0.0);
  EXPECT_NEAR(viewAngleDeg(about_x, ViewAngle::Incidence), 30.0, kTolDeg);
  EXPECT_NEAR(viewAngleDeg(about_x, ViewAngle::AlongY), 30.0, kTolDeg);
  EXPECT_NEAR(viewAngleDeg(about_x, ViewAngle::AlongX), 0.0, kTolDeg);
  const Pose about_y = facingPose(Vec3(0.0, 0.0, 0.5), 30 * kDeg, M_PI / 2, 0.0);
  EXPECT_NEAR(viewAngleDeg(about_y, ViewAngle::AlongX), 30.0, kTolDeg);
  EXPECT_NEAR(viewAngleDeg(about_y, ViewAngle::AlongY), 0.0, kTolDeg);
  const Pose diagonal = facingPose(Vec3(0.0, 0.0, 0.5), 40 * kDeg, M_PI / 4, 0.0);
  const double along = std::atan(std::tan(40 * kDeg) / std::sqrt(2.0)) / kDeg;
  EXPECT_NEAR(viewAngleDeg(diagonal, ViewAngle::Incidence), 40.0, kTolDeg);
  EXPECT_NEAR(viewAngleDeg(diagonal, ViewAngle::AlongX), along, kTolDeg);
  EXPECT_NEAR(viewAngleDeg(diagonal, ViewAngle::AlongY), along, kTolDeg);
  // A band along y hides the tilt about x, not the same tilt about y.
  MarkerRig rig;
  IdealPerceptionParams p;
  p.missed_bands = {{kHandMarkerId, 25.0, 35.0, ViewAngle::AlongY}};
  EXPECT_FALSE(idealRulesPass(rig.intrinsics(), p, kHandMarkerId, rig.handSpec().side, about_x));
  EXPECT_TRUE(idealRulesPass(rig.intrinsics(), p, kHandMarkerId, rig.handSpec().side, about_y));
}

// The search region is an optimisation only: on a moving sequence it is used,
// and it finds what a whole-image search finds.
TEST(Aruco, RegionOfInterestFindsWhatTheWholeImageFinds) {
  MarkerRig rig;
  ArucoPerception with_roi(rig.intrinsics(), rig.handSpec(), rig.objectSpec());
  ArucoPerception whole(rig.intrinsics(), rig.handSpec(), rig.objectSpec());
  with_roi.setFollowing(false);  // the search itself in the region (following: Follow.*)
  whole.setRegionOfInterest(false);
  double worst = 0;
  for (int k = 0; k < 30; ++k) {
    const double s = k / 29.0;
    rig.place("hand", facingPose(Vec3(-0.1 + 0.2 * s, -0.08, 0.6), 0.3 + 0.2 * s, 0.4, 0.1 * s));
    rig.place("object", facingPose(Vec3(0.12 - 0.1 * s, 0.12, 0.8), 0.5, 1.0 + s, -0.3));
    const cv::Mat& img = rig.render();
    const Observations a = with_roi.detect(img, k * 0.04), b = whole.detect(img, k * 0.04);
    ASSERT_EQ(a.hand.detected, b.hand.detected) << k;
    ASSERT_EQ(a.object.detected, b.object.detected) << k;
    ASSERT_TRUE(a.hand.detected && a.object.detected) << "image " << k << ": hand " << a.hand.detected << " object " << a.object.detected;
    for (size_t i = 0; i < 4; ++i) {
      worst = std::max<double>(worst, cv::norm(toCv(a.hand.corners[i]) - toCv(b.hand.corners[i])));
      worst = std::max<double>(worst, cv::norm(toCv(a.object.corners[i]) - toCv(b.object.corners[i])));
    }
  }
  EXPECT_GE(with_roi.regionOfInterestHits(), 25);  // every image after the first (a few may fall back)
  EXPECT_EQ(whole.regionOfInterestHits(), 0);
  // Corner refinement sees the same pixels: the corners agree to rounding.
  EXPECT_LT(worst, 1e-3) << "worst corner difference " << worst << " px";
}

// --- corners from edges ------------------------------------------------------
namespace {
// A dark convex quad on white, rasterised as OpenGL does without
// anti-aliasing: a pixel is dark when its centre (integer coordinates here) is
// inside.
cv::Mat aliasedQuad(const std::array<cv::Point2d, 4>& q, cv::Size size) {
  cv::Mat img(size, CV_8UC1, cv::Scalar(255));
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      int left = 0;
      for (size_t i = 0; i < 4; ++i) {
        const cv::Point2d a = q[i], b = q[(i + 1) % 4];
        left += (b.x - a.x) * (y - a.y) - (b.y - a.y) * (x - a.x) > 0 ? 1 : 0;
      }
      if (left == 0 || left == 4) img.at<unsigned char>(y, x) = 20;
    }
  return img;
}
double percentileOf(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(q * static_cast<double>(v.size() - 1))];
}
// Estimates handed in up to kPerturbPx off in x and y (SUBPIX left 0.1-0.35 px
// on the rig); refined corners, measured over 80: median 0.087 px, p90 0.18 px
// (from 0.41 and 0.57).  An aliased side that is exactly horizontal, vertical
// or at 45 deg carries no more than its staircase, up to half a pixel: the
// worst corners sit on such sides, so the test bounds the median and p90.
constexpr double kPerturbPx = 0.5;
constexpr double kRefinedMedianPx = 0.15;
constexpr double kRefinedP90Px = 0.3;
}  // namespace

TEST(EdgeRefine, CornersOfAnAliasedQuadComeBackFromOffEstimates) {
  Rng rng(7, 0);
  std::vector<double> before, after;
  for (int trial = 0; trial < 20; ++trial) {
    // A perspective-looking quad, 40-120 px across, at a random place and turn.
    const cv::Point2d c(160 + 40 * rng.uniform(), 120 + 30 * rng.uniform());
    const double r = 20 + 40 * rng.uniform(), a = 2 * M_PI * rng.uniform();
    std::array<cv::Point2d, 4> truth;
    for (size_t i = 0; i < 4; ++i) {
      const double ang = a + static_cast<double>(i) * M_PI / 2 + 0.15 * (rng.uniform() - 0.5);
      const double rad = r * (1 + 0.2 * (rng.uniform() - 0.5));
      truth[i] = c + rad * cv::Point2d(std::cos(ang), std::sin(ang));
    }
    const cv::Mat img = aliasedQuad(truth, {320, 240});
    std::array<cv::Point2f, 4> q;
    for (size_t i = 0; i < 4; ++i) {
      const cv::Point2d off(kPerturbPx * (2 * rng.uniform() - 1), kPerturbPx * (2 * rng.uniform() - 1));
      q[i] = cv::Point2f(truth[i] + off);
      before.push_back(cv::norm(cv::Point2d(q[i]) - truth[i]));
    }
    ASSERT_TRUE(refineQuadByEdges(img, q)) << "trial " << trial;
    for (size_t i = 0; i < 4; ++i) after.push_back(cv::norm(cv::Point2d(q[i]) - truth[i]));
  }
  const double med = percentileOf(after, 0.5), p90 = percentileOf(after, 0.9);
  std::printf("edge refinement, 80 corners: median %.3f px, p90 %.3f px (estimates: median %.3f, p90 %.3f)\n", med,
              p90, percentileOf(before, 0.5), percentileOf(before, 0.9));
  EXPECT_LT(med, kRefinedMedianPx);
  EXPECT_LT(p90, kRefinedP90Px);
}

TEST(EdgeRefine, AShiftOfTheImageShiftsTheCornersAndNothingElse) {
  const std::array<cv::Point2d, 4> quad = {cv::Point2d(100.3, 80.7), {160.9, 84.2}, {157.1, 141.6}, {97.8, 138.4}};
  const cv::Mat img = aliasedQuad(quad, {320, 240});
  std::array<cv::Point2f, 4> a, b;
  for (int i = 0; i < 4; ++i) a[static_cast<size_t>(i)] = cv::Point2f(quad[static_cast<size_t>(i)]);
  ASSERT_TRUE(refineQuadByEdges(img, a));
  const cv::Rect roi(37, 21, 200, 180);  // the detector's search region is such a crop
  for (int i = 0; i < 4; ++i) b[static_cast<size_t>(i)] = cv::Point2f(quad[static_cast<size_t>(i)]) - cv::Point2f(37, 21);
  ASSERT_TRUE(refineQuadByEdges(img(roi).clone(), b));
  for (int i = 0; i < 4; ++i)
    EXPECT_LT(cv::norm(a[static_cast<size_t>(i)] - (b[static_cast<size_t>(i)] + cv::Point2f(37, 21))), 1e-3) << i;
}

TEST(EdgeRefine, TooSmallOrFeaturelessQuadsAreLeftAlone) {
  const std::array<cv::Point2d, 4> tiny = {cv::Point2d(50, 50), {56, 50}, {56, 56}, {50, 56}};
  std::array<cv::Point2f, 4> q;
  for (int i = 0; i < 4; ++i) q[static_cast<size_t>(i)] = cv::Point2f(tiny[static_cast<size_t>(i)]);
  const auto before = q;
  EXPECT_FALSE(refineQuadByEdges(aliasedQuad(tiny, {120, 120}), q));  // sides under 8 px
  EXPECT_EQ(q, before);
  const cv::Mat blank(120, 120, CV_8UC1, cv::Scalar(128));
  std::array<cv::Point2f, 4> big = {cv::Point2f(20, 20), {90, 20}, {90, 90}, {20, 90}};
  const auto big_before = big;
  EXPECT_FALSE(refineQuadByEdges(blank, big));  // no edge anywhere
  EXPECT_EQ(big, big_before);
}

// --- following a marker from the previous image (marker_follow.hpp) ---------
namespace {
// The rule for a cheaper detector: its median and p95 pose errors per
// marker within 10 % of the search's, on the same images.
constexpr double kFollowAccuracyShare = 1.10;
// Following must take over on a smoothly moving sequence: measured 97 % of
// the images after each segment's first (the rest searched); a share below
// this would leave the cost of the search.
constexpr double kMinFollowedShare = 0.85;

// 40 segments of 5 images: both markers at a random pose of the rig's
// workspace, then moving as they do in the loop at 25 Hz (up to about 4 px
// and 1 deg per image).  `see` is called with each image and its index in
// the segment.
void movingSegments(MarkerRig& rig, const std::function<void(const cv::Mat&, int)>& see) {
  Rng rng(33, 0);
  rig.park("occluder");
  rig.park("ball");
  const auto u = [&](double a, double b) { return a + (b - a) * rng.uniform(); };
  for (int seg = 0; seg < 40; ++seg) {
    struct Path {
      Vec3 p, v;
      double tilt, axis, roll, dtilt, droll;
    };
    Path path[2];
    for (Path& q : path) {
      const double z = u(0.4, 1.1);
      q.p = Vec3(u(-0.25, 0.25) * MarkerRig::kWidth / rig.intrinsics().fx * z,
                 u(-0.25, 0.25) * MarkerRig::kHeight / rig.intrinsics().fy * z, z);
      q.v = Vec3(u(-1, 1), u(-1, 1), u(-1, 1)) * (0.004 * z);  // about 3 px per image at f ~ 600 px
      q.tilt = u(0, M_PI / 3.3), q.axis = u(0, 2 * M_PI), q.roll = u(0, 2 * M_PI);
      q.dtilt = u(-0.015, 0.015), q.droll = u(-0.015, 0.015);
    }
    for (int k = 0; k < 5; ++k) {
      for (int b = 0; b < 2; ++b) {
        const Path& q = path[b];
        rig.place(b == 0 ? "hand" : "object", facingPose(q.p + k * q.v, q.tilt + k * q.dtilt, q.axis, q.roll + k * q.droll));
      }
      see(rig.render(), k);
    }
  }
}
}  // namespace

TEST(Follow, AsAccurateAsTheSearchOnMovingMarkers) {
  MarkerRig rig;
  ArucoPerception follow(rig.intrinsics(), rig.handSpec(), rig.objectSpec());
  ArucoPerception search(rig.intrinsics(), rig.handSpec(), rig.objectSpec());
  search.setFollowing(false);
  std::map<std::string, std::vector<double>> t[2], r[2];
  int followable = 0, detected[2] = {0, 0};
  bool both_before = false;  // the search found both markers in the image before
  movingSegments(rig, [&](const cv::Mat& img, int k) {
    if (k == 0) follow.reset(), search.reset();
    followable += k > 0 && both_before ? 1 : 0;
    ArucoPerception* det[2] = {&follow, &search};
    for (int d = 0; d < 2; ++d) {
      const Observations ob = det[d]->detect(img, 0.04 * k);
      if (d == 1) both_before = ob.hand.detected && ob.object.detected;
      for (const char* body : {"hand", "object"}) {
        const MarkerObservation& o = std::string(body) == "hand" ? ob.hand : ob.object;
        if (!o.detected) continue;
        ++detected[d];
        const Pose truth = rig.truth(body);
        const PoseError e = poseError(o.cMx.cMx(), truth);
        t[d][body].push_back(e.t / truth.translation().z());
        r[d][body].push_back(deg(e.r));
      }
    }
  });
  const double share = static_cast<double>(follow.followedImages()) / followable;
  std::printf("followed %d of the %d images after one with both markers (%.1f %%); detections %d followed / %d searched\n",
              follow.followedImages(), followable, 100 * share, detected[0], detected[1]);
  EXPECT_GE(share, kMinFollowedShare);
  EXPECT_EQ(search.followedImages(), 0);
  EXPECT_GE(detected[0], detected[1]);  // following never loses a marker the search finds
  for (const char* body : {"hand", "object"}) {
    const double mt[2] = {percentile(t[0][body], 0.5), percentile(t[1][body], 0.5)};
    const double pt[2] = {percentile(t[0][body], 0.95), percentile(t[1][body], 0.95)};
    const double mr[2] = {percentile(r[0][body], 0.5), percentile(r[1][body], 0.5)};
    const double pr[2] = {percentile(r[0][body], 0.95), percentile(r[1][body], 0.95)};
    std::printf("%s: translation median %.4f / %.4f %%, p95 %.4f / %.4f %%; rotation median %.4f / %.4f deg, p95 %.4f / %.4f deg "
                "(followed / searched)\n",
                body, 100 * mt[0], 100 * mt[1], 100 * pt[0], 100 * pt[1], mr[0], mr[1], pr[0], pr[1]);
    EXPECT_LE(mt[0], kFollowAccuracyShare * mt[1]) << body;
    EXPECT_LE(pt[0], kFollowAccuracyShare * pt[1]) << body;
    EXPECT_LE(mr[0], kFollowAccuracyShare * mr[1]) << body;
    EXPECT_LE(pr[0], kFollowAccuracyShare * pr[1]) << body;
  }
}

namespace {
// The rig's hand marker seen whole, its corners as the search finds them, the grey image.
struct Seen {
  cv::Mat gray;
  std::array<cv::Point2f, 4> corners;
};
Seen seenWhole(MarkerRig& rig, const Pose& cMm) {
  rig.park("occluder");
  rig.park("ball");
  rig.park("object");
  rig.place("hand", cMm);
  ArucoPerception aruco(rig.intrinsics(), rig.handSpec(), rig.objectSpec());
  const Observations ob = aruco.detect(rig.render(), 0.0);
  EXPECT_TRUE(ob.hand.detected);
  Seen s;
  cv::cvtColor(rig.render(), s.gray, cv::COLOR_BGR2GRAY);
  for (size_t i = 0; i < 4; ++i) s.corners[i] = toCv(ob.hand.corners[i]);
  return s;
}
double worstCornerGap(const std::array<cv::Point2f, 4>& a, const std::array<cv::Point2f, 4>& b) {
  double w = 0;
  for (size_t i = 0; i < 4; ++i) w = std::max<double>(w, cv::norm(a[i] - b[i]));
  return w;
}
}  // namespace

TEST(Follow, FindsTheCornersAgainOrNothingWhereverItStarts) {
  // From estimates shifted by up to 2 modules (beyond the reach, 0.8 module):
  // the follower returns the search's corners, or nothing; never others.
  MarkerRig rig;
  const Seen s = seenWhole(rig, facingPose(Vec3(0.02, -0.01, 0.6), 0.4, 0.7, 0.3));
  const cv::Mat bits = markerBits(rig.handSpec().id);
  const double module_px = cv::norm(s.corners[1] - s.corners[0]) / 7.0;
  int found = 0, refused = 0;
  for (int k = 0; k < 24; ++k) {
    const double shift = module_px * 2.0 * (k % 8) / 7.0, angle = 2 * M_PI * k / 24.0;
    std::array<cv::Point2f, 4> start = s.corners;
    for (auto& c : start) c += cv::Point2f(static_cast<float>(shift * std::cos(angle)), static_cast<float>(shift * std::sin(angle)));
    const auto q = followMarker(s.gray, start, bits);
    if (!q) {
      ++refused;
      EXPECT_GT(shift, 0.3 * module_px) << "refused from " << shift << " px";
      continue;
    }
    ++found;
    EXPECT_LT(worstCornerGap(*q, s.corners), 0.05) << "from " << shift << " px";
  }
  std::printf("found again from %d starts, refused %d (module %.1f px)\n", found, refused, module_px);
  EXPECT_GT(refused, 0);  // the test reached beyond the reach
}

// Each marker is followed on its own: when one is not (hidden), the region is
// searched for it, and the other keeps the corners the follower found (a
// search never replaces a marker followed).
TEST(Follow, AMarkerFollowedIsKeptWhileTheOtherIsSearchedFor) {
  // px: the same corners computed on a sub-image (a few float ulps at 300 px, 3e-5 each).
  constexpr double kSameCornersPx = 1e-4;
  MarkerRig rig;
  ArucoPerception det(rig.intrinsics(), rig.handSpec(), rig.objectSpec());
  rig.place("hand", facingPose(Vec3(-0.08, 0.0, 0.6), 0.3, 0.4, 0.2));
  rig.place("object", facingPose(Vec3(0.1, 0.02, 0.65), 0.2, 1.2, -0.3));
  rig.park("occluder");
  Observations ob[2];
  for (int k = 0; k < 2; ++k) {  // both found twice: the next image is followed
    ob[k] = det.detect(rig.render(), 0.04 * k);
    ASSERT_TRUE(ob[k].hand.detected && ob[k].object.detected);
  }
  const int followed_before = det.followedImages();
  // The occluder in front of the can's marker, the hand where it was.
  rig.place("occluder", makePose(Mat3::Identity(), Vec3(0.1, 0.02, 0.45)));
  const cv::Mat& img = rig.render();
  const Observations hidden = det.detect(img, 0.08);
  ASSERT_FALSE(hidden.object.detected) << "the occluder must hide the can's marker";
  ASSERT_TRUE(hidden.hand.detected);
  EXPECT_EQ(det.followedImages(), followed_before);  // not every marker was followed: searched
  cv::Mat gray;
  cv::cvtColor(img, gray, cv::COLOR_BGR2GRAY);
  // Where the follower looks: the last corners, moved as they moved between the two images before.
  std::array<cv::Point2f, 4> predicted;
  for (size_t i = 0; i < 4; ++i) predicted[i] = 2 * toCv(ob[1].hand.corners[i]) - toCv(ob[0].hand.corners[i]);
  const auto followed = followMarker(gray, predicted, markerBits(rig.handSpec().id));
  ASSERT_TRUE(followed);
  std::array<cv::Point2f, 4> out;
  for (size_t i = 0; i < 4; ++i) out[i] = toCv(hidden.hand.corners[i]);
  // The follower's corners (to float rounding: it ran on the search region's
  // sub-image), not the search's, which differ from them by more.
  ArucoPerception searching(rig.intrinsics(), rig.handSpec(), rig.objectSpec());
  searching.setFollowing(false);
  const Observations searched = searching.detect(img, 0.08);
  ASSERT_TRUE(searched.hand.detected);
  std::array<cv::Point2f, 4> by_search;
  for (size_t i = 0; i < 4; ++i) by_search[i] = toCv(searched.hand.corners[i]);
  EXPECT_LT(worstCornerGap(out, *followed), kSameCornersPx);
  EXPECT_GT(worstCornerGap(by_search, *followed), 5 * kSameCornersPx);  // the test tells the two apart
}

TEST(Follow, AMarkerPartlyHiddenOrOfAnotherIdIsNotFollowed) {
  MarkerRig rig;
  const Pose cMm = facingPose(Vec3(0.0, 0.0, 0.6), 0.2, 0.0, 0.0);
  const Seen s = seenWhole(rig, cMm);
  const cv::Mat bits = markerBits(rig.handSpec().id);
  ASSERT_TRUE(followMarker(s.gray, s.corners, bits));
  EXPECT_TRUE(readsBackAs(s.gray, s.corners, bits));
  // Another id's code, and the code turned a quarter (the corners one step round).
  EXPECT_FALSE(followMarker(s.gray, s.corners, markerBits(rig.objectSpec().id)));
  const std::array<cv::Point2f, 4> turned = {s.corners[1], s.corners[2], s.corners[3], s.corners[0]};
  EXPECT_FALSE(followMarker(s.gray, turned, bits));
  // The occluder's edge over a part of the marker, at several depths of overlap.
  for (const double x : {0.05, 0.04, 0.035}) {
    rig.place("occluder", makePose(Mat3::Identity(), Vec3(x, 0.0, 0.5)));
    cv::Mat gray;
    cv::cvtColor(rig.render(), gray, cv::COLOR_BGR2GRAY);
    EXPECT_FALSE(followMarker(gray, s.corners, bits)) << "occluder at x = " << x;
  }
}
