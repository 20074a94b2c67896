#include "reemvs/core/pose.hpp"

#include <algorithm>
#include <cmath>

namespace reemvs {

Pose makePose(const Mat3& R, const Vec3& t) {
  Pose M = Pose::Identity();
  M.linear() = R;
  M.translation() = t;
  return M;
}

Mat3 skew(const Vec3& v) {
  Mat3 S;
  S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return S;
}

double sinc(double x) {
  if (std::abs(x) < 1e-4) return 1.0 - x * x / 6.0;
  return std::sin(x) / x;
}

Vec3 thetaU(const Mat3& R) {
  // Half the skew part is sin(theta) u; the trace gives cos(theta).
  const Vec3 s(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
  const double c = std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0);
  const double sn = 0.5 * s.norm();
  const double theta = std::atan2(sn, c);
  if (theta < 0.9 * M_PI) {
    return 0.5 * s / sinc(theta);
  }
  // Near pi: u u^T = (R + I... ) / (1 - cos); take the largest diagonal column.
  const Mat3 B = (R + R.transpose()) * 0.5 - c * Mat3::Identity();  // = (1-c) u u^T
  int k = 0;
  B.diagonal().maxCoeff(&k);
  Vec3 u = B.col(k) / std::sqrt(std::max(B(k, k), 1e-300));
  u.normalize();
  if (u.dot(s) < 0.0) u = -u;  // sign from the skew part (sin theta > 0)
  return theta * u;
}

Mat3 rotationFromThetaU(const Vec3& tu) {
  const double theta = tu.norm();
  if (theta < 1e-12) return Mat3::Identity() + skew(tu);
  return Eigen::AngleAxisd(theta, tu / theta).toRotationMatrix();
}

Mat6 twistTransform(const Pose& aMb) {
  Mat6 V = Mat6::Zero();
  const Mat3 R = aMb.linear();
  V.topLeftCorner<3, 3>() = R;
  V.topRightCorner<3, 3>() = skew(aMb.translation()) * R;
  V.bottomRightCorner<3, 3>() = R;
  return V;
}

Mat3 rotationFromQuaternionXYZW(double x, double y, double z, double w) {
  Eigen::Quaterniond q(w, x, y, z);
  q.normalize();
  return q.toRotationMatrix();
}

double rotationAngle(const Mat3& aRb) { return thetaU(aRb).norm(); }

Pose poseFromMujoco(const double* pos, const double* mat) {
  Mat3 R;
  R << mat[0], mat[1], mat[2], mat[3], mat[4], mat[5], mat[6], mat[7], mat[8];
  return makePose(R, Vec3(pos[0], pos[1], pos[2]));
}

}  // namespace reemvs
