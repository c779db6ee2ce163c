// Tests of the wheel assembly (models/wheels): factories and validation, the least-norm
// distribution every layer uses, and the actuator logic (deadband, saturation, quantization,
// momentum saturation). Moved from dynamics_test.cpp with the module.
#include "acsroute/models/wheels.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace acsroute {
namespace {

const double kPyramidElevation = std::atan(1.0 / std::sqrt(2.0));  // A A^T = 4/3 I

TEST(WheelAllocation, ThreeAxisInvertsExactlyWithinLimits) {
  // A = I: tau = -(M + w x h) and the applied torque is the commanded one; rounding on 1e-4 N m.
  const WheelAssembly wa = WheelAssembly::ThreeAxis(Wheels{});
  const Eigen::Vector3d w(0.01, -0.02, 0.03), M(1e-4, -2e-4, 3e-4);
  WheelVector h(3);
  h << 0.01, 0.02, -0.005;
  const ActuatorOutput a = AllocateWheelTorques(wa, M, w, h);
  const Eigen::Vector3d expected_tau = -(M + w.cross(Eigen::Vector3d(h)));
  EXPECT_LT((a.tau_command - expected_tau).norm(), 1e-19);
  EXPECT_EQ(a.tau, a.tau_command);
  EXPECT_LT((a.applied_B - M).norm(), 1e-19);
  EXPECT_LT(a.lost_B.norm(), 1e-19);
  EXPECT_FALSE(a.torque_saturated || a.in_deadband || a.momentum_saturated);
}

TEST(WheelAllocation, Pyramid4GivesTheLeastNormSolution) {
  // Pyramid axes a_j = (cb cos(j pi/2), cb sin(j pi/2), sb): a_0 + a_2 = a_1 + a_3, so the null
  // space of A is spanned by v = (1, -1, 1, -1). Every solution of A tau = b is tau* + s v; the
  // least-norm one is orthogonal to v and |tau* + s v|^2 = |tau*|^2 + 4 s^2.
  const WheelAssembly wa = WheelAssembly::Pyramid4(Wheels{}, kPyramidElevation);
  const Eigen::Vector3d w(0.02, 0.01, -0.03), M(2e-4, -1e-4, 3e-4);
  WheelVector h(4);
  h << 0.01, -0.01, 0.02, 0.0;
  const ActuatorOutput a = AllocateWheelTorques(wa, M, w, h);
  const Eigen::Vector3d b = -(M + w.cross(wa.axes_B * h));
  EXPECT_LT((wa.axes_B * a.tau_command - b).norm(), 1e-19);  // rounding on 1e-4 N m
  WheelVector v(4);
  v << 1, -1, 1, -1;
  EXPECT_LT((wa.axes_B * v).norm(), 1e-15);
  EXPECT_LT(std::abs(a.tau_command.dot(v)), 1e-19);
  for (double s : {1e-6, -1e-6}) {
    const WheelVector other = a.tau_command + s * v;
    EXPECT_LT((wa.axes_B * other - b).norm(), 1e-19);  // also a solution
    EXPECT_GT(other.norm(), a.tau_command.norm());
    EXPECT_NEAR(other.squaredNorm() - a.tau_command.squaredNorm(), 4 * s * s, 1e-20);
  }
  EXPECT_LT((a.applied_B - M).norm(), 1e-19);
  // A A^T = 4/3 I at this elevation: equal capability about every body axis.
  const Eigen::Matrix3d AAt = wa.axes_B * wa.axes_B.transpose();
  EXPECT_LT((AAt - 4.0 / 3 * Eigen::Matrix3d::Identity()).norm(), 1e-15);
}

TEST(WheelAllocation, DeadbandZeroesSmallCommands) {
  // Deadband 0.1 uN m. x: 50 nN m is realised as 0 (flagged); y: 0.2 mN m passes; z: a zero
  // command is not a deadband event.
  const WheelAssembly wa = WheelAssembly::ThreeAxis(Wheels{});
  const WheelVector h = WheelVector::Zero(3);
  const ActuatorOutput a =
      AllocateWheelTorques(wa, Eigen::Vector3d(5e-8, 2e-4, 0.0), Eigen::Vector3d::Zero(), h);
  EXPECT_TRUE(a.in_deadband);
  EXPECT_EQ(a.tau[0], 0.0);
  EXPECT_EQ(a.tau[1], -2e-4);
  EXPECT_EQ(a.tau[2], 0.0);
  EXPECT_EQ(a.applied_B, Eigen::Vector3d(0.0, 2e-4, 0.0));
  EXPECT_EQ(a.lost_B, Eigen::Vector3d(5e-8, 0.0, 0.0));
  EXPECT_FALSE(a.torque_saturated || a.momentum_saturated);
  const ActuatorOutput b =
      AllocateWheelTorques(wa, Eigen::Vector3d(0.0, 2e-4, 0.0), Eigen::Vector3d::Zero(), h);
  EXPECT_FALSE(b.in_deadband);
}

TEST(WheelAllocation, SaturationClipsAtMaxTorque) {
  const WheelAssembly wa = WheelAssembly::ThreeAxis(Wheels{});  // 1 mN m
  const ActuatorOutput a = AllocateWheelTorques(wa, Eigen::Vector3d(3e-3, -5e-4, -2e-3),
                                                Eigen::Vector3d::Zero(), WheelVector::Zero(3));
  EXPECT_TRUE(a.torque_saturated);
  EXPECT_EQ(a.tau_command, Eigen::Vector3d(-3e-3, 5e-4, 2e-3));
  EXPECT_EQ(a.tau, Eigen::Vector3d(-1e-3, 5e-4, 1e-3));
  EXPECT_EQ(a.applied_B, Eigen::Vector3d(1e-3, -5e-4, -1e-3));
  EXPECT_LT((a.lost_B - Eigen::Vector3d(2e-3, 0.0, -1e-3)).norm(), 1e-18);
  EXPECT_FALSE(a.in_deadband || a.momentum_saturated);
}

TEST(WheelAllocation, QuantizationRoundsToNearestMultiple) {
  // Quantum 10 uN m: -23.4 -> -20, -12.6 -> -10, 4 -> 0 (rounded to zero, not a deadband event:
  // the deadband sees the quantized value), -6.8 -> -10 uN m (nearest, not truncation).
  WheelAssembly wa = WheelAssembly::Pyramid4(Wheels{}, kPyramidElevation);
  wa.quantization = 1e-5;
  // Drive the allocator through a command whose least-norm solution is known: with w = 0 the
  // least-norm solution of -A tau = M for M = -A tau0 is tau0 when tau0 is orthogonal to the
  // null space (1, -1, 1, -1): -23.4 + 12.6 + 4 + 6.8 = 0.
  WheelVector tau0(4);
  tau0 << -2.34e-5, -1.26e-5, 0.4e-5, -0.68e-5;
  const Eigen::Vector3d M = -(wa.axes_B * tau0);
  const ActuatorOutput a =
      AllocateWheelTorques(wa, M, Eigen::Vector3d::Zero(), WheelVector::Zero(4));
  EXPECT_LT((a.tau_command - tau0).norm(), 1e-19);
  for (int j = 0; j < 4; ++j)
    EXPECT_DOUBLE_EQ(a.tau[j], 1e-5 * std::round(tau0[j] / 1e-5)) << "wheel " << j;
  EXPECT_FALSE(a.in_deadband);
  // Quantization before the deadband: with a 15 uN m deadband, the 10 uN m level is zeroed.
  wa.min_torque = WheelVector::Constant(4, 1.5e-5);
  const ActuatorOutput b =
      AllocateWheelTorques(wa, M, Eigen::Vector3d::Zero(), WheelVector::Zero(4));
  EXPECT_TRUE(b.in_deadband);
  for (int j = 0; j < 4; ++j) {
    const double q = 1e-5 * std::round(tau0[j] / 1e-5);
    EXPECT_DOUBLE_EQ(b.tau[j], std::abs(q) < 1.5e-5 ? 0.0 : q) << "wheel " << j;
  }
}

TEST(WheelAllocation, MomentumSaturationBlocksOnlyFillingTorque) {
  // Wheel x full positive, wheel y full negative, wheel z half full. With w = 0, tau = -M.
  const WheelAssembly wa = WheelAssembly::ThreeAxis(Wheels{});  // 0.05 N m s
  WheelVector h(3);
  h << 0.05, -0.05, 0.02;
  // tau = (+, +, +): x would fill further (blocked); y unloads (allowed); z has room.
  const ActuatorOutput a =
      AllocateWheelTorques(wa, Eigen::Vector3d(-5e-4, -5e-4, -5e-4), Eigen::Vector3d::Zero(), h);
  EXPECT_TRUE(a.momentum_saturated);
  EXPECT_EQ(a.tau, Eigen::Vector3d(0.0, 5e-4, 5e-4));
  EXPECT_EQ(a.lost_B, Eigen::Vector3d(-5e-4, 0.0, 0.0));
  // tau = (-, -, -): now y is blocked and x unloads.
  const ActuatorOutput b =
      AllocateWheelTorques(wa, Eigen::Vector3d(5e-4, 5e-4, 5e-4), Eigen::Vector3d::Zero(), h);
  EXPECT_TRUE(b.momentum_saturated);
  EXPECT_EQ(b.tau, Eigen::Vector3d(-5e-4, 0.0, -5e-4));
  // Below capacity nothing is blocked.
  h << 0.049, -0.049, 0.0;
  const ActuatorOutput c =
      AllocateWheelTorques(wa, Eigen::Vector3d(-5e-4, 5e-4, 0.0), Eigen::Vector3d::Zero(), h);
  EXPECT_FALSE(c.momentum_saturated);
  EXPECT_EQ(c.tau, Eigen::Vector3d(5e-4, -5e-4, 0.0));
}

// ---------------------------------------------------------------------------------------------
// Assemblies

TEST(WheelAssembly, FactoriesAndValidation) {
  Wheels w;
  w.max_torque = 2e-3;
  const WheelAssembly three = WheelAssembly::ThreeAxis(w);
  EXPECT_EQ(three.size(), 3);
  EXPECT_EQ(Eigen::Matrix3d(three.axes_B), Eigen::Matrix3d::Identity());
  EXPECT_EQ(three.max_torque, WheelVector::Constant(3, 2e-3));
  EXPECT_NO_THROW(three.Validate());
  const WheelAssembly pyr = WheelAssembly::Pyramid4(w, kPyramidElevation);
  EXPECT_EQ(pyr.size(), 4);
  EXPECT_LT((pyr.axes_B.col(1) - Eigen::Vector3d(0, std::sqrt(2.0 / 3), std::sqrt(1.0 / 3))).norm(),
            1e-15);
  EXPECT_NO_THROW(pyr.Validate());

  auto message = [](const WheelAssembly& a) -> std::string {
    try {
      a.Validate();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no throw";
  };
  WheelAssembly bad = three;
  bad.axes_B.col(1) *= 2;
  EXPECT_EQ(message(bad), "wheels: axis 1 has norm 2: must be a unit vector");
  bad = three;
  bad.min_torque[2] = 3e-3;
  EXPECT_EQ(message(bad),
            "wheels: min_torque[2] = 0.003 N m: must be >= 0 and < max_torque = 0.002 N m");
  bad = three;
  bad.max_momentum.resize(2);
  EXPECT_EQ(message(bad), "wheels: max_momentum has 2 entries for 3 wheels");
  bad = three;
  bad.quantization = -1e-6;
  EXPECT_EQ(message(bad), "wheels: quantization = -1e-06 N m: must be >= 0");
  // Four wheels in the xy plane (elevation 0) cannot act about z.
  // (The eigenvalue is 0 up to the eigensolver's rounding: only the message's start is fixed.)
  EXPECT_EQ(message(WheelAssembly::Pyramid4(w, 0.0))
                .rfind("wheels: the axes do not span R^3 (smallest eigenvalue of A A^T = ", 0),
            0u);
  bad = three;
  bad.axes_B.resize(3, 0);
  EXPECT_EQ(message(bad), "wheels: 0 wheels: must be between 1 and 8");
}

TEST(WheelDistribution, MatrixIsTheLeastNormRightInverse) {
  // P = A^T (A A^T)^-1: A P = I (it distributes exactly) and P's rows lie in the row space of A
  // (least norm: orthogonal to the null space (1, -1, 1, -1) of the pyramid).
  const WheelAssembly wa = WheelAssembly::Pyramid4(Wheels{}, kPyramidElevation);
  const WheelMatrix P = DistributionMatrix(wa);
  ASSERT_EQ(P.rows(), 4);
  EXPECT_LT((wa.axes_B * P - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-15);
  const Eigen::Vector4d null_space(1, -1, 1, -1);
  EXPECT_LT((P.transpose() * null_space).cwiseAbs().maxCoeff(), 1e-15);
  // Three wheels along the body axes: exactly the identity (the paper's numbers are unchanged).
  EXPECT_EQ(DistributionMatrix(WheelAssembly::ThreeAxis(Wheels{})),
            WheelMatrix(Eigen::Matrix3d::Identity()));
}

TEST(WheelDistribution, CommandedTorquesAreTheAllocatorsBeforeLimits) {
  const WheelAssembly wa = WheelAssembly::Pyramid4(Wheels{1.0, 0.0, 10.0}, kPyramidElevation);
  const Eigen::Vector3d M(2e-4, -1e-4, 3e-4), w(1e-3, -2e-3, 1.1e-3);
  WheelVector h(4);
  h << 0.01, -0.02, 0.03, 0.0;
  const WheelVector tau = CommandedWheelTorques(wa, M, w, h);
  EXPECT_EQ(tau, AllocateWheelTorques(wa, M, w, h).tau_command);
  // It solves -A tau = M + w x A h.
  EXPECT_LT((-wa.axes_B * tau - (M + w.cross(wa.axes_B * h))).norm(), 1e-18);
  // Momenta: A WheelMomenta(h_B) = h_B.
  const Eigen::Vector3d h_B(0.01, -0.02, 0.005);
  EXPECT_LT((wa.axes_B * WheelMomenta(wa, h_B) - h_B).norm(), 1e-17);
}

TEST(WheelDistribution, BodyAxisCapabilityOfThePyramid) {
  // Three-axis: each axis gets its wheel's limit. Pyramid at b = atan(1/sqrt 2): A A^T = 4/3 I,
  // so P = 3/4 A^T and a torque about z needs |P_jz| = 3/4 sin b = 3/4 / sqrt 3 from every
  // wheel: capability M0 / (sqrt(3)/4) = 4 M0 / sqrt(3); about x, wheels 0 and 2 carry
  // 3/4 cos b = 3/4 sqrt(2/3): capability 4 M0 / (3 sqrt(2/3)).
  const Wheels limits{1e-3, 0.0, 0.05};
  EXPECT_EQ(BodyAxisTorqueCapability(WheelAssembly::ThreeAxis(limits)),
            Eigen::Vector3d::Constant(1e-3));
  const Eigen::Vector3d cap =
      BodyAxisTorqueCapability(WheelAssembly::Pyramid4(limits, kPyramidElevation));
  EXPECT_NEAR(cap.z(), 4e-3 / std::sqrt(3.0), 1e-15);
  EXPECT_NEAR(cap.x(), 4e-3 / (3 * std::sqrt(2.0 / 3.0)), 1e-15);
  EXPECT_NEAR(cap.y(), cap.x(), 1e-15);
}

TEST(WheelDistribution, NamesAreAxesOnlyForTheBodyAxisLayout) {
  EXPECT_EQ(WheelName(WheelAssembly::ThreeAxis(Wheels{}), 1), "y");
  EXPECT_EQ(WheelName(WheelAssembly::Pyramid4(Wheels{}, kPyramidElevation), 1), "2");
}

}  // namespace
}  // namespace acsroute
