// Control laws against ViSP 3.5 as an independent oracle, and their properties.
#include <gtest/gtest.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/visual_features/vpFeaturePoint.h>
#include <visp3/visual_features/vpFeatureThetaU.h>
#include <visp3/visual_features/vpFeatureTranslation.h>
#include <visp3/vs/vpServo.h>

#include "reemvs/control/joint_limit_avoidance.hpp"
#include "reemvs/control/linalg.hpp"
#include "reemvs/control/pbvs.hpp"
#include "reemvs/control/projectors.hpp"
#include "reemvs/control/velocity_scaling.hpp"
#include "reemvs/control/gaze_task.hpp"
#include "reemvs/core/rng.hpp"

using namespace reemvs;

namespace {
// Agreement with ViSP, the oracle for features, interaction matrices and projectors.
constexpr double kOracleTol = 1e-9;

Pose randomPose(Rng& r, double max_angle = 2.5) {
  Vec3 axis(r.normal(), r.normal(), r.normal());
  axis.normalize();
  return makePose(rotationFromThetaU(max_angle * r.uniform() * axis), Vec3(r.normal(), r.normal(), r.normal()) * 0.3);
}
vpHomogeneousMatrix toVisp(const Pose& M) {
  vpHomogeneousMatrix V;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) V[i][j] = M.linear()(i, j);
    V[i][3] = M.translation()[i];
  }
  return V;
}
MatX toEigen(const vpMatrix& A) {
  MatX B(A.getRows(), A.getCols());
  for (unsigned i = 0; i < A.getRows(); ++i)
    for (unsigned j = 0; j < A.getCols(); ++j) B(i, j) = A[i][j];
  return B;
}
}  // namespace

TEST(Pbvs, ErrorAndInteractionMatrixMatchVisp) {
  Rng r(11);
  for (int i = 0; i < 100; ++i) {
    const Pose mstarMm = randomPose(r);
    const PbvsError e = pbvsError(mstarMm);
    // ViSP: the translation feature of cdMc (here m*Mm) and the thetau feature of cdRc.
    const vpHomogeneousMatrix M = toVisp(mstarMm);
    vpFeatureTranslation ft(vpFeatureTranslation::cdMc);
    ft.buildFrom(M);
    vpFeatureThetaU ftu(vpFeatureThetaU::cdRc);
    ftu.buildFrom(M);
    const MatX Lt = toEigen(ft.interaction());
    const MatX Ltu = toEigen(ftu.interaction());
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(e.e[k], ft[k], kOracleTol);
      EXPECT_NEAR(e.e[3 + k], ftu[k], kOracleTol);
    }
    EXPECT_NEAR((e.L.topRows<3>() - Lt).norm(), 0.0, kOracleTol);
    EXPECT_NEAR((e.L.bottomRows<3>() - Ltu).norm(), 0.0, kOracleTol);
  }
}

TEST(Gaze, PointInteractionMatrixMatchesVisp) {
  Rng r(12);
  for (int i = 0; i < 100; ++i) {
    const double x = r.normal() * 0.4, y = r.normal() * 0.4, Z = 0.3 + r.uniform();
    vpFeaturePoint p;
    p.buildFrom(x, y, Z);
    EXPECT_NEAR((pointInteractionMatrix(x, y, Z) - toEigen(p.interaction())).norm(), 0.0, kOracleTol);
  }
}

