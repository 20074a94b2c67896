// Lens distortion (perception/lens.hpp): the remap puts a point where the
// model says, distortion and undistortion agree, zero coefficients change
// nothing, and ArUco on the image rectified with the exact calibration is as
// accurate as on the pinhole image.
#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "marker_rig.hpp"
#include "reemvs/perception/aruco_perception.hpp"
#include "reemvs/perception/lens.hpp"

using namespace reemvs;
using reemvs::testing::facingPose;
using reemvs::testing::MarkerRig;

namespace {
// A moderate barrel lens, of the order of a 2012 VGA webcam's calibration.
DistortionCoeffs barrel() {
  DistortionCoeffs d;
  d << -0.25, 0.08, 0.001, -0.0005, 0.0;
  return d;
}
// The tolerance asked of distortion then undistortion.
constexpr double kRoundTripPx = 0.1;
// The image of a small blurred spot through the bilinear remap: its centroid
// within this of where the model puts its centre.
constexpr double kRemapCentroidPx = 0.2;
// ArUco through the lens with the exact calibration: median translation error
// at most this factor of the pinhole one (plus 0.01 % of the distance, the
// pinhole medians' own size, for noise).
constexpr double kLensAccuracyFactor = 3.0;
}  // namespace

TEST(Lens, DistortionThenUndistortionReturnsThePoints) {
  MarkerRig rig;
  const CameraIntrinsics& K = rig.intrinsics();
  const LensDistortion lens(K, barrel());
  double worst = 0;
  for (int i = 0; i <= 10; ++i)
    for (int j = 0; j <= 10; ++j) {
      const Vec2 p(40 + (K.width - 80) * i / 10.0, 40 + (K.height - 80) * j / 10.0);
      const Vec2 d = lens.distortPixel(p);
      std::vector<cv::Point2d> in{{d.x(), d.y()}}, out;
      cv::undistortPoints(in, out, cameraMatrix(K), distortionRow(barrel()), cv::noArray(), cameraMatrix(K));
      worst = std::max(worst, std::hypot(out[0].x - p.x(), out[0].y - p.y()));
    }
  EXPECT_LT(worst, kRoundTripPx);
}

TEST(Lens, TheRemapPutsAPointWhereTheModelSays) {
  MarkerRig rig;
  const CameraIntrinsics& K = rig.intrinsics();
  const LensDistortion lens(K, barrel());
  for (const Vec2& p : {Vec2(100, 80), Vec2(550, 90), Vec2(320, 240), Vec2(80, 420), Vec2(600, 430)}) {
    cv::Mat ideal = cv::Mat::zeros(K.height, K.width, CV_8UC3);
    cv::circle(ideal, {int(std::lround(p.x() * 16)), int(std::lround(p.y() * 16))}, 3 * 16, cv::Scalar::all(255), cv::FILLED,
               cv::LINE_AA, 4);
    cv::GaussianBlur(ideal, ideal, {0, 0}, 1.5);
    cv::Mat out;
    lens.apply(ideal, out);
    cv::Mat grey;
    cv::cvtColor(out, grey, cv::COLOR_BGR2GRAY);
    const cv::Moments m = cv::moments(grey);
    ASSERT_GT(m.m00, 0);
    const Vec2 expected = lens.distortPixel(p);
    EXPECT_NEAR(m.m10 / m.m00, expected.x(), kRemapCentroidPx) << p.transpose();
    EXPECT_NEAR(m.m01 / m.m00, expected.y(), kRemapCentroidPx) << p.transpose();
    if ((p - Vec2(K.cx, K.cy)).norm() > 100) {
      EXPECT_GT((expected - p).norm(), 1.0);  // the lens moves points off the centre
    }
  }
}

TEST(Lens, ZeroCoefficientsChangeNothing) {
  MarkerRig rig;
  const LensDistortion lens(rig.intrinsics(), DistortionCoeffs::Zero());
  EXPECT_TRUE(lens.identity());
  rig.place("hand", facingPose(Vec3(0.02, -0.01, 0.6), 0.3, 0.2, 0.1));
  const cv::Mat img = rig.render().clone();
  cv::Mat out;
  lens.apply(img, out);
  EXPECT_EQ(cv::norm(img, out, cv::NORM_INF), 0.0);
}

