#include "marker_rig.hpp"

#include <sstream>

#include "reemvs/core/source_dir.hpp"
#include "reemvs/core/version.hpp"

namespace reemvs::testing {

namespace {
constexpr double kPlateHalf = 0.08 / kBlackSquareShare / 2.0;  // same plates as the scene: 0.08 m marker
std::string rgb(double v) {
  std::ostringstream o;
  o << v << ' ' << v << ' ' << v;
  return o.str();
}
}

MarkerRig::MarkerRig(const RigOptions& opt) {
  const std::string tex = opt.texture_dir.empty() ? std::string(kSourceDir) + "/models/markers" : opt.texture_dir;
  std::ostringstream x;
  x << "<mujoco model='marker_rig'>\n"
    << "<compiler angle='radian' texturedir='" << tex << "'/>\n"
    << "<visual><global offwidth='" << kWidth << "' offheight='" << kHeight << "'/><quality offsamples='0'/>"
    << "<headlight ambient='" << rgb(0.4 * opt.light_scale) << "' diffuse='" << rgb(0.6 * opt.light_scale)
    << "' specular='0 0 0'/></visual>\n"
    << "<asset><texture name='t582' type='2d' file='aruco_582.png'/><material name='m582' texture='t582'/>"
    << "<texture name='t26' type='2d' file='aruco_26.png'/><material name='m26' texture='t26'/>"
    << "<material name='glow' rgba='1 1 1 1' emission='1' specular='0'/></asset>\n"
    << "<worldbody>\n"
    << "<camera name='cam' pos='0 0 0' fovy='56.2905'/>\n"
    << "<body name='hand' mocap='true' pos='0 0 -5'><site name='hand_marker' size='0.005'/>"
    << "<geom name='hand_marker_plate' type='box' size='" << kPlateHalf << ' ' << kPlateHalf
    << " 0.001' pos='0 0 -0.001' euler='" << opt.hand_plate_euler
    << "' material='m582' rgba='1 1 1 1' contype='0' conaffinity='0'/></body>\n"
    << "<body name='object' mocap='true' pos='1 0 -5'><site name='object_marker' size='0.005'/>"
    << "<geom name='object_marker_plate' type='box' size='" << kPlateHalf << ' ' << kPlateHalf
    << " 0.001' pos='0 0 -0.001' material='m26' rgba='1 1 1 1' contype='0' conaffinity='0'/></body>\n"
    << "<body name='occluder' mocap='true' pos='2 0 -5'><geom type='box' size='0.03 0.1 0.005' rgba='0.3 0.3 0.3 1'"
    << " contype='0' conaffinity='0'/></body>\n"
    << "<body name='ball' mocap='true' pos='3 0 -5'><geom type='sphere' size='0.004' material='glow'"
    << " contype='0' conaffinity='0'/></body>\n"
    << "</worldbody></mujoco>\n";
  model_ = loadModelFromString(x.str(), std::filesystem::temp_directory_path());
  data_ = makeData(*model_);
  mj_forward(model_.get(), data_.get());
  cam_ = requireId(*model_, mjOBJ_CAMERA, "cam");
  K_ = intrinsicsFromModel(*model_, cam_, kWidth, kHeight);
  wMc_ = opticalCameraPose(*data_, cam_);
  renderer_ = std::make_unique<OffscreenRenderer>(*model_);
  for (const char* b : {"hand", "object", "occluder", "ball"}) park(b);  // nothing in view until placed
}

MarkerSpec MarkerRig::handSpec() const {
  return {kHandMarkerId, "hand_marker", "hand_marker_plate", markerSideFromModel(*model_, "hand_marker_plate")};
}
MarkerSpec MarkerRig::objectSpec() const {
  return {kObjectMarkerId, "object_marker", "object_marker_plate", markerSideFromModel(*model_, "object_marker_plate")};
}

void MarkerRig::place(const std::string& body, const Pose& cMx) {
  const int b = requireId(*model_, mjOBJ_BODY, body);
  const int mocap = model_->body_mocapid[b];
  const Pose wMx = wMc_ * cMx;
  const Eigen::Quaterniond q(wMx.linear());
  for (int i = 0; i < 3; ++i) data_->mocap_pos[3 * mocap + i] = wMx.translation()[i];
  data_->mocap_quat[4 * mocap + 0] = q.w();
  data_->mocap_quat[4 * mocap + 1] = q.x();
  data_->mocap_quat[4 * mocap + 2] = q.y();
  data_->mocap_quat[4 * mocap + 3] = q.z();
  mj_forward(model_.get(), data_.get());
}

Pose MarkerRig::truth(const std::string& body) const {
  const int b = requireId(*model_, mjOBJ_BODY, body);
  return wMc_.inverse() * poseFromMujoco(data_->xpos + 3 * b, data_->xmat + 9 * b);
}

void MarkerRig::park(const std::string& body) {
  place(body, makePose(Mat3::Identity(), Vec3(0, 0, -10)));  // behind the camera
}

const cv::Mat& MarkerRig::render(const RenderFlags& flags) {
  return renderer_->render(*model_, *data_, cam_, kWidth, kHeight, flags);
}

Pose facingPose(const Vec3& cPm, double tilt, double axis_angle, double roll) {
  // Facing: marker x = camera x, marker y = -camera y (up in the image), marker z = -camera z.
  const Mat3 R0 = Vec3(1, -1, -1).asDiagonal();
  const Vec3 axis(std::cos(axis_angle), std::sin(axis_angle), 0);
  const Mat3 R = R0 * Eigen::AngleAxisd(tilt, axis).toRotationMatrix() *
                 Eigen::AngleAxisd(roll, Vec3::UnitZ()).toRotationMatrix();
  return makePose(R, cPm);
}

}  // namespace reemvs::testing
