// Tests of SplineRoute: interpolation, derivatives, continuity at knots, not-a-knot and natural
// end conditions, meridian and antimeridian cases, input validation, smoothing to a tolerance
// (docs/route-smoothing.md), the default tolerance from the coordinate precision, the imaged
// sub-span.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <nlopt.hpp>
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
  // chord parameter, and both end conditions reproduce polynomials of degree <= 2 (not-a-knot
  // even degree <= 5). So the route is the parallel at the constant speed
  // arc / chord = r dlon / (2 r sin(dlon / 2)), r the parallel's radius (rounding: a few eps).
  for (const SplineEnds ends : {SplineEnds::kNotAKnot, SplineEnds::kNatural}) {
    const Ellipsoid ell = Ellipsoid::Wgs84();
    std::vector<LatLon> w;
    const double dlon = 2.0 * kRadPerDeg;
    for (int i = 0; i <= 10; ++i) w.push_back({45.0 * kRadPerDeg, i * dlon});
    SplineRouteOptions o;
    o.ends = ends;
    const SplineRoute r(ell, w, o);
    const double speed = 0.5 * dlon / std::sin(0.5 * dlon);
    for (int i = 0; i <= 100; ++i) {
      const RouteJet j = r.Evaluate(r.p_end() * i / 100);
      EXPECT_NEAR(j.c[1].norm(), speed, 1e-12) << i;
      EXPECT_NEAR(CartesianToGeodetic(ell, j.value()).lat, 45.0 * kRadPerDeg, 1e-12) << i;
    }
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
  // 24 c4 + 120 c5 h. Compared with the size of the individual terms (rounding). The natural
  // ends are no longer the default (they put y''' = 0 where the curve has none, see
  // NotAKnotEndsConvergeAtTheEnds): asked for explicitly, they still hold exactly.
  SplineRouteOptions o;
  o.ends = SplineEnds::kNatural;
  const SplineRoute r(Ellipsoid::Wgs84(), EuropeTrack(), o);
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

TEST(SplineRoute, NotAKnotEndConditions) {
  // The default: no jump of the fifth derivative (120 c5, constant per interval) at knots 1, 2
  // and n-3, n-2, i.e. c5 equal on intervals 0, 1, 2 and on n-4, n-3, n-2; elsewhere it jumps.
  // Tolerance: rounding relative to the largest |c5| (c5 comes from an O(1)-conditioned solve).
  std::vector<LatLon> w = EuropeTrack();
  for (const auto& [lat, lon] : std::vector<std::pair<double, double>>{{47.5, 13.5}, {47.0, 15.0}})
    w.push_back({lat * kRadPerDeg, lon * kRadPerDeg});  // 8 points: knots 1, 2, 5, 6 freed
  const SplineRoute r(Ellipsoid::Wgs84(), w);
  const std::size_t m = Access::knots(r).size() - 1;  // intervals
  for (const auto coef : {&Access::LatCoef, &Access::LonCoef}) {
    double scale = 0.0;
    for (std::size_t i = 0; i < m; ++i) scale = std::max(scale, std::abs((*coef)(r, i)[5]));
    for (const std::size_t i : {std::size_t{0}, std::size_t{1}, m - 3, m - 2})
      EXPECT_NEAR((*coef)(r, i)[5], (*coef)(r, i + 1)[5], 1e-10 * scale) << "interval " << i;
    EXPECT_GT(std::abs((*coef)(r, 3)[5] - (*coef)(r, 2)[5]), 1e-3 * scale) << "knot 3 is a knot";
  }
}

/// d^3 r/ds^3 in arc length s from the p-derivatives of a jet: with v = |r'|, d/ds = (1/v) d/dp,
/// v' = r'.r''/v, v'' = (r'.r''' + r''.r'')/v - v'^2/v, r_ss = r''/v^2 - r' v'/v^3.
Eigen::Vector3d ArcLengthThirdDerivative(const RouteJet& j) {
  const Eigen::Vector3d r1 = j.Derivative(1), r2 = j.Derivative(2), r3 = j.Derivative(3);
  const double v = r1.norm(), vp = r1.dot(r2) / v;
  const double vpp = (r1.dot(r3) + r2.dot(r2)) / v - vp * vp / v;
  const double v3 = v * v * v;
  return (r3 / (v * v) - 3 * r2 * vp / v3 - r1 * vpp / v3 + 3 * r1 * vp * vp / (v3 * v)) / v;
}

TEST(SplineRoute, NotAKnotEndsConvergeAtTheEnds) {
  // Samples of a smooth curve (a circle of ~300 km radius drawn in lat/lon) every h: the third
  // derivative at the first knot converges like h^3 with not-a-knot ends (interior order),
  // whereas natural ends pin the lat/lon third derivatives to the (wrong) value zero, an
  // error that decays only with the boundary layer's own width (what remains of d3r/ds3 then
  // comes from the lat/lon -> E map's own curvature).
  const Ellipsoid ell = Ellipsoid::Wgs84();
  auto circle = [](double s) {  // s [m] along a circle of radius 300 km around (45 N, 5 E)
    const double R0 = 300e3, a = s / R0;
    return LatLon{(45.0 + R0 * std::sin(a) / 111e3) * kRadPerDeg,
                  (5.0 + R0 * (1 - std::cos(a)) / 78.8e3) * kRadPerDeg};
  };
  auto end_error = [&](double h, SplineEnds ends) {
    std::vector<LatLon> w;
    for (int i = 0; i * h <= 400e3 + 1e-6; ++i) w.push_back(circle(i * h));
    SplineRouteOptions o;
    o.ends = ends;
    const SplineRoute fine(ell, [&] {  // the same curve densely sampled: its own third derivative
      std::vector<LatLon> v;
      for (int i = 0; i * 2e3 <= 400e3 + 1e-6; ++i) v.push_back(circle(i * 2e3));
      return v;
    }());
    const SplineRoute r(ell, w, o);
    // Compare d^3 r/ds^3 in arc length s at the first point: parameter-free (the two
    // chord-length parameters differ by O((h / 300 km)^2)).
    const Eigen::Vector3d d3 = ArcLengthThirdDerivative(fine.Evaluate(0.0));
    return (ArcLengthThirdDerivative(r.Evaluate(0.0)) - d3).norm() / d3.norm();
  };
  const double e40 = end_error(40e3, SplineEnds::kNotAKnot);
  const double e20 = end_error(20e3, SplineEnds::kNotAKnot);
  const double e10 = end_error(10e3, SplineEnds::kNotAKnot);
  const double n20 = end_error(20e3, SplineEnds::kNatural);
  const double n10 = end_error(10e3, SplineEnds::kNatural);
  std::printf(
      "d3r/ds3 at the start, relative error: not-a-knot h = 40, 20, 10 km: %.3g %.3g %.3g; "
      "natural h = 20, 10 km: %.3g %.3g\n",
      e40, e20, e10, n20, n10);
  // At least third order (2^3 = 8; 6 allows the pre-asymptotic regime, the measured ratios are
  // ~15, fourth order); the dense reference's own error is (2/10)^3 e10 at most, negligible.
  EXPECT_GT(e40 / e20, 6.0);
  EXPECT_GT(e20 / e10, 6.0);
  EXPECT_LT(e10, 1e-3);
  // Natural: first order at best (measured 0.13, 0.066), a thousand times the not-a-knot error.
  EXPECT_GT(n10, 0.05);
  EXPECT_GT(n20, 0.1);
  EXPECT_GT(n10, 1e3 * e10);
}

TEST(SplineRoute, FewWaypointsFallBackToNaturalEnds) {
  // 4 and 5 points: not-a-knot needs two free knots at each end (n >= 6); below that the
  // default is the natural spline (the smoothest interpolant; a hand-drawn waypoints-example
  // of 5 points keeps its curve), bit for bit.
  for (const std::size_t n : {std::size_t{4}, std::size_t{5}}) {
    std::vector<LatLon> w =
        Deg({{10.0, 20.0}, {10.7, 21.1}, {11.9, 21.6}, {12.5, 23.0}, {12.9, 24.2}});
    w.resize(n);
    SplineRouteOptions natural;
    natural.ends = SplineEnds::kNatural;
    const SplineRoute a(Ellipsoid::Wgs84(), w), b(Ellipsoid::Wgs84(), w, natural);
    for (std::size_t i = 0; i + 1 < n; ++i) {
      EXPECT_EQ(Access::LatCoef(a, i), Access::LatCoef(b, i)) << n << " " << i;
      EXPECT_EQ(Access::LonCoef(a, i), Access::LonCoef(b, i)) << n << " " << i;
    }
  }
}

TEST(SplineRoute, ThreeWaypointsGiveTheInterpolatingQuadratic) {
  // With n = 3 both the natural and the not-a-knot quintic spline are the quadratic through
  // the data (it satisfies interpolation, C4 and either end conditions, and the spline is
  // unique): c3 = c4 = c5 = 0 on both intervals, to rounding relative to the quadratic's terms.
  for (const SplineEnds ends : {SplineEnds::kNotAKnot, SplineEnds::kNatural}) {
    SplineRouteOptions o;
    o.ends = ends;
    const SplineRoute r(Ellipsoid::Wgs84(), Deg({{10.0, 20.0}, {10.7, 21.1}, {11.9, 21.6}}), o);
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

// ---- Smoothing to a tolerance (docs/route-smoothing.md) ----

/// Points of the paper route (13), alpha = 0.05, k = 100, l = 1000 on Krasovsky, from geocentric
/// latitude lat0 to lat1 [deg], about `spacing` [m] apart, as geodetic lat/lon.
std::vector<LatLon> PaperPoints(double spacing, double lat0, double lat1) {
  const Ellipsoid ell = Ellipsoid::Krasovsky1940();
  const double p0 = PaperRoute::ParameterAtLatitude(100, lat0 * kRadPerDeg);
  const double p1 = PaperRoute::ParameterAtLatitude(100, lat1 * kRadPerDeg);
  const PaperRoute paper(ell, 0.05, 100, 1000, p0, p1);
  std::vector<LatLon> w;
  for (double p = p0; p <= p1; p += spacing / paper.Tangent(p).norm()) {
    const Geodetic g = CartesianToGeodetic(ell, paper.Evaluate(p).value());
    w.push_back({g.lat, g.lon});
  }
  return w;
}

/// The waypoints rounded to `decimals` decimal places of a degree (as a file would hold them).
std::vector<LatLon> Rounded(const std::vector<LatLon>& w, int decimals) {
  const double q = std::pow(10.0, decimals);
  std::vector<LatLon> r;
  for (const LatLon& x : w)
    r.push_back({std::round(x.lat * kDegPerRad * q) / q * kRadPerDeg,
                 std::round(x.lon * kDegPerRad * q) / q * kRadPerDeg});
  return r;
}

/// Largest |d^3 r/ds^3| [1/m^2] on a grid of `per_interval` points per knot interval.
double MaxArcLengthThird(const SplineRoute& r, int per_interval) {
  const std::vector<double>& knots = Access::knots(r);
  double m = 0.0;
  for (std::size_t i = 0; i + 1 < knots.size(); ++i)
    for (int j = 0; j < per_interval; ++j) {
      const double p = knots[i] + (knots[i + 1] - knots[i]) * (j + 0.5) / per_interval;
      m = std::max(m, ArcLengthThirdDerivative(r.Evaluate(p)).norm());
    }
  return m;
}

TEST(SplineRouteSmoothing, RoundedPaperRouteMeetsTheToleranceExactly) {
  // Paper route points every 5 km from 60 to 45 deg, rounded to 0.01 deg (a quantum of 1.1 km
  // in latitude, 0.56 km in longitude at 60 deg): the interpolant turns the rounding into
  // curvature; the smoothing spline at the rounding's own tolerance (half-diagonal of the
  // 0.005-deg box, 0.68 km at 45 deg) does not. Guarantees (SplineFitReport): max deviation <= tol
  // at every waypoint and >= (1 - 1e-6) tol; the curve then lies within 2 tol of the true
  // (unrounded) points by the triangle inequality.
  const Ellipsoid ell = Ellipsoid::Krasovsky1940();
  const std::vector<LatLon> truth = PaperPoints(5e3, 60, 45);
  const std::vector<LatLon> w = Rounded(truth, 2);
  const double tol = CoordinatePrecisionTolerance(ell, 2, w);
  EXPECT_NEAR(tol, 680.4, 0.1);  // at 45 deg, the widest east quantum
  SplineRouteOptions o;
  o.tolerance_m = tol;
  const SplineRoute smooth(ell, w, o);
  const SplineRoute interp(ell, w);
  const SplineFitReport& f = smooth.fit();
  ASSERT_EQ(f.outcome, SplineFitReport::Outcome::kToleranceMet) << SplineFitOutcomeName(f.outcome);
  EXPECT_LE(f.max_deviation_m, tol);
  EXPECT_GE(f.max_deviation_m, (1 - SplineFitReport::kRelativePrecision) * tol);
  const std::vector<double>& knots = Access::knots(smooth);
  double worst = 0.0;
  std::size_t worst_i = 0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    const Eigen::Vector3d wi = GeodeticToCartesian(ell, {w[i].lat, w[i].lon, 0.0});
    const Eigen::Vector3d ti = GeodeticToCartesian(ell, {truth[i].lat, truth[i].lon, 0.0});
    const Eigen::Vector3d ri = smooth.Evaluate(knots[i]).value();
    // Evaluate at a knot is the fitted knot value through the jet arithmetic: ~1e-9 m apart
    // from GeodeticToCartesian of the same value.
    EXPECT_LE((ri - wi).norm(), tol + 1e-8) << "waypoint " << i;
    EXPECT_LE((ri - ti).norm(), 2 * tol) << "waypoint " << i;
    if ((ri - wi).norm() > worst) worst = (ri - wi).norm(), worst_i = i;
  }
  EXPECT_EQ(worst_i, f.max_deviation_index);
  EXPECT_NEAR(worst, f.max_deviation_m, 1e-8);
  // Curvature derivative: the interpolant of rounded points has |r_sss| far above the true
  // route's; the smoothing spline's is of the true route's order.
  const double d3_interp = MaxArcLengthThird(interp, 8);
  const double d3_smooth = MaxArcLengthThird(smooth, 8);
  const double d3_true = MaxArcLengthThird(SplineRoute(ell, truth), 8);
  std::printf(
      "rounded paper route: tol %.6g m, max deviation %.9g m at waypoint %zu of %zu, "
      "lambda/hbar^5 %.4g, %d solves; max |r_sss| interp %.3g, smooth %.3g, true %.3g "
      "1/m^2 (factor %.3g); energy interp %.3g smooth %.3g 1/m^3 (factor %.3g)\n",
      tol, f.max_deviation_m, f.max_deviation_index, w.size(), f.lambda, f.solves, d3_interp,
      d3_smooth, d3_true, d3_interp / d3_smooth, interp.fit().energy, f.energy,
      interp.fit().energy / f.energy);
  EXPECT_GT(d3_interp / d3_smooth, 30.0);
  EXPECT_LT(d3_smooth, 3 * d3_true);
  EXPECT_GT(interp.fit().energy / f.energy, 1e3);
}

TEST(SplineRouteSmoothing, ToleranceZeroIsTheInterpolantBitForBit) {
  const Ellipsoid ell = Ellipsoid::Wgs84();
  SplineRouteOptions o;
  o.tolerance_m = 0.0;
  const SplineRoute a(ell, EuropeTrack()), b(ell, EuropeTrack(), o);
  EXPECT_EQ(b.fit().outcome, SplineFitReport::Outcome::kInterpolated);
  EXPECT_EQ(b.fit().max_deviation_m, 0.0);
  for (int i = 0; i <= 100; ++i) {
    const double p = a.p_end() * i / 100;
    const RouteJet ja = a.Evaluate(p), jb = b.Evaluate(p);
    for (int k = 0; k <= 3; ++k) EXPECT_EQ(ja.c[k], jb.c[k]) << "p = " << p << ", k = " << k;
  }
}

TEST(SplineRouteSmoothing, StraightLinesStayStraightForAnyTolerance) {
  // Unevenly spaced points on the equator (a geodesic) and on a meridian: zero latitude data
  // (resp. constant longitude) give an identically zero latitude (constant longitude) solution
  // of the linear fit for every lambda, so the curve stays on the line to rounding.
  const Ellipsoid ell = Ellipsoid::Wgs84();
  const std::vector<LatLon> eq =
      Deg({{0, 0}, {0, 0.3}, {0, 1.1}, {0, 1.5}, {0, 2.6}, {0, 3.0}, {0, 4.2}, {0, 4.4}});
  const std::vector<LatLon> mer =
      Deg({{-3, 7}, {-2.5, 7}, {-1, 7}, {0.2, 7}, {0.4, 7}, {2, 7}, {3.3, 7}});
  const Eigen::Vector3d east(-std::sin(7 * kRadPerDeg), std::cos(7 * kRadPerDeg), 0.0);
  for (const double tol : {0.01, 1.0, 1e3, 1e6}) {
    SplineRouteOptions o;
    o.tolerance_m = tol;
    const SplineRoute a(ell, eq, o), b(ell, mer, o);
    EXPECT_LE(a.fit().max_deviation_m, tol);
    EXPECT_LE(b.fit().max_deviation_m, tol);
    for (int i = 0; i <= 200; ++i) {
      const RouteJet ja = a.Evaluate(a.p_end() * i / 200), jb = b.Evaluate(b.p_end() * i / 200);
      for (int k = 0; k <= 3; ++k) {
        EXPECT_LE(std::abs(ja.c[k].z()), 8 * kEps * ja.c[k].norm()) << tol << " " << i;
        EXPECT_LE(std::abs(jb.c[k].dot(east)), 8 * kEps * jb.c[k].norm()) << tol << " " << i;
      }
    }
  }
}

TEST(SplineRouteSmoothing, DegenerateInputsTerminate) {
  const Ellipsoid ell = Ellipsoid::Wgs84();
  SplineRouteOptions o;
  // Three points: the least-squares quadratic interpolates them, the smoothest curve outright.
  o.tolerance_m = 100.0;
  const SplineRoute three(ell, Deg({{10.0, 20.0}, {10.7, 21.1}, {11.9, 21.6}}), o);
  EXPECT_EQ(three.fit().outcome, SplineFitReport::Outcome::kQuadraticLimit);
  EXPECT_LE(three.fit().max_deviation_m, 1e-6);
  // A tolerance larger than the whole spread: the least-squares quadratic, energy zero
  // (rounding relative to the interpolant's).
  o.tolerance_m = 1e6;
  const SplineRoute wide(ell, EuropeTrack(), o);
  EXPECT_EQ(wide.fit().outcome, SplineFitReport::Outcome::kQuadraticLimit);
  EXPECT_LE(wide.fit().max_deviation_m, 1e6);
  EXPECT_LT(wide.fit().energy, 1e-20 * SplineRoute(ell, EuropeTrack()).fit().energy);
  EXPECT_EQ(wide.fit().lambda, std::numeric_limits<double>::infinity());
  // A tolerance between: a root search that ends, within its budget of solves.
  o.tolerance_m = 10e3;
  const SplineRoute mid(ell, EuropeTrack(), o);
  EXPECT_EQ(mid.fit().outcome, SplineFitReport::Outcome::kToleranceMet);
  EXPECT_NEAR(mid.fit().max_deviation_m, 10e3, 10e3 * SplineFitReport::kRelativePrecision);
  EXPECT_LT(mid.fit().solves, 80);
  EXPECT_NE(mid.Describe().find("smoothing quintic spline (tolerance 10000 m, largest deviation"),
            std::string::npos)
      << mid.Describe();
}

TEST(SplineRouteSmoothing, RejectsBadTolerance) {
  const Ellipsoid ell = Ellipsoid::Wgs84();
  for (const double tol : {-1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    SplineRouteOptions o;
    o.tolerance_m = tol;
    try {
      SplineRoute r(ell, EuropeTrack(), o);
      ADD_FAILURE() << "no exception for " << tol;
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()),
                fmt::format("spline route: smoothing tolerance = {} m: expected a finite "
                            "distance >= 0",
                            tol));
    }
  }
}

TEST(SplineRouteSmoothing, CoordinatePrecisionToleranceIsTheRoundingBoxHalfDiagonal) {
  // WGS-84 at 45 deg: M = 6367381.8 m, N cos(lat) = 4517590.9 m; 0.005 deg = 8.7266e-5 rad:
  // 555.67 m north, 394.23 m east, half-diagonal 681.3 m. One decimal more: ten times less.
  const Ellipsoid ell = Ellipsoid::Wgs84();
  EXPECT_NEAR(CoordinatePrecisionTolerance(ell, 2, 45 * kRadPerDeg), 681.3, 0.1);
  EXPECT_NEAR(CoordinatePrecisionTolerance(ell, 3, 45 * kRadPerDeg),
              0.1 * CoordinatePrecisionTolerance(ell, 2, 45 * kRadPerDeg), 1e-12);
  // Over waypoints: the largest (the lowest latitude has the widest east quantum).
  EXPECT_EQ(CoordinatePrecisionTolerance(ell, 2, EuropeTrack()),
            CoordinatePrecisionTolerance(ell, 2, 48.0 * kRadPerDeg));
  // A rounded point is within it of the true one, at every latitude.
  for (double lat = -89; lat <= 89; lat += 7.3) {
    const double q = 0.005 * kRadPerDeg;
    const Eigen::Vector3d x = GeodeticToCartesian(ell, {lat * kRadPerDeg, 0.3, 0.0});
    const Eigen::Vector3d y = GeodeticToCartesian(ell, {lat * kRadPerDeg + q, 0.3 + q, 0.0});
    EXPECT_LE((x - y).norm(), CoordinatePrecisionTolerance(ell, 2, lat * kRadPerDeg + q) * 1.001)
        << lat;
  }
  EXPECT_THROW(CoordinatePrecisionTolerance(ell, -1, 0.0), std::invalid_argument);
  EXPECT_THROW(CoordinatePrecisionTolerance(ell, 16, 0.0), std::invalid_argument);
}

/// The constrained problem the penalised fit approximates: the spline through knot values z of
/// least energy (S2) subject to |X(z_i) - X(w_i)| <= tol at every waypoint, solved with NLopt's
/// SLSQP over u = (z - w) / (tol / a) (O(1) variables), gradients by central differences (the
/// energy is quadratic in z: exact to rounding).
struct ConstrainedFit {
  double energy = 0.0, max_deviation = 0.0;
  nlopt::result result = nlopt::FAILURE;
};
ConstrainedFit SolveConstrained(const Ellipsoid& ell, const std::vector<LatLon>& w, double tol,
                                const std::vector<LatLon>& start, double energy_scale) {
  const std::size_t n = w.size();
  const double q = tol / ell.a;  // [rad] per unit of u
  auto knots = [&](const std::vector<double>& u) {
    std::vector<LatLon> z(n);
    for (std::size_t i = 0; i < n; ++i)
      z[i] = {w[i].lat + q * u[2 * i], w[i].lon + q * u[2 * i + 1]};
    return z;
  };
  auto energy = [&](const std::vector<double>& u) {
    return SplineRoute(ell, knots(u)).fit().energy / energy_scale;
  };
  struct Data {
    decltype(energy)* f;
  } data{&energy};
  nlopt::opt opt(nlopt::LD_SLSQP, static_cast<unsigned>(2 * n));
  opt.set_min_objective(
      [](const std::vector<double>& u, std::vector<double>& g, void* d) {
        auto& f = *static_cast<Data*>(d)->f;
        if (!g.empty()) {
          std::vector<double> v = u;
          for (std::size_t j = 0; j < u.size(); ++j) {
            v[j] = u[j] + 1e-3;
            const double fp = f(v);
            v[j] = u[j] - 1e-3;
            g[j] = (fp - f(v)) / 2e-3;
            v[j] = u[j];
          }
        }
        return f(u);
      },
      &data);
  // |X(z_i) - X(w_i)|^2 / tol^2 - 1 <= 0: to first order |(M du_lat, N cos du_lon)|^2 q^2 / tol^2,
  // evaluated exactly; gradient by central differences in the two variables of point i.
  struct Point {
    const Ellipsoid* ell;
    LatLon w;
    double q, tol;
    std::size_t i;
  };
  std::vector<Point> pts;
  for (std::size_t i = 0; i < n; ++i) pts.push_back({&ell, w[i], q, tol, i});
  for (Point& p : pts)
    opt.add_inequality_constraint(
        [](const std::vector<double>& u, std::vector<double>& g, void* d) {
          const Point& p = *static_cast<Point*>(d);
          auto c = [&](double a, double b) {
            const Eigen::Vector3d x = GeodeticToCartesian(*p.ell, {p.w.lat, p.w.lon, 0.0});
            const Eigen::Vector3d y =
                GeodeticToCartesian(*p.ell, {p.w.lat + p.q * a, p.w.lon + p.q * b, 0.0});
            return (y - x).squaredNorm() / (p.tol * p.tol) - 1.0;
          };
          const double a = u[2 * p.i], b = u[2 * p.i + 1];
          if (!g.empty()) {
            std::fill(g.begin(), g.end(), 0.0);
            g[2 * p.i] = (c(a + 1e-6, b) - c(a - 1e-6, b)) / 2e-6;
            g[2 * p.i + 1] = (c(a, b + 1e-6) - c(a, b - 1e-6)) / 2e-6;
          }
          return c(a, b);
        },
        &p, 1e-9);
  opt.set_xtol_rel(1e-10);
  opt.set_ftol_rel(1e-12);
  opt.set_maxeval(400);
  std::vector<double> u(2 * n);
  for (std::size_t i = 0; i < n; ++i) {
    u[2 * i] = (start[i].lat - w[i].lat) / q;
    u[2 * i + 1] = (start[i].lon - w[i].lon) / q;
  }
  double f = 0.0;
  ConstrainedFit out;
  try {
    out.result = opt.optimize(u, f);
  } catch (const std::exception&) {
    out.result = nlopt::FAILURE;  // roundoff-limited: u holds the last iterate
  }
  const std::vector<LatLon> z = knots(u);
  out.energy = SplineRoute(ell, z).fit().energy;
  for (std::size_t i = 0; i < n; ++i)
    out.max_deviation =
        std::max(out.max_deviation, (GeodeticToCartesian(ell, {z[i].lat, z[i].lon, 0.0}) -
                                     GeodeticToCartesian(ell, {w[i].lat, w[i].lon, 0.0}))
                                        .norm());
  return out;
}

TEST(SplineRouteSmoothing, PenalisedFitAgainstTheConstrainedOptimum) {
  // The criterion is "the smoothest curve within the tolerance of every waypoint"; the
  // penalised spline at the lambda where the largest deviation equals the tolerance is feasible
  // but not that optimum (the optimum is a penalised spline with one weight per waypoint, zero
  // where the disc constraint is inactive). Compared here on 40 rounded paper-route points 25 km
  // apart: SLSQP started at the penalised fit finds a feasible curve only 1.4 % lower in energy
  // (it stops there: the same iterate after 400 and after 8000 evaluations). That is what this
  // test pins: the constrained search ends feasible, at most at the penalised energy, and
  // within 10 % of it. It is evidence, not a bound (SLSQP's stopping point is no proof of
  // optimality; a dual bound would need the convex QCQP solved to optimality).
  const Ellipsoid ell = Ellipsoid::Krasovsky1940();
  const std::vector<LatLon> w = Rounded(PaperPoints(25e3, 60, 52), 2);
  ASSERT_GE(w.size(), 20u);
  const double tol = CoordinatePrecisionTolerance(ell, 2, w);
  SplineRouteOptions o;
  o.tolerance_m = tol;
  const SplineRoute pen(ell, w, o);
  ASSERT_EQ(pen.fit().outcome, SplineFitReport::Outcome::kToleranceMet);
  std::vector<LatLon> start;
  const std::vector<double>& knots = Access::knots(pen);
  for (const double p : knots) {
    const Geodetic g = CartesianToGeodetic(ell, pen.Evaluate(p).value());
    start.push_back({g.lat, g.lon});
  }
  // The penalised fit's energy measured the same way as the constrained one's (the spline
  // through its own knot values: the same curve, weights at the fitted latitudes).
  const double e_pen = SplineRoute(ell, start).fit().energy;
  const ConstrainedFit con = SolveConstrained(ell, w, tol, start, e_pen);
  std::printf(
      "penalised vs constrained on %zu points, tol %.6g m: energy %.4g vs %.4g 1/m^3 "
      "(ratio %.3g), max deviation %.6g vs %.6g m, nlopt result %d\n",
      w.size(), tol, e_pen, con.energy, e_pen / con.energy, pen.fit().max_deviation_m,
      con.max_deviation, static_cast<int>(con.result));
  EXPECT_GT(con.result, 0);
  EXPECT_LE(con.max_deviation, tol * (1 + 1e-6));
  EXPECT_LE(con.energy, e_pen * (1 + 1e-6));
  EXPECT_LT(e_pen / con.energy, 1.1);
}

// ---- The imaged sub-span ----

TEST(SplineRouteSpan, BeginAndEndAreTheRequestedDistancesAlongTheCurve) {
  // Route::Length of the imaged start and end equal the request to 1e-6 relative: the
  // conversion is Newton on per-interval Simpson lengths (each to < 1 mm over a 5-km interval,
  // far less in practice) to 1e-9 m; Length(0, p) is one adaptive Simpson over the lead-in.
  const Ellipsoid ell = Ellipsoid::Krasovsky1940();
  const std::vector<LatLon> w = PaperPoints(5e3, 61, 44);
  SplineRouteOptions o;
  o.span = AlongRouteSpan::Metres(50e3, 1.2e6);
  const SplineRoute r(ell, w, o);
  EXPECT_NEAR(r.Length(0, r.p_begin()), 50e3, 1e-6 * 50e3);
  EXPECT_NEAR(r.Length(0, r.p_end()), 1.2e6, 1e-6 * 1.2e6);
  EXPECT_NEAR(r.DistanceAtParameter(r.p_begin()), 50e3, 1e-6);
  EXPECT_NEAR(r.Length(r.p_begin(), r.p_end()), 1.15e6, 1e-6 * 1.15e6);
  // The lead-in is still the curve: the first waypoint at p = 0.
  EXPECT_LE((r.Evaluate(0.0).value() - GeodeticToCartesian(ell, {w[0].lat, w[0].lon, 0.0})).norm(),
            1e-8);
  // Fractions of the whole length; the end defaults to the curve's end.
  o.span = AlongRouteSpan::Fractions(0.25, 0.75);
  const SplineRoute f(ell, w, o);
  const double L = f.curve_length();
  EXPECT_NEAR(L, f.Length(0, f.curve_end()), 1e-6 * L);
  EXPECT_NEAR(f.Length(0, f.p_begin()), 0.25 * L, 1e-6 * L);
  EXPECT_NEAR(f.Length(0, f.p_end()), 0.75 * L, 1e-6 * L);
  o.span = AlongRouteSpan::Metres(10e3, AlongRouteSpan::kCurveEnd);
  const SplineRoute e(ell, w, o);
  EXPECT_EQ(e.p_end(), e.curve_end());
  // The span of a smoothing spline is measured along the smoothed curve.
  o.tolerance_m = 100.0;
  o.span = AlongRouteSpan::Metres(50e3, 1.2e6);
  const SplineRoute s(ell, Rounded(w, 3), o);
  EXPECT_NEAR(s.Length(0, s.p_begin()), 50e3, 1e-6 * 50e3);
  EXPECT_NEAR(s.Length(0, s.p_end()), 1.2e6, 1e-6 * 1.2e6);
}

TEST(SplineRouteSpan, RejectsSpansOutsideTheCurve) {
  const Ellipsoid ell = Ellipsoid::Wgs84();
  auto message = [&](AlongRouteSpan span) -> std::string {
    SplineRouteOptions o;
    o.span = span;
    try {
      SplineRoute r(ell, Deg({{10.0, 20.0}, {10.0, 21.0}, {10.0, 22.0}}), o);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "(no exception)";
  };
  const double L = SplineRoute(ell, Deg({{10.0, 20.0}, {10.0, 21.0}, {10.0, 22.0}})).curve_length();
  EXPECT_EQ(message(AlongRouteSpan::Metres(-1, 1e3)),
            fmt::format("spline route: imaged start = -1 m: expected a distance in [0, {:.9g} m) "
                        "along the curve",
                        L));
  EXPECT_EQ(message(AlongRouteSpan::Metres(1e3, 1e3)),
            fmt::format("spline route: imaged end = 1000 m: expected a distance in (1000, {:.9g} "
                        "m] along the curve",
                        L));
  EXPECT_EQ(message(AlongRouteSpan::Metres(0, 1e7)),
            fmt::format("spline route: imaged end = 10000000 m: expected a distance in (0, {:.9g} "
                        "m] along the curve",
                        L));
  EXPECT_EQ(message(AlongRouteSpan::Fractions(0.5, 1.5)),
            "spline route: imaged end = 1.5: expected a fraction in (0.5, 1] along the curve");
  EXPECT_EQ(message(AlongRouteSpan::Fractions(1.0, 1.0)),
            "spline route: imaged start = 1: expected a fraction in [0, 1) along the curve");
}

}  // namespace
}  // namespace acsroute
