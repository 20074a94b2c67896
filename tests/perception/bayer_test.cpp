// The Bayer sensor (perception/bayer.hpp): each pattern samples the channel
// its tile says, demosaicing gives a flat colour back, and the remap straight
// onto the mosaic equals cv::remap followed by the mosaic, to the bit, for a
// lens, a lens rectified with a wrong calibration, and a map that leaves the
// source; with the noise added as the samples are made, it equals the noise
// added to the mosaic.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "reemvs/core/rng.hpp"
#include "reemvs/perception/bayer.hpp"
#include "reemvs/perception/lens.hpp"
#include "reemvs/perception/sensor.hpp"

using namespace reemvs;

namespace {
constexpr BayerPattern kPatterns[] = {BayerPattern::RGGB, BayerPattern::BGGR, BayerPattern::GRBG, BayerPattern::GBRG};

CameraIntrinsics headCamera() { return {656, 492, 466.0, 466.0, 328.0, 246.0}; }

DistortionCoeffs barrel() {
  DistortionCoeffs d;
  d << -0.25, 0.08, 0.001, -0.0005, 0.0;
  return d;
}

// A smooth random colour image (so that the interpolation has something to interpolate).
cv::Mat texture(int w, int h) {
  cv::Mat img(h, w, CV_8UC3);
  cv::theRNG().state = 17;
  cv::randu(img, 0, 256);
  cv::GaussianBlur(img, img, cv::Size(5, 5), 1.5);
  return img;
}

void expectRemapOntoMosaicExact(const cv::Mat& map1, const cv::Mat& map2, const cv::Mat& img) {
  cv::Mat remapped;
  cv::remap(img, remapped, map1, map2, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
  for (const BayerPattern p : kPatterns) {
    cv::Mat expected, raw;
    mosaic(remapped, expected, p);
    MosaicRemap(map1, map2, img.size(), p).apply(img, raw);
    EXPECT_EQ(cv::countNonZero(expected != raw), 0) << nameOf(p);
  }
}
}  // namespace

TEST(Bayer, EachPatternSamplesItsTilesChannel) {
  // Blue 10, green 20, red 30 everywhere: the sample says which channel a pixel took.
  const cv::Mat bgr(4, 6, CV_8UC3, cv::Scalar(10, 20, 30));
  const char* tiles[] = {"rggb", "bggr", "grbg", "gbrg"};
  for (int k = 0; k < 4; ++k) {
    cv::Mat raw;
    mosaic(bgr, raw, kPatterns[k]);
    std::string seen;
    for (int i = 0; i < 4; ++i) {
      const int v = raw.at<std::uint8_t>(i / 2 + 2, i % 2 + 4);  // the tile at (2, 4): the pattern repeats
      seen += v == 10 ? 'b' : v == 20 ? 'g' : v == 30 ? 'r' : '?';
      EXPECT_EQ(v, 10 * (bayerChannel(kPatterns[k], i / 2, i % 2) + 1));
    }
    EXPECT_EQ(seen, tiles[k]);
  }
}

TEST(Bayer, DemosaicKeepsAFlatColour) {
  // A flat colour has nothing to interpolate: every pixel off the border gets it back.
  const cv::Vec3b colour(40, 120, 200);
  const cv::Mat bgr(32, 48, CV_8UC3, cv::Scalar(colour[0], colour[1], colour[2]));
  for (const BayerPattern p : kPatterns) {
    cv::Mat raw, back;
    mosaic(bgr, raw, p);
    demosaic(raw, back, p);
    ASSERT_EQ(back.type(), CV_8UC3);
    for (int r = 2; r < back.rows - 2; ++r)
      for (int c = 2; c < back.cols - 2; ++c) ASSERT_EQ(back.at<cv::Vec3b>(r, c), colour) << nameOf(p) << " " << r << "," << c;
  }
}

TEST(Bayer, RemapOntoTheMosaicEqualsRemapThenMosaic) {
  const CameraIntrinsics K = headCamera();
  const cv::Mat img = texture(K.width, K.height);
  const LensDistortion lens(K, barrel());
  // The lens alone (its corners reach outside the render), and the lens
  // rectified with realistic_camera.yaml's calibration error, as one remap.
  const MosaicRemap lens_only = lens.mosaicRemap(BayerPattern::RGGB);
  ASSERT_FALSE(lens_only.empty());
  cv::Mat m1, m2;
  cv::convertMaps(lens.sourceMap(), cv::noArray(), m1, m2, CV_16SC2);
  expectRemapOntoMosaicExact(m1, m2, img);
  CameraIntrinsics believed = K;
  believed.fx *= 1.005, believed.fy *= 1.005, believed.cx += 2, believed.cy -= 1.5;
  DistortionCoeffs d = barrel();
  d[0] += 0.01;
  const Rectification rect(believed, d);
  cv::Mat composed;
  cv::remap(lens.sourceMap(), composed, rect.sourceMap(), cv::noArray(), cv::INTER_LINEAR, cv::BORDER_CONSTANT,
            cv::Scalar(-1e5f, -1e5f));
  cv::convertMaps(composed, cv::noArray(), m1, m2, CV_16SC2);
  expectRemapOntoMosaicExact(m1, m2, img);
  // A shift by (-3.4, 2.7) px: whole rows and columns read outside, some taps of the border pixels too.
  cv::Mat shift(K.height, K.width, CV_32FC2);
  for (int r = 0; r < K.height; ++r)
    for (int c = 0; c < K.width; ++c) shift.at<cv::Vec2f>(r, c) = cv::Vec2f(c - 3.4f, r + 2.7f);
  cv::convertMaps(shift, cv::noArray(), m1, m2, CV_16SC2);
  expectRemapOntoMosaicExact(m1, m2, img);
}

TEST(Bayer, NoiseAddedAsTheSamplesAreMadeEqualsNoiseOnTheMosaic) {
  // The head camera's one pass (samples and noise together) against the
  // remap onto the mosaic, then SensorNoise on it: the same image, frame after
  // frame, from two sensors of the same seed.
  const CameraIntrinsics K = headCamera();
  const cv::Mat img = texture(K.width, K.height);
  const MosaicRemap sampling = LensDistortion(K, barrel()).mosaicRemap(BayerPattern::GRBG);
  SensorNoise together({2.0, 25.0, 0}, 7), apart({2.0, 25.0, 0}, 7);
  for (int frame = 0; frame < 3; ++frame) {
    cv::Mat one_pass, raw, two_passes;
    const NoiseFrame noise = together.frame(K.height, K.width);
    sampling.apply(img, one_pass, &noise);
    sampling.apply(img, raw);
    apart.addNoise(raw, two_passes);
    EXPECT_EQ(cv::countNonZero(one_pass != two_passes), 0) << frame;
    EXPECT_GT(cv::norm(one_pass, raw, cv::NORM_L1), 0.5 * K.width * K.height) << "the noise should be there";
  }
}

TEST(Bayer, PinholeLensHasNoMosaicRemapAndBadInputIsRefused) {
  const CameraIntrinsics K = headCamera();
  EXPECT_TRUE(LensDistortion(K, DistortionCoeffs::Zero()).mosaicRemap(BayerPattern::RGGB).empty());
  const LensDistortion lens(K, barrel());
  cv::Mat raw;
  EXPECT_THROW(lens.mosaicRemap(BayerPattern::RGGB).apply(cv::Mat(10, 10, CV_8UC3), raw), std::invalid_argument);
  EXPECT_THROW(mosaic(cv::Mat(10, 10, CV_8UC1), raw, BayerPattern::RGGB), std::invalid_argument);
  EXPECT_THROW(mosaic(cv::Mat(10, 10, CV_8UC3), raw, BayerPattern::None), std::invalid_argument);
  EXPECT_THROW(demosaic(cv::Mat(10, 10, CV_8UC3), raw, BayerPattern::RGGB), std::invalid_argument);
}
