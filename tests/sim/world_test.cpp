#include "reemvs/core/pose.hpp"
#include <gtest/gtest.h>
TEST(Pose, SimPlaceholder) { EXPECT_NEAR(reemvs::sinc(0.0), 1.0, 1e-15); }
