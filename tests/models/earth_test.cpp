// Tests of the Earth model: ellipsoid constants, R_IE(t), geodetic <-> Cartesian, ray intersection.
//
// Rounding unit: kEps = 2^-52 (one ulp at 1). A double operation contributes at most kEps/2
// relative; the counts below are deliberately rounded up to whole kEps.
#include "acsroute/models/earth.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "acsroute/math/angles.hpp"

namespace acsroute {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

/// Residual of the ellipsoid equation (x^2 + y^2)/a^2 + z^2/b^2 - 1 (dimensionless).
double EllipsoidResidual(const Ellipsoid& ell, const Eigen::Vector3d& p) {
  const double a = ell.a, b = ell.b();
  return (p.x() * p.x() + p.y() * p.y()) / (a * a) + p.z() * p.z() / (b * b) - 1.0;
}

std::vector<Ellipsoid> BothEllipsoids() { return {Ellipsoid::Krasovsky1940(), Ellipsoid::Wgs84()}; }

// ------------------------------------------------------------------------------------------------
// Constants.

TEST(EarthEllipsoid, Krasovsky1940MatchesPublishedConstants) {
  const Ellipsoid k = Ellipsoid::Krasovsky1940();
  EXPECT_EQ(k.a, 6378245.0);
  EXPECT_EQ(k.flattening, 1.0 / 298.3);
  // b published to 0.1 mm (6356863.0188 m): half a unit of the last digit, 5e-5 m, dominates the
  // rounding of a * (1 - f) (2 ulp of 6.4e6 m ~ 2e-9 m).
  EXPECT_NEAR(k.b(), 6356863.0188, 5e-5 + 2e-9);
  // e^2 = f (2 - f), published as 0.00669342162296594323; the reference has more digits than a
  // double, so the tolerance is the rounding of 1/298.3, 2 - f and the product: 3 roundings of
  // relative kEps/2, i.e. <= 2 kEps * e2.
  EXPECT_NEAR(k.e2(), 0.00669342162296594323, 2 * kEps * 0.0067);
}

TEST(EarthEllipsoid, Wgs84MatchesPublishedConstants) {
  const Ellipsoid w = Ellipsoid::Wgs84();
  EXPECT_EQ(w.a, 6378137.0);
  EXPECT_EQ(w.flattening, 1.0 / 298.257223563);
  // b = 6356752.314245 m (NIMA TR8350.2, 6 decimals): half a unit of the last digit, 5e-7 m, plus
  // the rounding of a * (1 - f), 2 ulp(6.4e6 m) ~ 2e-9 m.
  EXPECT_NEAR(w.b(), 6356752.314245, 5e-7 + 2e-9);
  // e^2 = 0.00669437999014 (14 decimals): half a unit of the last digit, 5e-15.
  EXPECT_NEAR(w.e2(), 0.00669437999014, 5e-15);
}

// ------------------------------------------------------------------------------------------------
// Rotation R_IE(t).

TEST(EarthRotation, R_IE_IsAProperOrthonormalRotation) {
  EarthModel earth;
  earth.greenwich_angle_t0 = 0.3;
  for (double t : {0.0, 1.0, 1234.5, 86164.0, -5000.0, 3.0e5}) {
    const Eigen::Matrix3d R = earth.R_IE(t);
    // Entries of R^T R are c^2 + s^2 or c s - s c: c and s carry 1 rounding each, the products and
    // sum 2 more, so |R^T R - I| <= ~3 kEps; det = c^2 + s^2 likewise.
    EXPECT_LE((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 4 * kEps)
        << t;
    EXPECT_NEAR(R.determinant(), 1.0, 4 * kEps) << t;
  }
}

TEST(EarthRotation, R_IE_RotatesAboutZByGreenwichAngle) {
  EarthModel earth;
  earth.greenwich_angle_t0 = 0.3;
  for (double t : {0.0, 100.0, 7777.0, 40000.0}) {
    const double th = 0.3 + earth.rotation_rate * t;
    EXPECT_EQ(earth.GreenwichAngle(t), th);
    const Eigen::Matrix3d R = earth.R_IE(t);
    // The third axis is the rotation axis: exactly fixed.
    EXPECT_EQ(Eigen::Vector3d(R.col(2)), Eigen::Vector3d::UnitZ());
    EXPECT_EQ(Eigen::RowVector3d(R.row(2)), Eigen::RowVector3d::UnitZ());
    // Columns are E's axes in I; the angle here is < 3.3 rad, cos/sin round to 1 ulp (<= kEps).
    EXPECT_NEAR(R(0, 0), std::cos(th), kEps);
    EXPECT_NEAR(R(1, 0), std::sin(th), kEps);
    EXPECT_NEAR(R(0, 1), -std::sin(th), kEps);
    EXPECT_NEAR(R(1, 1), std::cos(th), kEps);
  }
  // Rotation by Omega dt between two epochs: R_IE(t2) = Rz(Omega (t2 - t1)) R_IE(t1). The angles
  // (< 3.3 rad) carry ~1 ulp each (<= 4.4e-16); the entries then agree to ~4 roundings: 8 kEps.
  const double t1 = 1000, t2 = 4000;
  const Eigen::Matrix3d Rz =
      Eigen::AngleAxisd(earth.rotation_rate * (t2 - t1), Eigen::Vector3d::UnitZ())
          .toRotationMatrix();
  EXPECT_LE((earth.R_IE(t2) - Rz * earth.R_IE(t1)).cwiseAbs().maxCoeff(), 8 * kEps);
}

TEST(EarthRotation, R_IE_IsPeriodicWithTheSiderealDay) {
  EarthModel earth;
  earth.greenwich_angle_t0 = 0.3;
  const double T = 2 * kPi / earth.rotation_rate;
  // Omega * (2 pi / Omega) = 2 pi (1 + d), |d| <= kEps (two roundings): an angle error 2 pi kEps,
  // plus the rounding of theta0 + 2 pi (ulp(6.6)/2 = 2 kEps) and of cos/sin (1 kEps): ~10 kEps.
  EXPECT_LE((earth.R_IE(T) - earth.R_IE(0)).cwiseAbs().maxCoeff(), 16 * kEps);
  // Half a day is a rotation by pi: x -> -x.
  EXPECT_LE((earth.R_IE(T / 2) * earth.R_IE(0).transpose() -
             Eigen::Vector3d(-1, -1, 1).asDiagonal().toDenseMatrix())
                .cwiseAbs()
                .maxCoeff(),
            16 * kEps);
}

TEST(EarthRotation, GreenwichAngleJetGivesTheRotatingFrameKinematics) {
  EarthModel earth;
  earth.greenwich_angle_t0 = -1.0;
  const double t = 2500;
  const Jet<3> th = earth.GreenwichAngleJet<3>(t);
  EXPECT_EQ(th.c, (std::array<double, 4>{earth.GreenwichAngle(t), earth.rotation_rate, 0, 0}));
  // A point fixed in E moves in I with d/dt (R p) = w x (R p), d2/dt2 = w x (w x R p).
  const Eigen::Vector3d p_E(4.0e6, -3.0e6, 3.5e6);
  const VJet<2> p_I = RotateZ(earth.GreenwichAngleJet<2>(t), VJet<2>::Constant(p_E));
  const Eigen::Vector3d w = earth.w_IE_I(), p = earth.R_IE(t) * p_E;
  EXPECT_EQ(w, Eigen::Vector3d(0, 0, earth.rotation_rate));
  // Each side: a rotation (4 roundings per component) and one or two scalings: 8 kEps relative to
  // the magnitude Omega^k |p|.
  const double Om = earth.rotation_rate, r = p_E.norm();
  EXPECT_LE((p_I.Derivative(0) - p).norm(), 8 * kEps * r);
  EXPECT_LE((p_I.Derivative(1) - w.cross(p)).norm(), 8 * kEps * Om * r);
  EXPECT_LE((p_I.Derivative(2) - w.cross(w.cross(p))).norm(), 8 * kEps * Om * Om * r);
}

// ------------------------------------------------------------------------------------------------
// Geodetic <-> Cartesian.

TEST(EarthGeodetic, KnownPointsOnTheAxes) {
  for (const Ellipsoid& ell : BothEllipsoids()) {
    const double a = ell.a, b = ell.b();
    // Equator, lon 0: nu = a / sqrt(1) = a and every factor is 1 or 0: exact.
    EXPECT_EQ(GeodeticToCartesian(ell, {0, 0, 0}), Eigen::Vector3d(a, 0, 0));
    EXPECT_EQ(GeodeticToCartesian(ell, {0, 0, 1000}), Eigen::Vector3d(a + 1000, 0, 0));
    // cos(fl(pi/2)) = 6.1e-17 and sin(fl(pi)) = 1.2e-16 are not 0: the "zero" components are
    // a * 6.1e-17 resp. a * 1.2e-16 (< 1e-9 m), bounded by 1e-16 a resp. 1.3e-16 a. The pole's z =
    // nu (1 - e2) = a sqrt(1 - e2) = b after ~4 roundings: 4 ulp(b).
    const Eigen::Vector3d y = GeodeticToCartesian(ell, {0, kPi / 2, 0});
    EXPECT_NEAR(y.x(), 0.0, 1e-16 * a);
    EXPECT_EQ(y.y(), a);
    EXPECT_EQ(y.z(), 0.0);
    const Eigen::Vector3d w = GeodeticToCartesian(ell, {0, kPi, 0});
    EXPECT_EQ(w.x(), -a);
    EXPECT_NEAR(w.y(), 0.0, 1.3e-16 * a);
    for (double sign : {1.0, -1.0}) {
      const Eigen::Vector3d pole = GeodeticToCartesian(ell, {sign * kPi / 2, 0.0, 0.0});
      EXPECT_NEAR(pole.x(), 0.0, 1e-16 * a);
      EXPECT_EQ(pole.y(), 0.0);
      EXPECT_NEAR(pole.z(), sign * b, 4 * kEps * b);
    }

    // And back. The equator point has z = 0, y = 0: lat = atan2(0, .) = 0, h = a - nu = 0 exactly.
    const Geodetic e = CartesianToGeodetic(ell, {a, 0, 0});
    EXPECT_EQ(e.lat, 0.0);
    EXPECT_EQ(e.lon, 0.0);
    EXPECT_EQ(e.h, 0.0);
    // On the polar axis: lat = +-pi/2 and h = |z| - b, exactly.
    for (double sign : {1.0, -1.0}) {
      const Geodetic n = CartesianToGeodetic(ell, {0, 0, sign * (b + 500.0)});
      EXPECT_EQ(n.lat, sign * kPi / 2);
      EXPECT_EQ(n.h, (b + 500.0) - b);
    }
    // The centre: no NaN (h = -b, on the polar-axis branch).
    const Geodetic c = CartesianToGeodetic(ell, Eigen::Vector3d::Zero());
    EXPECT_EQ(c.h, -b);
    EXPECT_FALSE(std::isnan(c.lat) || std::isnan(c.lon));
  }
}

/// Tolerances of a geodetic -> Cartesian -> geodetic round trip (see RoundTripOverGrid).
struct RoundTripTolerance {
  double lat;  ///< [rad]
  double lon;  ///< [rad]
  double h;    ///< [m]
};
RoundTripTolerance RoundTripTol(const Ellipsoid& ell, const Geodetic& g) {
  // Forward map: ~6 roundings per component, |dp| <= 3 kEps |p|. Latitude has sensitivity
  // 1/(M + h) to position, M >= a (1 - e2) the meridian radius, and |p| <= N + h <= (M + h)/(1 -
  // e2), so that is <= 3.1 kEps of latitude. The inverse adds the roundings of Bowring's two atan2
  // arguments (<= 4 each) and of atan2 (1), and its stop |d beta| < 1e-15 enters damped by the
  // iteration's contraction (~e2): <= 8 kEps in all; we allow 16 kEps = 3.6e-15 rad.
  const double lat_tol = 16 * kEps;
  // Longitude: atan2 of components with <= 3 kEps relative error each, plus its own rounding
  // (<= kEps * pi / 2): <= 5 kEps; allowed 16 kEps.
  const double lon_tol = 16 * kEps;
  // Height is 1-Lipschitz in position (3 kEps |p|); the formula rxy / cos(lat) - nu (resp.
  // z / sin(lat) - nu (1 - e2)) adds ~3 roundings of size N + h, and turns the latitude error into
  // (N + h) * A * dlat with A = |tan lat| (resp. |cot lat|), A <= 10 by the choice of branch.
  const double sl = std::sin(g.lat), cl = std::cos(g.lat);
  const double nu = ell.a / std::sqrt(1.0 - ell.e2() * sl * sl);
  const double A = std::abs(cl) > 0.1 ? std::abs(sl / cl) : std::abs(cl / sl);
  const double h_tol = (nu + std::abs(g.h)) * (8 * kEps + A * lat_tol);
  return {lat_tol, lon_tol, h_tol};
}

void ExpectRoundTrip(const Ellipsoid& ell, const Geodetic& g, bool check_lon) {
  const Eigen::Vector3d p = GeodeticToCartesian(ell, g);
  const Geodetic back = CartesianToGeodetic(ell, p);
  const RoundTripTolerance tol = RoundTripTol(ell, g);
  EXPECT_NEAR(back.lat, g.lat, tol.lat)
      << "lat " << g.lat / kRadPerDeg << " lon " << g.lon / kRadPerDeg << " h " << g.h;
  if (check_lon) {
    EXPECT_NEAR(std::remainder(back.lon - g.lon, 2 * kPi), 0.0, tol.lon)
        << "lat " << g.lat / kRadPerDeg << " lon " << g.lon / kRadPerDeg << " h " << g.h;
  }
  EXPECT_NEAR(back.h, g.h, tol.h) << "lat " << g.lat / kRadPerDeg << " lon " << g.lon / kRadPerDeg
                                  << " h " << g.h;
  EXPECT_LE(std::abs(back.lat), kPi / 2);
  EXPECT_GT(back.lon, -kPi);
  EXPECT_LE(back.lon, kPi);
}

TEST(EarthGeodetic, RoundTripOverGridOfLatitudeLongitudeAndHeight) {
  const std::vector<double> heights = {-1000, 0, 1, 400e3, 2.0e6, 20.2e6, 36.0e6};
  for (const Ellipsoid& ell : BothEllipsoids()) {
    for (int ilat = -24; ilat <= 24; ++ilat) {
      // 3.75 deg steps, which include the branch switch region of the height formula (84.26 deg).
      const double lat = ilat * 3.75 * kRadPerDeg;
      for (int ilon = -11; ilon <= 12; ++ilon) {
        const double lon =
            ilon * 15.0 * kRadPerDeg + 0.1;  // avoid only the trivial multiples of 90 deg
        for (double h : heights) {
          // At the poles the longitude is not defined by the point.
          ExpectRoundTrip(ell, {lat, std::remainder(lon, 2 * kPi), h}, std::abs(ilat) != 24);
        }
      }
    }
  }
}

TEST(EarthGeodetic, RoundTripResolvesLatitudeWithinMillimetresOfThePole) {
  // Points 1e-8 .. 1e-12 rad from the pole are 6 cm .. 6 um from the polar axis; their latitude
  // must come back to the same 16 kEps as elsewhere (the doc promises ~1e-12 rad everywhere).
  for (const Ellipsoid& ell : BothEllipsoids()) {
    for (double d : {1e-8, 1e-9, 1e-10, 1e-11, 1e-12}) {
      for (double sign : {1.0, -1.0}) {
        for (double h : {0.0, 700e3, 36.0e6}) {
          ExpectRoundTrip(ell, {sign * (kPi / 2 - d), 0.7, h}, true);
        }
      }
    }
  }
}

TEST(EarthGeodetic, ClosedFormHeightEqualsTheIterationsAndTheForwardTransforms) {
  // GeodeticHeight (Vermeille 2002) against the forward transform and against Bowring's
  // iteration. Both are exact up to rounding: the forward transform rounds p to ~1 ulp of
  // |p| (<= 4e6 * 2.2e-16 ~ 1e-8 m at 42 000 km), and the closed form loses at most a few
  // ulp of a in K + e^2 - 1 (a = 6.4e6 m: ~1e-9 m per ulp). 1e-7 m covers both with margin; a
  // wrong formula (e.g. the spherical h = |p| - a) is off by kilometres.
  for (const Ellipsoid& ell : BothEllipsoids()) {
    for (int ilat = -24; ilat <= 24; ++ilat) {
      const double lat = ilat * 3.75 * kRadPerDeg;
      for (double lon : {-2.9, -1.0, 0.1, 1.7}) {
        for (double h : {-1000.0, 0.0, 1.0, 400e3, 700e3, 2.0e6, 20.2e6, 36.0e6}) {
          const Eigen::Vector3d p = GeodeticToCartesian(ell, {lat, lon, h});
          EXPECT_NEAR(GeodeticHeight(ell, p), h, 1e-7) << "lat " << lat << " h " << h;
          EXPECT_NEAR(GeodeticHeight(ell, p), CartesianToGeodetic(ell, p).h, 1e-7);
        }
      }
    }
    // On the polar axis and in the equatorial plane.
    EXPECT_NEAR(GeodeticHeight(ell, {0, 0, ell.b() + 500e3}), 500e3, 1e-7);
    EXPECT_NEAR(GeodeticHeight(ell, {0, 0, -ell.b() - 500e3}), 500e3, 1e-7);
    EXPECT_NEAR(GeodeticHeight(ell, {ell.a + 500e3, 0, 0}), 500e3, 1e-7);
    // Near the centre the iteration answers (the closed form's evolute is there).
    const Eigen::Vector3d inner(1e4, 2e4, 3e4);
    EXPECT_EQ(GeodeticHeight(ell, inner), CartesianToGeodetic(ell, inner).h);
  }
}

TEST(EarthGeodetic, SurfaceNormalIsTheGeodeticUpDirection) {
  for (const Ellipsoid& ell : BothEllipsoids()) {
    for (int ilat = -12; ilat <= 12; ++ilat) {
      for (int ilon = -6; ilon <= 6; ++ilon) {
        const double lat = ilat * 7.5 * kRadPerDeg, lon = ilon * 30.0 * kRadPerDeg + 0.05;
        const Eigen::Vector3d up(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon),
                                 std::sin(lat));
        const Eigen::Vector3d n = SurfaceNormal(ell, GeodeticToCartesian(ell, {lat, lon, 0}));
        // Position: 3 kEps relative; gradient (x/a^2, y/a^2, z/b^2): 2 more; normalisation: 3
        // more; 'up': 2. The direction then agrees to ~10 kEps; allowed 16 kEps.
        EXPECT_LE((n - up).norm(), 16 * kEps) << lat / kRadPerDeg << " " << lon / kRadPerDeg;
      }
    }
  }
}

TEST(EarthGeodetic, SurfacePointJetMatchesCartesianAndRadiiOfCurvature) {
  for (const Ellipsoid& ell : BothEllipsoids()) {
    const double e2 = ell.e2();
    for (double lat0 :
         {-80 * kRadPerDeg, -30 * kRadPerDeg, 0.0, 45 * kRadPerDeg, 89 * kRadPerDeg}) {
      const double lon0 = 2.0;
      const double sl = std::sin(lat0), cl = std::cos(lat0), so = std::sin(lon0),
                   co = std::cos(lon0);
      const Eigen::Vector3d p = GeodeticToCartesian(ell, {lat0, lon0, 0});
      // Along a meridian: dp/dlat = M (-sin lat cos lon, -sin lat sin lon, cos lat), M the
      // meridian radius a (1 - e2) / (1 - e2 sin^2 lat)^(3/2).
      const double M = ell.a * (1 - e2) / std::pow(1 - e2 * sl * sl, 1.5);
      const VJet<2> along_lat =
          SurfacePointFromGeodetic(ell, Jet<2>::Variable(lat0), Jet<2>::Constant(lon0));
      // Along a parallel: dp/dlon = (-y, x, 0), d2p/dlon2 = (-x, -y, 0).
      const VJet<2> along_lon =
          SurfacePointFromGeodetic(ell, Jet<2>::Constant(lat0), Jet<2>::Variable(lon0));
      // Both sides: ~8 roundings on quantities of size a: 16 kEps * a ~ 2e-8 m.
      const double tol = 16 * kEps * ell.a;
      EXPECT_LE((along_lat.value() - p).norm(), tol);
      EXPECT_LE((along_lon.value() - p).norm(), tol);
      EXPECT_LE((along_lat.Derivative(1) - M * Eigen::Vector3d(-sl * co, -sl * so, cl)).norm(),
                tol);
      EXPECT_LE((along_lon.Derivative(1) - Eigen::Vector3d(-p.y(), p.x(), 0)).norm(), tol);
      EXPECT_LE((along_lon.Derivative(2) - Eigen::Vector3d(-p.x(), -p.y(), 0)).norm(), tol);
      // The meridian tangent is perpendicular to the surface normal (the normal's 16 kEps).
      EXPECT_LE(std::abs(along_lat.Derivative(1).normalized().dot(SurfaceNormal(ell, p))),
                32 * kEps);
    }
  }
}

// ------------------------------------------------------------------------------------------------
// Ray intersection.

TEST(EarthRay, StraightDownOverTheEquatorHitsAtSemiMajorAxisExactly) {
  for (const Ellipsoid& ell : BothEllipsoids()) {
    // o = (7e6, 0, 0), u = (-1, 0, 0): A = 1, B = -7e6, C = 4.9e13 - a^2 and disc = a^2 are
    // integers below 2^53, sqrt(a^2) = a, and C / (7e6 + a) = 7e6 - a is an exact quotient: no
    // rounding.
    for (double scale : {1.0, 5.0, 1e-3}) {  // dir need not be unit; these scale exactly
      const RayHit hit = IntersectRay(ell, {7.0e6, 0, 0}, {-scale, 0, 0});
      EXPECT_EQ(hit.kind, RayHit::Kind::kHit);
      EXPECT_EQ(hit.KindName(), "hit");
      EXPECT_EQ(hit.distance, 7.0e6 - ell.a);
      EXPECT_EQ(hit.point, Eigen::Vector3d(ell.a, 0, 0));
    }
  }
}

TEST(EarthRay, StraightDownOverThePoleHitsAtSemiMinorAxis) {
  for (const Ellipsoid& ell : BothEllipsoids()) {
    for (double sign : {1.0, -1.0}) {
      const RayHit hit = IntersectRay(ell, {0, 0, sign * 7.0e6}, {0, 0, -sign});
      EXPECT_EQ(hit.kind, RayHit::Kind::kHit);
      // The z scaling k = a/b is rounded; C = (7e6 k)^2 - a^2 is then known to ~3 kEps of 4.9e13
      // and the root C / (2 * 7e6 k^2 ...) to 3 kEps * 7e6 / 2, plus the rounding of b itself:
      // all below 16 kEps * |o| ~ 2.5e-8 m.
      const double tol = 16 * kEps * 7.0e6;
      EXPECT_NEAR(hit.distance, 7.0e6 - ell.b(), tol);
      EXPECT_LE((hit.point - Eigen::Vector3d(0, 0, sign * ell.b())).norm(), tol);
    }
  }
}

/// Both roots s1 <= s2 of |o + s u| on the ellipsoid, computed in long double from the unscaled
/// quadratic (independent of the implementation's sphere scaling). u is normalised here.
std::pair<long double, long double> BothRoots(const Ellipsoid& ell, const Eigen::Vector3d& o,
                                              const Eigen::Vector3d& dir) {
  using LD = long double;
  const LD a2 = LD(ell.a) * ell.a, b2 = LD(ell.b()) * ell.b();
  const LD n = std::sqrt(LD(dir.x()) * dir.x() + LD(dir.y()) * dir.y() + LD(dir.z()) * dir.z());
  const LD ux = dir.x() / n, uy = dir.y() / n, uz = dir.z() / n;
  const LD A = (ux * ux + uy * uy) / a2 + uz * uz / b2;
  const LD B = (o.x() * ux + o.y() * uy) / a2 + o.z() * uz / b2;
  const LD C = (LD(o.x()) * o.x() + LD(o.y()) * o.y()) / a2 + LD(o.z()) * o.z() / b2 - 1;
  const LD d = std::sqrt(B * B - A * C);
  return {(-B - d) / A, (-B + d) / A};
}

TEST(EarthRay, NearestOfTheTwoRootsIsReturned) {
  for (const Ellipsoid& ell : BothEllipsoids()) {
    const Eigen::Vector3d o(5.0e6, 2.0e6, 4.5e6);
    for (const Eigen::Vector3d& target : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1e6, -2e6, 0),
                                          Eigen::Vector3d(-3e6, 1e6, 2e6)}) {
      const Eigen::Vector3d dir = target - o;
      const auto [s1, s2] = BothRoots(ell, o, dir);
      ASSERT_GT(s2 - s1, 1e6L);  // a chord of > 1000 km: two clearly distinct roots
      const RayHit hit = IntersectRay(ell, o, dir);
      ASSERT_EQ(hit.kind, RayHit::Kind::kHit);
      // A chord this long crosses the surface steeply (the root is well conditioned): quadratic's
      // terms of size |o|^2 with ~8 roundings, divided by a slope of order |o|: 16 kEps |o|.
      const double tol = 16 * kEps * o.norm();
      EXPECT_NEAR(hit.distance, double(s1), tol);
      EXPECT_GT(std::abs(hit.distance - double(s2)), 1e6);
      EXPECT_LE((hit.point - (o + double(s1) * dir.normalized())).norm(), tol);
    }
  }
}

