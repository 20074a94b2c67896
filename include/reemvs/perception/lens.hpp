#pragma once
// Lens distortion of the head camera (a camera that behaves like a real
// one): the radial-tangential model of OpenCV (Brown-Conrady: k1, k2,
// p1, p2, k3) applied to the rendered pinhole image with a remap; the robot
// then rectifies the image with its own calibration (Rectification, as ROS's
// image_proc does) and detects on the rectified image with its believed
// pinhole intrinsics.  Each map is computed once; applying one is one
// cv::remap per frame.  With nothing between them that is not linear in the
// image (no JPEG), the two are one remap (LensThenRectification): the
// rectified pixel's source in the rendered image, the lens's map read where
// the rectification's points; one resampling of the render instead of two
// (a real camera samples the optical image once and the robot resamples it
// once: the render's second resampling was the simulation's own blur), at
// half the cost.
#include <opencv2/core.hpp>

#include "reemvs/core/pose.hpp"
#include "reemvs/perception/bayer.hpp"
#include "reemvs/sim/camera.hpp"
#include "reemvs/perception/image_params.hpp"

namespace reemvs {

class LensDistortion {
 public:
  LensDistortion(const CameraIntrinsics& K, const DistortionCoeffs& d);
  bool identity() const { return identity_; }
  // distorted(u, v) = ideal(the pixel whose ray the lens bends onto (u, v)), bilinear.
  void apply(const cv::Mat& ideal, cv::Mat& distorted) const;
  // Where the lens puts the ideal image's pixel p (for tests and overlays).
  Vec2 distortPixel(const Vec2& p) const;
  // For each distorted pixel, its source in the ideal image (CV_32FC2; empty when identity).
  const cv::Mat& sourceMap() const { return source_; }
  // The same remap straight onto a Bayer mosaic (bayer.hpp; empty when identity).
  MosaicRemap mosaicRemap(BayerPattern p) const;

 private:
  CameraIntrinsics K_;
  DistortionCoeffs d_;
  bool identity_;
  cv::Mat source_;       // float map
  cv::Mat map1_, map2_;  // the same, fixed-point (cv::convertMaps)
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
  // For each rectified pixel, its source in the distorted image (CV_32FC2; empty when identity).
  const cv::Mat& sourceMap() const { return source_; }

 private:
  bool identity_;
  cv::Mat source_;
  cv::Mat map1_, map2_;
};

// The lens, then the rectification, as one remap (see above): rectified(p) =
// ideal(lens source at (rectification source at p)), bilinear; black where
// either map leaves its image.
class LensThenRectification {
 public:
  LensThenRectification(const LensDistortion& lens, const Rectification& rectification);
  bool identity() const { return map1_.empty(); }
  void apply(const cv::Mat& ideal, cv::Mat& rectified) const;
  // The same remap straight onto a Bayer mosaic (bayer.hpp; empty when identity).
  MosaicRemap mosaicRemap(BayerPattern p) const;

 private:
  cv::Mat map1_, map2_;  // fixed-point
};

// OpenCV's 1 x 5 coefficient row for a DistortionCoeffs.
cv::Mat distortionRow(const DistortionCoeffs& d);

}  // namespace reemvs
