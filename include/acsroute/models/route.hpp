#pragma once
/// @file route.hpp
/// Routes on the rotating Earth: C3 curves p_EoT_E(p) in the Earth-fixed frame E with their
/// first three derivatives in the route parameter p, exactly (paper sec. 1.1: "three times
/// continuously differentiable parameterized curve"). Layer: models.
///
/// Kinds: the paper's family (13); waypoints joined by a quintic spline in geodetic latitude and
/// longitude (C4); GeoJSON LineStrings as a waypoint source; a geodesic segment on the ellipsoid.

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "acsroute/math/angles.hpp"
#include "acsroute/math/jet.hpp"
#include "acsroute/models/earth.hpp"

namespace acsroute {

/// Position and derivatives at one parameter value: c[k] = (d^k/dp^k p_EoT_E) / k!, k = 0..3.
using RouteJet = VJet<3>;

/// A route on the ellipsoid. Implementations are immutable after construction and thread-safe.
class Route {
 public:
  virtual ~Route() = default;
  /// p_EoT_E(p) [m] and its first three p-derivatives (as Taylor coefficients), p in
  /// [p_begin(), p_end()]. Outside that interval the result is unspecified (callers check).
  virtual RouteJet Evaluate(double p) const = 0;
  /// Parameter where imaging starts.
  virtual double p_begin() const = 0;
  /// Parameter where the route ends.
  virtual double p_end() const = 0;
  /// One-line description ("paper family (13): alpha=0.05, k=100, l=1000").
  virtual std::string Describe() const = 0;
  /// The shortest parameter interval over which the route's shape (direction, curvature) can
  /// change by order one, from the route's definition: what a sampling along the route must
  /// resolve (the feasibility screen puts ten evaluations into it). Default: the whole
  /// parameter interval, for routes that know no finer scale.
  virtual double FeatureScale() const { return p_end() - p_begin(); }

  /// Tangent dp_EoT_E/dp [m per unit p] at p.
  Eigen::Vector3d Tangent(double p) const { return Evaluate(p).c[1]; }
  /// Curve length between two parameters [m], by adaptive Simpson on |dp_EoT_E/dp|.
  double Length(double p0, double p1) const;
};

/// The paper's family (13): geocentric latitude phi = pi/2 - k p, longitude
/// lambda = alpha sin(l p) / sin(k p), on the ellipsoid with the paper's radius
/// h(phi) = 1 / sqrt(cos^2 phi / a^2 + sin^2 phi / b^2) (sec. 4). Valid for 0 < p < pi / k.
class PaperRoute final : public Route {
 public:
  /// p_begin/p_end: the imaged parameter interval, inside (0, pi/k). Throws std::invalid_argument
  /// otherwise or if k <= 0.
  PaperRoute(const Ellipsoid& ell, double alpha, double k, double l, double p_begin, double p_end);
  /// Route parameter at which the geocentric latitude equals phi [rad]: p = (pi/2 - phi) / k.
  static double ParameterAtLatitude(double k, double phi) { return (kPi / 2 - phi) / k; }

  RouteJet Evaluate(double p) const override;
  double p_begin() const override { return p_begin_; }
  double p_end() const override { return p_end_; }
  std::string Describe() const override;
  /// 1 / max(k, |l|): one radian of the phase of sin(k p) or sin(l p) in eq. (13).
  double FeatureScale() const override;

 private:
  Ellipsoid ell_;
  double alpha_, k_, l_, p_begin_, p_end_;
};

/// A waypoint: geodetic latitude and longitude [rad].
struct LatLon {
  double lat = 0.0;  ///< [rad]
  double lon = 0.0;  ///< [rad]
};

/// Smallest number of waypoints a spline route accepts.
inline constexpr int kMinSplineWaypoints = 3;

}  // namespace acsroute

namespace acsroute {

/// Waypoints joined by an interpolating quintic spline in geodetic latitude and longitude
/// (C4, hence C3 on the ellipsoid), the parameter p being the cumulative chord length between
/// waypoints [m] (|dp_EoT_E/dp| = arc/chord ~ 1 on smooth, evenly spaced waypoints; zig-zags make
/// it vary, which the p-equation absorbs). Longitudes are unwrapped so that a route
/// may cross the antimeridian. End conditions: natural-type (third and fourth derivatives zero at
/// both ends). Throws std::invalid_argument for fewer than kMinSplineWaypoints points, repeated
/// consecutive points, or points within 1e-6 rad of a pole (longitude undefined there).
class SplineRoute final : public Route {
 public:
  SplineRoute(const Ellipsoid& ell, std::vector<LatLon> waypoints);
  RouteJet Evaluate(double p) const override;
  double p_begin() const override { return 0.0; }
  double p_end() const override;
  std::string Describe() const override;
  /// The shortest interval between consecutive knots: each interval is its own quintic.
  double FeatureScale() const override;
  const std::vector<LatLon>& waypoints() const { return waypoints_; }

 private:
  Ellipsoid ell_;
  std::vector<LatLon> waypoints_;
  std::vector<double> knots_;  // p at each waypoint
  // Per-interval quintic coefficients of lat(p) and lon(p) in the local variable p - knots_[i].
  std::vector<std::array<double, 6>> lat_coef_, lon_coef_;

  // The polynomial of interval i (between knots i and i+1) evaluated at p, which may lie
  // outside that interval; Evaluate picks the interval containing p.
  RouteJet EvaluateInterval(std::size_t i, double p) const;
  // Tests compare the two interval polynomials meeting at a knot (continuity of the spline).
  friend struct SplineRouteTestAccess;
};

/// The geodesic (shortest path on the ellipsoid) between two points, parameterised by arc
/// length p in metres, p in [0, length]. Computed by solving the geodesic boundary-value problem
/// (shooting on the initial azimuth) with the geodesic equation of the implicit surface; the
/// position and its first three derivatives follow from the equation itself (Taylor series of
/// order 12 about nodes <= 40 km apart, 6.25e-3 a on bodies larger than the Earth, so at most
/// 514 nodes on any body; position accurate to ~1e-7 m, relative to the Earth). Throws
/// std::invalid_argument for non-finite endpoints or |lat| > pi/2, coincident endpoints (chord
/// < 1 mm, "geodesic route: endpoints coincide"), and nearly antipodal ones, where the shortest
/// geodesic is not unique or ill-conditioned: `to` closer than 2 pi f + 0.01 rad to the antipode
/// of `from` on the auxiliary sphere (x/a, y/a, z/b); 1.78 deg on WGS-84. Throws
/// std::runtime_error if the shooting fails to converge (not observed outside that region).
class GeodesicRoute final : public Route {
 public:
  GeodesicRoute(const Ellipsoid& ell, LatLon from, LatLon to);
  RouteJet Evaluate(double p) const override;
  double p_begin() const override { return 0.0; }
  double p_end() const override { return length_; }
  std::string Describe() const override;
  /// The polar radius b [m]: a geodesic turns only with the ellipsoid's own curvature.
  double FeatureScale() const override { return ell_.b(); }

 private:
  Ellipsoid ell_;
  LatLon from_, to_;
  double length_ = 0.0;
  double node_step_ = 0.0;
  // Taylor coefficients of p_EoT_E in arc length about each node, high order, for evaluation
  // anywhere by a short polynomial.
  std::vector<std::vector<Eigen::Vector3d>> nodes_;
};

}  // namespace acsroute
