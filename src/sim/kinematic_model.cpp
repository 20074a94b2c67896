#include "reemvs/sim/kinematic_model.hpp"

#include "reemvs/sim/camera.hpp"

namespace reemvs {

KinematicModel::KinematicModel(ModelPtr nominal, const std::string& hand_site, const std::string& marker_site,
                               const std::string& camera)
    : model_(std::move(nominal)),
      robot_(*model_),
      data_(makeData(*model_)),
      hand_site_(requireId(*model_, mjOBJ_SITE, hand_site)),
      marker_site_(requireId(*model_, mjOBJ_SITE, marker_site)),
      camera_(requireId(*model_, mjOBJ_CAMERA, camera)),
      q_(VecX::Zero(robot_.size())) {
  mj_kinematics(model_.get(), data_.get());
  mj_camlight(model_.get(), data_.get());
  const Pose wMh = handPose();
  const Pose wMm = handMarkerPose();
  mVh_ = twistTransform(wMm.inverse() * wMh);
}

void KinematicModel::update(const MeasuredJoints& meas) {
  q_ = meas.q();
  robot_.setJointPositions(*data_, q_);
  computePositions(*model_, *data_);  // frames, Jacobian anchors and camera poses, as the World computes them
}

Pose KinematicModel::handPose() const {
  return poseFromMujoco(data_->site_xpos + 3 * hand_site_, data_->site_xmat + 9 * hand_site_);
}
Pose KinematicModel::handMarkerPose() const {
  return poseFromMujoco(data_->site_xpos + 3 * marker_site_, data_->site_xmat + 9 * marker_site_);
}
Pose KinematicModel::cameraPose() const { return opticalCameraPose(*data_, camera_); }

Mat6X KinematicModel::worldJacobian(const Vec3& point, int body, const JointSet& joints) const {
  // MuJoCo writes row-major 3 x nv; Eigen's MatX is column-major, so fill a row-major map.
  Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> jp(3, model_->nv), jr(3, model_->nv);
  mj_jac(model_.get(), data_.get(), jp.data(), jr.data(), point.data(), body);
  Mat6X J(6, joints.size());
  for (int k = 0; k < joints.size(); ++k) {
    const int dof = robot_.joint(joints[k]).dof_adr;
    J.block<3, 1>(0, k) = jp.col(dof);
    J.block<3, 1>(3, k) = jr.col(dof);
  }
  return J;
}

Mat6X KinematicModel::handJacobian(const JointSet& joints) const {
  const Pose wMh = handPose();
  Mat6X J = worldJacobian(wMh.translation(), model_->site_bodyid[hand_site_], joints);
  const Mat3 hRw = wMh.linear().transpose();
  J.topRows<3>() = hRw * J.topRows<3>();
  J.bottomRows<3>() = hRw * J.bottomRows<3>();
  return J;
}

Mat6X KinematicModel::cameraJacobian(const JointSet& joints) const {
  const Pose wMc = cameraPose();
  Mat6X J = worldJacobian(wMc.translation(), model_->cam_bodyid[camera_], joints);
  const Mat3 cRw = wMc.linear().transpose();
  J.topRows<3>() = cRw * J.topRows<3>();
  J.bottomRows<3>() = cRw * J.bottomRows<3>();
  return J;
}

Eigen::Matrix<double, 3, Eigen::Dynamic> KinematicModel::markerPointJacobianWorld(const JointSet& joints) const {
  const Pose wMm = handMarkerPose();
  return worldJacobian(wMm.translation(), model_->site_bodyid[marker_site_], joints).topRows<3>();
}

}  // namespace reemvs
