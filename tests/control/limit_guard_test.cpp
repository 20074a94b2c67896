// The joint-limit guard (control/limit_guard.hpp) and the head scan (control/acquisition.hpp).
#include <gtest/gtest.h>

#include <cmath>

#include "reemvs/control/acquisition.hpp"
#include "reemvs/control/limit_guard.hpp"
#include "reemvs/control/velocity_scaling.hpp"
#include "reemvs/core/rng.hpp"

using namespace reemvs;

namespace {
constexpr double kTight = 1e-12;
const LimitGuardParams kGuard{true, 0.06, 4.0};
VecX vec(std::initializer_list<double> v) {
  VecX x(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double a : v) x[i++] = a;
  return x;
}
}  // namespace

TEST(LimitGuard, BoxClosesTowardTheLimitAndServoesBackBeyondIt) {
  const VecX qmin = vec({-1, -1, -1, -1}), qmax = vec({1, 1, 1, 1});
  // Mid-range; 0.03 rad from (limit - margin); at it; 0.02 rad past it.
  const VecX q = vec({0.0, 0.91, 0.94, 0.96});
  const VelocityBox b = limitVelocityBox(q, qmin, qmax, 0.2, kGuard);
  EXPECT_NEAR(b.hi[0], 0.2, kTight);  // the velocity bound
  EXPECT_NEAR(b.lo[0], -0.2, kTight);
  EXPECT_NEAR(b.hi[1], 4.0 * 0.03, kTight);  // gain x distance, under the bound
  EXPECT_NEAR(b.hi[2], 0.0, kTight);
  EXPECT_NEAR(b.hi[3], -4.0 * 0.02, kTight);  // beyond: back toward the margin
  EXPECT_NEAR(b.lo[3], -0.2, kTight);
  for (Eigen::Index i = 0; i < q.size(); ++i) EXPECT_LE(b.lo[i], b.hi[i]);
  // The lower side mirrors it.
  const VelocityBox m = limitVelocityBox(-q, qmin, qmax, 0.2, kGuard);
  EXPECT_NEAR(m.lo[3], 4.0 * 0.02, kTight);
}

TEST(LimitGuard, PerJointMarginsMoveEachJointsPoint) {
  const VecX qmin = vec({-1, -1}), qmax = vec({1, 1});
  // The same position, 0.1 rad from the upper limit: inside a 0.06 margin, past a 0.13 one.
  const VelocityBox b = limitVelocityBox(vec({0.9, 0.9}), qmin, qmax, 0.2, kGuard, vec({0.06, 0.13}));
  EXPECT_NEAR(b.hi[0], 4.0 * 0.04, kTight);
  EXPECT_NEAR(b.hi[1], -4.0 * 0.03, kTight);
  EXPECT_THROW(limitVelocityBox(vec({0.9, 0.9}), qmin, qmax, 0.2, kGuard, vec({0.06})), std::invalid_argument);
  EXPECT_THROW(limitVelocityBox(vec({0.9, 0.9}), qmin, qmax, 0.2, kGuard, vec({0.06, -0.01})), std::invalid_argument);
}

TEST(LimitGuard, AStatedBiasBoundRaisesTheMarginToItPlusTheOvershoot) {
  RobustParams p;  // 0.06 rad on the hand's joints, 0.01 on the neck's
  EXPECT_DOUBLE_EQ(p.guardMargin("arm_right_4", false), p.limit_guard.margin);
  EXPECT_DOUBLE_EQ(p.guardMargin("head_2", true), p.neck_limit_margin);
  p.bias_bound = {{"arm_right_4", 0.04}, {"head_2", 0.04}, {"arm_right_1", 0.08}};
  EXPECT_DOUBLE_EQ(p.guardMargin("arm_right_4", false), p.limit_guard.margin);  // 0.05 < 0.06: kept
  EXPECT_DOUBLE_EQ(p.guardMargin("head_2", true), 0.04 + kGuardOvershootRad);
  EXPECT_DOUBLE_EQ(p.guardMargin("arm_right_1", false), 0.08 + kGuardOvershootRad);
  EXPECT_DOUBLE_EQ(p.guardMargin("head_1", true), p.neck_limit_margin);  // no bound stated for it
}

TEST(LimitGuard, ClipCountsTheJointsItHeld) {
  const VelocityBox b{vec({-0.2, -0.2}), vec({0.2, 0.0})};
  const GuardedVelocity g = clipToBox(vec({0.1, 0.1}), b);
  EXPECT_EQ(g.saturated, 1);
  EXPECT_NEAR(g.qdot[0], 0.1, kTight);
  EXPECT_NEAR(g.qdot[1], 0.0, kTight);
}

