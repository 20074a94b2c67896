#pragma once
// Poses, rotations and twists, in the paper's and ViSP's notation:
// aMb is the pose of frame b in frame a (a 4x4 homogeneous transform),
// aVb the 6x6 velocity twist transform that maps a twist (v, w) expressed in
// b to the same rigid motion expressed in a.  Twists are ordered (v, w).
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace reemvs {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using VecX = Eigen::VectorXd;
using Mat3 = Eigen::Matrix3d;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using MatX = Eigen::MatrixXd;
using Mat6X = Eigen::Matrix<double, 6, Eigen::Dynamic>;
using Pose = Eigen::Isometry3d;

// Make a pose from a rotation and a translation.
Pose makePose(const Mat3& R, const Vec3& t);

// Skew-symmetric matrix [v]x, such that [v]x w = v x w.
Mat3 skew(const Vec3& v);

// sin(x)/x, continuous at 0.
double sinc(double x);

// The axis-angle vector theta*u of a rotation matrix, theta in [0, pi].
// Accurate near 0 and near pi.
Vec3 thetaU(const Mat3& R);

// The rotation matrix of an axis-angle vector theta*u (Rodrigues).
Mat3 rotationFromThetaU(const Vec3& tu);

// aVb = [aRb  [atb]x aRb; 0  aRb] for aMb.
Mat6 twistTransform(const Pose& aMb);

// Rotation from a quaternion given as (x, y, z, w), normalised first.
Mat3 rotationFromQuaternionXYZW(double x, double y, double z, double w);

// Geodesic angle between two rotations, in [0, pi].
double rotationAngle(const Mat3& aRb);

// Pose from MuJoCo's xpos (3) and xmat (9, row-major).
Pose poseFromMujoco(const double* pos, const double* mat);

}  // namespace reemvs
