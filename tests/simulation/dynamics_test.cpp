// Tests of the plant (rigid body + reaction wheels) and of the wheel actuator model: the
// equations against hand evaluation, conservation laws and their convergence order, closed-form
// motions (axisymmetric precession, gravity-gradient pitch libration), and the allocation logic.
#include "acsroute/simulation/dynamics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "acsroute/math/angles.hpp"
#include "acsroute/math/integrators.hpp"
#include "acsroute/models/disturbances.hpp"
#include "acsroute/models/orbit.hpp"

namespace acsroute {
namespace {

const double kPyramidElevation = std::atan(1.0 / std::sqrt(2.0));  // A A^T = 4/3 I

// A general (non-diagonal) inertia: the paper's diagonal with products of inertia, so that the
// tests exercise every term of J w and w x J w.
Eigen::Matrix3d GeneralInertia() {
  Eigen::Matrix3d J;
  J << 0.7, 0.02, -0.01, 0.02, 0.579, 0.015, -0.01, 0.015, 0.5;
  return J;
}

// The plant with constant motor torques over a step and an external torque M_ext(t, state).
struct Plant {
  Eigen::Matrix3d J, J_inv;
  WheelAxes A;
  std::function<Eigen::Vector3d(double, const PlantState&)> M_ext = nullptr;

  Plant(const Eigen::Matrix3d& J_B, const WheelAxes& axes)
      : J(J_B), J_inv(J_B.inverse()), A(axes) {}