TEST(EarthRay, RayPointingAwayMisses) {
  for (const Ellipsoid& ell : BothEllipsoids()) {
    for (const Eigen::Vector3d& dir :
         {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(0, 1, 0)}) {
      const RayHit hit = IntersectRay(ell, {7.0e6, 0, 0}, dir);
      EXPECT_EQ(hit.kind, RayHit::Kind::kMiss);
      EXPECT_EQ(hit.KindName(), "miss");
      EXPECT_EQ(hit.distance, 0.0);
      EXPECT_EQ(hit.point, Eigen::Vector3d::Zero());
    }
  }
}

TEST(EarthRay, RayPassingBesideTheEarthMisses) {
  for (const Ellipsoid& ell : BothEllipsoids()) {
    // From (7e6, 0, 0) at 71.6 deg off nadir the closest approach is 7e6 sin(71.6 deg) = 6.64e6 m
    // > a; towards the Earth (B < 0), so the miss comes from the negative discriminant.
    const RayHit hit = IntersectRay(ell, {7.0e6, 0, 0}, {-1, 3, 0});
    EXPECT_EQ(hit.kind, RayHit::Kind::kMiss);
    // Over the pole, passing 10 km above it (b + 10 km > b).
    const RayHit hit2 = IntersectRay(ell, {-8.0e6, 0, ell.b() + 1.0e4}, {1, 0, 0});
    EXPECT_EQ(hit2.kind, RayHit::Kind::kMiss);
  }
}

