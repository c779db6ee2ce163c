// Tests of the disturbance torques (paper sec. 3.2) against hand calculations.
#include "acsroute/models/disturbances.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "acsroute/math/angles.hpp"

namespace acsroute {
namespace {

TEST(Disturbances, GravityGradientMatchesHandCalculation) {
  // r_B = r (cos th, 0, sin th), J = diag(Jx, Jy, Jz): r x J r = r^2 (0, (Jx - Jz) sin th cos th,
  // 0), so M = 3 mu / r^3 (Jx - Jz) sin th cos th along y. At th = 45 deg, r = 7000 km, the paper's
  // diagonal: 3 * 3.986004418e14 / 3.43e20 * 0.2 * 0.5 = 3.48630e-7 N m.
  const double mu = 3.986004418e14, r = 7.0e6, th = kPi / 4;
  const Eigen::Matrix3d J = Eigen::Vector3d(0.7, 0.579, 0.5).asDiagonal();
  const Eigen::Vector3d M =
      GravityGradientTorque_B(mu, r * Eigen::Vector3d(std::cos(th), 0, std::sin(th)), J);
  EXPECT_NEAR(M.x(), 0.0, 1e-22);
  EXPECT_NEAR(M.z(), 0.0, 1e-22);
  EXPECT_NEAR(M.y(), 3.4863015e-7, 1e-13);  // hand value to 8 digits
  // Along a principal axis, or for a spherical body, there is no torque.
  EXPECT_LT(GravityGradientTorque_B(mu, Eigen::Vector3d(0, 0, r), J).norm(), 1e-22);
  EXPECT_LT(GravityGradientTorque_B(mu, Eigen::Vector3d(1, 2, 3) * 2e6, Eigen::Matrix3d::Identity())
                .norm(),
            1e-22);
}

TEST(Disturbances, GravityGradientIsInvariantUnderRotation) {
  // The formula is frame-covariant: torque in B from (r_B, J_B) equals R_BI times the torque
  // from (r_I, J_I = R_IB J_B R_BI); rounding ~1e-16 relative on 1e-6 N m.
  const double mu = 3.986004418e14;
  Eigen::Matrix3d J;
  J << 0.7, 0.002, 0.005, 0.002, 0.579, 0.009, 0.005, 0.009, 0.5;
  const Eigen::Matrix3d R_BI =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  const Eigen::Vector3d r_I(3.0e6, -5.0e6, 4.0e6);
  const Eigen::Vector3d M_B = GravityGradientTorque_B(mu, R_BI * r_I, J);
  const Eigen::Vector3d M_I = GravityGradientTorque_B(mu, r_I, R_BI.transpose() * J * R_BI);
  EXPECT_LT((M_B - R_BI * M_I).norm(), 1e-21);
}

TEST(Disturbances, AerodynamicTorqueMatchesHandCalculation) {
  // v_rel = 7500 m/s along x, e_a = y: e_a x e_v = -z, M = +rho C_x S v^2 r_a / 2 along z
  // = 0.5 * 1e-12 * 2.2 * 0.2 * 7500^2 * 0.05 = 6.1875e-7 N m.
  AerodynamicModel m;
  m.cp_direction_B = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d M = AerodynamicTorque_B(m, 1e-12, Eigen::Vector3d(7500, 0, 0));
  EXPECT_NEAR(M.z(), 6.1875e-7, 1e-20);
  EXPECT_EQ(M.x(), 0.0);
  EXPECT_EQ(M.y(), 0.0);
  // Centre of pressure on the velocity line: no torque. Disabled: no torque. v = 0: no NaN.
  m.cp_direction_B = Eigen::Vector3d::UnitX();
  EXPECT_LT(AerodynamicTorque_B(m, 1e-12, Eigen::Vector3d(7500, 0, 0)).norm(), 1e-30);
  EXPECT_EQ(AerodynamicTorque_B(m, 1e-12, Eigen::Vector3d::Zero()).norm(), 0.0);
  m.enabled = false;
  m.cp_direction_B = Eigen::Vector3d::UnitY();
  EXPECT_EQ(AerodynamicTorque_B(m, 1e-12, Eigen::Vector3d(7500, 0, 0)).norm(), 0.0);
}

TEST(Disturbances, VelocityRelativeToAtmosphereRemovesCorotation) {
  EarthModel earth;
  // A point at rest in E (co-rotating) has zero velocity relative to the atmosphere.
  const Eigen::Vector3d p(7.0e6, 0, 0);
  const Eigen::Vector3d v = earth.w_IE_I().cross(p);
  EXPECT_LT(VelocityRelativeToAtmosphere_I(earth, p, v).norm(), 1e-12);
  // Polar orbit over the equator: relative velocity gains -Omega r along y.
  const Eigen::Vector3d vr = VelocityRelativeToAtmosphere_I(earth, p, Eigen::Vector3d(0, 0, 7546));
  EXPECT_NEAR(vr.y(), -7.292115e-5 * 7.0e6, 1e-9);
}

TEST(Disturbances, ExponentialAtmosphereFollowsTheTable) {
  // At a band's base altitude the density is the tabulated rho0.
  EXPECT_DOUBLE_EQ(ExponentialAtmosphereDensity(600e3), 1.454e-13);
  EXPECT_DOUBLE_EQ(ExponentialAtmosphereDensity(0.0), 1.225);
  // The paper's altitude, 7000 km - 6378.245 km = 621.755 km: 1.454e-13 exp(-21.755/71.835).
  EXPECT_NEAR(ExponentialAtmosphereDensity(621.755e3), 1.454e-13 * std::exp(-21.755 / 71.835),
              1e-27);
  // Monotone decreasing over the table's range (checked every km).
  double prev = ExponentialAtmosphereDensity(0.0);
  for (double h = 1e3; h <= 1200e3; h += 1e3) {
    const double rho = ExponentialAtmosphereDensity(h);
    EXPECT_LT(rho, prev) << h;
    prev = rho;
  }
  EXPECT_DOUBLE_EQ(ExponentialAtmosphereDensity(-100.0), 1.225);
}

TEST(Disturbances, CompiledAtmosphereTableEqualsDataFile) {
  // data/atmosphere_exponential.csv is the documented source; the code must match it exactly at
  // every base altitude (density) and, through the density one km above, in scale height.
  std::ifstream in(ACSROUTE_SOURCE_DIR "/data/atmosphere_exponential.csv");
  ASSERT_TRUE(in) << "data/atmosphere_exponential.csv missing";
  std::string line;
  int rows = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("base_altitude_km", 0) == 0) continue;
    std::stringstream ss(line);
    double h0, rho0, H;
    char c1, c2;
    ss >> h0 >> c1 >> rho0 >> c2 >> H;
    ASSERT_TRUE(ss) << line;
    EXPECT_DOUBLE_EQ(ExponentialAtmosphereDensity(h0 * 1e3), rho0) << line;
    EXPECT_NEAR(ExponentialAtmosphereDensity(h0 * 1e3 + 1e3), rho0 * std::exp(-1.0 / H),
                1e-12 * rho0)
        << line;
    ++rows;
  }
  EXPECT_EQ(rows, 28);
}

