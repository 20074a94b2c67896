// The perception rig through the camera's effects, each alone: pose
// error (median, p95) of both markers over 50 poses each, and the detection
// rate, as a function of the effect's level; the level where detection
// starts to fail (below 99 %).  Noise (on three samples per pixel and on a
// Bayer mosaic), JPEG, exposure, light, motion blur, lens distortion.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <functional>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "marker_rig.hpp"
#include "reemvs/core/rng.hpp"
#include "reemvs/perception/aruco_perception.hpp"
#include "reemvs/perception/bayer.hpp"
#include "reemvs/perception/image_chain.hpp"
#include "reemvs/perception/lens.hpp"
#include "reemvs/perception/sensor.hpp"

using namespace reemvs;
using reemvs::testing::facingPose;
using reemvs::testing::MarkerRig;

namespace {
constexpr int kPosesPerMarker = 50;
// "Detection starts to fail": the rate over both markers' poses below this.
constexpr double kDetectionRateFloor = 0.99;
// The single-marker rig's accuracy thresholds (perception_test.cpp,
// Aruco.PoseAccuracyOverTheWorkspace): an effect at a level a 2012 camera has
// (read noise 2 DN with shot noise, JPEG 80) must keep them.
constexpr double kMedianTranslationShare = 0.001;
constexpr double kP95TranslationShare = 0.012;
double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(p * static_cast<double>(v.size() - 1) + 0.5)];
}

struct Level {
  double rate = 0, t_median = 0, t_p95 = 0, r_median_deg = 0, r_p95_deg = 0;
};

// An effect at its strongest level must show: the median translation error at
// least this many times the effect-off level's, or the detection rate below
// the floor (measured at the strongest levels: 14x to 100x the median, or
// rates of 0-27 %).  A sweep whose effect were not applied would fail here.
constexpr double kDegradedFactor = 5.0;
bool degraded(const Level& strong, const Level& off) {
  return strong.rate < kDetectionRateFloor || strong.t_median >= kDegradedFactor * off.t_median;
}


// Both markers over the same 50 poses each, every image through `effect`.
Level measure(MarkerRig& rig, const std::function<void(const cv::Mat&, cv::Mat&)>& effect) {
  ArucoPerception aruco(rig.intrinsics(), rig.handSpec(), rig.objectSpec());
  Rng rng(1717, 0);
  std::vector<double> t, r;
  int seen = 0, total = 0;
  cv::Mat img;
  for (const char* body : {"hand", "object"}) {
    for (const char* b : {"occluder", "ball", "hand", "object"}) rig.park(b);
    for (int i = 0; i < kPosesPerMarker; ++i) {
      const double z = 0.4 + 0.8 * rng.uniform();
      const double x = (rng.uniform() - 0.5) * 0.6 * MarkerRig::kWidth / rig.intrinsics().fx * z;
      const double y = (rng.uniform() - 0.5) * 0.6 * MarkerRig::kHeight / rig.intrinsics().fy * z;
      rig.place(body, facingPose(Vec3(x, y, z), (M_PI / 3.0) * rng.uniform(), 2 * M_PI * rng.uniform(),
                                 2 * M_PI * rng.uniform()));
      effect(rig.render(), img);
      aruco.reset();
      const Observations ob = aruco.detect(img, 0.0);
      const MarkerObservation& o = std::string(body) == "hand" ? ob.hand : ob.object;
      ++total;
      if (!o.detected) continue;
      ++seen;
      const Pose truth = rig.truth(body);
      t.push_back((o.cMx.translation() - truth.translation()).norm() / z);
      r.push_back(rotationAngle(truth.linear().transpose() * o.cMx.rotation()) * 180 / M_PI);
    }
  }
  return {static_cast<double>(seen) / total, percentile(t, 0.5), percentile(t, 0.95), percentile(r, 0.5),
          percentile(r, 0.95)};
}

void print(const char* what, double level, const Level& l) {
  std::printf("%-14s %6.2f  detected %5.1f %%  translation median %.3f %% p95 %.3f %%  rotation median %.3f deg p95 %.3f deg\n",
              what, level, 100 * l.rate, 100 * l.t_median, 100 * l.t_p95, l.r_median_deg, l.r_p95_deg);
}
}  // namespace