  // One RK4 step; the quaternion is renormalised in the stages and at the end (Unpack): the unit
  // sphere is invariant under the exact flow, so this changes the ODE only off the sphere and
  // keeps RK4's order.
  PlantState Step(double t, const PlantState& x, const WheelVector& tau, double h) const {
    const int n = static_cast<int>(A.cols());
    auto f = [&](double s, const PlantVector& v) {
      const PlantState y = Unpack(v, n);
      const Eigen::Vector3d M = M_ext ? M_ext(s, y) : Eigen::Vector3d::Zero();
      return PackRates(PlantDerivative(J, J_inv, A, y, tau, M));
    };
    return Unpack(Rk4Step(f, t, Pack(x), h), n);
  }
};

PlantState RigidBodyState(const Eigen::Vector3d& w, int wheels) {
  PlantState x;
  x.q_IB = Eigen::Quaterniond(Eigen::AngleAxisd(0.8, Eigen::Vector3d(1, 2, -1).normalized()));
  x.w_IB_B = w;
  x.h = WheelVector::Zero(wheels);
  return x;
}

// ---------------------------------------------------------------------------------------------
// Equations

TEST(PlantDerivative, MatchesTheEquationsOfMotion) {
  // J dw/dt = M_ext - w x (J w + A h) - A tau and dh/dt = tau, evaluated by hand; rounding on
  // terms of ~1e-3 N m: 1e-17.
  const Eigen::Matrix3d J = GeneralInertia();
  const WheelAssembly wa = WheelAssembly::Pyramid4(Wheels{}, kPyramidElevation);
  PlantState x = RigidBodyState(Eigen::Vector3d(0.05, -0.12, 0.2), 4);
  x.h << 0.01, -0.02, 0.03, 0.005;
  WheelVector tau(4);
  tau << 1e-3, -5e-4, 2e-4, -8e-4;
  const Eigen::Vector3d M_ext(1e-6, -2e-6, 3e-6);
  const PlantRates r = PlantDerivative(J, J.inverse(), wa.axes_B, x, tau, M_ext);
  const Eigen::Vector3d w = x.w_IB_B;
  const Eigen::Vector3d Ah = wa.axes_B * x.h;
  const Eigen::Vector3d rhs = M_ext - w.cross(J * w + Ah) - wa.axes_B * tau;
  EXPECT_LT((J * r.w_dot_B - rhs).norm(), 1e-17);
  EXPECT_EQ(r.h_dot, tau);

  // Kinematics: for constant w the exact attitude is q(t) = q(0) * exp(w t / 2) (rotation by
  // |w| t about w in B, right-multiplied since w is in B: R_IB' = R_IB [w]x). Central difference
  // with dt = 1e-3 s: truncation dt^2 |w|^3 / 24 ~ 1e-10, rounding 1e-16 / dt ~ 1e-13.
  const double dt = 1e-3;
  auto q_at = [&](double t) {
    return x.q_IB * Eigen::Quaterniond(Eigen::AngleAxisd(w.norm() * t, w.normalized()));
  };
  const Eigen::Vector4d fd =
      (q_at(dt).coeffs() - q_at(-dt).coeffs()) / (2 * dt);  // Eigen order x, y, z, w
  const Eigen::Vector4d fd_wxyz(fd[3], fd[0], fd[1], fd[2]);
  EXPECT_LT((r.q_dot_wxyz - fd_wxyz).norm(), 1e-9);

  // Packed layout.
  const PlantVector v = PackRates(r);
  ASSERT_EQ(v.size(), 11);
  EXPECT_EQ(v.head<4>(), r.q_dot_wxyz);
  EXPECT_EQ(v.segment<3>(4), r.w_dot_B);
  EXPECT_EQ(v.tail<4>(), tau);
}

TEST(PlantDerivative, RejectsMismatchedSizes) {
  const Eigen::Matrix3d J = GeneralInertia();
  const WheelAxes A = WheelAssembly::ThreeAxis(Wheels{}).axes_B;
  const PlantState x = RigidBodyState(Eigen::Vector3d::Zero(), 3);
  try {
    PlantDerivative(J, J.inverse(), A, x, WheelVector::Zero(2), Eigen::Vector3d::Zero());
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "PlantDerivative: tau has 2 entries for 3 wheels");
  }
}

TEST(PlantState, PackUnpackRoundTripAndRenormalisation) {
  PlantState x = RigidBodyState(Eigen::Vector3d(0.1, -0.2, 0.3), 4);
  x.h << 1, 2, 3, 4;
  const PlantVector v = Pack(x);
  ASSERT_EQ(v.size(), 11);
  // Layout [q_w, q_x, q_y, q_z, w, h].
  EXPECT_EQ(v[0], x.q_IB.w());
  EXPECT_EQ(v[1], x.q_IB.x());
  EXPECT_EQ(v[3], x.q_IB.z());
  EXPECT_EQ(v.segment<3>(4), x.w_IB_B);
  EXPECT_EQ(v.tail<4>(), x.h);
  // Round trip: exact but for the renormalisation of a unit quaternion (a few ulp).
  const PlantState y = Unpack(v, 4);
  EXPECT_LT((y.q_IB.coeffs() - x.q_IB.coeffs()).norm(), 4e-16);
  EXPECT_EQ(y.w_IB_B, x.w_IB_B);
  EXPECT_EQ(y.h, x.h);
  // A quaternion off the unit sphere comes back on it, same rotation.
  PlantVector off = v;
  off.head<4>() *= 1.3;
  const PlantState z = Unpack(off, 4);
  EXPECT_NEAR(z.q_IB.norm(), 1.0, 4e-16);
  EXPECT_LT((z.q_IB.coeffs() - x.q_IB.coeffs()).norm(), 4e-16);
  try {
    Unpack(v, 3);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "Unpack: vector of size 11 for 3 wheels: expected 10");
  }
}

// ---------------------------------------------------------------------------------------------
// Torque-free rigid body

struct ConservationErrors {
  double momentum;  // max over the run of |H_I(t) - H_I(0)| / |H_I(0)|
  double energy;    // max over the run of |E(t) - E(0)| / E(0)
};

