// Tests of the generic integrators: convergence order of RK4 and of the Dormand-Prince 5(4)
// solution, tolerance achieved by the step-size control, rejections, and the failure modes.
#include "acsroute/math/integrators.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>
#include <string>

#include "acsroute/math/angles.hpp"
#include "acsroute/models/orbit.hpp"

namespace acsroute {
namespace {

using Vec1 = Eigen::Matrix<double, 1, 1>;
using Vec2 = Eigen::Vector2d;
using Vec6 = Eigen::Matrix<double, 6, 1>;

// |x(T) - x_exact(T)| of fixed-step RK4 with n steps on [0, T].
template <class Vec, class F, class Exact>
double Rk4GlobalError(F f, const Vec& x0, double T, int n, Exact exact) {
  Vec x = x0;
  const double h = T / n;
  for (int i = 0; i < n; ++i) x = Rk4Step(f, i * h, x, h);
  return (x - exact(T)).norm();
}

TEST(IntegratorRk4, FourthOrderOnExponentialDecay) {
  // x' = lambda x, lambda = -1, T = 1. RK4's amplification is the degree-4 Taylor polynomial
  // R(z) of e^z, z = lambda h, and e^-z R(z) = 1 - z^5/120 (1 - 5z/6 + O(z^2)), so the global
  // relative error is T lambda^5 h^4 / 120 (1 - 5 lambda h / 6 + ...) and the ratio for halving
  // h is 16 (1 - 5 lambda h / 12 + O(h^2)) = 16.7 at h = 0.1: the window 14..18 (16 +- 12%)
  // admits this O(h) correction with room and nothing of a neighbouring order (8 or 32).
  // Error sizes: 3e-7 at h = 0.1 against rounding ~1e-16 per step: rounding is irrelevant.
  const double lambda = -1.0;
  auto f = [lambda](double, const Vec1& x) -> Vec1 { return lambda * x; };
  auto exact = [lambda](double t) { return Vec1(std::exp(lambda * t)); };
  const double e1 = Rk4GlobalError(f, Vec1(1.0), 1.0, 10, exact);
  const double e2 = Rk4GlobalError(f, Vec1(1.0), 1.0, 20, exact);
  const double e4 = Rk4GlobalError(f, Vec1(1.0), 1.0, 40, exact);
  EXPECT_GT(e1 / e2, 14.0);
  EXPECT_LT(e1 / e2, 18.0);
  EXPECT_GT(e2 / e4, 14.0);
  EXPECT_LT(e2 / e4, 18.0);
  // Leading term itself at h = 0.1: e^-1 T h^4 / 120 (1 + 5 h / 6) = 3.32e-7; the next term of
  // e^-z R(z), 15 z^2 / 5040 relative to 1/120, adds 0.36 %: 1 % tolerance.
  EXPECT_NEAR(e1, std::exp(-1.0) * 1e-4 / 120 * (1 + 5.0 / 60), 0.01 * 3.32e-7);
  // And exactly: on a linear problem n RK4 steps are R(z)^n, to rounding (a few ulp per step).
  const double z = -0.1, R = 1 + z + z * z / 2 + z * z * z / 6 + z * z * z * z / 24;
  EXPECT_NEAR(e1, std::pow(R, 10) - std::exp(-1.0), 1e-15);
}

TEST(IntegratorRk4, FourthOrderOnHarmonicOscillator) {
  // x'' = -x from (1, 0) over T = 10 (1.6 periods). For z = i theta (theta = h) RK4's error per
  // step is a phase lag theta^5/120 with relative corrections O(theta^2), plus an amplitude loss
  // O(theta^6); the global error is T h^4 / 120 (1 + O(h)), 8.3e-6 at h = 0.1, and the halving
  // ratio is 16 (1 + O(h)) with a small coefficient: window 14..18 as above.
  auto f = [](double, const Vec2& x) -> Vec2 { return Vec2(x[1], -x[0]); };
  auto exact = [](double t) { return Vec2(std::cos(t), -std::sin(t)); };
  const double e1 = Rk4GlobalError(f, Vec2(1.0, 0.0), 10.0, 100, exact);
  const double e2 = Rk4GlobalError(f, Vec2(1.0, 0.0), 10.0, 200, exact);
  EXPECT_GT(e1 / e2, 14.0);
  EXPECT_LT(e1 / e2, 18.0);
  // Leading term T h^4 / 120 = 8.33e-6: relative corrections O(h^2) to the phase (0.36 %) and
  // the amplitude loss T h^5 / 144 in quadrature (0.3 %): 1 % tolerance.
  EXPECT_NEAR(e1, 10.0 * 1e-4 / 120, 0.01 * 8.33e-6);
}

TEST(IntegratorDormandPrince, FifthOrderWithFixedSteps) {
  // With tolerances of 1 every step is accepted and the controller always wants 5 h, so the
  // step is h_max throughout: a fixed-step run of the 5th-order (propagated) solution. On
  // x' = -x its amplification is R(z) = 1 + sum_k z^(k+1) b^T A^k 1 = sum_{k<=5} z^k/k! + z^6/600
  // (from the tableau), and e^-z R(z) = 1 + z^6/3600 (1 - 12 z / 7 + O(z^2)): global error
  // e^-1 T h^5 / 3600 (1 + 1.71 h), so halving h divides it by 32 (1 + 1.71 h) / (1 + 0.86 h)
  // = 34.5 at h = 0.1, 33.3 at h = 0.05; the window 28..36 (32 +- 12 %) holds both and excludes
  // the neighbouring orders. Sizes 1.2e-9 and 3.6e-11 at h = 0.1, 0.05 against rounding ~1e-16
  // per step.
  auto f = [](double, const Vec1& x) -> Vec1 { return -x; };
  auto run = [&](double h) {
    const double z = -h;
    double R = 1, term = 1;
    for (int k = 1; k <= 5; ++k) R += (term *= z / k);
    R += std::pow(z, 6) / 600;
    DormandPrinceOptions o;
    o.rel_tol = o.abs_tol = 1.0;
    o.h_initial = o.h_max = o.h_min = h;
    const auto r = IntegrateDormandPrince(f, 0.0, Vec1(1.0), 1.0, o);
    EXPECT_EQ(r.rejected_steps, 0);
    EXPECT_EQ(r.accepted_steps, std::lround(1.0 / h));
    EXPECT_EQ(r.t, 1.0);
    // Fixed steps on a linear problem: exactly R(z)^n up to rounding (a few ulp per step).
    EXPECT_NEAR(r.x[0], std::pow(R, std::lround(1.0 / h)), 1e-14);
    return std::abs(r.x[0] - std::exp(-1.0));
  };
  const double e1 = run(0.1), e2 = run(0.05), e4 = run(0.025);
  EXPECT_GT(e1 / e2, 28.0);
  EXPECT_LT(e1 / e2, 36.0);
  EXPECT_GT(e2 / e4, 28.0);
  EXPECT_LT(e2 / e4, 36.0);
}

TEST(IntegratorDormandPrince, ReachesToleranceOnOscillator) {
  // Each accepted step's local error is within tol in the weighted RMS norm (scale ~ tol here:
  // |x| <= 1, rel_tol = abs_tol = tol); the oscillator neither amplifies nor damps errors, so
  // the global error is at most the sum of the local ones: <= tol * steps. (The 5th-order
  // solution is propagated while the estimate is of the 4th-order one: in practice it is
  // smaller.) Step count: the estimate is O(h^5), so the controller's h ~ tol^(1/5) and a 1e4
  // times tighter tolerance costs 10^(4/5) = 6.31 times the steps; the ramp from h_initial and
  // the shortened last step shift the counts by a few steps in ~100: window 6.31 +- 20 %.
  auto f = [](double, const Vec2& x) -> Vec2 { return Vec2(x[1], -x[0]); };
  int observed = 0;
  double t_prev = 0.0;
  bool monotone = true;
  auto obs = [&](double t, const Vec2&) {
    ++observed;
    monotone = monotone && t > t_prev;
    t_prev = t;
  };
  const double T = 10 * kPi;  // 5 periods
  long steps[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    const double tol = k == 0 ? 1e-6 : 1e-10;
    DormandPrinceOptions o;
    o.rel_tol = tol;
    o.abs_tol = tol;
    observed = 0;
    t_prev = 0.0;
    const auto r = IntegrateDormandPrince(f, 0.0, Vec2(1.0, 0.0), T, o, obs);
    EXPECT_EQ(r.t, T);
    EXPECT_EQ(observed, r.accepted_steps);
    EXPECT_TRUE(monotone);
    EXPECT_EQ(t_prev, T);
    EXPECT_EQ(r.evaluations, 1 + 6 * (r.accepted_steps + r.rejected_steps));  // FSAL
    const double err = (r.x - Vec2(std::cos(T), -std::sin(T))).norm();
    EXPECT_LT(err, tol * r.accepted_steps) << "tol " << tol;
    steps[k] = r.accepted_steps;
  }
  const double ratio = double(steps[1]) / double(steps[0]);
  EXPECT_GT(ratio, 0.8 * 6.31);
  EXPECT_LT(ratio, 1.2 * 6.31);
}

TEST(IntegratorDormandPrince, KeplerEnergyAndPositionAgainstAnalyticOrbit) {
  // Kepler problem r'' = -mu r/|r|^3 with mu = 1, a = 1, e = 0.6 (perigee at r = 0.4 with speed
  // 2: strong step-size variation), three periods (n = 1), ending at perigee. Energy
  // -mu/(2a) = -0.5 is conserved by the flow; each accepted step's local error is ~tol in the
  // scaled norm and |r|, |v|, 1/r are ~1 in these units, so the energy changes by ~tol per step
  // and, summed without cancellation, by at most ~tol * steps. The position drifts along the
  // orbit because an energy error changes the period, so errors grow like the sum of the local
  // ones times (1 + n t): bound tol * steps * (1 + n T) against Orbit::StateAt (Kepler solved to
  // rounding). At perigee an along-track time error dt moves r by v dt and v by |a| dt, so the
  // velocity error is |a| / v = (1 / 0.4^2) / 2 = 3.1 times the position error: factor 4.
  KeplerElements el;
  el.semi_major_axis = 1.0;
  el.eccentricity = 0.6;
  el.inclination = 0.4;
  el.raan = 0.7;
  el.arg_perigee = 1.1;
  const Orbit orbit = Orbit::Keplerian(1.0, el);
  const OrbitState s0 = orbit.StateAt(0.0);
  Vec6 x0;
  x0 << s0.p_IoS_I, s0.v_IoS_I;
  auto f = [](double, const Vec6& x) -> Vec6 {
    const Eigen::Vector3d r = x.head<3>();
    Vec6 d;
    d << x.tail<3>(), -r / (r.squaredNorm() * r.norm());
    return d;
  };
  auto energy = [](const Vec6& x) {
    return 0.5 * x.tail<3>().squaredNorm() - 1 / x.head<3>().norm();
  };
  const double T = 3 * orbit.period();
  DormandPrinceOptions o;
  o.rel_tol = 1e-10;
  o.abs_tol = 1e-10;
  const auto r = IntegrateDormandPrince(f, 0.0, x0, T, o);
  const double tol = 1e-10;
  EXPECT_NEAR(energy(r.x), -0.5, tol * r.accepted_steps);
  const OrbitState s1 = orbit.StateAt(T);
  EXPECT_LT((r.x.head<3>() - s1.p_IoS_I).norm(), tol * r.accepted_steps * (1 + T));
  EXPECT_LT((r.x.tail<3>() - s1.v_IoS_I).norm(), 4 * tol * r.accepted_steps * (1 + T));
}

TEST(IntegratorDormandPrince, RejectsStepsOnStiffStart) {
  // x' = -k (x - cos t), k = 100, x(0) = 0: a transient e^(-100 t) and then the slow solution
  // (k^2 cos t + k sin t)/(k^2 + 1). The first trial step h = 1 has k h = 100, far outside the
  // method's stability region (|z| < ~3.3): rejected. The run must still end accurate: the
  // problem is contractive (errors decay like e^(-k t)), so the global error stays ~ tol per
  // step, bound tol * steps.
  const double k = 100.0;
  auto f = [k](double t, const Vec1& x) -> Vec1 { return Vec1(-k * (x[0] - std::cos(t))); };
  auto exact = [k](double t) {
    const double c = -k * k / (k * k + 1);
    return (k * k * std::cos(t) + k * std::sin(t)) / (k * k + 1) + c * std::exp(-k * t);
  };
  DormandPrinceOptions o;
  o.rel_tol = o.abs_tol = 1e-8;
  o.h_initial = 1.0;
  const auto r = IntegrateDormandPrince(f, 0.0, Vec1(0.0), 2.0, o);
  EXPECT_GT(r.rejected_steps, 0);
  EXPECT_NEAR(r.x[0], exact(2.0), 1e-8 * r.accepted_steps);
}

TEST(IntegratorDormandPrince, ThrowsBelowHMinNamingTime) {
  // x' = x^2, x(0) = 1: x = 1/(1 - t) blows up at t = 1. Near t = 1 the controller shrinks h
  // like (1 - t) tol^(1/5), so it must give up just before t = 1.
  auto f = [](double, const Vec1& x) -> Vec1 { return Vec1(x[0] * x[0]); };
  try {
    IntegrateDormandPrince(f, 0.0, Vec1(1.0), 2.0, DormandPrinceOptions{});
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("IntegrateDormandPrince: step size "), std::string::npos) << msg;
    EXPECT_NE(msg.find(" below h_min = 1e-09 at t = 0.99999"), std::string::npos) << msg;
  }
  // Deterministic case, exact message: x' = -1000 x with h_min = h_initial = 1. The first step
  // has an enormous error estimate, so the factor is the floor 0.2: h = 0.2 < h_min at t = 0.
  auto stiff = [](double, const Vec1& x) -> Vec1 { return -1000.0 * x; };
  DormandPrinceOptions o;
  o.h_min = o.h_initial = 1.0;
  try {
    IntegrateDormandPrince(stiff, 0.0, Vec1(1.0), 5.0, o);
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "IntegrateDormandPrince: step size 0.2 below h_min = 1 at t = 0");
  }
}

