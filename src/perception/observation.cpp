#include "reemvs/perception/observation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace reemvs {

double incidenceDeg(const Pose& cMx) {
  const Vec3 to_camera = -cMx.translation().normalized();
  return std::acos(std::clamp(cMx.linear().col(2).dot(to_camera), -1.0, 1.0)) * 180.0 / M_PI;
}

double viewAngleDeg(const Pose& cMx, ViewAngle a) {
  if (a == ViewAngle::Incidence) return incidenceDeg(cMx);
  const Vec3 v = cMx.linear().transpose() * -cMx.translation().normalized();  // to the camera, marker frame
  return std::atan2(std::abs(a == ViewAngle::AlongX ? v.x() : v.y()), v.z()) * 180.0 / M_PI;
}

double borderMargin(const std::array<ImagePoint, 4>& c, int width, int height) {
  double m = std::numeric_limits<double>::infinity();
  for (const auto& p : c) {
    m = std::min({m, static_cast<double>(p.x), static_cast<double>(p.y), width - 1.0 - p.x, height - 1.0 - p.y});
  }
  return m;
}

}  // namespace reemvs