ConservationErrors TorqueFreeRun(double h, double T) {
  const Plant p(GeneralInertia(), WheelAssembly::ThreeAxis(Wheels{}).axes_B);
  PlantState x = RigidBodyState(Eigen::Vector3d(0.1, -0.05, 0.2), 3);  // |w| = 0.23 rad/s
  const Eigen::Vector3d H0 = TotalMomentum_I(p.J, p.A, x);
  const double E0 = BodyKineticEnergy(p.J, x);
  const WheelVector tau = WheelVector::Zero(3);
  const int n = static_cast<int>(std::lround(T / h));
  ConservationErrors e{0.0, 0.0};
  for (int i = 0; i < n; ++i) {
    x = p.Step(i * h, x, tau, h);
    e.momentum = std::max(e.momentum, (TotalMomentum_I(p.J, p.A, x) - H0).norm() / H0.norm());
    e.energy = std::max(e.energy, std::abs(BodyKineticEnergy(p.J, x) - E0) / E0);
  }
  return e;
}

TEST(DynamicsRigidBody, TorqueFreeConservesMomentumAndEnergyToFourthOrder) {
  // h = 0, tau = 0, M_ext = 0: H_I = R_IB J w and E = w.J w / 2 are invariants of the flow.
  // |w| = 0.23 rad/s, principal moments 0.496, 0.579, 0.703 kg m^2, T = 1000 s, h = 0.1 s.
  // Energy: E depends only on the body-frame motion w(t), which changes at the rate
  // |w'| / |w| <= |w| (J_max - J_min) / (2 J_min) = 0.23 * 0.207 / 0.993 = 0.048 rad/s
  // (w x J w = w x (J - c) w with c midway); RK4's error is then bounded by
  // dE / E = 2 dw / w <= 2 T 0.048^5 h^4 / 120 = 4.2e-10: tolerance 1e-9.
  // Momentum: the fast part is the rotation at |w|, for which RK4 lags the attitude about w by
  // 2 (|w| h / 2)^5 / 120 per step (quaternion kinematics: frequency |w| / 2). That moves H_I
  // only through w x H (sin of the angle between w and H: 0.13), a direction that turns with
  // the body about H_I, so these contributions cancel turn by turn and stay at ~ the lag per
  // radian, 0.13 (|w| h)^4 / 1920 = 2e-11; the slow (nutation) part adds at most the bound
  // above, 4e-10: tolerance 1e-9 as well.
  // Order: halving h divides the errors by 16 (1 + O(h)), window 14..18 as in the integrator
  // tests. H_I's error is compared over the 1000 s run (h = 0.1 -> 0.05; a rounding random walk
  // sqrt(2e4) * 1e-16 = 1.4e-14 is far below both). E's leading h^4 error only oscillates with
  // the nutation while a secular drift enters at h^5 t, so over long runs the h^5 t term competes
  // with the bounded h^4 one and the ratio creeps above 16; and at h = 0.05 s E's error comes
  // within a factor ~10 of rounding. The energy order is therefore measured over T = 100 s with
  // h = 0.2 -> 0.1 s (errors ~1e-12, rounding ~3e-15).
  const ConservationErrors e1 = TorqueFreeRun(0.1, 1000.0);
  const ConservationErrors e2 = TorqueFreeRun(0.05, 1000.0);
  EXPECT_LT(e1.momentum, 1e-9);
  EXPECT_LT(e1.energy, 1e-9);
  EXPECT_GT(e1.momentum / e2.momentum, 14.0);
  EXPECT_LT(e1.momentum / e2.momentum, 18.0);
  const ConservationErrors f1 = TorqueFreeRun(0.2, 100.0);
  const ConservationErrors f2 = TorqueFreeRun(0.1, 100.0);
  EXPECT_GT(f1.energy / f2.energy, 14.0);
  EXPECT_LT(f1.energy / f2.energy, 18.0);
}

