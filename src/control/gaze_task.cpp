#include "reemvs/control/gaze_task.hpp"

#include "reemvs/control/linalg.hpp"
#include "reemvs/control/velocity_scaling.hpp"

namespace reemvs {

Eigen::Matrix<double, 2, 6> pointInteractionMatrix(double x, double y, double Z) {
  Eigen::Matrix<double, 2, 6> L;
  L << -1.0 / Z, 0.0, x / Z, x * y, -(1.0 + x * x), y,  //
      0.0, -1.0 / Z, y / Z, 1.0 + y * y, -x * y, -x;
  return L;
}

GazeCommand computeGazeCommand(const Vec3& cPm, const Vec3& cPo, const KinematicModel& model,
                               const JointSet& hand_joints, const VecX& qdot_h, const GazeTaskParams& p) {
  GazeCommand out;
  const Vec3 mid = 0.5 * (cPm + cPo);
  out.depth = mid.z();
  const int nn = p.joints.size();
  if (!(mid.z() > 1e-6) || !mid.allFinite()) {
    out.qdot = VecX::Zero(nn);
    out.finite = false;
    out.scale = 0.0;
    return out;
  }
  out.s = Vec2(mid.x() / mid.z(), mid.y() / mid.z());
  out.e = out.s - p.desired;
  const auto L = pointInteractionMatrix(out.s.x(), out.s.y(), mid.z());

  const MatX Jn = L * model.cameraJacobian(p.joints);
  Vec2 rhs = -p.lambda * out.e;
  if (p.feed_forward != FeedForward::None && hand_joints.size() > 0) {
    // J_t qdot_t: the camera moves with the torso joints among the hand task's
    // joints; the arm joints' columns of the camera Jacobian are zero, so the
    // whole hand-joint velocity can be used as it is (no per-cycle subset).
    rhs -= L * (model.cameraJacobian(hand_joints) * qdot_h);
    if (p.feed_forward == FeedForward::TorsoArm) {
      // The midpoint moves at half the hand-marker origin's velocity (eq. 10, J_h).
      const Mat3 cRw = model.cameraPose().linear().transpose();
      const MatX Jh = -0.5 * L.leftCols<3>() * cRw * model.markerPointJacobianWorld(hand_joints);
      rhs -= Jh * qdot_h;
    }
  }
  const VecX qdot = pseudoInverse(Jn) * rhs;
  const ScaledVelocity sc = scaleToBounds(qdot, VecX::Constant(nn, p.max_velocity));
  out.qdot = sc.qdot;
  out.scale = sc.factor;
  out.finite = sc.finite;
  return out;
}

}  // namespace reemvs
