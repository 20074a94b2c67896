#include "reemvs/core/pose.hpp"

#include <gtest/gtest.h>

#include "reemvs/core/rng.hpp"

using namespace reemvs;

// Round-off of a few double operations.
constexpr double kTol = 1e-12;

TEST(Pose, ThetaURoundTripIncludingNearPi) {
  Rng rng(7);
  for (int i = 0; i < 200; ++i) {
    Vec3 axis(rng.normal(), rng.normal(), rng.normal());
    axis.normalize();
    const double theta = (i < 20) ? M_PI - 1e-7 * i : M_PI * rng.uniform();
    const Vec3 tu = theta * axis;
    const Vec3 back = thetaU(rotationFromThetaU(tu));
    EXPECT_NEAR((rotationFromThetaU(back) - rotationFromThetaU(tu)).norm(), 0.0, 1e-9) << "theta " << theta;
    if (theta < 3.0) {
      EXPECT_NEAR((back - tu).norm(), 0.0, 1e-9);
    }
  }
}

TEST(Pose, TwistTransformMatchesHandComputedValue) {
  // aMb: rotation of +90 deg about z, translation (1, 2, 3).
  Mat3 R;
  R << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  const Pose aMb = makePose(R, Vec3(1, 2, 3));
  // A pure rotation of frame b about its own z at 1 rad/s: in a, w = (0,0,1) and the
  // velocity of a's origin point is w x (-t) = (0,0,1) x (-1,-2,-3) = (2, -1, 0).
  Vec6 vb;
  vb << 0, 0, 0, 0, 0, 1;
  const Vec6 va = twistTransform(aMb) * vb;
  EXPECT_NEAR(va[0], 2.0, kTol);
  EXPECT_NEAR(va[1], -1.0, kTol);
  EXPECT_NEAR(va[2], 0.0, kTol);
  EXPECT_NEAR(va[5], 1.0, kTol);
}

TEST(Pose, QuaternionXYZWOrder) {
  // 90 deg about x: (x, y, z, w) = (sin 45, 0, 0, cos 45).
  const Mat3 R = rotationFromQuaternionXYZW(std::sqrt(0.5), 0, 0, std::sqrt(0.5));
  EXPECT_NEAR((R * Vec3::UnitY() - Vec3::UnitZ()).norm(), 0.0, kTol);
}

TEST(Rng, SameSeedSameStreamSameNumbers) {
  Rng a(42, 3), b(42, 3), c(42, 4);
  bool differ = false;
  for (int i = 0; i < 100; ++i) {
    const double x = a.normal();
    EXPECT_EQ(x, b.normal());
    differ |= x != c.normal();
  }
  EXPECT_TRUE(differ);
}

TEST(Rng, NormalHasUnitVariance) {
  Rng r(1);
  double s = 0, s2 = 0;
  constexpr int kN = 200000;
  for (int i = 0; i < kN; ++i) {
    const double x = r.normal();
    s += x, s2 += x * x;
  }
  // 5 standard errors of the sample mean / variance at N = 2e5.
  EXPECT_NEAR(s / kN, 0.0, 5.0 / std::sqrt(kN));
  EXPECT_NEAR(s2 / kN, 1.0, 5.0 * std::sqrt(2.0 / kN));
}
