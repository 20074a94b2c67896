#pragma once
// The controller's kinematic model: the nominal model with its own mjData,
// set from encoder readings only.  This is the robot's *belief* ("hat"
// estimates of the paper): with encoder bias, every pose and Jacobian here
// differs from the truth, as on the real REEM (paper, Fig. 12).
//
// It cannot read the true world: it is built from a compiled model, never from
// a World or an mjData, and its only input is MeasuredJoints.
#include <string>

#include "reemvs/core/joints.hpp"
#include "reemvs/core/pose.hpp"
#include "reemvs/sim/encoder.hpp"
#include "reemvs/sim/mujoco.hpp"
#include "reemvs/sim/robot.hpp"

namespace reemvs {

class KinematicModel {
 public:
  // `nominal`: the model the robot believes in (the same MJCF by default).
  // `hand_site`, `marker_site`: the hand frame {h} and the hand-marker frame {m};
  // `camera`: the head camera.
  KinematicModel(ModelPtr nominal, const std::string& hand_site = "arm_right_tool",
                 const std::string& marker_site = "hand_marker", const std::string& camera = "head_camera");

  // Set the believed configuration.
  void update(const MeasuredJoints& q);
  const VecX& q() const { return q_; }

  const Robot& robot() const { return robot_; }
  const mjModel& model() const { return *model_; }
  // The nominal model's state at the believed configuration (positions and
  // the quantities update computes): for rays against the robot's own body.
  const mjData& data() const { return *data_; }

  // Believed poses in the world (base) frame.
  Pose handPose() const;        // wMh
  Pose handMarkerPose() const;  // wMm
  Pose cameraPose() const;      // wMc, optical frame (z forward, y down)
  // mVh: constant twist transform from the hand frame to the marker frame.
  Mat6 markerFromHandTwist() const { return mVh_; }

  // hJ(q_set): Jacobian of the hand frame, twist (v, w) expressed in {h}.
  Mat6X handJacobian(const JointSet& joints) const;
  // cJ(q_set): Jacobian of the camera optical frame, twist expressed in {c}.
  Mat6X cameraJacobian(const JointSet& joints) const;
  // Linear-velocity Jacobian of the hand-marker origin, expressed in the world frame.
  Eigen::Matrix<double, 3, Eigen::Dynamic> markerPointJacobianWorld(const JointSet& joints) const;

  int handSite() const { return hand_site_; }
  int markerSite() const { return marker_site_; }
  int camera() const { return camera_; }

 private:
  // Jacobian (world frame, rows v then w) of a point attached to body `body`, restricted to joints.
  Mat6X worldJacobian(const Vec3& point, int body, const JointSet& joints) const;

  ModelPtr model_;
  Robot robot_;
  DataPtr data_;
  int hand_site_, marker_site_, camera_;
  Mat6 mVh_;
  VecX q_;
};

}  // namespace reemvs
