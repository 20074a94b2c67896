#include "reemvs/control/hand_view.hpp"

#include <algorithm>
#include <cmath>

namespace reemvs {

namespace {
// grad of 1/2 max(0, theta - theta0)^2 for one marker (normal n, unit vector
// d to the camera, distance r, all in {c}); zero below the threshold, and for
// a marker that does not face the camera (theta >= 90 deg: its gradient would
// turn it further round the back).
VecX incidenceDescent(double theta, const Vec3& n, const Vec3& d, double r, const KinematicModel& model,
                      const JointSet& joints, double threshold_rad) {
  if (theta <= threshold_rad || theta >= M_PI / 2) return VecX::Zero(joints.size());
  const Mat3 across = Mat3::Identity() - d * d.transpose();
  const Eigen::Matrix<double, 3, Eigen::Dynamic> Jv = model.cameraJacobian(joints).topRows<3>();
  const VecX grad_theta = -(Jv.transpose() * (across * n)) / (r * std::sin(theta));
  return (theta - threshold_rad) * grad_theta;
}
}  // namespace

HandView handViewGradient(const Pose& cMm, const std::vector<Pose>& faces, const KinematicModel& model,
                          const JointSet& joints, double threshold_rad) {
  HandView out;
  out.gradient = VecX::Zero(joints.size());
  out.incidence_rad = M_PI;
  Vec3 n = Vec3::Zero(), d = Vec3::Zero();
  double r = 0;
  for (size_t k = 0; k < faces.size(); ++k) {
    const Pose cMx = cMm * faces[k];
    const double dist = cMx.translation().norm();
    if (!(dist > 1e-6)) continue;
    const Vec3 to_camera = -cMx.translation() / dist;
    const Vec3 normal = cMx.linear().col(2);
    const double theta = std::acos(std::clamp(normal.dot(to_camera), -1.0, 1.0));
    if (theta < out.incidence_rad) {
      out.incidence_rad = theta, out.face = static_cast<int>(k);
      n = normal, d = to_camera, r = dist;
    }
  }
  if (out.face >= 0) out.gradient = incidenceDescent(out.incidence_rad, n, d, r, model, joints, threshold_rad);
  return out;
}

VecX markerViewGradient(const Pose& cMx, const KinematicModel& model, const JointSet& joints, double threshold_rad) {
  const double r = cMx.translation().norm();
  if (!(r > 1e-6)) return VecX::Zero(joints.size());
  const Vec3 d = -cMx.translation() / r, n = cMx.linear().col(2);
  const double theta = std::acos(std::clamp(n.dot(d), -1.0, 1.0));
  return incidenceDescent(theta, n, d, r, model, joints, threshold_rad);
}

}  // namespace reemvs