TEST(CameraEffects, ReadNoiseSweep) {
  MarkerRig rig;
  double fails_at = -1;
  for (double read : {0.0, 2.0, 8.0, 16.0, 32.0, 64.0}) {
    SensorNoise noise({read, 25.0, 0}, 3);
    const Level l = measure(rig, [&](const cv::Mat& in, cv::Mat& out) { noise.apply(in, out); });
    print("read noise DN", read, l);
    if (read <= 2.0) {
      EXPECT_LE(l.t_median, kMedianTranslationShare) << read;
      EXPECT_LE(l.t_p95, kP95TranslationShare) << read;
      EXPECT_GE(l.rate, kDetectionRateFloor) << read;
    }
    if (fails_at < 0 && l.rate < kDetectionRateFloor) fails_at = read;
  }
  std::printf("detection below 99 %% from read noise %.0f DN\n", fails_at);
  EXPECT_GT(fails_at, 2.0) << "the sweep should reach the level where detection fails";
}

TEST(CameraEffects, BayerReadNoiseSweep) {
  // A Bayer sensor (rggb; camera.bayer): one sample per pixel, the noise on
  // it (read noise as above, with 25 e-/DN of shot noise), demosaiced
  // (bilinear).  The p95 is not held to kP95TranslationShare: the mosaic
  // samples each colour at a quarter or a half of the pixels, and the
  // demosaiced edges of the small, far markers cost the p95 (measured 1.28 %
  // at 0 DN against 0.69 % with three samples per pixel; medians 0.065 %
  // against 0.014 %): the resolution a single-chip camera really has.
  MarkerRig rig;
  double fails_at = -1;
  for (double read : {0.0, 2.0, 8.0, 16.0, 32.0}) {
    SensorNoise noise({read, 25.0, 0}, 3);
    cv::Mat raw, noisy;
    const Level l = measure(rig, [&](const cv::Mat& in, cv::Mat& out) {
      mosaic(in, raw, BayerPattern::RGGB);
      noise.apply(raw, noisy);
      demosaic(noisy, out, BayerPattern::RGGB);
    });
    print("Bayer, read DN", read, l);
    if (read <= 2.0) {
      EXPECT_LE(l.t_median, kMedianTranslationShare) << read;
      EXPECT_GE(l.rate, kDetectionRateFloor) << read;
    }
    if (fails_at < 0 && l.rate < kDetectionRateFloor) fails_at = read;
  }
  std::printf("Bayer: detection below 99 %% from read noise %.0f DN\n", fails_at);
  EXPECT_GT(fails_at, 2.0) << "the sweep should reach the level where detection fails";
}

TEST(CameraEffects, JpegSweep) {
  MarkerRig rig;
  const Level off = measure(rig, [](const cv::Mat& in, cv::Mat& out) { in.copyTo(out); });
  Level strongest;
  for (int q : {95, 80, 50, 20, 5}) {
    SensorNoise jpeg({0, 0, q}, 3);
    const Level l = measure(rig, [&](const cv::Mat& in, cv::Mat& out) { jpeg.apply(in, out); });
    print("JPEG quality", q, l);
    if (q >= 80) {
      EXPECT_LE(l.t_median, kMedianTranslationShare) << q;
      EXPECT_GE(l.rate, kDetectionRateFloor) << q;
    }
    strongest = l;
  }
  EXPECT_TRUE(degraded(strongest, off)) << "JPEG at quality 5 left the estimate as it was (measured: 0.306 % median, 28x)";
}

TEST(CameraEffects, ExposureSweep) {
  // The image scaled as a darker or brighter exposure would (saturating), then 2 DN of read noise.
  MarkerRig rig;
  SensorNoise noise({2.0, 25.0, 0}, 3);
  Level off;
  for (double gain : {1.0, 0.3, 0.1, 0.05, 2.0, 4.0}) {
    const Level l = measure(rig, [&](const cv::Mat& in, cv::Mat& out) {
      cv::Mat scaled;
      in.convertTo(scaled, in.type(), gain);
      noise.apply(scaled, out);
    });
    print("exposure x", gain, l);
    if (gain == 1.0) {
      EXPECT_GE(l.rate, kDetectionRateFloor);
      off = l;
    }
    if (gain != 1.0 && (gain <= 0.05 || gain >= 4.0)) {
      EXPECT_TRUE(degraded(l, off)) << "exposure x" << gain << " left the estimate as it was (measured: 0 % detected at "
                                    << "x0.05, 100x the median at x4)";
    }
  }
}