TEST(EarthRay, GrazingRayIsTangentWithFiniteDistance) {
  // From (0, 0, Z) above the pole, the ray with direction (a cos az, a sin az, -sqrt(Z^2 - b^2))
  // grazes the ellipsoid. (Scaling z by a/b maps it on a sphere of radius a; the tangent from
  // (0, 0, Z a/b) has tan(alpha) = a / sqrt(Z^2 - b^2) after unscaling.) It touches at
  // z = b^2 / Z, rho = a sqrt(1 - b^2 / Z^2), at distance sqrt((Z^2 - b^2)(a^2 + Z^2 - b^2)) / Z.
  for (const Ellipsoid& ell : BothEllipsoids()) {
    const double a = ell.a, b = ell.b();
    for (double Z : {7.0e6, 1.2e7, 4.2e7}) {
      for (double az : {0.0, 0.7, -2.5}) {
        const double q = std::sqrt(Z * Z - b * b);
        const Eigen::Vector3d o(0, 0, Z), dir(a * std::cos(az), a * std::sin(az), -q);
        const RayHit hit = IntersectRay(ell, o, dir);
        EXPECT_EQ(hit.kind, RayHit::Kind::kTangent) << Z << " " << az;
        EXPECT_EQ(hit.KindName(), "tangent");
        ASSERT_TRUE(std::isfinite(hit.distance));
        ASSERT_TRUE(hit.point.allFinite());
        // The tangent distance -B/A is the foot of the perpendicular from the (scaled) centre:
        // well conditioned (condition ~ |o| / s <= 2); the rounded inputs (dir, k = a/b) and ~8
        // operations give <= 16 kEps |o|.
        const double tol = 16 * kEps * Z;
        EXPECT_NEAR(hit.distance, std::sqrt(q * q * (a * a + q * q)) / Z, tol);
        const double rho = a * std::sqrt(1 - b * b / (Z * Z));
        EXPECT_LE(
            (hit.point - Eigen::Vector3d(rho * std::cos(az), rho * std::sin(az), b * b / Z)).norm(),
            tol);
        // Tilting the ray by 1e-9 rad changes disc / B^2 by O(1e-9), far beyond both the 1e-12
        // tangency band and the rounding of disc (~kEps B^2): inward hits, outward misses.
        const Eigen::Vector3d side = Eigen::Vector3d(-std::sin(az), std::cos(az), 0).cross(dir);
        const Eigen::Vector3d tilt = 1e-9 * dir.norm() * side.normalized();  // toward the Earth
        EXPECT_EQ(IntersectRay(ell, o, dir + tilt).kind, RayHit::Kind::kHit) << Z << " " << az;
        EXPECT_EQ(IntersectRay(ell, o, dir - tilt).kind, RayHit::Kind::kMiss) << Z << " " << az;
      }
    }
  }
}

