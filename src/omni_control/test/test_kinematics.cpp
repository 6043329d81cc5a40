#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "omni_control/kinematics.hpp"
#include "omni_description/urdf_geometry.hpp"
#include "test_helpers.hpp"

using namespace omni_control;
using omni_control::test::kL;
using omni_control::test::kRadius;
using omni_control::test::paperWheels;

TEST(Kinematics, WorldMatrixIsPaperEquationOne) {
  const OmniKinematics kin(paperWheels());
  for (double th : {0.0, 0.3, 1.2, -2.5, M_PI}) {
    const double c = std::cos(th), s = std::sin(th);
    Eigen::Matrix<double, 4, 3> paper;
    paper << c, s, kL,   //
        -c, -s, kL,      //
        s, -c, kL,       //
        -s, c, kL;
    EXPECT_TRUE(kin.worldMatrix(th).isApprox(paper, 1e-12)) << "heading " << th << "\n"
                                                            << kin.worldMatrix(th);
  }
}

// The kinematics of the real URDF, as the control loop builds them.
TEST(Kinematics, UrdfRobotGivesPaperEquationOne) {
  std::ifstream in(OMNI_URDF_PATH);
  std::stringstream urdf;
  urdf << in.rdbuf();
  ASSERT_FALSE(urdf.str().empty()) << OMNI_URDF_PATH;
  const OmniKinematics kin(
      omni_description::wheelGeometryFromUrdf(urdf.str(), omni_description::defaultWheelJoints()));
  // Rows of eq. 1 at heading 0: (1 0 l), (−1 0 l), (0 −1 l), (0 1 l).
  Eigen::Matrix<double, 4, 3> paper;
  paper << 1, 0, kL, -1, 0, kL, 0, -1, kL, 0, 1, kL;
  EXPECT_LT((kin.worldMatrix(0.0) - paper).norm(), 1e-6) << kin.worldMatrix(0.0);
}

TEST(Kinematics, JointVelocitiesAreRimSpeedsOverRadius) {
  const OmniKinematics kin(paperWheels());
  const Twist2D forward{0.2, 0.0, 0.0};
  const Eigen::VectorXd q = kin.jointVelocities(forward);
  EXPECT_NEAR(q(0), 0.2 / kRadius, 1e-12);
  EXPECT_NEAR(q(1), -0.2 / kRadius, 1e-12);
  EXPECT_NEAR(q(2), 0.0, 1e-12);
  EXPECT_NEAR(q(3), 0.0, 1e-12);
  const Eigen::VectorXd spin = kin.jointVelocities({0.0, 0.0, 1.0});
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(spin(i), kL / kRadius, 1e-12);
}

TEST(Kinematics, ForwardOfInverseIsIdentity) {
  const OmniKinematics kin(paperWheels());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int k = 0; k < 100; ++k) {
    const Twist2D t{u(rng), u(rng), u(rng)};
    const auto fk = kin.forwardFromJointVelocities(kin.jointVelocities(t));
    EXPECT_NEAR(fk.twist.vx, t.vx, 1e-12);
    EXPECT_NEAR(fk.twist.vy, t.vy, 1e-12);
    EXPECT_NEAR(fk.twist.wz, t.wz, 1e-12);
    EXPECT_LT(fk.inconsistency, 1e-12);
  }
}

TEST(Kinematics, ResidualSpaceIsTheOneOneMinusOneMinusOnePattern) {
  const OmniKinematics kin(paperWheels());
  ASSERT_EQ(kin.residualBasis().cols(), 1);
  Eigen::Vector4d pattern(1, 1, -1, -1);
  pattern.normalize();
  EXPECT_NEAR(std::abs(kin.residualBasis().col(0).dot(pattern)), 1.0, 1e-12);
}

