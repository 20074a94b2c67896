#pragma once
// Lens distortion of the head camera (issue "a camera that behaves like a
// real one"): the radial-tangential model of OpenCV (Brown-Conrady: k1, k2,
// p1, p2, k3) applied to the rendered pinhole image with a remap; the robot
// then rectifies the image with its own calibration (Rectification, as ROS's
// image_proc does) and detects on the rectified image with its believed
// pinhole intrinsics.  Each map is computed once; applying one is one
// cv::remap per frame.
#include <opencv2/core.hpp>

#include "reemvs/core/pose.hpp"
#include "reemvs/sim/camera.hpp"

namespace reemvs {

// (k1, k2, p1, p2, k3), OpenCV's order.
using DistortionCoeffs = Eigen::Matrix<double, 5, 1>;

class LensDistortion {
 public:
  LensDistortion(const CameraIntrinsics& K, const DistortionCoeffs& d);
  bool identity() const { return identity_; }
  // distorted(u, v) = ideal(the pixel whose ray the lens bends onto (u, v)), bilinear.
  void apply(const cv::Mat& ideal, cv::Mat& distorted) const;
  // Where the lens puts the ideal image's pixel p (for tests and overlays).
  Vec2 distortPixel(const Vec2& p) const;

 private:
  CameraIntrinsics K_;
  DistortionCoeffs d_;
  bool identity_;
  cv::Mat map1_, map2_;  // fixed-point maps (cv::convertMaps)
};

// The rectification a robot applies with its calibration (intrinsics K and
// distortion d, as it believes them): rectified(u, v) = distorted(where its
// lens model puts the ray of (u, v)); the rectified image is a pinhole image
// with intrinsics K.
class Rectification {
 public:
  Rectification(const CameraIntrinsics& K, const DistortionCoeffs& d);
  bool identity() const { return identity_; }
  void apply(const cv::Mat& distorted, cv::Mat& rectified) const;

 private:
  bool identity_;
  cv::Mat map1_, map2_;
};

// OpenCV's 1 x 5 coefficient row for a DistortionCoeffs.
cv::Mat distortionRow(const DistortionCoeffs& d);

}  // namespace reemvs