TEST(LimitGuard, SaturationInTheNullSpaceKeepsTheTaskWhenTheOthersCan) {
  // A 2-D task on 3 joints; joint 0 may not move toward its limit.
  MatX J(2, 3);
  J << 1, 1, 0,  //
      0, 1, 1;
  const VecX qdot = vec({0.1, 0.05, -0.05});
  const VelocityBox box{vec({-0.2, -0.2, -0.2}), vec({0.0, 0.2, 0.2})};
  const GuardedVelocity g = saturateInNullSpace(J, qdot, box);
  EXPECT_EQ(g.saturated, 1);
  EXPECT_NEAR(g.qdot[0], 0.0, kTight);
  // The task velocity is the unguarded command's: the other two joints took it up.
  EXPECT_LT((J * g.qdot - J * qdot).norm(), 1e-9);
  for (Eigen::Index i = 0; i < 3; ++i) {
    EXPECT_LE(g.qdot[i], box.hi[i] + kTight);
    EXPECT_GE(g.qdot[i], box.lo[i] - kTight);
  }
}

// Guarded before it is scaled: joint 0, pressed toward its limit (box edge
// 0), no longer sets the factor.  A 1-D task on 3 joints, the unscaled
// command [3, 0.1, 0.1] (task velocity 3.2), the bound 1 rad/s.  Scaled first
// (factor 1/3), then guarded, the two free joints would carry 1.07 of task
// velocity; guarded first, they take up the whole 3.2 (1.6 each) and the
// scaling brings them to the bound: twice the task velocity, in its direction.
TEST(LimitGuard, TheGuardBeforeTheScalingLetsTheFreeJointsSetTheFactor) {
  MatX J(1, 3);
  J << 1, 1, 1;
  const VecX qdot = vec({3.0, 0.1, 0.1});
  const double vmax = 1.0;
  const VelocityBox positions{vec({-5.0, -5.0, -5.0}), vec({0.0, 5.0, 5.0})};
  const GuardedScaled g = guardThenScale(J, qdot, positions, vmax);
  ASSERT_TRUE(g.finite);
  EXPECT_EQ(g.saturated, 1);
  EXPECT_NEAR(g.qdot[0], 0.0, kTight);
  EXPECT_NEAR(g.qdot[1], vmax, kTight);
  EXPECT_NEAR(g.qdot[2], vmax, kTight);
  EXPECT_NEAR(g.scale, 1.0 / 1.6, kTight);
  // The old order, for the record of what it cost.
  const ScaledVelocity first = scaleToBounds(qdot, VecX::Constant(3, vmax));
  const VelocityBox bounded{positions.lo.cwiseMax(-vmax), positions.hi.cwiseMin(vmax)};
  const GuardedVelocity then = saturateInNullSpace(J, first.qdot, bounded);
  EXPECT_NEAR((J * then.qdot)[0], 3.2 / 3.0, 1e-9);
  EXPECT_NEAR((J * g.qdot)[0], 2.0, 1e-9);
}

// Inside its margin a joint must move back out at the box's lower edge (> 0);
// the scaling does not cut that speed, and nothing leaves the bounded box.
TEST(LimitGuard, TheGuardBeforeTheScalingKeepsTheSpeedBackOut) {
  MatX J(1, 2);
  J << 1, 1;
  const VecX qdot = vec({0.3, 4.0});
  const VelocityBox positions{vec({0.2, -5.0}), vec({0.2, 5.0})};
  const GuardedScaled g = guardThenScale(J, qdot, positions, 1.0);
  ASSERT_TRUE(g.finite);
  EXPECT_NEAR(g.qdot[0], 0.2, kTight);
  EXPECT_LE(std::abs(g.qdot[1]), 1.0 + kTight);
  const VecX bad = vec({std::nan(""), 0.0});
  const GuardedScaled f = guardThenScale(J, bad, positions, 1.0);
  EXPECT_FALSE(f.finite);
  EXPECT_EQ(f.qdot.norm(), 0.0);
}