TEST(Lens, ArucoOnTheImageRectifiedWithTheExactCalibrationIsAsAccurate) {
  MarkerRig rig;
  rig.park("object");
  rig.park("occluder");
  rig.park("ball");
  const LensDistortion lens(rig.intrinsics(), barrel());
  const Rectification rectify(rig.intrinsics(), barrel());
  ArucoPerception pinhole(rig.intrinsics(), rig.handSpec(), rig.objectSpec());
  ArucoPerception through(rig.intrinsics(), rig.handSpec(), rig.objectSpec());
  std::vector<double> e_pin, e_lens;
  for (int i = 0; i < 24; ++i) {
    const double z = 0.45 + 0.03 * i;
    const Vec3 c((i % 5 - 2) * 0.06 * z, (i % 3 - 1) * 0.05 * z, z);  // off-centre, where the lens bends most
    const Pose p = facingPose(c, 0.5 * (i % 4) / 3.0, 0.7 * i, 0.3 * i);
    rig.place("hand", p);
    const cv::Mat img = rig.render().clone();
    cv::Mat bent, rectified;
    lens.apply(img, bent);
    rectify.apply(bent, rectified);
    pinhole.reset();
    through.reset();
    const Observations a = pinhole.detect(img, 0.0), b = through.detect(rectified, 0.0);
    ASSERT_TRUE(a.hand.detected && b.hand.detected) << i;
    const Pose truth = rig.truth("hand");
    e_pin.push_back((a.hand.cMx.translation() - truth.translation()).norm() / z);
    e_lens.push_back((b.hand.cMx.translation() - truth.translation()).norm() / z);
  }
  std::nth_element(e_pin.begin(), e_pin.begin() + 12, e_pin.end());
  std::nth_element(e_lens.begin(), e_lens.begin() + 12, e_lens.end());
  std::printf("median translation error / distance: pinhole %.5f, through the lens %.5f\n", e_pin[12], e_lens[12]);
  EXPECT_LE(e_lens[12], kLensAccuracyFactor * e_pin[12] + 1e-4);
}

// The lens and the rectification as one remap: a spot lands where the two
// remaps put it, and where the believed pinhole model says (with a calibration
// error, away from the true position); with the exact calibration the
// composition is the pinhole image, the spot back where it started.
TEST(Lens, OneRemapPutsAPointWhereTheTwoDo) {
  MarkerRig rig;
  const CameraIntrinsics& K = rig.intrinsics();
  const LensDistortion lens(K, barrel());
  DistortionCoeffs believed = barrel();
  believed[0] += 0.02;  // k1 off by 0.02
  for (const DistortionCoeffs& d : {barrel(), believed}) {
    const Rectification rectify(K, d);
    const LensThenRectification both(lens, rectify);
    ASSERT_FALSE(both.identity());
    for (const Vec2& p : {Vec2(100, 80), Vec2(550, 90), Vec2(320, 240), Vec2(80, 420), Vec2(600, 430)}) {
      cv::Mat ideal = cv::Mat::zeros(K.height, K.width, CV_8UC3);
      cv::circle(ideal, {int(std::lround(p.x() * 16)), int(std::lround(p.y() * 16))}, 3 * 16, cv::Scalar::all(255),
                 cv::FILLED, cv::LINE_AA, 4);
      cv::GaussianBlur(ideal, ideal, {0, 0}, 1.5);
      cv::Mat bent, two, one;
      lens.apply(ideal, bent);
      rectify.apply(bent, two);
      both.apply(ideal, one);
      const auto centroid = [](const cv::Mat& img) {
        cv::Mat grey;
        cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
        const cv::Moments m = cv::moments(grey);
        return Vec2(m.m10 / m.m00, m.m01 / m.m00);
      };
      // Where the robot's model puts the lens's image of p back: undistorted with the believed coefficients.
      const Vec2 bentp = lens.distortPixel(p);
      std::vector<cv::Point2d> in{{bentp.x(), bentp.y()}}, out;
      cv::undistortPoints(in, out, cameraMatrix(K), distortionRow(d), cv::noArray(), cameraMatrix(K));
      const Vec2 expected(out[0].x, out[0].y);
      EXPECT_LT((centroid(one) - centroid(two)).norm(), kRemapCentroidPx) << p.transpose();
      EXPECT_LT((centroid(one) - expected).norm(), kRemapCentroidPx) << p.transpose();
      if (d == barrel()) {
        EXPECT_LT((centroid(one) - p).norm(), kRemapCentroidPx) << p.transpose();
      } else if ((p - Vec2(K.cx, K.cy)).norm() > 250) {
        EXPECT_GT((centroid(one) - p).norm(), 1.0) << p.transpose();  // the calibration error shows in the corners
      }
    }
  }
  EXPECT_TRUE(LensThenRectification(LensDistortion(K, DistortionCoeffs::Zero()), Rectification(K, DistortionCoeffs::Zero()))
                  .identity());
}
