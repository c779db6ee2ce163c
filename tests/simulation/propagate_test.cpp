// Tests of the open-loop propagation (propagate.hpp): the frames and Euler sequences, the
// conservation laws of the torque-free gyrostat to RK4's order, the gravity-gradient pitch
// libration against the pendulum's closed form, the stepping and streaming, the options'
// ranges and the work cap, and the fast loop against a plain RK4 of the same plant.
#include "acsroute/simulation/propagate.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "acsroute/io/json_reader.hpp"
#include "acsroute/io/scenario.hpp"
#include "acsroute/math/angles.hpp"
#include "acsroute/math/integrators.hpp"
#include "range_boundaries.hpp"

namespace acsroute {
namespace {

// A general (non-diagonal) inertia, the one of dynamics_test.cpp: principal moments 0.496,
// 0.579, 0.703 kg m^2.
Eigen::Matrix3d GeneralInertia() {
  Eigen::Matrix3d J;
  J << 0.7, 0.02, -0.01, 0.02, 0.579, 0.015, -0.01, 0.015, 0.5;
  return J;
}

struct World {
  EarthModel earth;
  Orbit orbit = Orbit::Circular(3.986004418e14, 7.0e6, 0.9, 0.3, 0.2);
  Spacecraft sc;
  DisturbanceModel dist;
  PropagationModel model() const { return {earth, orbit, sc, dist}; }
  World() {
    dist.gravity_gradient = false;
    dist.aerodynamic.enabled = false;
  }
};

// ---------------------------------------------------------------------------------------------
// Frames and angles

TEST(Propagate, LvlhFrameOfACircularOrbit) {
  // z_L nadir, y_L the negative orbit normal, x_L = y_L x z_L along v on a circle; w_IL_L =
  // (0, -n, 0). Rounding on unit vectors and on n ~ 1e-3 rad/s: 1e-15 and 1e-18.
  const World s;
  const OrbitState os = s.orbit.StateAt(123.0);
  const Eigen::Matrix3d R_IL = LvlhRotation_IL(os);
  EXPECT_LT((R_IL.transpose() * R_IL - Eigen::Matrix3d::Identity()).norm(), 1e-15);
  EXPECT_NEAR(R_IL.determinant(), 1.0, 1e-15);
  EXPECT_LT((R_IL.col(0) - os.v_IoS_I.normalized()).norm(), 1e-15);
  EXPECT_LT((R_IL.col(2) + os.p_IoS_I.normalized()).norm(), 1e-15);
  const Eigen::Vector3d w_IL_L = R_IL.transpose() * LvlhRate_IL_I(os);
  EXPECT_LT((w_IL_L - Eigen::Vector3d(0, -s.orbit.mean_motion(), 0)).norm(), 1e-18);
}

TEST(Propagate, EulerSequencesRoundTrip) {
  // Each sequence: R_BF from the angles and back to rounding (1e-15 rad). 3-2-1 is
  // R1(a1) R2(a2) R3(a3): a pure yaw a3 turns x_B towards y_F (passive: row 0 = (c, s, 0)).
  const Eigen::Vector3d a(0.3, -0.4, 1.2);
  for (const EulerSequence seq : {EulerSequence::k231, EulerSequence::k321}) {
    const Eigen::Matrix3d R = RotationFromEuler(seq, a);
    EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-15);
    EXPECT_LT((EulerAngles(seq, R) - a).norm(), 1e-15) << EulerSequenceName(seq);
  }
  const Eigen::Matrix3d yaw = RotationFromEuler(EulerSequence::k321, Eigen::Vector3d(0, 0, 0.5));
  EXPECT_LT((yaw.row(0) - Eigen::RowVector3d(std::cos(0.5), std::sin(0.5), 0)).norm(), 1e-16);
  // The two sequences agree for a single rotation and differ for compound ones.
  EXPECT_LT((RotationFromEuler(EulerSequence::k231, Eigen::Vector3d(0, 0.2, 0)) -
             RotationFromEuler(EulerSequence::k321, Eigen::Vector3d(0, 0.2, 0)))
                .norm(),
            1e-16);
  EXPECT_GT((RotationFromEuler(EulerSequence::k231, a) - RotationFromEuler(EulerSequence::k321, a))
                .norm(),
            0.1);
}

TEST(Propagate, InitialStateFromLvlhAndInertialFrames) {
  World s;
  PropagationOptions o;
  o.start = 50.0;
  o.q_FB = Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d(1, -1, 2).normalized()));
  o.w_FB_B = Eigen::Vector3d(1e-3, 2e-3, -3e-3);
  const PlantState x = InitialPropagationState(s.model(), o);
  const OrbitState os = s.orbit.StateAt(50.0);
  const Eigen::Matrix3d R_IL = LvlhRotation_IL(os);
  // R_IB = R_IL R_LB and w_IB_B = w_LB_B + R_BI w_IL_I, to rounding.
  EXPECT_LT((x.q_IB.toRotationMatrix() - R_IL * o.q_FB.toRotationMatrix()).norm(), 1e-15);
  EXPECT_LT((x.w_IB_B - o.w_FB_B - x.q_IB.conjugate() * LvlhRate_IL_I(os)).norm(), 1e-18);
  EXPECT_EQ(x.h, WheelVector::Zero(3));
  o.frame = AttitudeFrame::kInertial;
  o.wheel_momenta = WheelVector::Constant(3, 0.01);
  const PlantState y = InitialPropagationState(s.model(), o);
  // quaternion -> matrix -> quaternion: a few ulp
  EXPECT_LT((y.q_IB.coeffs() - o.q_FB.coeffs()).norm(), 4e-16);
  EXPECT_EQ(y.w_IB_B, o.w_FB_B);
  EXPECT_EQ(y.h, o.wheel_momenta);
  o.wheel_momenta = WheelVector::Constant(4, 0.01);
  EXPECT_THROW(InitialPropagationState(s.model(), o), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Torque-free gyrostat: momentum and energy

struct Drift {
  double momentum, energy;  // max relative drifts over the run
};

Drift TorqueFree(double h, double T, const WheelVector& wheels) {
  World s;
  s.sc.J_B = GeneralInertia();
  PropagationOptions o;
  o.frame = AttitudeFrame::kInertial;
  o.q_FB = Eigen::Quaterniond(Eigen::AngleAxisd(0.8, Eigen::Vector3d(1, 2, -1).normalized()));
  o.w_FB_B = Eigen::Vector3d(0.1, -0.05, 0.2);  // |w| = 0.23 rad/s
  o.wheel_momenta = wheels;
  o.duration = T;
  o.step = h;
  o.output_interval = 1.0;  // the drifts are sampled at the rows (every 1 s) and the end
  const PropagationSummary r = Propagate(s.model(), o);
  EXPECT_EQ(r.steps, std::lround(T / h));
  return {r.max_momentum_drift / r.H0_I.norm(), r.max_energy_drift / r.energy0};
}

TEST(Propagate, TorqueFreeConservesMomentumAndEnergyToFourthOrder) {
  // No disturbance, tau = 0: H_I = R_IB (J w + A h) and E = w.J w / 2 are invariants (the wheels
  // hold h, so w.J w' = -w.(w x H_B) = 0). The bound of DynamicsRigidBody.TorqueFree... with the
  // wheels idle: the body-frame motion changes at the rate lambda <= |w| (J_max - J_min) /
  // (2 J_min) = 0.048 rad/s, and RK4 leaves dE / E = 2 dw / w <= 2 T lambda^5 h^4 / 120 = 4.2e-10
  // over T = 1000 s at h = 0.1 s: tolerance 1e-9 for both (the momentum's fast part, the
  // rotation at |w| about H, cancels turn by turn; dynamics_test.cpp argues it in full).
  // With wheels holding A h = (0.01, -0.02, 0.005) N m s the gyroscopic term w x A h adds
  // |A h| / J_min = 0.0231 / 0.496 = 0.047 rad/s to lambda: 0.095 rad/s, and the bound becomes
  // 2 T 0.095^5 h^4 / 120 = 1.3e-8: tolerance 2e-8.
  // Order: halving h divides the errors by 16 (1 + O(h)), window 14..18; energy over 100 s
  // from h = 0.2 s, where the h^4 term dominates the h^5 t drift (dynamics_test.cpp).
  const WheelVector idle = WheelVector::Zero(3);
  const Drift e1 = TorqueFree(0.1, 1000.0, idle);
  const Drift e2 = TorqueFree(0.05, 1000.0, idle);
  EXPECT_LT(e1.momentum, 1e-9);
  EXPECT_LT(e1.energy, 1e-9);
  EXPECT_GT(e1.momentum / e2.momentum, 14.0);
  EXPECT_LT(e1.momentum / e2.momentum, 18.0);
  const Drift f1 = TorqueFree(0.2, 100.0, idle);
  const Drift f2 = TorqueFree(0.1, 100.0, idle);
  EXPECT_GT(f1.energy / f2.energy, 14.0);
  EXPECT_LT(f1.energy / f2.energy, 18.0);

  WheelVector spun(3);
  spun << 0.01, -0.02, 0.005;
  const Drift g = TorqueFree(0.1, 1000.0, spun);
  EXPECT_LT(g.momentum, 2e-8);
  EXPECT_LT(g.energy, 2e-8);
  // The wheels change the motion (they are not ignored): the run differs from the idle one.
  EXPECT_NE(g.energy, e1.energy);
}

// ---------------------------------------------------------------------------------------------
// Gravity-gradient pitch libration

// Arithmetic-geometric mean.
double Agm(double a, double b) {
  for (int i = 0; i < 40 && std::abs(a - b) > 1e-16 * a; ++i) {
    const double m = 0.5 * (a + b);
    b = std::sqrt(a * b);
    a = m;
  }
  return a;
}

TEST(Propagate, GravityGradientPitchLibrationPeriod) {
  // LVLH on a circular orbit (propagate.hpp): x_L along v, y_L = -orbit normal, z_L nadir;
  // L turns at w_IL_L = (0, -n, 0). Body B = L pitched by theta about y: R_LB = rotation by theta
  // about y_L, w_IB_B = (0, theta' - n, 0) (y is unchanged by a rotation about y). The radial
  // unit vector in B is e = R_BL (0, 0, 1) = (-sin theta, 0, cos theta), and with
  // J = diag(Jx, Jy, Jz) the gravity-gradient torque 3 n^2 e x J e (sec. 3.2; mu / r^3 = n^2)
  // is (0, -3 n^2 (Jx - Jz) sin theta cos theta, 0). Euler's y equation (w along a principal
  // axis: w x J w = 0; n constant) is then the pendulum
  //   Jy theta'' = -3 n^2 (Jx - Jz) sin theta cos theta,
  // i.e. phi'' = -omega^2 sin phi with phi = 2 theta and the small-angle frequency
  //   omega = n sqrt(3 (Jx - Jz) / Jy)
  // (Hughes, Spacecraft Attitude Dynamics, sec. 9.3, the pitch equation of the gravity-gradient
  // satellite; Wertz, Spacecraft Attitude Determination and Control, sec. 17.2). The pendulum's
  // exact frequency at amplitude phi0 is omega pi / (2 K(sin(phi0 / 2))) = omega AGM(1,
  // cos(phi0 / 2)) = omega (1 - phi0^2 / 16 + O(phi0^4)) = omega (1 - theta0^2 / 4 + ...).
  // J = diag(0.8, 0.9, 0.3): the Lagrange region Jy > Jx > Jz, where roll and yaw are stable
  // too; omega = n sqrt(5/3).
  //
  // theta0 = 0.05 rad: the amplitude^2 shift theta0^2 / 4 = 6.25e-4 and the next term
  // (11/3072) phi0^4 = 3.6e-7. Four periods (~18,000 s) at h = 2 s: omega h = 2.8e-3, RK4's
  // phase error (omega h)^5 / 120 per step is ~1e-11 rad in all; a zero crossing interpolated
  // linearly between rows 2 s apart errs by <= h^2 |theta'''| / (8 |theta'|) ~ h^2 omega^2 / 8
  // = 1e-6 s of the 15,700 s measured (6e-11); rounding in theta (1e-16 against
  // theta0 omega = 7e-5 rad/s) moves a crossing by 1e-12 s. So the measured frequency equals
  // the pendulum's exact one to 1e-9, and differs from the linear theory by theta0^2 / 4 to the
  // O(theta0^4) term: 6.25e-4 within 4e-7 (the 3.6e-7 of the next term plus the 1e-9).
  World s;
  s.orbit = Orbit::Circular(3.986004418e14, 7.0e6, 0.9, 0.3, 0.2);
  s.sc.J_B = Eigen::Vector3d(0.8, 0.9, 0.3).asDiagonal();
  s.dist.gravity_gradient = true;
  const double n = s.orbit.mean_motion();
  const double omega = n * std::sqrt(3 * (0.8 - 0.3) / 0.9);
  const double theta0 = 0.05;
  const double omega_pendulum = omega * Agm(1.0, std::cos(theta0));  // phi0 / 2 = theta0

  PropagationOptions o;
  o.frame = AttitudeFrame::kLvlh;
  o.q_FB = Eigen::Quaterniond(Eigen::AngleAxisd(theta0, Eigen::Vector3d::UnitY()));
  o.w_FB_B.setZero();  // theta' = 0 at the start: theta = theta0 at t = 0 (a turning point)
  o.step = 2.0;
  o.output_interval = 2.0;
  o.duration = 4 * 2 * kPi / omega;
  std::vector<double> crossings;
  double th_prev = NAN, t_prev = NAN, out_of_plane = 0.0;
  const PropagationSummary sum = Propagate(s.model(), o, [&](const PropagationRow& r) {
    const double th = r.euler_321_BL.y();  // pitch
    if (std::isnan(th_prev)) {
      EXPECT_NEAR(th, theta0, 1e-15);
    }
    if (!std::isnan(th_prev) && (th_prev > 0) != (th > 0))
      crossings.push_back(t_prev + (r.t - t_prev) * th_prev / (th_prev - th));
    th_prev = th;
    t_prev = r.t;
    out_of_plane = std::max({out_of_plane, std::abs(r.w_LB_B.x()), std::abs(r.w_LB_B.z())});
  });
  ASSERT_EQ(crossings.size(), 8u);
  const double omega_measured =
      kPi * double(crossings.size() - 1) / (crossings.back() - crossings.front());
  EXPECT_NEAR(omega_measured / omega_pendulum - 1.0, 0.0, 1e-9);
  EXPECT_NEAR(omega_measured / omega - 1.0, -theta0 * theta0 / 4, 4e-7);
  // The libration stays in the orbit plane: roll and yaw rates come only from rounding in the
  // initial attitude and the steps (~1e-16 n ~ 1e-19 rad/s, stable in the Lagrange region, so
  // not amplified): 1e-15 rad/s is 1e-12 n.
  EXPECT_LT(out_of_plane, 1e-15);
  EXPECT_EQ(sum.rows, static_cast<long>(std::floor(o.duration / 2.0)) + 2);
}

// ---------------------------------------------------------------------------------------------
// Stepping, rows, options

TEST(Propagate, RowsAtEveryIntervalAndAtTheEnd) {
  // 10.5 s at 1 s intervals with steps <= 0.3 s: 10 intervals of 4 steps of 0.25 s, then 0.5 s
  // in 2 steps; rows at 0, 1, ..., 10 and 10.5.
  World s;
  PropagationOptions o;
  o.start = 100.0;
  o.duration = 10.5;
  o.step = 0.3;
  o.output_interval = 1.0;
  EXPECT_EQ(o.EstimateSteps(10.5), 42);
  std::vector<double> t;
  const PropagationSummary r =
      Propagate(s.model(), o, [&](const PropagationRow& row) { t.push_back(row.t); });
  EXPECT_EQ(r.steps, 42);
  ASSERT_EQ(t.size(), 12u);
  EXPECT_EQ(r.rows, 12);
  for (int k = 0; k <= 10; ++k) EXPECT_EQ(t[k], 100.0 + k);
  EXPECT_EQ(t.back(), 110.5);
  EXPECT_EQ(r.t_end, 110.5);
  EXPECT_EQ(r.final_row.t, 110.5);
  // Without a duration: one orbit period.
  o.duration = NAN;
  o.step = 100;
  o.output_interval = 1e6;
  EXPECT_EQ(Propagate(s.model(), o).t_end, 100.0 + s.orbit.period());
}

TEST(Propagate, StepsAreRefusedBeforeTheFirstStep) {
  World s;
  PropagationOptions o;
  o.duration = 6000;
  o.step = 1e-6;
  long rows = 0;
  try {
    Propagate(s.model(), o, [&](const PropagationRow&) { ++rows; });
    FAIL() << "expected a WorkLimitError";
  } catch (const WorkLimitError& e) {
    EXPECT_STREQ(e.what(),
                 "the propagation would take 6e+09 RK4 steps (span 6000 s / propagation.step_s "
                 "1e-06 s); the limit is 1e+07 (limits.max_simulation_steps): raise "
                 "propagation.step_s, shorten propagation.duration_s or raise the limit");
  }
  EXPECT_EQ(rows, 0);
}

TEST(Propagate, ValidateNamesTheKey) {
  PropagationOptions o;
  o.step = 0;
  EXPECT_EQ(test_support::ValidateError(o),
            "propagation.step_s = 0: expected a number in [1e-06, 100]");
  o = PropagationOptions{};
  o.q_FB = Eigen::Quaterniond(2, 0, 0, 0);
  EXPECT_EQ(test_support::ValidateError(o),
            "propagation.q_FB_wxyz: expected a unit quaternion (norm within 1e-6 of 1), norm 2");
  o = PropagationOptions{};
  o.w_FB_B.x() = NAN;
  EXPECT_EQ(test_support::ValidateError(o), "propagation.rate_rad_s: expected finite numbers");
}

TEST(Propagate, LoaderAndValidateRejectTheSameBoundaryValues) {
  using O = PropagationOptions;
  const std::string dir = std::string(ACSROUTE_SOURCE_DIR) + "/tests/data/scenario";
  test_support::ExpectLoaderAndValidateAgree<O>(
      ReadJsonFile(dir + "/paper.json"), dir,
      {{"propagation", "start_s", O::kStartRange, [](O& o, double v) { o.start = v; }},
       {"propagation", "duration_s", O::kDurationRange, [](O& o, double v) { o.duration = v; }},
       {"propagation", "step_s", O::kStepRange, [](O& o, double v) { o.step = v; }},
       {"propagation", "output_interval_s", O::kOutputIntervalRange,
        [](O& o, double v) { o.output_interval = v; }}});
}

TEST(Propagate, ScenarioSectionAndOptionalRoute) {
  nlohmann::json doc = ReadJsonFile(ACSROUTE_SOURCE_DIR "/scenarios/paper-l1000.json");
  doc["propagation"] = {{"frame", "inertial"},
                        {"euler_deg", {10, -20, 30}},
                        {"euler_sequence", "321"},
                        {"rate_rad_s", {1e-3, 0, -1e-3}},
                        {"wheel_momenta_Nms", {0.01, 0, -0.01}},
                        {"duration_s", 60},
                        {"step_s", 0.05},
                        {"output_interval_s", 5}};
  const Scenario sc = ParseScenario(doc, "p.json", ACSROUTE_SOURCE_DIR "/scenarios");
  const PropagationOptions& o = sc.propagation;
  EXPECT_EQ(o.frame, AttitudeFrame::kInertial);
  // q_FB is R_FB = R_BF^T of the angles, to rounding.
  const Eigen::Matrix3d R_BF =
      RotationFromEuler(EulerSequence::k321, kRadPerDeg * Eigen::Vector3d(10, -20, 30));
  EXPECT_LT((o.q_FB.toRotationMatrix() - R_BF.transpose()).norm(), 1e-15);
  EXPECT_EQ(o.w_FB_B, Eigen::Vector3d(1e-3, 0, -1e-3));
  EXPECT_EQ(o.wheel_momenta, Eigen::Vector3d(0.01, 0, -0.01));
  EXPECT_EQ(o.duration, 60);
  EXPECT_EQ(o.step, 0.05);
  EXPECT_EQ(o.output_interval, 5);
  EXPECT_EQ(o.work.max_simulation_steps, sc.mission.limits.work.max_simulation_steps);
  // Without a route: an error for the imaging commands, fine for propagate (route null).
  doc.erase("route");
  try {
    ParseScenario(doc, "p.json", ".");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("route"), std::string::npos) << e.what();
  }
  const Scenario p = ParseScenario(doc, "p.json", ".", ScenarioUse::kPropagation);
  EXPECT_EQ(p.mission.route, nullptr);
  // The work check of propagate names the key.
  doc["propagation"]["step_s"] = 1e-6;
  doc["propagation"]["duration_s"] = 1e5;
  try {
    ParseScenario(doc, "p.json", ".", ScenarioUse::kPropagation);
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("p.json: propagation.step_s: the propagation would take "
                                          "1e+11 RK4 steps",
                                          0),
              0u)
        << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// The loop against a plain RK4 of the same plant

// RK4 on Pack/Unpack of the plant with the environmental torques of disturbances.hpp evaluated
// from scratch at every stage (EnvironmentAt and EnvironmentalTorques with J, the plant's J + dJ
// in PlantDerivative), the quaternion renormalised after every step: the definition of what
// Propagate computes, without its caching.
PlantState PlainPropagate(const PropagationModel& m, const PropagationOptions& o, double h,
                          long n) {
  const int nw = m.spacecraft.wheels.size();
  const Eigen::Matrix3d J = m.spacecraft.J_B;
  const Eigen::Matrix3d Jt = J + m.disturbances.inertia_error_B;
  const Eigen::Matrix3d Jt_inv = Jt.inverse();
  const WheelVector tau = WheelVector::Zero(nw);
  auto f = [&](double t, const PlantVector& v) {
    const PlantState s = Unpack(v, nw);
    const OrbitState os = m.orbit.StateAt(t);
    const Eigen::Vector3d M =
        EnvironmentalTorques(m.disturbances, m.earth, J, s.q_IB.toRotationMatrix().transpose(),
                             os.p_IoS_I, os.v_IoS_I, t)
            .total_B();
    return PackRates(PlantDerivative(Jt, Jt_inv, m.spacecraft.wheels.axes_B, s, tau, M));
  };
  PlantVector v = Pack(InitialPropagationState(m, o));
  for (long j = 0; j < n; ++j) v = Pack(Unpack(Rk4Step(f, o.start + j * h, v, h), nw));
  return Unpack(v, nw);
}

TEST(Propagate, AgreesWithAPlainRk4OfThePlant) {
  // The paper scenario's orbit, inertia (with dJ) and disturbances (gravity gradient,
  // aerodynamics with the exponential atmosphere), a pyramid of four wheels holding momenta, an
  // attitude and rate away from LVLH. Over 600 s at 0.05 s (12,000 steps) both loops take the
  // same steps with the same torques; they differ only in rounding (the order of operations of
  // the cached environment and the per-time factors), ~1e-16 relative per step, which the
  // unstable roll-yaw motion of this inertia (e-folding time ~ 1/n ~ 1000 s) hardly grows over
  // 600 s: a random walk sqrt(12000) 1e-16 ~ 1e-14, amplified by at most e^0.6 ~ 2: tolerance
  // 1e-12 relative on w and 1e-12 on q.
  Scenario sc = LoadScenario(ACSROUTE_SOURCE_DIR "/scenarios/paper-l1000.json");
  sc.mission.spacecraft.wheels = WheelAssembly::Pyramid4(Wheels{}, 0.6155);
  const PropagationModel m{sc.mission.earth, sc.mission.orbit, sc.mission.spacecraft,
                           sc.mission.disturbances};
  PropagationOptions o;
  o.start = 30.0;
  o.q_FB = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  o.w_FB_B = Eigen::Vector3d(2e-3, -1e-3, 5e-4);
  o.wheel_momenta = WheelVector::Constant(4, 0.0);
  o.wheel_momenta << 0.01, -0.005, 0.002, 0.0;
  o.duration = 600;
  o.step = 0.05;
  o.output_interval = 600;
  const PropagationSummary r = Propagate(m, o);
  ASSERT_EQ(r.steps, 12000);
  const PlantState p = PlainPropagate(m, o, 0.05, 12000);
  const double w_scale = p.w_IB_B.norm();
  EXPECT_LT((r.final.w_IB_B - p.w_IB_B).norm(), 1e-12 * w_scale);
  EXPECT_LT((r.final.q_IB.coeffs() - p.q_IB.coeffs()).norm(), 1e-12);
  EXPECT_EQ(r.final.h, p.h);
  // The disturbances acted: the motion differs from the torque-free one by far more.
  sc.mission.disturbances.gravity_gradient = false;
  sc.mission.disturbances.aerodynamic.enabled = false;
  const PlantState free = PlainPropagate(m, o, 0.05, 12000);
  EXPECT_GT((free.w_IB_B - p.w_IB_B).norm(), 1e-6 * w_scale);
}

}  // namespace
}  // namespace acsroute