TEST(LimitGuard, SaturationInTheNullSpaceIsAlwaysInsideTheBox) {
  Rng rng(16, 0);
  const auto u = [&](double a, double b) { return a + (b - a) * rng.uniform(); };
  for (int trial = 0; trial < 200; ++trial) {
    MatX J(6, 9);
    for (Eigen::Index r = 0; r < 6; ++r)
      for (Eigen::Index c = 0; c < 9; ++c) J(r, c) = u(-1, 1);
    VecX qdot(9), lo(9), hi(9);
    for (Eigen::Index i = 0; i < 9; ++i) {
      qdot[i] = u(-0.2, 0.2);
      hi[i] = u(-0.05, 0.2);
      lo[i] = std::min(hi[i], u(-0.2, 0.0));
    }
    const GuardedVelocity g = saturateInNullSpace(J, qdot, VelocityBox{lo, hi});
    for (Eigen::Index i = 0; i < 9; ++i) {
      EXPECT_LE(g.qdot[i], hi[i] + kTight) << trial;
      EXPECT_GE(g.qdot[i], lo[i] - kTight) << trial;
    }
    EXPECT_TRUE(g.qdot.allFinite());
  }
}

TEST(HeadScan, VisitsTheFourCornersOfItsBoxInTurn) {
  RobustParams p;
  HeadScan scan(p);
  Vec2 head(-0.3, 0.47);
  constexpr double dt = 0.01;
  int corners_reached = 0;
  Vec2 last_target(1e9, 1e9);
  for (int k = 0; k < 6000 && corners_reached < 5; ++k) {
    const Vec2 v = scan.velocity(head, 0.2);
    EXPECT_LE(v.cwiseAbs().maxCoeff(), 0.2 + kTight);
    head += dt * v;
    for (const Vec2& c : {Vec2(p.scan_pan[0], p.scan_tilt[0]), Vec2(p.scan_pan[1], p.scan_tilt[0]),
                          Vec2(p.scan_pan[1], p.scan_tilt[1]), Vec2(p.scan_pan[0], p.scan_tilt[1])})
      if ((head - c).norm() < HeadScan::kReached && (c - last_target).norm() > 1e-9) {
        ++corners_reached;
        last_target = c;
      }
    // Never outside the box by more than one step (dt at the velocity bound).
    constexpr double kOneStep = dt * 0.2;
    EXPECT_GE(head.x(), std::min(-0.3, p.scan_pan[0]) - kOneStep - kTight);
    EXPECT_LE(head.x(), std::max(-0.3, p.scan_pan[1]) + kOneStep + kTight);
  }
  EXPECT_GE(corners_reached, 5);  // round the box and on
}

TEST(HeadScan, CoverageTimeIsTheLoopRoundItsBoxAtTheBound) {
  // From its first corner, round the box back to it: the perimeter at the
  // velocity bound (each leg moves one joint, at vmax), plus the slow approach
  // to each of the five corners reached (within 0.1 rad the speed is
  // proportional to the distance: at most (0.1 / vmax) ln(0.1 / kReached)
  // more per corner).
  RobustParams p;
  const HeadScan scan(p);
  constexpr double vmax = 0.2;
  const double perimeter = 2 * ((p.scan_pan[1] - p.scan_pan[0]) + (p.scan_tilt[1] - p.scan_tilt[0]));
  const Vec2 first(p.scan_pan[0], p.scan_tilt[1]);
  const double slow = 0.1 / vmax * std::log(0.1 / HeadScan::kReached);
  const double t0 = scan.coverageTime(first, vmax);
  EXPECT_GE(t0, (perimeter - 5 * HeadScan::kReached) / vmax);
  EXPECT_LE(t0, perimeter / vmax + 5 * slow);
  // From farther away it first travels to that corner, at the bound.
  const Vec2 away = first + Vec2(0.6, 0);
  EXPECT_NEAR(scan.coverageTime(away, vmax) - t0, 0.6 / vmax, slow);
  // Twice the bound, half the time (to the integration step).
  EXPECT_NEAR(scan.coverageTime(first, 2 * vmax), t0 / 2, 2 * HeadScan::kCoverageStepS);
  // The run's time-out: the scan and the hand's allowance, never below the configured one.
  EXPECT_DOUBLE_EQ(acquisitionTimeout(p, first, vmax), std::max(p.acquisition_timeout_s, t0 + kHandAfterScanS));
  p.acquisition_timeout_from_scan = false;
  EXPECT_DOUBLE_EQ(acquisitionTimeout(p, first, vmax), p.acquisition_timeout_s);
  p.acquisition_timeout_from_scan = true;
  p.acquisition_timeout_s = 1000;
  EXPECT_DOUBLE_EQ(acquisitionTimeout(p, first, vmax), 1000);
}