TEST(EarthRay, OriginInsideIsReported) {
  for (const Ellipsoid& ell : BothEllipsoids()) {
    for (const Eigen::Vector3d& o :
         {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1e6, 2e6, 3e6),
          Eigen::Vector3d(ell.a - 1.0, 0, 0), Eigen::Vector3d(0, 0, ell.b() - 1.0)}) {
      const RayHit hit = IntersectRay(ell, o, {1, 0, 0});
      EXPECT_EQ(hit.kind, RayHit::Kind::kInside);
      EXPECT_EQ(hit.KindName(), "origin inside");
      EXPECT_EQ(hit.distance, 0.0);
    }
  }
}

TEST(EarthRay, DegenerateDirectionMissesWithoutNaN) {
  const Ellipsoid ell = Ellipsoid::Wgs84();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& dir :
       {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(nan, 0, -1), Eigen::Vector3d(0, -inf, 0)}) {
    const RayHit hit = IntersectRay(ell, {7.0e6, 0, 0}, dir);
    EXPECT_EQ(hit.kind, RayHit::Kind::kMiss);
    EXPECT_EQ(hit.distance, 0.0);
    EXPECT_TRUE(hit.point.allFinite());
  }
  // A non-finite origin is no ray either.
  const RayHit hit = IntersectRay(ell, {nan, 0, 0}, {-1, 0, 0});
  EXPECT_EQ(hit.kind, RayHit::Kind::kMiss);
  EXPECT_TRUE(hit.point.allFinite());
}