TEST(CameraEffects, MotionBlurSweep) {
  // Each marker moving across the image during the exposure by `blur` px (8
  // renders averaged, as camera.blur_subframes does); the truth is the
  // exposure's middle.
  MarkerRig rig;
  constexpr int kSubframes = 8;
  Level off;
  for (double blur : {0.0, 2.0, 5.0, 10.0, 20.0, 40.0}) {
    ArucoPerception aruco(rig.intrinsics(), rig.handSpec(), rig.objectSpec());
    Rng rng(1717, 0);
    std::vector<double> t, r;
    int seen = 0, total = 0;
    for (const char* body : {"hand", "object"}) {
      for (const char* b : {"occluder", "ball", "hand", "object"}) rig.park(b);
      for (int i = 0; i < kPosesPerMarker; ++i) {
        const double z = 0.4 + 0.8 * rng.uniform();
        const double x = (rng.uniform() - 0.5) * 0.6 * MarkerRig::kWidth / rig.intrinsics().fx * z;
        const double y = (rng.uniform() - 0.5) * 0.6 * MarkerRig::kHeight / rig.intrinsics().fy * z;
        const Pose mid = facingPose(Vec3(x, y, z), (M_PI / 3.0) * rng.uniform(), 2 * M_PI * rng.uniform(),
                                    2 * M_PI * rng.uniform());
        const double direction = 2 * M_PI * rng.uniform();
        const Vec3 sweep = blur * z / rig.intrinsics().fx * Vec3(std::cos(direction), std::sin(direction), 0);
        cv::Mat acc = cv::Mat::zeros(MarkerRig::kHeight, MarkerRig::kWidth, CV_32FC3), img;
        for (int k = 0; k < kSubframes; ++k) {
          const double s = static_cast<double>(k) / (kSubframes - 1) - 0.5;
          rig.place(body, makePose(mid.linear(), mid.translation() + s * sweep));
          cv::accumulate(rig.render(), acc);
        }
        acc.convertTo(img, CV_8UC3, 1.0 / kSubframes);
        aruco.reset();
        const Observations ob = aruco.detect(img, 0.0);
        const MarkerObservation& o = std::string(body) == "hand" ? ob.hand : ob.object;
        ++total;
        if (!o.detected) continue;
        ++seen;
        t.push_back((o.cMx.translation() - mid.translation()).norm() / z);
        r.push_back(rotationAngle(mid.linear().transpose() * o.cMx.rotation()) * 180 / M_PI);
      }
    }
    const Level l{static_cast<double>(seen) / total, percentile(t, 0.5), percentile(t, 0.95), percentile(r, 0.5),
                  percentile(r, 0.95)};
    print("blur px", blur, l);
    if (blur == 0.0) {
      EXPECT_GE(l.rate, kDetectionRateFloor);
      EXPECT_LE(l.t_median, kMedianTranslationShare);
      off = l;
    }
    if (blur >= 10.0) {
      EXPECT_TRUE(degraded(l, off)) << blur << " px of blur (measured: 27 % detected at 10 px)";
    }
  }
}

TEST(CameraEffects, LightSweep) {
  // The rig's light (its headlight's ambient and diffuse terms) scaled in the
  // renderer, so that shading and saturation follow it (lighting.scale and
  // lighting.ambient_scale do this to the scene's lights); 2 DN of read noise
  // with shot noise, as in the exposure sweep, which scales the image instead.
  SensorNoise noise({2.0, 25.0, 0}, 3);
  Level off;
  for (double scale : {1.0, 0.3, 0.1, 0.05, 2.0, 4.0}) {
    reemvs::testing::RigOptions o;
    o.light_scale = scale;
    MarkerRig rig(o);
    const Level l = measure(rig, [&](const cv::Mat& in, cv::Mat& out) { noise.apply(in, out); });
    print("light x", scale, l);
    if (scale == 1.0) {
      EXPECT_GE(l.rate, kDetectionRateFloor);
      EXPECT_LE(l.t_median, kMedianTranslationShare);
      off = l;
    }
    if (scale <= 0.05) {
      EXPECT_TRUE(degraded(l, off)) << "light x" << scale << " (measured: 0 % detected)";
    }
  }
}

