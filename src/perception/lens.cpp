#include "reemvs/perception/lens.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace reemvs {

cv::Mat distortionRow(const DistortionCoeffs& d) { return (cv::Mat_<double>(1, 5) << d[0], d[1], d[2], d[3], d[4]); }

LensDistortion::LensDistortion(const CameraIntrinsics& K, const DistortionCoeffs& d)
    : K_(K), d_(d), identity_(d.isZero(0.0)) {
  if (identity_) return;
  // For every pixel of the distorted image, the pixel of the ideal image its
  // ray comes from: undistort the pixel grid with the true coefficients.
  std::vector<cv::Point2f> grid;
  grid.reserve(static_cast<size_t>(K.width) * K.height);
  for (int v = 0; v < K.height; ++v)
    for (int u = 0; u < K.width; ++u) grid.emplace_back(static_cast<float>(u), static_cast<float>(v));
  std::vector<cv::Point2f> src;
  const cv::Matx33d Km = cameraMatrix(K);
  cv::undistortPoints(grid, src, Km, distortionRow(d), cv::noArray(), Km);
  source_ = cv::Mat(K.height, K.width, CV_32FC2, src.data()).clone();
  cv::convertMaps(source_, cv::noArray(), map1_, map2_, CV_16SC2);
}

void LensDistortion::apply(const cv::Mat& ideal, cv::Mat& distorted) const {
  if (identity_) {
    ideal.copyTo(distorted);
    return;
  }
  cv::remap(ideal, distorted, map1_, map2_, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
}

MosaicRemap LensDistortion::mosaicRemap(BayerPattern p) const {
  return identity_ ? MosaicRemap{} : MosaicRemap(map1_, map2_, map1_.size(), p);
}

Rectification::Rectification(const CameraIntrinsics& K, const DistortionCoeffs& d) : identity_(d.isZero(0.0)) {
  if (identity_) return;
  const cv::Matx33d Km = cameraMatrix(K);
  cv::Mat x, y;
  cv::initUndistortRectifyMap(Km, distortionRow(d), cv::noArray(), Km, cv::Size(K.width, K.height), CV_32FC1, x, y);
  cv::merge(std::vector<cv::Mat>{x, y}, source_);
  cv::convertMaps(source_, cv::noArray(), map1_, map2_, CV_16SC2);
}

void Rectification::apply(const cv::Mat& distorted, cv::Mat& rectified) const {
  if (identity_) {
    distorted.copyTo(rectified);
    return;
  }
  cv::remap(distorted, rectified, map1_, map2_, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
}

LensThenRectification::LensThenRectification(const LensDistortion& lens, const Rectification& rectification) {
  if (lens.identity() && rectification.identity()) return;
  cv::Mat composed;
  if (lens.identity()) {
    composed = rectification.sourceMap();
  } else if (rectification.identity()) {
    composed = lens.sourceMap();
  } else {
    // The lens's map read (bilinear) where the rectification's points; a
    // point off the distorted image takes a source off the ideal one: black.
    constexpr float kOff = -1e5f;
    cv::remap(lens.sourceMap(), composed, rectification.sourceMap(), cv::noArray(), cv::INTER_LINEAR, cv::BORDER_CONSTANT,
              cv::Scalar(kOff, kOff));
  }
  cv::convertMaps(composed, cv::noArray(), map1_, map2_, CV_16SC2);
}

void LensThenRectification::apply(const cv::Mat& ideal, cv::Mat& rectified) const {
  if (identity()) {
    ideal.copyTo(rectified);
    return;
  }
  cv::remap(ideal, rectified, map1_, map2_, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
}

MosaicRemap LensThenRectification::mosaicRemap(BayerPattern p) const {
  return identity() ? MosaicRemap{} : MosaicRemap(map1_, map2_, map1_.size(), p);
}

Vec2 LensDistortion::distortPixel(const Vec2& p) const {
  const Vec2 n = K_.normalise(p);
  std::vector<cv::Point3d> ray{{n.x(), n.y(), 1.0}};
  std::vector<cv::Point2d> out;
  cv::projectPoints(ray, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cameraMatrix(K_), distortionRow(d_), out);
  return {out[0].x, out[0].y};
}

}  // namespace reemvs