TEST(Kinematics, OneSlippingWheelIsFlaggedSharedSlipIsNot) {
  const OmniKinematics kin(paperWheels());
  const Eigen::VectorXd rim = kin.rimSpeeds({0.3, -0.1, 0.4});
  // Wheel 2 delivers 0.1 m/s less than it should: half of that error lies along
  // (1, 1, −1, −1)/2, so the residual norm is 0.05 m/s.
  Eigen::VectorXd one_slips = rim;
  one_slips(2) -= 0.1;
  EXPECT_NEAR(kin.forwardFromRimSpeeds(one_slips).inconsistency, 0.05, 1e-12);
  // Every wheel slipping by the same 30 %: still a rigid motion, invisible here.
  EXPECT_LT(kin.forwardFromRimSpeeds(0.7 * rim).inconsistency, 1e-12);
}

TEST(Kinematics, SaturationKeepsDirection) {
  const OmniKinematics kin(paperWheels());
  const Twist2D t{0.4, 0.3, 1.5};
  Eigen::VectorXd q = kin.jointVelocities(t);
  const double peak = q.cwiseAbs().maxCoeff();
  const double scale = OmniKinematics::saturate(q, 5.0);
  EXPECT_NEAR(scale, 5.0 / peak, 1e-12);
  EXPECT_NEAR(q.cwiseAbs().maxCoeff(), 5.0, 1e-12);
  const auto fk = kin.forwardFromJointVelocities(q);
  EXPECT_NEAR(fk.twist.vx / t.vx, scale, 1e-12);
  EXPECT_NEAR(fk.twist.vy / t.vy, scale, 1e-12);
  EXPECT_NEAR(fk.twist.wz / t.wz, scale, 1e-12);
  // Below the limit nothing changes.
  Eigen::VectorXd small = kin.jointVelocities({0.01, 0, 0});
  const Eigen::VectorXd before = small;
  EXPECT_EQ(OmniKinematics::saturate(small, 5.0), 1.0);
  EXPECT_TRUE(small.isApprox(before));
}

TEST(Kinematics, ThreeWheelKiwiHasNoResidual) {
  std::vector<WheelGeometry> kiwi;
  for (int i = 0; i < 3; ++i) {
    const double a = 2.0 * M_PI * i / 3.0;
    kiwi.push_back({"w" + std::to_string(i), {0.2 * std::cos(a), 0.2 * std::sin(a)},
                    {-std::sin(a), std::cos(a)}, 0.04});
  }
  const OmniKinematics kin(kiwi);
  EXPECT_EQ(kin.residualBasis().cols(), 0);
  const Twist2D t{0.1, 0.2, -0.3};
  const auto fk = kin.forwardFromJointVelocities(kin.jointVelocities(t));
  EXPECT_NEAR(fk.twist.vy, 0.2, 1e-12);
  EXPECT_NEAR(fk.twist.wz, -0.3, 1e-12);
  EXPECT_LT(fk.inconsistency, 1e-12);
}

TEST(Kinematics, RejectsBadGeometry) {
  auto w = paperWheels();
  EXPECT_THROW(OmniKinematics({w[0], w[1]}), std::invalid_argument);
  auto zero_radius = w;
  zero_radius[1].radius = 0.0;
  EXPECT_THROW(OmniKinematics{zero_radius}, std::invalid_argument);
  auto no_direction = w;
  no_direction[2].drive_direction = {0.0, 0.0};
  EXPECT_THROW(OmniKinematics{no_direction}, std::invalid_argument);
  // All wheels pushing along x: no sideways motion possible.
  auto parallel = w;
  for (auto& wheel : parallel) wheel.drive_direction = {1.0, 0.0};
  parallel[0].position = {0.0, 0.1};
  EXPECT_THROW(OmniKinematics{parallel}, std::invalid_argument);
  const OmniKinematics kin(w);
  EXPECT_THROW(kin.forwardFromRimSpeeds(Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

TEST(Kinematics, WrapAngle) {
  EXPECT_NEAR(wrapAngle(3.0 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrapAngle(-M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrapAngle(-0.5), -0.5, 1e-12);
  EXPECT_NEAR(wrapAngle(7.0), 7.0 - 2.0 * M_PI, 1e-12);
}