TEST(DynamicsRigidBody, AxisymmetricBodyPrecessesAtClosedFormRate) {
  // J = diag(It, It, Ia): Euler's equations give w3 = const and
  //   (w1 + i w2)' = i Omega_p (w1 + i w2),  Omega_p = (Ia - It) / It * w3,
  // so w1 + i w2 = (w1 + i w2)(0) exp(i Omega_p t). Here It = 0.6, Ia = 0.4, w3 = 0.3 rad/s:
  // Omega_p = -0.1 rad/s (a prolate body: the transverse rate turns opposite to the spin).
  // RK4 on this linear system with theta = Omega_p h = 0.01 lags the phase by theta^5/120 per
  // step: after T = 200 s (2000 steps) 1.67e-9 rad, i.e. 3.33e-11 rad/s on |w_perp| = 0.02
  // rad/s; the amplitude loss theta^6 / 144 per step (1.4e-11 relative in all) is orthogonal
  // and negligible, and relative corrections to the phase are O(theta^2) = 1e-4. The error grows
  // monotonically, so its maximum is the final one: 3.33e-11 rad/s to 1 %. w3 is constant to
  // rounding (the z component of w x J w is It w1 w2 - It w2 w1): 1e-15 over the run.
  const double It = 0.6, Ia = 0.4, w3 = 0.3;
  const Plant p(Eigen::Vector3d(It, It, Ia).asDiagonal(),
                WheelAssembly::ThreeAxis(Wheels{}).axes_B);
  const std::complex<double> wp0(0.012, -0.016);  // |w_perp| = 0.02 rad/s
  PlantState x = RigidBodyState(Eigen::Vector3d(wp0.real(), wp0.imag(), w3), 3);
  const double Omega_p = (Ia - It) / It * w3;
  const double h = 0.1;
  const WheelVector tau = WheelVector::Zero(3);
  double max_err = 0.0, max_dw3 = 0.0;
  for (int i = 1; i <= 2000; ++i) {
    x = p.Step((i - 1) * h, x, tau, h);
    const std::complex<double> exact = wp0 * std::exp(std::complex<double>(0.0, Omega_p * i * h));
    max_err = std::max(max_err, std::abs(std::complex<double>(x.w_IB_B.x(), x.w_IB_B.y()) - exact));
    max_dw3 = std::max(max_dw3, std::abs(x.w_IB_B.z() - w3));
  }
  EXPECT_NEAR(max_err, 0.02 * 2000 * 1e-10 / 120, 0.01 * 3.33e-11);
  EXPECT_LT(max_dw3, 1e-15);
  // The motion is a precession, not a numerically damped one: over 200 s the transverse rate
  // turned by Omega_p T = -20 rad, i.e. more than three revolutions.
  EXPECT_NEAR(std::abs(std::complex<double>(x.w_IB_B.x(), x.w_IB_B.y())), 0.02, 1e-10);
}

// ---------------------------------------------------------------------------------------------
// Gravity-gradient pitch libration

