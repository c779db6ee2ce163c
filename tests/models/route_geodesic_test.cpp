// Tests of GeodesicRoute: great circle on a sphere, lengths against Vincenty's inverse formula on
// WGS-84, invariants (on the surface, unit speed), derivatives, endpoints, input validation.

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "acsroute/math/angles.hpp"
#include "acsroute/models/earth.hpp"
#include "acsroute/models/route.hpp"

namespace acsroute {
namespace {
constexpr double kEps = std::numeric_limits<double>::epsilon();

LatLon Deg(double lat, double lon) { return {lat * kRadPerDeg, lon * kRadPerDeg}; }

Eigen::Vector3d Point(const Ellipsoid& ell, const LatLon& q) {
  return GeodeticToCartesian(ell, {q.lat, q.lon, 0.0});
}

std::string ThrowMessage(const Ellipsoid& ell, LatLon from, LatLon to) {
  try {
    GeodesicRoute r(ell, from, to);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no exception)";
}

/// Vincenty's inverse formula (T. Vincenty, Survey Review 23(176), 1975, with the standard
/// iteration on the auxiliary-sphere longitude): geodesic distance [m] and forward azimuth at the
/// first point [rad, clockwise from north]. Truncated series in u^2 <= e'^2: error ~0.1 mm on
/// WGS-84 (Karney, J. Geodesy 87, 2013, sec. 1). An independent method: auxiliary sphere and
/// series, no ODE.
struct Vincenty {
  double s = 0.0, az1 = 0.0;
  bool converged = false;
};
Vincenty VincentyInverse(const Ellipsoid& ell, LatLon p1, LatLon p2) {
  const double a = ell.a, f = ell.flattening, b = ell.b();
  const double L = std::remainder(p2.lon - p1.lon, 2 * kPi);
  const double U1 = std::atan2((1 - f) * std::sin(p1.lat), std::cos(p1.lat));
  const double U2 = std::atan2((1 - f) * std::sin(p2.lat), std::cos(p2.lat));
  const double sU1 = std::sin(U1), cU1 = std::cos(U1), sU2 = std::sin(U2), cU2 = std::cos(U2);
  double lambda = L, sinS = 0, cosS = 0, sigma = 0, cos2A = 0, cos2Sm = 0, sl = 0, cl = 0;
  Vincenty out;
  for (int it = 0; it < 1000; ++it) {
    sl = std::sin(lambda);
    cl = std::cos(lambda);
    sinS = std::hypot(cU2 * sl, cU1 * sU2 - sU1 * cU2 * cl);
    cosS = sU1 * sU2 + cU1 * cU2 * cl;
    sigma = std::atan2(sinS, cosS);
    const double sinA = cU1 * cU2 * sl / sinS;
    cos2A = 1 - sinA * sinA;
    cos2Sm = cos2A != 0 ? cosS - 2 * sU1 * sU2 / cos2A : 0.0;
    const double C = f / 16 * cos2A * (4 + f * (4 - 3 * cos2A));
    const double prev = lambda;
    lambda = L + (1 - C) * f * sinA *
                     (sigma + C * sinS * (cos2Sm + C * cosS * (-1 + 2 * cos2Sm * cos2Sm)));
    if (std::abs(lambda - prev) < 1e-15) {
      out.converged = true;
      break;
    }
  }
  const double u2 = cos2A * (a * a - b * b) / (b * b);
  const double A = 1 + u2 / 16384 * (4096 + u2 * (-768 + u2 * (320 - 175 * u2)));
  const double B = u2 / 1024 * (256 + u2 * (-128 + u2 * (74 - 47 * u2)));
  const double dS =
      B * sinS *
      (cos2Sm + B / 4 *
                    (cosS * (-1 + 2 * cos2Sm * cos2Sm) -
                     B / 6 * cos2Sm * (-3 + 4 * sinS * sinS) * (-3 + 4 * cos2Sm * cos2Sm)));
  out.s = b * A * (sigma - dS);
  out.az1 = std::atan2(cU2 * sl, cU1 * sU2 - sU1 * cU2 * cl);
  return out;
}

/// Composite Gauss-Legendre quadrature, 64 panels of 8 points: for the smooth integrands below
/// (analytic, periodic in sigma, varying by O(f)) exact to rounding.
double Quadrature(const std::function<double(double)>& f, double lo, double hi) {
  constexpr int n = 8, panels = 64;
  static const std::pair<std::array<double, n>, std::array<double, n>> rule = [] {
    std::array<double, n> x{}, w{};
    for (int i = 0; i < n; ++i) {
      double z = std::cos(kPi * (i + 0.75) / (n + 0.5)), dp = 1.0;
      for (int it = 0; it < 100; ++it) {  // Newton on the Legendre polynomial P_n
        double p0 = 1.0, p1 = z;
        for (int k = 2; k <= n; ++k) {
          const double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        dp = n * (z * p1 - p0) / (z * z - 1);
        const double dz = p1 / dp;
        z -= dz;
        if (std::abs(dz) < 1e-16) break;
      }
      x[i] = z;
      w[i] = 2 / ((1 - z * z) * dp * dp);
    }
    return std::make_pair(x, w);
  }();
  const double h = (hi - lo) / panels;
  double sum = 0.0;
  for (int p = 0; p < panels; ++p) {
    const double c = lo + (p + 0.5) * h;
    for (int i = 0; i < n; ++i) sum += rule.second[i] * f(c + 0.5 * h * rule.first[i]);
  }
  return 0.5 * h * sum;
}

/// The direct geodesic problem solved exactly (to rounding) with Bessel's auxiliary sphere:
/// from p1 with azimuth az1 [rad] over the distance s [m], returns the end point. Integrals
/// (Karney, J. Geodesy 87, 2013, eqs. (7), (8)) by quadrature, no series truncation:
///   s / b = int sqrt(1 + k^2 sin^2 sigma) dsigma,
///   lambda = omega - f sin(alpha0) int (2 - f) / (1 + (1 - f) sqrt(1 + k^2 sin^2 sigma)) dsigma.
LatLon ExactDirect(const Ellipsoid& ell, LatLon p1, double az1, double s) {
  const double f = ell.flattening, b = ell.b(), ep2 = ell.e2() / (1 - ell.e2());
  const double beta1 = std::atan2((1 - f) * std::sin(p1.lat), std::cos(p1.lat));
  const double sa0 = std::sin(az1) * std::cos(beta1);
  const double ca0 = std::hypot(std::cos(az1), std::sin(az1) * std::sin(beta1));
  const double sig1 = std::atan2(std::sin(beta1), std::cos(az1) * std::cos(beta1));
  const double om1 = std::atan2(sa0 * std::sin(sig1), std::cos(sig1));
  const double k2 = ep2 * ca0 * ca0;
  auto speed = [&](double t) { return std::sqrt(1 + k2 * std::sin(t) * std::sin(t)); };
  double sig2 = sig1 + s / b;
  for (int it = 0; it < 50; ++it) {  // Newton on the distance integral for the end's sigma
    const double F = b * Quadrature(speed, sig1, sig2) - s;
    sig2 -= F / (b * speed(sig2));
    if (std::abs(F) < 1e-10) break;
  }
  const double beta2 = std::atan2(ca0 * std::sin(sig2), std::hypot(ca0 * std::cos(sig2), sa0));
  const double om2 = std::atan2(sa0 * std::sin(sig2), std::cos(sig2));
  const double I =
      Quadrature([&](double t) { return (2 - f) / (1 + (1 - f) * speed(t)); }, sig1, sig2);
  // om2 - om1 may be off by 2 pi: irrelevant, the result is used as a Cartesian point.
  return {std::atan2(std::sin(beta2), (1 - f) * std::cos(beta2)),
          p1.lon + (om2 - om1) - f * sa0 * I};
}

/// Azimuth of a tangent vector t at geodetic (lat, lon): clockwise from north [rad].
double Azimuth(const LatLon& q, const Eigen::Vector3d& t) {
  const Eigen::Vector3d north(-std::sin(q.lat) * std::cos(q.lon),
                              -std::sin(q.lat) * std::sin(q.lon), std::cos(q.lat));
  const Eigen::Vector3d east(-std::sin(q.lon), std::cos(q.lon), 0.0);
  return std::atan2(t.dot(east), t.dot(north));
}

/// Bounds of |d^k x / ds^k|, k = 0..5, along the route: k <= 3 from the route's jets, k = 4, 5 by
/// first and second differences of the returned third derivative on a grid of spacing ds (a
/// small fraction of the Earth radius over which the curve's curvature varies).
std::array<double, 6> DerivativeBounds(const Route& r, double ds) {
  std::array<double, 6> M{};
  const int n = static_cast<int>(std::ceil((r.p_end() - r.p_begin()) / ds));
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

/// Returned derivatives k = 1..3 against central differences of derivative k-1 (the same
/// argument as in route_spline_test.cpp): truncation h^2/6 M_{k+2}, rounding delta_{k-1} / h with
/// delta_j = 16 eps (M_j + R^(1-j)); optimal h; tolerance twice the bound.
void ExpectDerivativesMatchFiniteDifferences(const Route& r, const std::vector<double>& ps,
                                             double ds_bounds) {
  const std::array<double, 6> M = DerivativeBounds(r, ds_bounds);
  const double R = 6.4e6;  // [m]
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
      EXPECT_LE(err, tol) << "derivative " << k << " at s = " << p << " (h = " << h << ")";
    }
  }
}

// Accuracy budget of the route itself: Newton stops at a miss < 1e-7 m at the end (typically
// ~5e-9 m); the Taylor integration (order 12, steps <= 40 km, compensated sums) is exact to
// rounding, ~1e-9 m. Positions along the route are off by at most the miss times m(s) / m(L)
// (reduced lengths), below 3 for the lines tested; lengths by about the miss. 1e-6 m leaves a
// wide margin and is what the route promises.
constexpr double kRouteTol = 1e-6;  // [m]

TEST(GeodesicRoute, OnASphereIsTheGreatCircle) {
  const Ellipsoid sphere{6371000.0, 0.0};
  const std::pair<LatLon, LatLon> cases[] = {
      {Deg(10.0, 20.0), Deg(40.0, 100.0)},    // ~ 7700 km
      {Deg(-35.0, 150.0), Deg(50.0, -20.0)},  // ~ 16600 km, past the quarter circle
      {Deg(48.0, 2.0), Deg(48.5, 3.0)},       // ~ 90 km
      {Deg(90.0, 0.0), Deg(10.0, 45.0)},      // from the pole
  };
  for (const auto& [from, to] : cases) {
    const GeodesicRoute r(sphere, from, to);
    const Eigen::Vector3d u0 = Point(sphere, from) / sphere.a, u1 = Point(sphere, to) / sphere.a;
    const double theta = std::atan2(u0.cross(u1).norm(), u0.dot(u1));
    // Length: a * central angle; the reference itself is rounded to ~ a * 1e-16 = 1e-9 m.
    EXPECT_NEAR(r.p_end(), sphere.a * theta, kRouteTol) << r.Describe();
    for (int i = 0; i <= 40; ++i) {
      const double s = r.p_end() * i / 40, phi = s / sphere.a;
      const Eigen::Vector3d slerp =
          sphere.a * (std::sin(theta - phi) * u0 + std::sin(phi) * u1) / std::sin(theta);
      EXPECT_LE((r.Evaluate(s).value() - slerp).norm(), 3 * kRouteTol) << r.Describe() << " " << s;
    }
  }
}

TEST(GeodesicRoute, LengthMatchesVincentyOnWgs84) {
  const Ellipsoid ell = Ellipsoid::Wgs84();
  struct Case {
    const char* name;
    LatLon from, to;
  };
  const Case cases[] = {
      {"short ~100 km", Deg(45.0, 10.0), Deg(45.6, 11.0)},
      {"medium ~1000 km", Deg(52.5, 13.4), Deg(48.1, 1.0)},
      {"long ~5500 km", Deg(40.7, -74.0), Deg(51.5, -0.1)},
      {"meridional ~7800 km", Deg(-10.0, 30.0), Deg(60.0, 30.0)},
      {"equatorial ~4450 km", Deg(0.0, 0.0), Deg(0.0, 40.0)},
      {"southern, across the antimeridian", Deg(-33.9, 151.2), Deg(-36.8, -73.0)},
      {"nearly antipodal ~19700 km", Deg(40.0, 0.0), Deg(-38.0, 176.0)},
  };
  for (const Case& c : cases) {
    const GeodesicRoute r(ell, c.from, c.to);
    const Vincenty v = VincentyInverse(ell, c.from, c.to);
    ASSERT_TRUE(v.converged) << c.name;
    // Vincenty's own error (0.1 mm) dominates; our route's is ~1e-7 m.
    EXPECT_NEAR(r.p_end(), v.s, 2e-4) << c.name;
    // Initial azimuth: an error of 0.1 mm at the far end is ~ 1e-4 / m(L) rad, m(L) >= 1e5 m.
    const double az1 = Azimuth(c.from, r.Tangent(0.0));
    EXPECT_NEAR(az1, v.az1, 2e-9) << c.name;
    // Sharper: the exact direct solution from our initial azimuth over our length lands on `to`.
    // An azimuth error d_az moves the end by m(L) d_az, a length error dL by dL, so this bounds
    // both at the route's accuracy (kRouteTol), 200 times tighter than Vincenty allows.
    const LatLon end = ExactDirect(ell, c.from, az1, r.p_end());
    EXPECT_LE((Point(ell, end) - Point(ell, c.to)).norm(), kRouteTol) << c.name;
  }
}

TEST(GeodesicRoute, EndpointsMatch) {
  const Ellipsoid ell = Ellipsoid::Wgs84();
  const LatLon from = Deg(35.0, 139.7), to = Deg(1.3, 103.8);
  const GeodesicRoute r(ell, from, to);
  // Start: the stored series at s = 0 is the start point itself (no arithmetic).
  EXPECT_EQ(r.Evaluate(0.0).value(), Point(ell, from));
  // End: the shooting tolerance.
  EXPECT_LE((r.Evaluate(r.p_end()).value() - Point(ell, to)).norm(), kRouteTol);
  EXPECT_EQ(r.p_begin(), 0.0);
}

TEST(GeodesicRoute, StaysOnTheEllipsoidWithUnitSpeed) {
  const Ellipsoid ell = Ellipsoid::Wgs84();
  const double a2 = ell.a * ell.a, b2 = ell.b() * ell.b();
  // ~ 11000 km, and a nearly antipodal ~ 19600 km line (there the chord from `from` to `to` is
  // almost normal at `from`, the hard case for a tangent start).
  const std::pair<LatLon, LatLon> cases[] = {{Deg(64.1, -21.9), Deg(-33.9, 18.4)},
                                             {Deg(3.9466, 149.03), Deg(-1.4306, 331.58)}};
  for (const auto& [from, to] : cases) {
    const GeodesicRoute r(ell, from, to);
    for (int i = 0; i <= 1000; ++i) {
      const RouteJet j = r.Evaluate(r.p_end() * i / 1000);
      const Eigen::Vector3d& x = j.value();
      const Eigen::Vector3d n = SurfaceNormal(ell, x);
      // F = x^T G x - 1, F, x'^T G x and |x'| are invariants of the geodesic equation, which
      // the Taylor integration keeps to rounding: F and |x'| - 1 ~ a few eps. 1e-14 in F is a
      // 32 nm height error (dF = 2 dh / R).
      const double F = (x.x() * x.x() + x.y() * x.y()) / a2 + x.z() * x.z() / b2 - 1.0;
      EXPECT_LE(std::abs(F), 1e-14) << i;
      EXPECT_NEAR(j.c[1].norm(), 1.0, 1e-14) << i;
      EXPECT_LE(std::abs(j.c[1].dot(n)), 1e-14) << i;
      // The acceleration of a geodesic is normal to the surface (no geodesic curvature), to
      // rounding relative to its size.
      const Eigen::Vector3d acc = j.Derivative(2);
      EXPECT_LE((acc - acc.dot(n) * n).norm(), 1e-12 * acc.norm()) << i;
    }
  }
}

TEST(GeodesicRoute, DerivativesMatchFiniteDifferences) {
  const GeodesicRoute r(Ellipsoid::Wgs84(), Deg(40.7, -74.0), Deg(51.5, -0.1));
  std::vector<double> ps;
  for (int i = 1; i < 25; ++i) ps.push_back(r.p_end() * (i - 0.29) / 25);
  // Include points where Evaluate switches from one node's series to the next (midpoints).
  const double step = r.p_end() / std::ceil(1.02 * r.p_end() / 40e3);
  for (int j = 10; j < 13; ++j) ps.push_back((j + 0.5) * step);
  ExpectDerivativesMatchFiniteDifferences(r, ps, 5e3);
}

TEST(GeodesicRoute, MeridianAndEquatorAreGeodesics) {
  const Ellipsoid ell = Ellipsoid::Wgs84();
  {
    const GeodesicRoute r(ell, Deg(-10.0, 30.0), Deg(60.0, 30.0));
    const Eigen::Vector3d east(-std::sin(30 * kRadPerDeg), std::cos(30 * kRadPerDeg), 0.0);
    for (int i = 0; i <= 50; ++i)
      EXPECT_LE(std::abs(r.Evaluate(r.p_end() * i / 50).value().dot(east)), kRouteTol) << i;
  }
  {
    // Up to lambda_12 = (1 - f) pi the equator is the shortest line, of length a * lambda_12.
    const GeodesicRoute r(ell, Deg(0.0, -20.0), Deg(0.0, 158.0));
    EXPECT_NEAR(r.p_end(), ell.a * 178.0 * kRadPerDeg, kRouteTol);
    for (int i = 0; i <= 50; ++i)
      EXPECT_LE(std::abs(r.Evaluate(r.p_end() * i / 50).value().z()), kRouteTol) << i;
  }
}

TEST(GeodesicRoute, DescribeNamesTheEndpoints) {
  const GeodesicRoute r(Ellipsoid::Wgs84(), Deg(45.0, 10.0), Deg(45.6, 11.0));
  const std::string d = r.Describe();
  EXPECT_NE(d.find("geodesic from (45.000000, 10.000000) deg to (45.600000, 11.000000) deg"),
            std::string::npos)
      << d;
}

TEST(GeodesicRoute, RejectsCoincidentAndAntipodalEndpoints) {
  const Ellipsoid ell = Ellipsoid::Wgs84();
  EXPECT_EQ(ThrowMessage(ell, Deg(10.0, 20.0), Deg(10.0, 20.0)),
            "geodesic route: endpoints coincide");
  EXPECT_EQ(ThrowMessage(ell, Deg(10.0, 20.0), Deg(10.0, 380.0)),
            "geodesic route: endpoints coincide");
  // Exact antipodes, and a point on the antipodal parallel 0.5 deg from the antipode (inside
  // the cut locus: two shortest geodesics). Limit: 2 pi f + 0.01 rad = 1.780 deg on WGS-84.
  EXPECT_EQ(ThrowMessage(ell, Deg(0.0, 0.0), Deg(0.0, 180.0)),
            "geodesic route: endpoints nearly antipodal (0.000 deg from the antipode of 'from', "
            "need >= 1.780 deg): the shortest geodesic is not unique or ill-conditioned");
  EXPECT_NE(ThrowMessage(ell, Deg(30.0, 10.0), Deg(-30.0, -170.5)).find("nearly antipodal"),
            std::string::npos);
  EXPECT_NE(ThrowMessage(ell, Deg(0.0, 0.0), Deg(0.0, 178.5)).find("nearly antipodal"),
            std::string::npos);
  EXPECT_EQ(ThrowMessage(ell, {std::nan(""), 0.0}, Deg(1.0, 1.0)),
            "geodesic route: from is not finite (lat = nan, lon = 0)");
  EXPECT_EQ(ThrowMessage(ell, Deg(1.0, 1.0), {2.0, 0.0}),
            "geodesic route: to: latitude 114.591559 deg outside [-90, 90]");
  // On a sphere only the antipode itself is ambiguous; the margin is 0.01 rad.
  const Ellipsoid sphere{6371000.0, 0.0};
  EXPECT_NE(ThrowMessage(sphere, Deg(0.0, 0.0), Deg(0.0, 179.5)).find("nearly antipodal"),
            std::string::npos);
  EXPECT_NO_THROW(GeodesicRoute(sphere, Deg(0.0, 0.0), Deg(0.0, 179.0)));
}

TEST(GeodesicRoute, WorkIsBoundedOnLargeBodiesAndLengthScalesWithTheBody) {
  // Geodesics of an ellipsoid scaled by c are the originals scaled by c. The node step grows
  // with the body (6.25e-3 rad), so a = 1e12 m takes at most 514 nodes per shot where it took
  // L / 40 km = 2.6e6 (over 25 s); the relative accuracy is the same (error ~ (h / R)^13), so
  // the lengths agree to the shooting tolerance relative to the Earth's route (1e-7 m in ~1e6 m,
  // ~1e-13), taken as 1e-11 for rounding of the larger numbers.
  const Ellipsoid earth = Ellipsoid::Krasovsky1940();
  const GeodesicRoute r(earth, Deg(59.8, 0.3), Deg(52.5, 1.0));
  for (double c : {10.0, 1e5}) {
    const Ellipsoid big{earth.a * c, earth.flattening};
    const auto t0 = std::chrono::steady_clock::now();
    const GeodesicRoute rb(big, Deg(59.8, 0.3), Deg(52.5, 1.0));
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_NEAR(rb.p_end() / c, r.p_end(), 1e-11 * r.p_end()) << c;
    // Milliseconds in fact; 5 s leaves room for a loaded machine and fails the old 2.6e6 nodes.
    EXPECT_LT(seconds, 5.0) << c;
  }
}

}  // namespace
}  // namespace acsroute
