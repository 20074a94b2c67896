#include "reemvs/sim/camera.hpp"

#include <cmath>
#include <stdexcept>

namespace reemvs {

Mat3 mujocoToOpticalRotation() { return Vec3(1.0, -1.0, -1.0).asDiagonal(); }

CameraIntrinsics intrinsicsFromModel(const mjModel& m, int cam_id, int width, int height) {
  if (cam_id < 0 || cam_id >= m.ncam) throw std::invalid_argument("intrinsicsFromModel: bad camera id");
  if (width <= 0 || height <= 0) throw std::invalid_argument("intrinsicsFromModel: resolution must be > 0");
  const double fovy = m.cam_fovy[cam_id] * M_PI / 180.0;  // MJCF fovy is in degrees
  CameraIntrinsics k;
  k.width = width;
  k.height = height;
  k.fy = 0.5 * height / std::tan(0.5 * fovy);
  k.fx = k.fy;
  k.cx = 0.5 * (width - 1);
  k.cy = 0.5 * (height - 1);
  return k;
}

Pose opticalCameraPose(const mjData& d, int cam_id) {
  Pose wMmj = poseFromMujoco(d.cam_xpos + 3 * cam_id, d.cam_xmat + 9 * cam_id);
  return makePose(wMmj.linear() * mujocoToOpticalRotation(), wMmj.translation());
}

}  // namespace reemvs
