#include "reemvs/control/pbvs.hpp"

#include <cmath>

namespace reemvs {

Pose relativeToGoal(const Pose& oMmstar, const Pose& cMo, const Pose& cMm) {
  return oMmstar.inverse() * cMo.inverse() * cMm;
}

Mat3 thetaUInteraction(const Vec3& tu) {
  const double theta = tu.norm();
  if (theta < 1e-12) return Mat3::Identity();
  const Vec3 u = tu / theta;
  const Mat3 S = skew(u);
  const double s2 = sinc(0.5 * theta);
  return Mat3::Identity() + 0.5 * theta * S + (1.0 - sinc(theta) / (s2 * s2)) * S * S;
}

PbvsError pbvsError(const Pose& mstarMm) {
  PbvsError r;
  r.mstarMm = mstarMm;
  const Vec3 tu = thetaU(mstarMm.linear());
  r.e.head<3>() = mstarMm.translation();
  r.e.tail<3>() = tu;
  r.L.setZero();
  r.L.topLeftCorner<3, 3>() = mstarMm.linear();
  r.L.bottomRightCorner<3, 3>() = thetaUInteraction(tu);
  return r;
}

}  // namespace reemvs
