// Tests of the Route interface and the paper's route family (13).
#include "acsroute/models/route.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "acsroute/math/angles.hpp"

namespace acsroute {
namespace {

PaperRoute MakePaper(double l) {
  return PaperRoute(Ellipsoid::Krasovsky1940(), 0.05, 100, l,
                    PaperRoute::ParameterAtLatitude(100, 70 * kRadPerDeg),
                    PaperRoute::ParameterAtLatitude(100, 20 * kRadPerDeg));
}

TEST(PaperRoute, FollowsEquation13InGeocentricLatitudeAndLongitude) {
  const PaperRoute route = MakePaper(1000);
  const Ellipsoid ell = Ellipsoid::Krasovsky1940();
  for (double p = route.p_begin(); p <= route.p_end(); p += 1.7e-4) {
    const Eigen::Vector3d x = route.Evaluate(p).c[0];
    const double phi = std::atan2(x.z(), std::hypot(x.x(), x.y()));
    const double lambda = std::atan2(x.y(), x.x());
    // Angles recovered by atan2 from ~6e6 m coordinates: rounding ~1e-16 rad.
    EXPECT_NEAR(phi, kPi / 2 - 100 * p, 1e-14);
    EXPECT_NEAR(lambda, 0.05 * std::sin(1000 * p) / std::sin(100 * p), 1e-14);
    // On the ellipsoid: the paper's h(phi) is the ellipsoid radius at geocentric latitude phi.
    const double F =
        (x.x() * x.x() + x.y() * x.y()) / (ell.a * ell.a) + x.z() * x.z() / (ell.b() * ell.b());
    EXPECT_NEAR(F, 1.0, 1e-15 * 8);
  }
}

TEST(PaperRoute, DerivativesMatchCentralDifferences) {
  for (double l : {1000.0, 3000.0}) {
    const PaperRoute route = MakePaper(l);
    const double R = 6.4e6, alpha = 0.05, k = 100;
    // Bound on |d^n p_EoT/dp^n| on this span: the longitude term contributes ~R alpha l^n /
    // sin(kp) * cos(phi) = R alpha l^n, the latitude term R k^n; products of the factors under
    // Leibniz's rule are bounded by 4x the sum (generous).
    auto bound = [&](int n) { return 4 * R * (alpha * std::pow(l, n) + std::pow(k, n)); };
    for (double p :
         {route.p_begin() + 1e-4, 0.5 * (route.p_begin() + route.p_end()), route.p_end() - 1e-4}) {
      const double d = 1e-7;
      const RouteJet j0 = route.Evaluate(p);
      const RouteJet jp = route.Evaluate(p + d), jm = route.Evaluate(p - d);
      for (int n = 0; n < 3; ++n) {
        const Eigen::Vector3d fd = (jp.Derivative(n) - jm.Derivative(n)) / (2 * d);
        // Central difference: truncation d^2/6 |f^(n+3)| plus rounding 2 eps |f^(n)| / (2d).
        const double tol = d * d / 6 * bound(n + 3) + 1e-16 * bound(n) / d * 4;
        EXPECT_LT((fd - j0.Derivative(n + 1)).norm(), tol) << "l = " << l << " n = " << n;
      }
    }
  }
}

TEST(PaperRoute, RejectsParametersOutsideTheDomain) {
  const Ellipsoid ell = Ellipsoid::Krasovsky1940();
  EXPECT_THROW(PaperRoute(ell, 0.05, 100, 1000, 0.0, 0.01), std::invalid_argument);
  EXPECT_THROW(PaperRoute(ell, 0.05, 100, 1000, 0.01, 0.005), std::invalid_argument);
  EXPECT_THROW(PaperRoute(ell, 0.05, 100, 1000, 0.01, kPi / 100), std::invalid_argument);
  EXPECT_THROW(PaperRoute(ell, 0.05, -1, 1000, 0.01, 0.02), std::invalid_argument);
  try {
    PaperRoute(ell, 0.05, 100, 1000, 0.02, 0.01);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "paper route: need 0 < p_begin < p_end < pi/k = 0.0314159, got p_begin = 0.02, "
                 "p_end = 0.01");
  }
}

TEST(Route, LengthOfAMeridianArcMatchesTheClosedForm) {
  // alpha = 0: the route is the meridian lambda = 0. On a sphere (flattening 0) its length
  // between latitudes is R * (phi0 - phi1); adaptive Simpson to 1 mm.
  const Ellipsoid sphere{6371e3, 0.0};
  const PaperRoute route(sphere, 0.0, 100, 1000,
                         PaperRoute::ParameterAtLatitude(100, 60 * kRadPerDeg),
                         PaperRoute::ParameterAtLatitude(100, 10 * kRadPerDeg));
  EXPECT_NEAR(route.Length(route.p_begin(), route.p_end()), 6371e3 * 50 * kRadPerDeg, 1e-2);
}

}  // namespace
}  // namespace acsroute