TEST(Disturbances, InertiaErrorTorqueIsWhatTheNominalModelMisses) {
  // With the true inertia J + dJ, the torque needed for (w, wdot) is w x (J + dJ) w + (J + dJ)
  // wdot; the nominal model supplies w x J w + J wdot; the difference is -M_in (our sign).
  Eigen::Matrix3d J;
  J << 0.7, 0.002, 0.005, 0.002, 0.579, 0.009, 0.005, 0.009, 0.5;
  Eigen::Matrix3d dJ;
  dJ << 0.014, 0.001, 0, 0.001, -0.01, 0.002, 0, 0.002, 0.008;
  const Eigen::Vector3d w(0.01, -0.02, 0.005), wdot(1e-4, 2e-4, -3e-4);
  // On the reference: w_rel = 0, A = identity, so the commanded acceleration is wdot_ref.
  const Eigen::Vector3d M_in =
      InertiaErrorTorque_B(dJ, w, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(), w, wdot);
  const Eigen::Vector3d need_true = w.cross((J + dJ) * w) + (J + dJ) * wdot;
  const Eigen::Vector3d need_nominal = w.cross(J * w) + J * wdot;
  EXPECT_LT((need_nominal - M_in - need_true).norm(), 1e-18);
}

TEST(Disturbances, EnvironmentalTorquesSwitchOff) {
  EarthModel earth;
  DisturbanceModel model;
  const Eigen::Matrix3d J = Eigen::Vector3d(0.7, 0.579, 0.5).asDiagonal();
  const Eigen::Matrix3d R_BI =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  const Eigen::Vector3d p(7.0e6 * std::cos(0.3), 0, 7.0e6 * std::sin(0.3)), v(0, 7546, 0);
  const DisturbanceTorques on = EnvironmentalTorques(model, earth, J, R_BI, p, v, 0.0);
  EXPECT_GT(on.gravity_gradient_B.norm(), 0.0);
  EXPECT_GT(on.aerodynamic_B.norm(), 0.0);
  model.gravity_gradient = false;
  model.aerodynamic.enabled = false;
  const DisturbanceTorques off = EnvironmentalTorques(model, earth, J, R_BI, p, v, 0.0);
  EXPECT_EQ(off.total_B().norm(), 0.0);
  // Fixed density replaces the model: torque scales linearly with it.
  model.aerodynamic.enabled = true;
  model.aerodynamic.fixed_density = 1e-12;
  const Eigen::Vector3d a1 = EnvironmentalTorques(model, earth, J, R_BI, p, v, 0.0).aerodynamic_B;
  model.aerodynamic.fixed_density = 2e-12;
  const Eigen::Vector3d a2 = EnvironmentalTorques(model, earth, J, R_BI, p, v, 0.0).aerodynamic_B;
  EXPECT_LT((a2 - 2 * a1).norm(), 1e-16 * a2.norm());
}

}  // namespace
}  // namespace acsroute