TEST(DynamicsGravityGradient, PitchLibrationFrequency) {
  // Orbital frame O on a circular orbit: x_O along the velocity, y_O along the orbit normal
  // r x v, z_O radial outward (x_O = y_O x z_O). O turns at n about y_O. Body B = O rotated by
  // the pitch theta about y: R_OB = Ry(theta), w_IB_B = (0, n + theta', 0), and the radial unit
  // vector in B is e = Ry(-theta) z = (-sin theta, 0, cos theta). With J = diag(Jx, Jy, Jz),
  // e x J e = (0, e_z Jx e_x - e_x Jz e_z, 0), so the gravity-gradient torque 3 n^2 e x J e is
  // about y only, M_y = -3 n^2 (Jx - Jz) sin theta cos theta, and Euler's y equation (w x J w = 0
  // for w along a principal axis; n constant) is the pendulum
  //   Jy theta'' = -3 n^2 (Jx - Jz) sin theta cos theta,
  // stable for Jx > Jz (along-track axis larger than the radial one) with small-angle frequency
  //   omega = n sqrt(3 (Jx - Jz) / Jy).
  // With phi = 2 theta it is phi'' = -omega^2 sin phi, whose frequency at amplitude phi0 is
  // omega (1 - phi0^2 / 16 + O(phi0^4)): for theta0 = 1e-3 rad, omega (1 - 2.5e-7).
  // J = diag(0.8, 0.9, 0.3): omega = n sqrt(5/3) = 1.29 n. The inertia is in the Lagrange region
  // Jy > Jx > Jz, where roll and yaw are stable too; with Jx > Jy they are not, and rounding-level
  // roll/yaw rates then grow exponentially (e-folding time ~ 1/n).
  const double mu = 3.986004418e14;
  const Orbit orbit = Orbit::Circular(mu, 7.0e6, 0.9, 0.3, 0.2);
  const double n = orbit.mean_motion();
  const Eigen::Matrix3d J = Eigen::Vector3d(0.8, 0.9, 0.3).asDiagonal();
  const double omega = n * std::sqrt(3 * (0.8 - 0.3) / 0.9);
  const double theta0 = 1e-3;

  auto R_IO = [&](double t) {
    const OrbitState s = orbit.StateAt(t);
    Eigen::Matrix3d R;
    R.col(2) = s.p_IoS_I.normalized();
    R.col(1) = s.p_IoS_I.cross(s.v_IoS_I).normalized();
    R.col(0) = R.col(1).cross(R.col(2));
    return R;
  };
  Plant p(J, WheelAssembly::ThreeAxis(Wheels{}).axes_B);
  p.M_ext = [&](double t, const PlantState& y) {
    return GravityGradientTorque_B(mu, y.q_IB.conjugate() * orbit.StateAt(t).p_IoS_I, J);
  };
  PlantState x;
  x.q_IB = Eigen::Quaterniond(R_IO(0.0) * Eigen::AngleAxisd(theta0, Eigen::Vector3d::UnitY()));
  x.w_IB_B = Eigen::Vector3d(0.0, n, 0.0);  // theta' = 0: theta = theta0 cos(omega t)
  x.h = WheelVector::Zero(3);
  const WheelVector tau = WheelVector::Zero(3);

  // Four libration periods (~18,000 s) at h = 2 s: omega h = 2.8e-3, RK4 phase error
  // (omega h)^5 / 120 per step, ~1e-11 rad in all (5e-13 of the 25 rad); linear interpolation of a
  // zero crossing of a sine between samples errs by <= h (omega h)^2 / 24 ~ 1e-6 s, 1e-10 of the
  // span; rounding in theta (1e-16 rad against theta0 omega = 1.4e-6 rad/s) moves a crossing by <
  // 1e-9 s. So the measured frequency carries only the pendulum's -2.5e-7: the tolerance 1e-6 on
  // the small-angle closed form is 4x that shift, and the shift itself is pinned to 2e-8 (10 %).
  const double h = 2.0;
  const int steps = static_cast<int>(4 * 2 * kPi / omega / h);
  auto pitch = [&](double t, const PlantState& y) {
    const Eigen::Matrix3d R_OB = R_IO(t).transpose() * y.q_IB.toRotationMatrix();
    return std::atan2(R_OB(0, 2), R_OB(0, 0));
  };
  std::vector<double> crossings;
  double th_prev = pitch(0.0, x), out_of_plane = 0.0;
  EXPECT_NEAR(th_prev, theta0, 1e-15);
  for (int i = 1; i <= steps; ++i) {
    x = p.Step((i - 1) * h, x, tau, h);
    const double th = pitch(i * h, x);
    if ((th_prev > 0) != (th > 0)) crossings.push_back((i - 1) * h + h * th_prev / (th_prev - th));
    th_prev = th;
    out_of_plane = std::max({out_of_plane, std::abs(x.w_IB_B.x()), std::abs(x.w_IB_B.z())});
  }
  ASSERT_EQ(crossings.size(), 8u);
  const double omega_measured =
      kPi * double(crossings.size() - 1) / (crossings.back() - crossings.front());
  EXPECT_NEAR(omega_measured / omega - 1.0, 0.0, 1e-6);
  EXPECT_NEAR(omega_measured / omega - 1.0, -theta0 * theta0 / 4, 2e-8);
  // The first zero is a quarter period in, lengthened by the same factor (1 + theta0^2 / 4):
  // 2.8e-4 s later than the small-angle value; interpolation errs by ~1e-6 s. The libration
  // stays in the orbit plane: roll and yaw rates come only from rounding in the initial attitude
  // and the steps (~1e-16 n = 1e-19 rad/s, stable here, so not amplified); 1e-15 rad/s is
  // 1e-12 n.
  EXPECT_NEAR(crossings.front(), kPi / (2 * omega) * (1 + theta0 * theta0 / 4), 1e-5);
  EXPECT_LT(out_of_plane, 1e-15);
}

