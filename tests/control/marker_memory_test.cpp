// The memories' gate (control/acquisition.hpp, MarkerMemory): a detection that
// disagrees with what a memory holds is not taken, until enough in a row agree.
#include <gtest/gtest.h>

#include "reemvs/control/acquisition.hpp"

using namespace reemvs;

namespace {
Pose at(double x, double turn_deg = 0) {
  return makePose(Eigen::AngleAxisd(turn_deg * M_PI / 180, Vec3::UnitX()).toRotationMatrix(), Vec3(x, 0.1, 0.5));
}
}  // namespace

TEST(MarkerMemory, TakesWhatAgreesAndHoldsAgainstOneImagesFlip) {
  MarkerMemory m;
  EXPECT_FALSE(m.value().has_value());
  EXPECT_TRUE(m.offer(at(0.30), true));  // the first detection: nothing to disagree with
  EXPECT_TRUE(m.offer(at(0.31, 5), true));  // 1 cm, 5 deg: within 3 cm / 10 deg
  EXPECT_NEAR(m.value()->translation().x(), 0.31, 1e-12);
  // One image's pose flipped (60 deg): not taken, the memory unchanged.
  EXPECT_FALSE(m.offer(at(0.31, 65), true));
  EXPECT_NEAR(m.value()->translation().x(), 0.31, 1e-12);
  // Back to agreeing: taken again, and the outlier forgotten.
  EXPECT_TRUE(m.offer(at(0.312, 5), true));
  // 5 cm off, in kConfirmDetections agreeing images: taken at the last of them.
  for (int k = 1; k < MarkerMemory::kConfirmDetections; ++k) EXPECT_FALSE(m.offer(at(0.36 + 0.001 * k, 5), true)) << k;
  EXPECT_TRUE(m.offer(at(0.36 + 0.001 * MarkerMemory::kConfirmDetections, 5), true));
  EXPECT_NEAR(m.value()->translation().x(), 0.36 + 0.001 * MarkerMemory::kConfirmDetections, 1e-12);
}

TEST(MarkerMemory, OutliersThatDisagreeWithEachOtherAreNeverTaken) {
  MarkerMemory m;
  m.offer(at(0.30), true);
  for (int k = 0; k < 10; ++k) EXPECT_FALSE(m.offer(at(0.30, k % 2 ? 60 : -60), true)) << k;
  EXPECT_NEAR(rotationAngle(m.value()->linear()), 0.0, 1e-12);
}

TEST(MarkerMemory, WithoutTheGateTheMemoryIsTheLastDetection) {
  MarkerMemory m;
  m.offer(at(0.30), false);
  EXPECT_TRUE(m.offer(at(0.30, 65), false));
  EXPECT_NEAR(rotationAngle(m.value()->linear()), 65 * M_PI / 180, 1e-12);
}