TEST(EarthRay, HitPointsLieOnTheEllipsoidAndOnTheRay) {
  for (const Ellipsoid& ell : BothEllipsoids()) {
    int hits = 0;
    for (double r : {6.9e6, 1.0e7, 4.2164e7}) {
      for (int i = 0; i < 12; ++i) {
        const Eigen::Vector3d o =
            GeodeticToCartesian(ell, {(-75 + 13.0 * i) * kRadPerDeg, 0.5 * i, r - ell.a});
        for (int j = 0; j < 12; ++j) {
          const Eigen::Vector3d target =
              GeodeticToCartesian(ell, {(-80 + 14.0 * j) * kRadPerDeg, 0.5 * i + 0.2 * (j - 6), 0});
          const Eigen::Vector3d dir = target - o;
          const RayHit hit = IntersectRay(ell, o, dir);
          if (hit.kind != RayHit::Kind::kHit) continue;
          ++hits;
          // The computed s is a root of the computed quadratic, whose terms (size (|o| + s)^2)
          // carry ~8 roundings: the exact quadratic's residual at s is <= 8 kEps (|o| + s)^2, i.e.
          // 8 kEps ((|o| + s)/b)^2 in the normalised equation; the final o + s u adds kEps |o|
          // (slope 2/b): allowed 16 kEps ((|o| + s)/b)^2.
          const double L = (o.norm() + hit.distance) / ell.b();
          EXPECT_LE(std::abs(EllipsoidResidual(ell, hit.point)), 16 * kEps * L * L);
          // The point is on the ray at the returned distance (o + s u, 2 roundings of |o| + s).
          EXPECT_LE((hit.point - o - hit.distance * dir.normalized()).norm(),
                    4 * kEps * (o.norm() + hit.distance));
          // If the target faces the origin, it is the nearest root itself. Near grazing the root
          // loses accuracy as 1/cos(incidence) (slope of the quadratic): tolerance 16 kEps
          // (|o| + s)^2 / (b cos i).
          const double cos_i = -dir.normalized().dot(SurfaceNormal(ell, target));
          if (cos_i > 0.05) {
            EXPECT_LE((hit.point - target).norm(), 16 * kEps * L * L * ell.b() / cos_i);
          }
        }
      }
    }
    EXPECT_GT(hits, 100);  // the sample really exercises the hit branch
  }
}

}  // namespace
}  // namespace acsroute
