#pragma once
// The camera model, in one place: intrinsics from an MJCF camera and the
// MuJoCo-to-OpenCV camera-frame conversion.
//
// MuJoCo cameras look along -z with +y up; OpenCV and ViSP cameras look along
// +z with +y down.  The optical frame c is the MuJoCo camera frame rotated by
// pi about its x axis: cvRmj = diag(1, -1, -1).
//
// Intrinsics: MuJoCo renders a symmetric pinhole frustum of vertical field of
// view fovy over H rows, square pixels:  fy = fx = (H/2) / tan(fovy/2).  In
// OpenCV's pixel convention the centre of pixel (u, v) is at integer (u, v),
// so the optical axis falls at cx = (W-1)/2, cy = (H-1)/2 (tested against
// rendered spheres: Renderer.SphereCentroidMatchesTheCameraModel in
// tests/perception/perception_test.cpp).
#include <mujoco/mujoco.h>

#include <opencv2/core.hpp>

#include "reemvs/core/camera_intrinsics.hpp"
#include "reemvs/core/pose.hpp"

namespace reemvs {

// OpenCV's camera matrix of the intrinsics.
inline cv::Matx33d cameraMatrix(const CameraIntrinsics& k) { return {k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1}; }

// Rotation from the MuJoCo camera frame to the optical frame (and back: it is its own inverse).
Mat3 mujocoToOpticalRotation();

// Intrinsics of MJCF camera `cam_id` rendered at width x height.
CameraIntrinsics intrinsicsFromModel(const mjModel& m, int cam_id, int width, int height);

// wMc: pose of the optical frame of camera `cam_id` in the world, from d's cam_xpos/cam_xmat.
Pose opticalCameraPose(const mjData& d, int cam_id);

}  // namespace reemvs
