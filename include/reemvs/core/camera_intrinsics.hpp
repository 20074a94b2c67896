#pragma once
// A pinhole camera's intrinsics, in pixels, OpenCV's convention (the centre
// of pixel (u, v) at integer (u, v)).  The camera model that makes them from
// an MJCF camera is sim/camera.hpp; OpenCV's matrix of them, cameraMatrix().
#include "reemvs/core/pose.hpp"

namespace reemvs {

struct CameraIntrinsics {
  int width = 0, height = 0;  // px
  double fx = 0, fy = 0, cx = 0, cy = 0;  // px

  // Pixel of a point in the optical frame (z > 0).
  Vec2 project(const Vec3& cP) const { return {fx * cP.x() / cP.z() + cx, fy * cP.y() / cP.z() + cy}; }
  // Normalised coordinates (x, y) of a pixel.
  Vec2 normalise(const Vec2& px) const { return {(px.x() - cx) / fx, (px.y() - cy) / fy}; }
  // The 3 x 3 matrix K.
  Mat3 matrix() const {
    Mat3 k;
    k << fx, 0, cx, 0, fy, cy, 0, 0, 1;
    return k;
  }
};

}  // namespace reemvs
