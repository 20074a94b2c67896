// The sensor's noise and the JPEG transport (perception/sensor.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "reemvs/perception/sensor.hpp"

using namespace reemvs;

namespace {
// A flat grey frame's statistics against the parameters: rounding to whole DN
// adds 1/12 DN^2 of variance (0.2 % of the 36 DN^2 here) and the sampling
// error of a standard deviation over ~1 M values is 0.07 %: 1 % bounds both.
constexpr double kStdRelativeTolerance = 0.01;
// The mean moves by the sampling error (6 DN / sqrt(1 M) = 0.006 DN) and the
// clipping at 0 and 255 (none at 128 with sigma 6): 0.05 DN.
constexpr double kMeanToleranceDn = 0.05;

cv::Mat grey(int v) { return cv::Mat(492, 656, CV_8UC3, cv::Scalar(v, v, v)); }

void stats(const cv::Mat& m, double& mean, double& std) {
  cv::Scalar mu, sd;
  cv::meanStdDev(m.reshape(1), mu, sd);
  mean = mu[0];
  std = sd[0];
}
}  // namespace

TEST(SensorNoise, FlatGreyHasTheParametersMeanAndStd) {
  SensorNoise s({2.0, 4.0, 0}, 7);  // read 2 DN, 4 e-/DN: at 128 DN sigma = sqrt(4 + 32) = 6 DN
  cv::Mat out;
  s.apply(grey(128), out);
  double mean = 0, std = 0;
  stats(out, mean, std);
  EXPECT_NEAR(mean, 128.0, kMeanToleranceDn);
  EXPECT_NEAR(std, std::sqrt(36.0 + 1.0 / 12), kStdRelativeTolerance * 6.0);
  // Shot noise grows with the signal: at 32 DN, sqrt(4 + 8).
  s.apply(grey(32), out);
  stats(out, mean, std);
  EXPECT_NEAR(std, std::sqrt(12.0 + 1.0 / 12), kStdRelativeTolerance * std::sqrt(12.0));
}

TEST(SensorNoise, IsDeterministicForASeedAndDiffersAcrossSeeds) {
  SensorNoise a({3.0, 2.0, 0}, 11), b({3.0, 2.0, 0}, 11), c({3.0, 2.0, 0}, 12);
  cv::Mat x, y, z;
  for (int frame = 0; frame < 3; ++frame) {  // frame after frame, the same sequence
    a.apply(grey(100), x);
    b.apply(grey(100), y);
    c.apply(grey(100), z);
    EXPECT_EQ(cv::norm(x, y, cv::NORM_INF), 0.0);
    EXPECT_GT(cv::norm(x, z, cv::NORM_INF), 0.0);
  }
  // Two frames of one camera differ.
  cv::Mat x2;
  a.apply(grey(100), x2);
  EXPECT_GT(cv::norm(x, x2, cv::NORM_INF), 0.0);
}

TEST(SensorNoise, ZeroParametersLeaveTheImageAlone) {
  SensorNoise s({0, 0, 0}, 1);
  EXPECT_TRUE(s.identity());
  cv::Mat in = grey(77), out;
  in.at<cv::Vec3b>(10, 10) = cv::Vec3b(1, 2, 3);
  s.apply(in, out);
  EXPECT_EQ(cv::norm(in, out, cv::NORM_INF), 0.0);
}

TEST(SensorNoise, ClipsAtBlackAndWhite) {
  SensorNoise s({20.0, 0, 0}, 3);
  cv::Mat out;
  s.apply(grey(0), out);
  double mn = 0, mx = 0;
  cv::minMaxLoc(out.reshape(1), &mn, &mx);
  EXPECT_EQ(mn, 0.0);  // never wrapped round to 255
  EXPECT_LT(mx, 255.0);
  s.apply(grey(255), out);
  cv::minMaxLoc(out.reshape(1), &mn, &mx);
  EXPECT_EQ(mx, 255.0);
  EXPECT_GT(mn, 0.0);
}

TEST(SensorNoise, JpegChangesTheImageLittleAtHighQuality) {
  cv::Mat in(492, 656, CV_8UC3);
  cv::randu(in, 0, 255);
  cv::GaussianBlur(in, in, cv::Size(9, 9), 3);  // image-like: smooth
  SensorNoise s({0, 0, 90}, 1);
  EXPECT_FALSE(s.identity());
  cv::Mat out;
  s.apply(in, out);
  ASSERT_EQ(out.size(), in.size());
  ASSERT_EQ(out.type(), in.type());
  const double rms = cv::norm(in, out, cv::NORM_L2) / std::sqrt(static_cast<double>(in.total() * 3));
  EXPECT_GT(rms, 0.0);
  constexpr double kJpeg90RmsDn = 4.0;  // quality 90 on this smooth random image: measured 2.6 DN RMS
  EXPECT_LT(rms, kJpeg90RmsDn);
  std::printf("JPEG 90 on a smooth random image: %.2f DN RMS\n", rms);
}

TEST(AutoExposure, BringsTheMeanToItsTargetWithinTheGainRange) {
  cv::Mat out;
  EXPECT_NEAR(autoExpose(grey(50), out, 100.0), 2.0, 1e-12);
  double mean = 0, std = 0;
  stats(out, mean, std);
  EXPECT_NEAR(mean, 100.0, 0.5);  // rounding to whole DN
  // Too dark for the range: the gain stops at its limit.
  EXPECT_NEAR(autoExpose(grey(10), out, 120.0), kMaxAutoExposureGain, 1e-12);
  stats(out, mean, std);
  EXPECT_NEAR(mean, 40.0, 0.5);
  EXPECT_NEAR(autoExpose(grey(240), out, 30.0), kMinAutoExposureGain, 1e-12);
}