TEST(IntegratorDormandPrince, ThrowsOnMaxStepsAndBadOptions) {
  auto f = [](double, const Vec2& x) -> Vec2 { return Vec2(x[1], -x[0]); };
  DormandPrinceOptions o;
  o.max_steps = 0;
  try {
    IntegrateDormandPrince(f, 0.0, Vec2(1.0, 0.0), 1.0, o);
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "IntegrateDormandPrince: max_steps = 0 exceeded at t = 0");
  }
  o.max_steps = 10;  // 10 steps of at most h_max = 10 cannot reach 1e3
  EXPECT_THROW(IntegrateDormandPrince(f, 0.0, Vec2(1.0, 0.0), 1e3, o), std::runtime_error);

  DormandPrinceOptions bad;
  bad.h_min = 0.0;
  try {
    IntegrateDormandPrince(f, 0.0, Vec2(1.0, 0.0), 1.0, bad);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "IntegrateDormandPrince: h_min = 0, h_max = 10: need 0 < h_min <= h_max");
  }
  EXPECT_THROW(IntegrateDormandPrince(f, 1.0, Vec2(1.0, 0.0), 0.0, DormandPrinceOptions{}),
               std::invalid_argument);
  // t1 == t0: nothing to do, x0 back.
  const auto r = IntegrateDormandPrince(f, 1.0, Vec2(1.0, 2.0), 1.0, DormandPrinceOptions{});
  EXPECT_EQ(r.x, Vec2(1.0, 2.0));
  EXPECT_EQ(r.accepted_steps, 0);
}

}  // namespace
}  // namespace acsroute
