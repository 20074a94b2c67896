#include "reemvs/control/hand_view.hpp"

#include <algorithm>
#include <cmath>

namespace reemvs {

namespace {
// A marker at cMx: its normal n, the unit vector d to the camera, their
// distance r and the incidence; false when it sits at the camera's centre.
constexpr double kAtTheCameraM = 1e-6;  // closer than a micrometre: no line of sight to speak of
struct Sight {
  Vec3 n, d;
  double r, theta;
};
bool sightOf(const Pose& cMx, Sight& s) {
  s.r = cMx.translation().norm();
  if (!(s.r > kAtTheCameraM)) return false;
  s.d = -cMx.translation() / s.r;
  s.n = cMx.linear().col(2);
  s.theta = std::acos(std::clamp(s.n.dot(s.d), -1.0, 1.0));
  return true;
}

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

double gateShortfallRad(const std::vector<double>& gates_rad, size_t k) {
  if (k >= gates_rad.size()) return 0.0;
  return *std::max_element(gates_rad.begin(), gates_rad.end()) - gates_rad[k];
}

HandView handViewGradient(const Pose& cMm, const std::vector<Pose>& faces, const KinematicModel& model,
                          const JointSet& joints, double threshold_rad, const std::vector<double>& gates_rad) {
  HandView out;
  out.gradient = VecX::Zero(joints.size());
  out.incidence_rad = M_PI;
  Sight best{};
  double best_counted = M_PI, best_shortfall = 0;
  for (size_t k = 0; k < faces.size(); ++k) {
    Sight s{};
    const double shortfall = gateShortfallRad(gates_rad, k);
    if (sightOf(cMm * faces[k], s) && s.theta + shortfall < best_counted) {
      best_counted = s.theta + shortfall, best_shortfall = shortfall;
      out.incidence_rad = s.theta, out.face = static_cast<int>(k);
      best = s;
    }
  }
  // The face's own threshold, its gate's shortfall below the set's widest
  // gate taken off, never below square-on (a hand_view_deg under the
  // shortfall would push the face through its normal and back).
  if (out.face >= 0)
    out.gradient = incidenceDescent(best.theta, best.n, best.d, best.r, model, joints,
                                    std::max(0.0, threshold_rad - best_shortfall));
  return out;
}

VecX markerViewGradient(const Pose& cMx, const KinematicModel& model, const JointSet& joints, double threshold_rad) {
  Sight s{};
  if (!sightOf(cMx, s)) return VecX::Zero(joints.size());
  return incidenceDescent(s.theta, s.n, s.d, s.r, model, joints, threshold_rad);
}

}  // namespace reemvs
