// Tests of the one-axis error bounds (paper sec. 3.3): regime classification, the paper's closed
// forms against the numerically integrated L1 norm of the impulse response, continuity at
// critical damping, the bang-bang worst case in a simulation, scaling laws, input checks.
#include "acsroute/analysis/bounds.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "acsroute/math/integrators.hpp"

namespace acsroute {
namespace {

// J = 2 kg m^2, k_a = 1 N m give w_n = sqrt(2 k_a / J) = 1 rad/s and zeta = k_w / 4.
constexpr double kJ = 2.0, kKa = 1.0;
double KwFor(double zeta) { return 4.0 * zeta; }

TEST(BoundsRegime, ClassifiesAndReportsNaturalFrequencyAndDampingRatio) {
  const AxisBounds u = ComputeAxisBounds(kJ, kKa, KwFor(0.5), 1.0);
  EXPECT_EQ(u.regime, DampingRegime::kUnderdamped);
  EXPECT_DOUBLE_EQ(u.w_n, 1.0);
  EXPECT_DOUBLE_EQ(u.zeta, 0.5);
  EXPECT_EQ(ComputeAxisBounds(kJ, kKa, KwFor(2.0), 1.0).regime, DampingRegime::kOverdamped);
  EXPECT_EQ(ComputeAxisBounds(kJ, kKa, KwFor(1.0), 1.0).regime, DampingRegime::kCritical);
  // The band is |k_w^2 - 8 k_a J| <= 1e-10 * 8 k_a J, i.e. |zeta - 1| <~ 5e-11.
  EXPECT_EQ(ClassifyDamping(kJ, kKa, KwFor(1.0 + 2e-11)), DampingRegime::kCritical);
  EXPECT_EQ(ClassifyDamping(kJ, kKa, KwFor(1.0 - 2e-11)), DampingRegime::kCritical);
  EXPECT_EQ(ClassifyDamping(kJ, kKa, KwFor(1.0 + 1e-9)), DampingRegime::kOverdamped);
  EXPECT_EQ(ClassifyDamping(kJ, kKa, KwFor(1.0 - 1e-9)), DampingRegime::kUnderdamped);
  EXPECT_STREQ(ToString(DampingRegime::kOverdamped), "overdamped");
}

TEST(BoundsImpulse, InitialValuesDerivativeAndSignChanges) {
  for (double zeta : {0.3, 1.0, 2.0}) {
    const double kw = KwFor(zeta);
    // A unit impulse gives a(0+) = 0, a'(0+) = 1/J.
    EXPECT_EQ(ImpulseResponse(kJ, kKa, kw, BoundOutput::kAttitude, 0.0), 0.0);
    EXPECT_DOUBLE_EQ(ImpulseResponse(kJ, kKa, kw, BoundOutput::kRate, 0.0), 1.0 / kJ);
    // Central difference of h_a against h_a': error ~ dt^2 |h_a'''| / 6 <= 1e-10 * 52 / 12
    // = 4e-10 with dt = 1e-5 s (|h_a'''| <= lambda_fast^3 / J, lambda_fast = 2 + sqrt(3) at
    // zeta = 2), rounding ~ 1e-17 / 1e-5 = 1e-12.
    for (double t : {0.3, 1.7, 4.0}) {
      const double dt = 1e-5;
      const double fd = (ImpulseResponse(kJ, kKa, kw, BoundOutput::kAttitude, t + dt) -
                         ImpulseResponse(kJ, kKa, kw, BoundOutput::kAttitude, t - dt)) /
                        (2 * dt);
      EXPECT_NEAR(fd, ImpulseResponse(kJ, kKa, kw, BoundOutput::kRate, t), 1e-9) << zeta;
    }
    // The analytic sign changes are zeros: |h(t_k)| ~ rounding of t_k times |h'| ~ 1e-15.
    for (BoundOutput out : {BoundOutput::kAttitude, BoundOutput::kRate})
      for (double t : ImpulseResponseSignChanges(kJ, kKa, kw, out, 30.0))
        EXPECT_NEAR(ImpulseResponse(kJ, kKa, kw, out, t), 0.0, 1e-14) << zeta << " " << t;
  }
  EXPECT_EQ(ImpulseResponseSignChanges(kJ, kKa, KwFor(0.3), BoundOutput::kAttitude, 30.0).size(),
            9u);  // k pi / psi < 30 s with psi = sqrt(1 - 0.09) = 0.954: k = 1..9
}

// Numerical M_max ||h||_1: adaptive GK15 to 1e-13 per piece, tail beyond 40 / lambda_slow below
// 1e-13 relative (docs/bounds.md), so comparisons at 1e-10 leave a 1000x margin.
constexpr double kQuadRelTol = 1e-10;

struct PaperCase {
  double zeta;
  DampingRegime regime;
};

void ExpectPaperEqualsL1(const PaperCase& c) {
  const double kw = KwFor(c.zeta), M = 0.01;
  const AxisBounds b = ComputeAxisBounds(kJ, kKa, kw, M);
  ASSERT_EQ(b.regime, c.regime) << c.zeta;
  const double num_a = M * ImpulseResponseL1Numerical(kJ, kKa, kw, BoundOutput::kAttitude);
  const double num_r = M * ImpulseResponseL1Numerical(kJ, kKa, kw, BoundOutput::kRate);
  const double ratio_a = b.attitude_paper / num_a, ratio_r = b.rate_paper / num_r;
  std::printf("  zeta %-6g %-11s paper/L1: attitude %.15f rate %.15f\n", c.zeta, ToString(c.regime),
              ratio_a, ratio_r);
  // The paper's bounds are upper bounds; they turn out to be the L1 norms exactly.
  EXPECT_GE(ratio_a, 1.0 - kQuadRelTol);
  EXPECT_GE(ratio_r, 1.0 - kQuadRelTol);
  EXPECT_NEAR(ratio_a, 1.0, kQuadRelTol) << c.zeta;
  EXPECT_NEAR(ratio_r, 1.0, kQuadRelTol) << c.zeta;
  // Tight closed forms: the same values, computed stably.
  EXPECT_NEAR(b.attitude_tight / num_a, 1.0, kQuadRelTol) << c.zeta;
  EXPECT_NEAR(b.rate_tight / num_r, 1.0, kQuadRelTol) << c.zeta;
}

TEST(BoundsPaper, OverdampedClosedFormsAreTheL1Norms) {
  for (double z : {1.01, 1.5, 3.0, 10.0}) ExpectPaperEqualsL1({z, DampingRegime::kOverdamped});
}

TEST(BoundsPaper, UnderdampedCothBoundsAreTheL1Norms) {
  for (double z : {0.02, 0.3, 0.5, 0.7, 0.99})
    ExpectPaperEqualsL1({z, DampingRegime::kUnderdamped});
}

TEST(BoundsPaper, CriticalClosedFormsAreTheL1Norms) {
  ExpectPaperEqualsL1({1.0, DampingRegime::kCritical});
}

TEST(BoundsTight, ContinuousAcrossCriticalDamping) {
  const AxisBounds crit = ComputeAxisBounds(kJ, kKa, KwFor(1.0), 1.0);
  EXPECT_DOUBLE_EQ(crit.rate_tight, 2.0 / std::numbers::e / std::sqrt(2.0 * kJ * kKa));
  for (double delta : {1e-2, 1e-4, 1e-6, 1e-8}) {
    for (double sign : {-1.0, 1.0}) {
      const AxisBounds b = ComputeAxisBounds(kJ, kKa, KwFor(1.0 + sign * delta), 1.0);
      ASSERT_NE(b.regime, DampingRegime::kCritical);
      // Rate: 2 exp(-(1 + x/3 + O(x^2))), x = 1 - 1/zeta^2 ~ 2 (zeta - 1): relative change
      // ~ (2/3) delta. Attitude: exactly constant above, coth(pi/(2u)) - 1 ~ 2 exp(-pi/sqrt(2
      // delta)) < 1e-6 below. Both within delta.
      EXPECT_NEAR(b.rate_tight / crit.rate_tight, 1.0, delta) << sign * delta;
      EXPECT_NEAR(b.attitude_tight / crit.attitude_tight, 1.0, delta) << sign * delta;
      // The paper's pow/arccos forms converge too; their rounding error eps / (2 r) with
      // r = sqrt(2 delta) >= 1.4e-4 stays below 1e-12.
      EXPECT_NEAR(b.rate_paper / crit.rate_tight, 1.0, delta) << sign * delta;
      EXPECT_NEAR(b.attitude_paper / crit.attitude_tight, 1.0, delta) << sign * delta;
    }
  }
}

TEST(BoundsTight, SmallZetaAndNearCriticalAgreeWithQuadrature) {
  // Far from the paper's cases: many lobes (zeta = 0.005: ~2500 sign changes), and within
  // 1e-6 of critical damping where only the stable forms are accurate to 1e-10.
  for (double z : {0.005, 1.0 - 1e-6, 1.0 + 1e-6}) {
    const double kw = KwFor(z);
    const AxisBounds b = ComputeAxisBounds(kJ, kKa, kw, 1.0);
    EXPECT_NEAR(b.attitude_tight / ImpulseResponseL1Numerical(kJ, kKa, kw, BoundOutput::kAttitude),
                1.0, kQuadRelTol)
        << z;
    EXPECT_NEAR(b.rate_tight / ImpulseResponseL1Numerical(kJ, kKa, kw, BoundOutput::kRate), 1.0,
                kQuadRelTol)
        << z;
  }
}

TEST(BoundsTail, HorizonFollowsTheSlowPole) {
  // zeta = 3: the slow pole is w_n (3 - sqrt(8)) = 0.172 rad/s, not zeta w_n = 3 rad/s. Cut at
  // 40 / (zeta w_n) = 13.3 s, int |h_a| misses exp(-0.172 * 13.3) = 10 % of ||h_a||_1.
  const double kw = KwFor(3.0), full = 1.0 / (2.0 * kKa);
  const double short_cut =
      ImpulseResponseL1Numerical(kJ, kKa, kw, BoundOutput::kAttitude, 40.0 / 3);
  std::printf("  zeta 3: int_0^{40/(zeta w_n)} |h_a| / ||h_a||_1 = %.4f\n", short_cut / full);
  EXPECT_LT(short_cut / full, 0.95);
  // Default horizon 40 / lambda_slow: the missing tail is ~exp(-40) (lambda_f / (lambda_f -
  // lambda_s)) ~ 4e-18: doubling the horizon changes nothing at the quadrature tolerance.
  for (double zeta : {0.05, 0.7, 1.0, 3.0}) {
    const double k = KwFor(zeta), T = ImpulseResponseTailHorizon(kJ, kKa, k);
    for (BoundOutput out : {BoundOutput::kAttitude, BoundOutput::kRate})
      EXPECT_NEAR(ImpulseResponseL1Numerical(kJ, kKa, k, out, T) /
                      ImpulseResponseL1Numerical(kJ, kKa, k, out, 2 * T),
                  1.0, 1e-12)
          << zeta;
  }
}

// Simulates J a'' + k_w a' + 2 k_a a = M_max sign(h(T - t)) from rest to T, by RK4 on each
// interval between switches (the input is constant there, so RK4 keeps its order). Returns the
// state at T; `peak` gets max |component| over the steps.
Eigen::Vector2d SimulateBangBang(double J, double k_a, double k_w, double M_max, BoundOutput out,
                                 double T, double h_max, Eigen::Vector2d* peak) {
  std::vector<double> knots{0.0};
  const std::vector<double> zeros = ImpulseResponseSignChanges(J, k_a, k_w, out, T);
  for (auto it = zeros.rbegin(); it != zeros.rend(); ++it) knots.push_back(T - *it);
  knots.push_back(T);
  Eigen::Vector2d x = Eigen::Vector2d::Zero();
  *peak = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i + 1 < knots.size(); ++i) {
    const double t0 = knots[i], t1 = knots[i + 1];
    const double tau_mid = T - 0.5 * (t0 + t1);
    const double M =
        ImpulseResponse(J, k_a, k_w, out, tau_mid) >= 0.0 ? M_max : -M_max;  // sign(h(T - t))
    const auto f = [&](double, const Eigen::Vector2d& s) {
      return Eigen::Vector2d(s[1], (M - k_w * s[1] - 2.0 * k_a * s[0]) / J);
    };
    const int n = std::max(1, static_cast<int>(std::ceil((t1 - t0) / h_max)));
    const double h = (t1 - t0) / n;
    for (int k = 0; k < n; ++k) {
      x = Rk4Step(f, t0 + k * h, x, h);
      *peak = peak->cwiseMax(x.cwiseAbs());
    }
  }
  return x;
}

TEST(BoundsWorstCase, BangBangDisturbanceReachesTheTightValues) {
  const double M = 0.02;
  for (double zeta : {0.3, 1.0, 2.0}) {
    const double kw = KwFor(zeta);
    const AxisBounds b = ComputeAxisBounds(kJ, kKa, kw, M);
    // T = 40 / lambda_slow: the tail int_T^inf |h| left out is < 1e-13 of ||h||_1.
    const double T = ImpulseResponseTailHorizon(kJ, kKa, kw);
    // RK4 with h = 5e-3 s: global error ~ w_n T (w_n h)^4 / 10 ~ 150 * 6e-10 / 10 ~ 1e-8
    // relative (measured: 1e-14 to 2e-10), far above the tail.
    constexpr double kSimRelTol = 1e-8, kStep = 5e-3;
    Eigen::Vector2d peak;
    const Eigen::Vector2d xa =
        SimulateBangBang(kJ, kKa, kw, M, BoundOutput::kAttitude, T, kStep, &peak);
    std::printf("  zeta %g: a(T)/attitude_tight - 1 = %.2e\n", zeta, xa[0] / b.attitude_tight - 1);
    EXPECT_NEAR(xa[0] / b.attitude_tight, 1.0, kSimRelTol) << zeta;
    EXPECT_LE(peak[0], b.attitude_tight * (1 + kSimRelTol)) << zeta;
    EXPECT_LE(peak[1], b.rate_tight * (1 + kSimRelTol)) << zeta;
    const Eigen::Vector2d xr =
        SimulateBangBang(kJ, kKa, kw, M, BoundOutput::kRate, T, kStep, &peak);
    std::printf("  zeta %g: a'(T)/rate_tight - 1 = %.2e\n", zeta, xr[1] / b.rate_tight - 1);
    EXPECT_NEAR(xr[1] / b.rate_tight, 1.0, kSimRelTol) << zeta;
    EXPECT_LE(peak[0], b.attitude_tight * (1 + kSimRelTol)) << zeta;
    EXPECT_LE(peak[1], b.rate_tight * (1 + kSimRelTol)) << zeta;
  }
}

TEST(BoundsScaling, LinearInMmaxAndFunctionsOfZetaOnly) {
  const AxisBounds b1 = ComputeAxisBounds(kJ, kKa, KwFor(0.4), 1e-3);
  const AxisBounds b3 = ComputeAxisBounds(kJ, kKa, KwFor(0.4), 3e-3);
  // One multiplication by M_max in each formula: exact up to a couple of roundings.
  EXPECT_NEAR(b3.attitude_tight / b1.attitude_tight, 3.0, 1e-14);
  EXPECT_NEAR(b3.rate_tight / b1.rate_tight, 3.0, 1e-14);
  EXPECT_NEAR(b3.attitude_paper / b1.attitude_paper, 3.0, 1e-14);
  EXPECT_NEAR(b3.rate_paper / b1.rate_paper, 3.0, 1e-14);
  EXPECT_EQ(ComputeAxisBounds(kJ, kKa, 1.0, 0.0).rate_tight, 0.0);
  // a_tight = M_max / (2 k_a) f(zeta), rate_tight = M_max / sqrt(2 J k_a) g(zeta): a satellite
  // axis (J = 350 kg m^2, k_a = 0.8 N m) at the same zeta gives the same f, g to rounding
  // (~10 operations, 1e-14).
  for (double zeta : {0.3, 1.0, 2.5}) {
    const double J = 350.0, ka = 0.8, kw = zeta * 2.0 * std::sqrt(2.0 * ka * J), M = 4e-5;
    const AxisBounds s = ComputeAxisBounds(J, ka, kw, M);
    const AxisBounds r = ComputeAxisBounds(kJ, kKa, KwFor(zeta), 1.0);
    EXPECT_NEAR(s.zeta, zeta, 1e-15);
    EXPECT_NEAR(s.attitude_tight * 2.0 * ka / M, r.attitude_tight * 2.0 * kKa, 1e-14) << zeta;
    EXPECT_NEAR(s.rate_tight * std::sqrt(2.0 * J * ka) / M,
                r.rate_tight * std::sqrt(2.0 * kJ * kKa), 1e-14)
        << zeta;
  }
  // f(zeta) in closed form at zeta = 0.5: coth(pi * 0.5 / (2 sqrt(0.75))) = coth(0.9069).
  EXPECT_NEAR(ComputeAxisBounds(kJ, kKa, KwFor(0.5), 1.0).attitude_tight * 2.0 * kKa,
              1.0 / std::tanh(std::numbers::pi * 0.5 / (2.0 * std::sqrt(0.75))), 1e-15);
}

TEST(BoundsInvalid, ThrowsNamingTheArgument) {
  const auto message = [](auto&& call) {
    try {
      call();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  EXPECT_EQ(message([] { ComputeAxisBounds(0.0, 1.0, 1.0, 1.0); }),
            "ComputeAxisBounds: J = 0: must be > 0 [kg m^2]");
  EXPECT_EQ(message([] { ComputeAxisBounds(1.0, -1.0, 1.0, 1.0); }),
            "ComputeAxisBounds: k_a = -1: must be > 0 [N m]");
  EXPECT_EQ(message([] { ComputeAxisBounds(1.0, 1.0, 0.0, 1.0); }),
            "ComputeAxisBounds: k_w = 0: must be > 0 [N m s]");
  EXPECT_EQ(message([] { ComputeAxisBounds(1.0, 1.0, 1.0, -0.5); }),
            "ComputeAxisBounds: M_max = -0.5: must be >= 0 [N m]");
  EXPECT_EQ(message([] { ComputeAxisBounds(std::nan(""), 1.0, 1.0, 1.0); }),
            "ComputeAxisBounds: J = nan: must be > 0 [kg m^2]");
  EXPECT_EQ(
      message([] { ComputeAxisBounds(1.0, std::numeric_limits<double>::infinity(), 1.0, 1.0); }),
      "ComputeAxisBounds: k_a = inf: must be > 0 [N m]");
  EXPECT_EQ(message([] { PaperAxisBounds(1.0, 1.0, -2.0, 1.0); }),
            "PaperAxisBounds: k_w = -2: must be > 0 [N m s]");
  EXPECT_EQ(message([] { ImpulseResponse(1.0, 1.0, 1.0, BoundOutput::kRate, -1.0); }),
            "ImpulseResponse: t = -1: must be >= 0 [s]");
  EXPECT_EQ(message([] {
              ImpulseResponseSignChanges(2.0, 1.0, 1.0, BoundOutput::kAttitude,
                                         std::numeric_limits<double>::infinity());
            }),
            "ImpulseResponseSignChanges: t_end = inf: must be finite and >= 0 [s]");
}

// Prints the table of docs/bounds.md (f, g and the paper/numerical ratios over zeta).
TEST(BoundsTable, RatiosOverZeta) {
  std::printf(
      "  zeta | f = a_tight 2k_a/M | g = rate_tight sqrt(2Jk_a)/M | paper/L1 a | paper/L1 rate\n");
  for (double zeta : {0.3, 0.5, 0.7, 1.0, 1.5, 3.0}) {
    const double kw = KwFor(zeta);
    const AxisBounds b = ComputeAxisBounds(kJ, kKa, kw, 1.0);
    const double na = ImpulseResponseL1Numerical(kJ, kKa, kw, BoundOutput::kAttitude);
    const double nr = ImpulseResponseL1Numerical(kJ, kKa, kw, BoundOutput::kRate);
    std::printf("  %4g | %.12f | %.12f | %.13f | %.13f\n", zeta, b.attitude_tight * 2.0 * kKa,
                b.rate_tight * std::sqrt(2.0 * kJ * kKa), b.attitude_paper / na, b.rate_paper / nr);
    EXPECT_NEAR(b.attitude_paper / na, 1.0, kQuadRelTol);
    EXPECT_NEAR(b.rate_paper / nr, 1.0, kQuadRelTol);
  }
}

}  // namespace
}  // namespace acsroute