TEST(CameraEffects, DistortionSweep) {
  // A barrel lens of growing strength (the lens tests' coefficients times
  // `level`: k1 = -0.25 at 1), rectified with the exact calibration and with
  // k1 believed 0.01 off (realistic_camera.yaml's calibration error), as the
  // head camera does (one remap).  Poses over the middle 60 % of the image.
  MarkerRig rig;
  DistortionCoeffs unit;
  unit << -0.25, 0.08, 0.001, -0.0005, 0.0;
  Level exact;
  for (double k1_error : {0.0, 0.01}) {
    for (double level : {0.0, 0.5, 1.0, 2.0, 3.0}) {
      const LensDistortion lens(rig.intrinsics(), level * unit);
      DistortionCoeffs believed = level * unit;
      believed[0] += k1_error;
      const LensThenRectification camera(lens, Rectification(rig.intrinsics(), believed));
      const Level l = measure(rig, [&](const cv::Mat& in, cv::Mat& out) { camera.apply(in, out); });
      print(k1_error > 0 ? "lens, k1 off" : "lens, exact", level, l);
      if (k1_error == 0.0 && level <= 1.0) {
        EXPECT_GE(l.rate, kDetectionRateFloor) << level;
        EXPECT_LE(l.t_median, kMedianTranslationShare) << level;
      }
      if (k1_error == 0.0 && level == 1.0) exact = l;
      // The calibration error shows (a rectification that ignored the believed
      // coefficients would not): measured 0.165 % against 0.012 % at level 1.
      if (k1_error > 0 && level == 1.0) {
        EXPECT_TRUE(degraded(l, exact)) << "k1 0.01 off left the estimate as it was";
      }
    }
  }
}

// The image chain (perception/image_chain.hpp) as data: the effects each
// camera composes, in order, with the fusions it makes; and its image equal,
// byte for byte, to the kernels applied by hand in that order.
TEST(ImageChain, ComposesTheEffectsInOrderWithItsFusions) {
  CameraIntrinsics K;
  K.width = 160, K.height = 120, K.fx = K.fy = 150, K.cx = 79.5, K.cy = 59.5;
  const auto names = [&](const ImageEffectsConfig& c, const DistortionCoeffs& believed) {
    return ImageChain(c, ImageChainSetup{K, K, believed, 7}).names();
  };
  using Names = std::vector<std::string>;
  DistortionCoeffs barrel;
  barrel << -0.25, 0.08, 0.001, -0.0005, 0;
  ImageEffectsConfig c;
  EXPECT_EQ(names(c, DistortionCoeffs::Zero()), Names{});  // an ideal pinhole: the render as it is
  c.noise.read_std_dn = 2;
  EXPECT_EQ(names(c, DistortionCoeffs::Zero()), Names{"sensor_noise"});
  c.distortion = barrel;
  EXPECT_EQ(names(c, barrel), (Names{"lens_and_rectification", "sensor_noise"}));
  c.noise.jpeg_quality = 80;  // JPEG between the lens and the rectification keeps them apart
  EXPECT_EQ(names(c, barrel), (Names{"lens", "sensor_noise", "jpeg", "rectification"}));
  c.bayer = BayerPattern::RGGB;  // the samples straight through the lens, the noise on them
  EXPECT_EQ(names(c, barrel), (Names{"bayer_sampling_with_noise", "demosaic", "jpeg", "rectification"}));
  c.auto_exposure_target_dn = 110;  // the exposure comes between the samples and their noise
  EXPECT_EQ(names(c, barrel), (Names{"bayer_sampling", "auto_exposure", "sensor_noise", "demosaic", "jpeg", "rectification"}));
  c.distortion.setZero();
  EXPECT_EQ(names(c, DistortionCoeffs::Zero()), (Names{"bayer_mosaic", "auto_exposure", "sensor_noise", "demosaic", "jpeg"}));

  // The lens apart, noise, JPEG, rectification: the chain's image is the kernels' in that order.
  cv::Mat scene(K.height, K.width, CV_8UC3);
  Rng rng(3, 0);
  for (int r = 0; r < scene.rows; ++r)
    for (int col = 0; col < scene.cols; ++col)
      scene.at<cv::Vec3b>(r, col) = cv::Vec3b(static_cast<uchar>(rng.uniform() * 255), static_cast<uchar>((r * 2) % 256),
                                              static_cast<uchar>((col * 3) % 256));
  ImageEffectsConfig apart;
  apart.distortion = barrel;
  apart.noise.read_std_dn = 2;
  apart.noise.jpeg_quality = 80;
  ImageChain chain(apart, ImageChainSetup{K, K, barrel, 7});
  const cv::Mat by_chain = chain.apply(scene).clone();
  const LensDistortion lens(K, barrel);
  const Rectification rect(K, barrel);
  SensorNoise sensor(apart.noise, 7);
  cv::Mat a, b, c2, d;
  lens.apply(scene, a);
  sensor.addNoise(a, b);
  sensor.compress(b, c2);
  rect.apply(c2, d);
  ASSERT_EQ(by_chain.size(), d.size());
  EXPECT_EQ(cv::norm(by_chain, d, cv::NORM_INF), 0.0);
}
