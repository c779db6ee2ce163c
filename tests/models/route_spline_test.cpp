// Tests of SplineRoute: interpolation, derivatives, continuity at knots, natural end conditions,
// meridian and antimeridian cases, input validation.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "acsroute/math/angles.hpp"
#include "acsroute/models/earth.hpp"
#include "acsroute/models/route.hpp"

namespace acsroute {

/// White-box access to the interval polynomials (declared a friend of SplineRoute).
struct SplineRouteTestAccess {
  static const std::vector<double>& knots(const SplineRoute& r) { return r.knots_; }
  static RouteJet EvaluateInterval(const SplineRoute& r, std::size_t i, double p) {
    return r.EvaluateInterval(i, p);
  }
  static const std::array<double, 6>& LatCoef(const SplineRoute& r, std::size_t i) {
    return r.lat_coef_[i];
  }
  static const std::array<double, 6>& LonCoef(const SplineRoute& r, std::size_t i) {
    return r.lon_coef_[i];
  }
};

namespace {

using Access = SplineRouteTestAccess;
constexpr double kEps = std::numeric_limits<double>::epsilon();

std::vector<LatLon> Deg(const std::vector<std::pair<double, double>>& ll) {
  std::vector<LatLon> w;
  for (const auto& [lat, lon] : ll) w.push_back({lat * kRadPerDeg, lon * kRadPerDeg});
  return w;
}

// An irregularly spaced track over central Europe, chords 110-250 km.
std::vector<LatLon> EuropeTrack() {
  return Deg({{48.0, 2.0}, {49.0, 4.5}, {50.5, 5.0}, {51.0, 8.0}, {50.0, 11.0}, {48.5, 12.0}});
}

std::string ThrowMessage(const Ellipsoid& ell, const std::vector<LatLon>& w) {
  try {
    SplineRoute r(ell, w);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no exception)";
}

/// Bounds of |d^k p_EoT_E / dp^k|, k = 0..5, over the whole route. k <= 3 from the route's own
/// jets; k = 4, 5 by first and second differences of the returned third derivative on a grid of
/// spacing dp (a small fraction of the length over which the route's curvature varies, so the
/// differences are the derivatives to a few per cent; the factor 2 applied by the caller covers
/// that and the grid missing the exact maximum).
std::array<double, 6> DerivativeBounds(const Route& r, double dp) {
  std::array<double, 6> M{};
  const int n = static_cast<int>(std::ceil((r.p_end() - r.p_begin()) / dp));
  std::vector<Eigen::Vector3d> d3;
  for (int i = 0; i <= n; ++i) {
    const RouteJet j = r.Evaluate(r.p_begin() + (r.p_end() - r.p_begin()) * i / n);
    for (int k = 0; k <= 3; ++k) M[k] = std::max(M[k], j.Derivative(k).norm());
    d3.push_back(j.Derivative(3));
  }
  const double h = (r.p_end() - r.p_begin()) / n;
  for (int i = 1; i < n; ++i) {
    M[4] = std::max(M[4], (d3[i + 1] - d3[i - 1]).norm() / (2 * h));
    M[5] = std::max(M[5], (d3[i + 1] - 2 * d3[i] + d3[i - 1]).norm() / (h * h));
  }
  return M;
}

/// Checks the returned derivatives k = 1..3 against central differences of derivative k-1.
/// Error of the central difference of g = x^(k-1) with step h: h^2/6 |x^(k+2)| (truncation,
/// Taylor's remainder; x^(k+2) may jump at knots, the bound still holds) plus delta_{k-1} / h
/// (rounding, delta = error of the returned x^(k-1)). delta_j = 16 eps S_j with the natural scale
/// S_j = M_j + R^(1-j): the jet arithmetic performs ~16 roundings, each at most eps of a term of
/// that size. h is the step minimising the sum, (3 delta / M_{k+2})^(1/3); the tolerance is
/// twice the resulting bound.
void ExpectDerivativesMatchFiniteDifferences(const Route& r, const std::vector<double>& ps,
                                             double dp_bounds) {
  const std::array<double, 6> M = DerivativeBounds(r, dp_bounds);
  const double R = 6.4e6;  // [m] Earth radius, sets the scale of the derivatives
  for (int k = 1; k <= 3; ++k) {
    const double delta = 16 * kEps * (M[k - 1] + std::pow(R, 1 - (k - 1)));
    const double h = std::cbrt(3 * delta / M[k + 2]);
    const double tol = 2 * (h * h / 6 * M[k + 2] + delta / h);
    EXPECT_LT(tol, 1e-6 * M[k]) << "check k = " << k << " would be vacuous";
    for (const double p : ps) {
      const double pp = p + h, pm = p - h;
      const Eigen::Vector3d fd =
          (r.Evaluate(pp).Derivative(k - 1) - r.Evaluate(pm).Derivative(k - 1)) / (pp - pm);
      const double err = (fd - r.Evaluate(p).Derivative(k)).norm();
      EXPECT_LE(err, tol) << "derivative " << k << " at p = " << p << " (h = " << h
                          << ", |x^(k)| = " << r.Evaluate(p).Derivative(k).norm() << ")";
    }
  }
}

TEST(SplineRoute, InterpolatesEveryWaypoint) {
  const Ellipsoid ell = Ellipsoid::Wgs84();
  const std::vector<LatLon> w = EuropeTrack();
  const SplineRoute r(ell, w);
  const std::vector<double>& knots = Access::knots(r);
  ASSERT_EQ(knots.size(), w.size());
  EXPECT_EQ(r.p_end(), knots.back());
  // The knot value and the test's reference are the same formula on the same lat/lon, rounded
  // in a different order (jet products vs GeodeticToCartesian) with ~2 ulp each; at the last
  // knot the polynomial is evaluated at t = h, adding ~1e-16 rad of rounding in lat/lon. One ulp
  // of a 6.4e6 m coordinate is 2^-30 m = 0.93e-9 m: allow 4 ulp.
  const double tol = 4 * std::ldexp(1.0, -30);
  for (std::size_t i = 0; i < w.size(); ++i) {
    const Eigen::Vector3d ref = GeodeticToCartesian(ell, {w[i].lat, w[i].lon, 0.0});
    EXPECT_LE((r.Evaluate(knots[i]).value() - ref).norm(), tol) << "waypoint " << i;
  }
  // The parameter is the cumulative chord length.
  for (std::size_t i = 1; i < w.size(); ++i) {
    const Eigen::Vector3d a = GeodeticToCartesian(ell, {w[i - 1].lat, w[i - 1].lon, 0.0});
    const Eigen::Vector3d b = GeodeticToCartesian(ell, {w[i].lat, w[i].lon, 0.0});
    EXPECT_NEAR(knots[i] - knots[i - 1], (b - a).norm(), 1e-8);  // rounding of 1e6 m sums
  }
}

TEST(SplineRoute, ReproducesLinearDataWithArcOverChordSpeed) {
  // Equally spaced waypoints on a parallel: latitude is constant and longitude linear in the
  // chord parameter, and the natural quintic spline reproduces polynomials of degree <= 2. So
  // the route is the parallel at the constant speed arc / chord = r dlon / (2 r sin(dlon / 2)),
  // r the parallel's radius (rounding: a few eps).
  const Ellipsoid ell = Ellipsoid::Wgs84();
  std::vector<LatLon> w;
  const double dlon = 2.0 * kRadPerDeg;
  for (int i = 0; i <= 10; ++i) w.push_back({45.0 * kRadPerDeg, i * dlon});
  const SplineRoute r(ell, w);
  const double speed = 0.5 * dlon / std::sin(0.5 * dlon);
  for (int i = 0; i <= 100; ++i) {
    const RouteJet j = r.Evaluate(r.p_end() * i / 100);
    EXPECT_NEAR(j.c[1].norm(), speed, 1e-12) << i;
    EXPECT_NEAR(CartesianToGeodetic(ell, j.value()).lat, 45.0 * kRadPerDeg, 1e-12) << i;
  }
}

TEST(SplineRoute, DerivativesMatchFiniteDifferences) {
  const SplineRoute r(Ellipsoid::Wgs84(), EuropeTrack());
  const std::vector<double>& knots = Access::knots(r);
  std::vector<double> ps;
  for (int i = 1; i < 20; ++i) ps.push_back(r.p_end() * (i - 0.37) / 20);     // inside intervals
  for (std::size_t i = 1; i + 1 < knots.size(); ++i) ps.push_back(knots[i]);  // across knots
  // Grid for the derivative bounds: 1 km, ~1/150 of the knot spacing.
  ExpectDerivativesMatchFiniteDifferences(r, ps, 1e3);
}

TEST(SplineRoute, ContinuousAcrossInteriorKnots) {
  const Ellipsoid ell = Ellipsoid::Wgs84();
  const std::vector<LatLon> w = EuropeTrack();
  const SplineRoute r(ell, w);
  const std::vector<double>& knots = Access::knots(r);
  // Natural scales: Dy = largest lat/lon step between knots, h = shortest interval. The left
  // polynomial at t = h sums terms of size ~ Dy / h^k in its k-th derivative; the third and
  // fourth derivatives match only through the linear solve, whose residual is ~ eps times those
  // terms times the condition of the (scaled, O(1)-entry) system, here small. Tolerance for the
  // k-th derivative of p_EoT_E: 1e3 eps R Dy / h^k plus, for the value, 4 ulp of R.
  double Dy = 0.0, hmin = 1e300;
  for (std::size_t i = 1; i < w.size(); ++i) {
    Dy = std::max({Dy, std::abs(w[i].lat - w[i - 1].lat), std::abs(w[i].lon - w[i - 1].lon)});
    hmin = std::min(hmin, knots[i] - knots[i - 1]);
  }
  const double R = ell.a;
  for (std::size_t i = 1; i + 1 < knots.size(); ++i) {
    const RouteJet left = Access::EvaluateInterval(r, i - 1, knots[i]);
    const RouteJet right = Access::EvaluateInterval(r, i, knots[i]);
    for (int k = 0; k <= 3; ++k) {
      const double tol = 1e3 * kEps * R * Dy / std::pow(hmin, k) + (k == 0 ? 4 * 0.93e-9 : 0.0);
      const double jump = (left.Derivative(k) - right.Derivative(k)).norm();
      EXPECT_LE(jump, tol) << "knot " << i << ", derivative " << k;
      if (k > 0) {
        EXPECT_LT(tol, 1e-6 * right.Derivative(k).norm()) << "vacuous check";
      }
    }
  }
}

TEST(SplineRoute, NaturalEndConditions) {
  // y''' = y'''' = 0 at both ends, for latitude and longitude: at t = 0 these are 6 c3 and
  // 24 c4 of the first interval; at t = h of the last, 6 c3 + 24 c4 h + 60 c5 h^2 and
  // 24 c4 + 120 c5 h. Compared with the size of the individual terms (rounding).
  const SplineRoute r(Ellipsoid::Wgs84(), EuropeTrack());
  const std::vector<double>& knots = Access::knots(r);
  const std::size_t last = knots.size() - 2;
  const double h = knots[last + 1] - knots[last];
  for (const auto coef : {&Access::LatCoef, &Access::LonCoef}) {
    const std::array<double, 6>& c0 = (*coef)(r, 0);
    const std::array<double, 6>& cn = (*coef)(r, last);
    EXPECT_NEAR(c0[3], 0.0, 1e-12 * std::abs(cn[3]));
    EXPECT_NEAR(c0[4], 0.0, 1e-12 * std::abs(cn[4]));
    const double t3[3] = {6 * cn[3], 24 * cn[4] * h, 60 * cn[5] * h * h};
    const double t4[2] = {24 * cn[4], 120 * cn[5] * h};
    const double scale3 = std::abs(t3[0]) + std::abs(t3[1]) + std::abs(t3[2]);
    const double scale4 = std::abs(t4[0]) + std::abs(t4[1]);
    EXPECT_NEAR(t3[0] + t3[1] + t3[2], 0.0, 1e-12 * scale3);
    EXPECT_NEAR(t4[0] + t4[1], 0.0, 1e-12 * scale4);
    EXPECT_GT(scale3, 0.0);
  }
}

TEST(SplineRoute, ThreeWaypointsGiveTheInterpolatingQuadratic) {
  // With n = 3 the natural quintic spline is the quadratic through the data (it satisfies
  // interpolation, C4 and the end conditions, and the spline is unique): c3 = c4 = c5 = 0 on
  // both intervals, to rounding relative to the quadratic's terms.
  const SplineRoute r(Ellipsoid::Wgs84(), Deg({{10.0, 20.0}, {10.7, 21.1}, {11.9, 21.6}}));
  const std::vector<double>& knots = Access::knots(r);
  for (std::size_t i = 0; i < 2; ++i) {
    const double h = knots[i + 1] - knots[i];
    for (const auto coef : {&Access::LatCoef, &Access::LonCoef}) {
      const std::array<double, 6>& c = (*coef)(r, i);
      const double scale = std::abs(c[1]) * h + std::abs(c[2]) * h * h;  // [rad] quadratic terms
      for (int k = 3; k <= 5; ++k)
        EXPECT_NEAR(c[k] * std::pow(h, k), 0.0, 1e-13 * scale) << "interval " << i << " c" << k;
    }
  }
}

TEST(SplineRoute, MeridianWaypointsStayOnTheMeridian) {
  const Ellipsoid ell = Ellipsoid::Wgs84();
  const double lon = 30.0 * kRadPerDeg;
  const SplineRoute r(ell, Deg({{-20.0, 30.0}, {-5.0, 30.0}, {3.0, 30.0}, {25.0, 30.0}}));
  // Constant longitude data give an identically constant longitude polynomial (zero right-hand
  // side, zero solution), so the route is the meridian ellipse: longitude and the east component
  // of every derivative vanish to the rounding of the Cartesian evaluation (a few eps relative).
  const Eigen::Vector3d east(-std::sin(lon), std::cos(lon), 0.0);
  for (int i = 0; i <= 50; ++i) {
    const RouteJet j = r.Evaluate(r.p_end() * i / 50);
    EXPECT_NEAR(std::atan2(j.value().y(), j.value().x()), lon, 4 * kEps);
    for (int k = 0; k <= 3; ++k)
      EXPECT_LE(std::abs(j.c[k].dot(east)), 8 * kEps * j.c[k].norm()) << "p index " << i;
  }
}

TEST(SplineRoute, CrossesTheAntimeridianContinuously) {
  const Ellipsoid ell = Ellipsoid::Wgs84();
  const std::vector<LatLon> w = Deg({{10.0, 179.0}, {11.0, -179.5}, {12.0, -178.0}});
  const SplineRoute r(ell, w);
  // Chords ~ 200 km each: no detour the long way round the Earth.
  EXPECT_LT(r.p_end(), 500e3);
  // Continuity and no 360-degree jump: unit-ish speed everywhere (a wrap through the other side
  // would give |dp_EoT_E/dp| ~ 2 pi R / p_end ~ 1e2), and consecutive samples 1 km apart are
  // 1 km apart in space; the longitude passes through 180 deg eastwards.
  const int n = static_cast<int>(r.p_end() / 1e3);
  Eigen::Vector3d prev = r.Evaluate(0.0).value();
  double prev_lon = 179.0 * kRadPerDeg;
  for (int i = 1; i <= n; ++i) {
    const double p = r.p_end() * i / n;
    const RouteJet j = r.Evaluate(p);
    EXPECT_NEAR(j.c[1].norm(), 1.0, 0.01) << p;
    EXPECT_NEAR((j.value() - prev).norm(), r.p_end() / n, 0.01 * r.p_end() / n) << p;
    double lon = std::atan2(j.value().y(), j.value().x());
    if (lon < 0) lon += 2 * kPi;  // continuous across 180 deg
    EXPECT_GT(lon, prev_lon) << p;
    EXPECT_LE(lon, (360.0 - 178.0) * kRadPerDeg + 1e-12);
    prev = j.value();
    prev_lon = lon;
  }
  // Still interpolates the waypoint past the antimeridian (tolerance as in InterpolatesEvery...).
  const Eigen::Vector3d ref = GeodeticToCartesian(ell, {w[1].lat, w[1].lon, 0.0});
  EXPECT_LE((r.Evaluate(Access::knots(r)[1]).value() - ref).norm(), 4 * 0.93e-9);
}

TEST(SplineRoute, ThousandWaypointsInterpolateEveryPoint) {
  // A winding 1000-waypoint track (chords ~ 20-60 km), the size of the largest scenarios. Its
  // build time is measured by bench/route_bench.cpp (BM_SplineRouteBuild), not asserted here.
  std::vector<LatLon> w;
  for (int i = 0; i < 1000; ++i) {
    const double s = i * 1e-3;
    w.push_back({(40.0 + 20.0 * std::sin(7 * s) + 0.05 * std::sin(97.0 * i)) * kRadPerDeg,
                 (-170.0 + 300.0 * s + 0.05 * std::cos(61.0 * i)) * kRadPerDeg});
  }
  const Ellipsoid ell = Ellipsoid::Wgs84();
  const SplineRoute r(ell, w);
  const std::vector<double>& knots = Access::knots(r);
  for (std::size_t i = 0; i < w.size(); i += 37) {
    const Eigen::Vector3d ref = GeodeticToCartesian(ell, {w[i].lat, w[i].lon, 0.0});
    EXPECT_LE((r.Evaluate(knots[i]).value() - ref).norm(), 4 * 0.93e-9) << i;
  }
  EXPECT_LE(
      (r.Evaluate(r.p_end()).value() - GeodeticToCartesian(ell, {w.back().lat, w.back().lon, 0.0}))
          .norm(),
      1e-6);  // last knot: polynomial at t = h, 1000 intervals of unwrapped longitude
}

TEST(SplineRoute, DescribeNamesTheWaypoints) {
  const SplineRoute r(Ellipsoid::Wgs84(), Deg({{10.0, 20.0}, {10.7, 21.1}, {11.9, 21.6}}));
  const std::string d = r.Describe();
  EXPECT_NE(d.find("quintic spline through 3 waypoints"), std::string::npos) << d;
  EXPECT_NE(d.find("(10.000000, 20.000000) deg"), std::string::npos) << d;
}

TEST(SplineRoute, RejectsBadWaypoints) {
  const Ellipsoid ell = Ellipsoid::Wgs84();
  EXPECT_EQ(ThrowMessage(ell, Deg({{10.0, 20.0}, {11.0, 21.0}})),
            "spline route: need at least 3 waypoints, got 2");
  EXPECT_EQ(ThrowMessage(ell, {}), "spline route: need at least 3 waypoints, got 0");
  EXPECT_EQ(ThrowMessage(ell, Deg({{10.0, 20.0}, {11.0, 21.0}, {11.0, 21.0}, {12.0, 22.0}})),
            "spline route: waypoints 1 and 2 coincide (chord < 1 mm)");
  // The same point written with longitudes 360 deg apart also coincides.
  EXPECT_EQ(ThrowMessage(ell, Deg({{10.0, 20.0}, {11.0, 21.0}, {11.0, 21.0 - 360.0}})),
            "spline route: waypoints 1 and 2 coincide (chord < 1 mm)");
  EXPECT_EQ(ThrowMessage(ell, {{0.1, 0.2}, {kPi / 2, 0.0}, {0.3, 0.4}}),
            "spline route: waypoint 1: latitude 90 deg is within 1e-6 rad of a pole "
            "(longitude undefined there)");
  EXPECT_EQ(ThrowMessage(ell, {{0.1, 0.2}, {0.2, 0.3}, {-kPi / 2 + 0.5e-6, 0.4}}),
            "spline route: waypoint 2: latitude -89.9999714 deg is within 1e-6 rad of a pole "
            "(longitude undefined there)");
  EXPECT_EQ(ThrowMessage(ell, {{0.1, 0.2}, {2.0, 0.3}, {0.3, 0.4}}),
            "spline route: waypoint 1: latitude 114.591559 deg outside [-90, 90]");
  EXPECT_EQ(ThrowMessage(ell, {{std::nan(""), 0.0}, {0.2, 0.3}, {0.3, 0.4}}),
            "spline route: waypoint 0 is not finite (lat = nan, lon = 0)");
  EXPECT_EQ(ThrowMessage(ell, {{0.1, 0.2}, {0.2, 0.3}, {0.3, INFINITY}}),
            "spline route: waypoint 2 is not finite (lat = 0.3, lon = inf)");
  // Just outside the pole margin is accepted.
  EXPECT_NO_THROW(SplineRoute(ell, {{0.1, 0.2}, {kPi / 2 - 2e-6, 0.3}, {0.3, 0.4}}));
}

}  // namespace
}  // namespace acsroute
