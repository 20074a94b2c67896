#pragma once
// A bare test scene for perception and rendering: a camera at the world origin,
// the two ArUco plates and an occluder on mocap bodies, and a small emissive
// sphere.  Each marker body's frame is its ArUco frame (the plate's +z face,
// where MuJoCo 2.2.2 shows a 2-D texture).  Poses are set in the camera's
// optical frame (z forward, y down).
#include <mujoco/mujoco.h>

#include <filesystem>
#include <string>

#include "reemvs/core/pose.hpp"
#include "reemvs/perception/marker_layout.hpp"
#include "reemvs/sim/camera.hpp"
#include "reemvs/sim/mujoco.hpp"
#include "reemvs/sim/renderer.hpp"

namespace reemvs::testing {

struct RigOptions {
  std::string texture_dir;         // where aruco_<id>.png are (models/markers by default)
  std::string hand_plate_euler = "0 0 0";  // plate geom orientation in its marker frame (mistakes show here)
  double light_scale = 1.0;                // the headlight's ambient and diffuse terms times this
};

class MarkerRig {
 public:
  static constexpr int kWidth = 656, kHeight = 492;

  explicit MarkerRig(const RigOptions& opt = {});
  const mjModel& model() const { return *model_; }
  mjData& data() { return *data_; }
  const CameraIntrinsics& intrinsics() const { return K_; }
  MarkerSpec handSpec() const;
  MarkerSpec objectSpec() const;

  // Place body "hand" / "object" / "occluder" / "ball" at cMx (optical frame of the camera).
  void place(const std::string& body, const Pose& cMx);
  // Ground truth of a body's frame in the optical frame.
  Pose truth(const std::string& body) const;
  // Move a body far out of view.
  void park(const std::string& body);
  const cv::Mat& render(const RenderFlags& flags = {});

 private:
  ModelPtr model_;
  DataPtr data_;
  int cam_ = -1;
  CameraIntrinsics K_;
  Pose wMc_;
  std::unique_ptr<OffscreenRenderer> renderer_;
};

// Marker facing the camera (its z toward the camera, its y up in the image) at
// distance `z` on the optical axis, tilted by `tilt` about the axis in its
// plane at angle `axis_angle` from its x, and turned by `roll` about its normal.
Pose facingPose(const Vec3& cPm, double tilt, double axis_angle, double roll);

}  // namespace reemvs::testing