TEST(Projectors, ClassicalAndSwitchedLargeMatchVispServo) {
  Rng r(13);
  for (int i = 0; i < 50; ++i) {
    // A 6 x 9 task, as the hand task's J_h; an error vector whose norm spans e0..e1 and beyond.
    MatX J(6, 9);
    for (int a = 0; a < 6; ++a)
      for (int b = 0; b < 9; ++b) J(a, b) = r.normal();
    VecX e(6);
    for (int a = 0; a < 6; ++a) e[a] = r.normal();
    e *= (0.05 + 1.0 * r.uniform()) / e.norm();
    // ViSP: a generic feature whose error is e and interaction matrix is J (with eJe = I).
    vpServo task;
    task.setServo(vpServo::EYEINHAND_L_cVe_eJe);
    task.setInteractionMatrixType(vpServo::DESIRED, vpServo::PSEUDO_INVERSE);
    vpMatrix eJe(6, 9);
    for (int a = 0; a < 6; ++a)
      for (int b = 0; b < 9; ++b) eJe[a][b] = J(a, b);
    task.set_eJe(eJe);
    task.set_cVe(vpVelocityTwistMatrix());
    // Current features from a pose whose translation and thetau are e; desired features
    // at the identity (zero), and L taken at the desired features (= I): error e, Jacobian J.
    const vpHomogeneousMatrix cdMc = toVisp(makePose(rotationFromThetaU(e.tail<3>()), e.head<3>()));
    vpFeatureTranslation s(vpFeatureTranslation::cdMc), sd(vpFeatureTranslation::cdMc);
    vpFeatureThetaU stu(vpFeatureThetaU::cdRc), sdtu(vpFeatureThetaU::cdRc);
    s.buildFrom(cdMc);
    stu.buildFrom(cdMc);
    sd.buildFrom(vpHomogeneousMatrix());
    sdtu.buildFrom(vpHomogeneousMatrix());
    task.addFeature(s, sd);
    task.addFeature(stu, sdtu);
    task.setLambda(0.2);
    task.computeControlLaw();
    const MatX Jv = toEigen(task.getTaskJacobian());
    ASSERT_NEAR((Jv - J).norm(), 0.0, 1e-12) << "oracle set-up";
    const MatX Jp = pseudoInverse(J);
    ProjectorParams pc;
    pc.type = ProjectorType::Classical;
    EXPECT_NEAR((computeProjector(e, J, Jp, pc).P - toEigen(task.getI_WpW())).norm(), 0.0, kOracleTol);
    ProjectorParams pl;
    EXPECT_NEAR((computeProjector(e, J, Jp, pl).P - toEigen(task.getLargeP())).norm(), 0.0, kOracleTol);
  }
}

// One suite over every projector: the secondary task must not disturb what the projector protects.
class ProjectorProperty : public ::testing::TestWithParam<ProjectorType> {};
TEST_P(ProjectorProperty, SecondaryTaskLeavesProtectedQuantityUnchanged) {
  Rng r(14);
  for (int i = 0; i < 50; ++i) {
    MatX J(6, 9);
    for (int a = 0; a < 6; ++a)
      for (int b = 0; b < 9; ++b) J(a, b) = r.normal();
    VecX e(6), g(9);
    for (int a = 0; a < 6; ++a) e[a] = r.normal();
    for (int a = 0; a < 9; ++a) g[a] = r.normal();
    e *= 2.0;  // ||e|| > e1: the large operator fully active
    ProjectorParams p;
    p.type = GetParam();
    const Projector P = computeProjector(e, J, pseudoInverse(J), p);
    ASSERT_TRUE(P.P.allFinite());
    const VecX de = J * P.P * g;
    if (GetParam() == ProjectorType::Classical) {
      EXPECT_NEAR(de.norm(), 0.0, 1e-9);
    }
    if (GetParam() == ProjectorType::Large) {
      EXPECT_NEAR(P.blend, 1.0, 1e-12);
      EXPECT_NEAR(e.dot(de), 0.0, 1e-9);  // d||e||^2/dt unchanged by P g
      EXPECT_GT(de.norm(), 1e-3);        // ... while single components do change
    }
    if (GetParam() == ProjectorType::None) {
      EXPECT_EQ(P.P.norm(), 0.0);
    }
  }
}
INSTANTIATE_TEST_SUITE_P(AllProjectors, ProjectorProperty,
                         ::testing::Values(ProjectorType::None, ProjectorType::Classical, ProjectorType::Large));

TEST(Projectors, LargeOperatorNeverNonFiniteNearZeroError) {
  MatX J = MatX::Random(6, 9);
  for (double s : {1e-3, 1e-9, 1e-200, 0.0}) {
    VecX e = VecX::Constant(6, s);
    const Projector P = computeProjector(e, J, pseudoInverse(J), ProjectorParams{});
    EXPECT_TRUE(P.P.allFinite()) << s;
    EXPECT_EQ(P.blend, 0.0) << s;
  }
}