// ---------------------------------------------------------------------------------------------
// Wheels driven into momentum saturation

TEST(DynamicsWheels, TotalMomentumConservedThroughSaturation) {
  // Pyramid of 4 wheels, no external torque, a constant commanded torque (3, -2, 1.5) mN m,
  // three times what a wheel delivers (1 mN m), re-allocated every 0.1 s step and held over the
  // step. Motor torques are internal: H_I = R_IB (J w + A h) is conserved by the flow whatever
  // tau does, including its jumps at the step boundaries where wheels saturate (RK4 sees a
  // smooth right-hand side inside each step). The wheels fill their 0.05 N m s in ~50 s and the
  // body spins up to |w| ~ |A h| / J ~ 0.2 rad/s; RK4's error after 3000 steps of 0.1 s is then
  // ~ T |w|^5 h^4 / 120 = 300 * 3.2e-4 * 1e-4 / 120 = 8e-8 relative: tolerance 2e-7 relative.
  const Wheels limits;  // 1 mN m, 0.1 uN m deadband, 0.05 N m s
  const WheelAssembly wa = WheelAssembly::Pyramid4(limits, kPyramidElevation);
  wa.Validate();
  const Plant p(GeneralInertia(), wa.axes_B);
  PlantState x = RigidBodyState(Eigen::Vector3d(0.01, 0.02, -0.01), 4);
  x.h << 0.01, -0.02, 0.015, 0.0;
  const Eigen::Vector3d M_cmd(3e-3, -2e-3, 1.5e-3);
  const Eigen::Vector3d H0 = TotalMomentum_I(p.J, p.A, x);
  const double h = 0.1;
  double max_dH = 0.0, max_h = 0.0, max_consistency = 0.0;
  int torque_sat_steps = 0, momentum_sat_steps = 0;
  Eigen::Vector3d last_lost = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3000; ++i) {
    const ActuatorOutput a = AllocateWheelTorques(wa, M_cmd, x.w_IB_B, x.h);
    torque_sat_steps += a.torque_saturated;
    momentum_sat_steps += a.momentum_saturated;
    // applied = -A tau - w x A h and lost = commanded - applied, to rounding (1e-18 N m).
    const Eigen::Vector3d applied = -wa.axes_B * a.tau - x.w_IB_B.cross(wa.axes_B * x.h);
    max_consistency = std::max({max_consistency, (a.applied_B - applied).norm(),
                                (a.lost_B - (M_cmd - a.applied_B)).norm()});
    last_lost = a.lost_B;
    x = p.Step(i * h, x, a.tau, h);
    max_dH = std::max(max_dH, (TotalMomentum_I(p.J, p.A, x) - H0).norm());
    max_h = std::max(max_h, x.h.cwiseAbs().maxCoeff());
  }
  EXPECT_LT(max_dH, 2e-7 * H0.norm()) << "|H0| = " << H0.norm();
  EXPECT_LT(max_consistency, 1e-17);
  EXPECT_GT(torque_sat_steps, 0);
  EXPECT_GT(momentum_sat_steps, 0);
  // A wheel may overshoot its capacity by one step of full torque before it is blocked.
  EXPECT_LE(max_h, limits.max_momentum + limits.max_torque * h);
  EXPECT_GT(max_h, limits.max_momentum);
  // At the end the wheels cannot absorb the command: most of it is reported lost.
  EXPECT_GT(last_lost.norm(), 0.5 * M_cmd.norm());
}

// ---------------------------------------------------------------------------------------------
// Allocation

}  // namespace
}  // namespace acsroute