TEST(JointLimitAvoidance, CriticalZoneActsEvenWhenPrimaryTaskDominates) {
  // ViSP 3.5.0's secondaryTaskJointLimitAvoidance skips joint i when
  // b = |qdot1_i| / |(P g_i)_i| >= 1.  Here the joint is in its critical zone,
  // driven toward its upper limit with b > 1: the skipping behaviour would
  // return zero and let the joint reach its limit.
  const int n = 3;
  VecX qmin = VecX::Zero(n), qmax = VecX::Ones(n);
  VecX q(n);
  q << 0.5, 0.98, 0.5;  // joint 1 beyond l1max = 0.9 + 0.03
  VecX qdot1(n);
  qdot1 << 0.0, 0.5, 0.0;
  const MatX P = 0.3 * MatX::Identity(n, n);  // (P g_1)_1 = 0.3 < |qdot1_1|: b = 1.67
  const JlaResult r = jointLimitAvoidance(q, qdot1, qmin, qmax, P, JlaParams{});
  EXPECT_EQ(r.activation[1], 1.0);
  const double qdot = qdot1[1] + r.qdot2[1];
  // The joint moves away from its limit at lambda_tune |qdot1| (ref. [14]).
  EXPECT_NEAR(qdot, -JlaParams{}.lambda_tune * qdot1[1], 1e-12);
  EXPECT_EQ(r.qdot2[0], 0.0);
}

TEST(JointLimitAvoidance, ZonesAndSigmoid) {
  const JlaParams p;
  EXPECT_EQ(jlaActivation(0.5, 0, 1, p), 0.0);
  EXPECT_EQ(jlaActivation(0.99, 0, 1, p), 1.0);
  EXPECT_NEAR(jlaActivation(0.9 + 0.015, 0, 1, p), 0.5, 1e-12);  // mid-transition: sigmoid 1/2
  EXPECT_NEAR(jlaActivation(0.1 - 0.015, 0, 1, p), 0.5, 1e-12);
}

TEST(VelocityScaling, BoundsHoldAndDirectionIsKept) {
  Rng r(15);
  for (int i = 0; i < 100; ++i) {
    VecX v(9), b = VecX::Constant(9, 0.2);
    for (int k = 0; k < 9; ++k) v[k] = r.normal();
    const ScaledVelocity s = scaleToBounds(v, b);
    EXPECT_LE(s.qdot.cwiseAbs().maxCoeff(), 0.2 + 1e-15);
    EXPECT_NEAR((s.qdot.normalized() - v.normalized()).norm(), 0.0, 1e-12);
  }
  VecX bad = VecX::Zero(3);
  bad[1] = std::nan("");
  const ScaledVelocity s = scaleToBounds(bad, VecX::Ones(3));
  EXPECT_FALSE(s.finite);
  EXPECT_TRUE(s.qdot.allFinite());
  EXPECT_EQ(s.qdot.norm(), 0.0);
}

TEST(Pbvs, ThetaUInteractionMatchesFiniteDifferences) {
  // d/dt thetau(m*Rm) for the rotation of {m} at w (expressed in {m}): m*Rm(t) = R0 exp([w]x t).
  Rng r(16);
  constexpr double kStep = 1e-6;
  for (int i = 0; i < 50; ++i) {
    const Vec3 tu = Vec3(r.normal(), r.normal(), r.normal()).normalized() * 2.8 * r.uniform();
    const Vec3 w(r.normal(), r.normal(), r.normal());
    const Mat3 R0 = rotationFromThetaU(tu);
    const Vec3 fd = (thetaU(R0 * rotationFromThetaU(w * kStep)) - thetaU(R0 * rotationFromThetaU(-w * kStep))) / (2 * kStep);
    EXPECT_NEAR((thetaUInteraction(tu) * w - fd).norm(), 0.0, 1e-6);
  }
}
