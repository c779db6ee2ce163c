/// @file route_spline.cpp
/// SplineRoute: waypoints joined by the natural interpolating quintic spline in geodetic latitude
/// and longitude, parameterised by cumulative chord length.
///
/// Method. On each interval [p_i, p_i + h_i] the spline is the quintic Hermite interpolant of the
/// value y, slope d = y' and second derivative s = y'' at both ends, so value, first and second
/// derivatives are continuous by construction. The unknown knot slopes and second derivatives
/// (2 per knot, 2n in all) follow from continuity of the third and fourth derivatives at the
/// n - 2 interior knots and from the natural end conditions y''' = y'''' = 0 at both ends
/// (4 equations): a block-tridiagonal system, solved by sparse LU. This natural quintic spline
/// is the interpolant minimising the integral of (y''')^2; it exists and is unique for n >= 3
/// distinct knots (for n = 3 it is the interpolating quadratic). Latitude and longitude share the
/// knots, hence the matrix: one factorisation, two right-hand sides.

#include <fmt/format.h>

#include <Eigen/Sparse>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "acsroute/math/angles.hpp"
#include "acsroute/models/route.hpp"

namespace acsroute {
namespace {

/// A linear functional of the quintic Hermite data (y0, d0, s0, y1, d1, s1) of one interval:
/// coefficient of y1 - y0 (the y0 coefficient is always its negative), and of d0, s0, d1, s1.
struct HermiteFunctional {
  double dy, d0, s0, d1, s1;
};

// Third and fourth derivatives of the quintic Hermite interpolant on [0, h] at t = 0 and t = h.
// From y = y0 + d0 t + s0 t^2/2 + c3 t^3 + c4 t^4 + c5 t^5 with (see QuinticCoefficients)
// c3 h^3 = 10 D0 - 4 D1 h + D2 h^2 / 2, c4 h^4 = -15 D0 + 7 D1 h - D2 h^2, and the values at h by
// the reflection t -> h - t (odd derivatives change sign).
HermiteFunctional Third0(double h) {
  return {60 / (h * h * h), -36 / (h * h), -9 / h, -24 / (h * h), 3 / h};
}
HermiteFunctional Fourth0(double h) {
  const double h2 = h * h;
  return {-360 / (h2 * h2), 192 / (h2 * h), 36 / h2, 168 / (h2 * h), -24 / h2};
}
HermiteFunctional ThirdH(double h) {
  return {60 / (h * h * h), -24 / (h * h), -3 / h, -36 / (h * h), 9 / h};
}
HermiteFunctional FourthH(double h) {
  const double h2 = h * h;
  return {360 / (h2 * h2), -168 / (h2 * h), -24 / h2, -192 / (h2 * h), 36 / h2};
}

/// Power-basis coefficients (in t = p - p_i) of the quintic with value, slope and second
/// derivative (y0, d0, s0) at t = 0 and (y1, d1, s1) at t = h.
std::array<double, 6> QuinticCoefficients(double h, double y0, double d0, double s0, double y1,
                                          double d1, double s1) {
  const double D0 = (y1 - y0) - d0 * h - 0.5 * s0 * h * h;
  const double D1 = (d1 - d0) - s0 * h;
  const double D2 = s1 - s0;
  const double h2 = h * h, h3 = h2 * h;
  return {y0,
          d0,
          0.5 * s0,
          (10 * D0 - 4 * D1 * h + 0.5 * D2 * h2) / h3,
          (-15 * D0 + 7 * D1 * h - D2 * h2) / (h3 * h),
          (6 * D0 - 3 * D1 * h + 0.5 * D2 * h2) / (h3 * h2)};
}

/// The quintic with power coefficients c in t, at the jet t (Horner on series).
Jet<3> PolyJet(const std::array<double, 6>& c, const Jet<3>& t) {
  Jet<3> r = Jet<3>::Constant(c[5]);
  for (int k = 4; k >= 0; --k) r = r * t + c[k];
  return r;
}

/// Wraps an angle difference into (-pi, pi].
double WrapPi(double x) {
  double r = std::remainder(x, 2 * kPi);  // in [-pi, pi]
  if (r <= -kPi) r += 2 * kPi;
  return r;
}
constexpr double kPoleMargin = 1e-6;  // [rad] longitude undefined closer to a pole
constexpr double kMinChord = 1e-3;    // [m] consecutive waypoints closer than this coincide

}  // namespace

SplineRoute::SplineRoute(const Ellipsoid& ell, std::vector<LatLon> waypoints)
    : ell_(ell), waypoints_(std::move(waypoints)) {
  const std::size_t n = waypoints_.size();
  if (n < static_cast<std::size_t>(kMinSplineWaypoints))
    throw std::invalid_argument(
        fmt::format("spline route: need at least {} waypoints, got {}", kMinSplineWaypoints, n));
  for (std::size_t i = 0; i < n; ++i) {
    const LatLon& w = waypoints_[i];
    if (!std::isfinite(w.lat) || !std::isfinite(w.lon))
      throw std::invalid_argument(fmt::format(
          "spline route: waypoint {} is not finite (lat = {}, lon = {})", i, w.lat, w.lon));
    if (std::abs(w.lat) > kPi / 2)
      throw std::invalid_argument(
          fmt::format("spline route: waypoint {}: latitude {:.9g} deg outside [-90, 90]", i,
                      w.lat * kDegPerRad));
    if (std::abs(w.lat) > kPi / 2 - kPoleMargin)
      throw std::invalid_argument(
          fmt::format("spline route: waypoint {}: latitude {:.9g} deg is within 1e-6 rad of a pole "
                      "(longitude undefined there)",
                      i, w.lat * kDegPerRad));
  }

  // Knots: cumulative chord length of the points on the ellipsoid.
  knots_.resize(n);
  knots_[0] = 0.0;
  Eigen::Vector3d prev = GeodeticToCartesian(ell_, {waypoints_[0].lat, waypoints_[0].lon, 0.0});
  for (std::size_t i = 1; i < n; ++i) {
    const Eigen::Vector3d cur =
        GeodeticToCartesian(ell_, {waypoints_[i].lat, waypoints_[i].lon, 0.0});
    const double chord = (cur - prev).norm();
    if (!(chord >= kMinChord))
      throw std::invalid_argument(
          fmt::format("spline route: waypoints {} and {} coincide (chord < 1 mm)", i - 1, i));
    knots_[i] = knots_[i - 1] + chord;
    prev = cur;
  }

  // Interpolated data: latitude, and longitude unwrapped so that consecutive differences lie in
  // (-pi, pi] (a route may cross the antimeridian).
  Eigen::MatrixX2d y(n, 2);
  y(0, 0) = waypoints_[0].lat;
  y(0, 1) = waypoints_[0].lon;
  for (std::size_t i = 1; i < n; ++i) {
    y(i, 0) = waypoints_[i].lat;
    y(i, 1) = y(i - 1, 1) + WrapPi(waypoints_[i].lon - waypoints_[i - 1].lon);
  }

  // Unknowns, per knot j: d_j H_j and s_j H_j^2 (columns 2j, 2j+1), with H_j the mean length of
  // the adjacent intervals, and the equations of knot i scaled by H_i^3 resp. H_i^4: every entry
  // is then O(1) whatever the length unit and the spacing, which keeps the LU well conditioned.
  std::vector<double> h(n - 1), H(n);
  for (std::size_t i = 0; i + 1 < n; ++i) h[i] = knots_[i + 1] - knots_[i];
  H[0] = h[0];
  H[n - 1] = h[n - 2];
  for (std::size_t i = 1; i + 1 < n; ++i) H[i] = 0.5 * (h[i - 1] + h[i]);

  const Eigen::Index dim = static_cast<Eigen::Index>(2 * n);
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(16 * n);
  Eigen::MatrixX2d rhs = Eigen::MatrixX2d::Zero(dim, 2);
  // Adds sign * F(interval k) to row `row` scaled by `scale`.
  auto add = [&](Eigen::Index row, double scale, double sign, std::size_t k,
                 const HermiteFunctional& F) {
    const Eigen::Index c0 = static_cast<Eigen::Index>(2 * k), c1 = c0 + 2;
    triplets.emplace_back(row, c0, sign * scale * F.d0 / H[k]);
    triplets.emplace_back(row, c0 + 1, sign * scale * F.s0 / (H[k] * H[k]));
    triplets.emplace_back(row, c1, sign * scale * F.d1 / H[k + 1]);
    triplets.emplace_back(row, c1 + 1, sign * scale * F.s1 / (H[k + 1] * H[k + 1]));
    const Eigen::RowVector2d dy = y.row(k + 1) - y.row(k);
    rhs.row(row) -= sign * scale * F.dy * dy;
  };
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Index r3 = static_cast<Eigen::Index>(2 * i), r4 = r3 + 1;
    const double s3 = H[i] * H[i] * H[i], s4 = s3 * H[i];
    // Continuity: (left interval at its end) - (right interval at its start) = 0; at the ends
    // only one interval exists and the condition is the natural one, y''' = y'''' = 0.
    if (i > 0) {
      add(r3, s3, 1.0, i - 1, ThirdH(h[i - 1]));
      add(r4, s4, 1.0, i - 1, FourthH(h[i - 1]));
    }
    if (i + 1 < n) {
      add(r3, s3, -1.0, i, Third0(h[i]));
      add(r4, s4, -1.0, i, Fourth0(h[i]));
    }
  }
  Eigen::SparseMatrix<double> A(dim, dim);
  A.setFromTriplets(triplets.begin(), triplets.end());  // sums duplicates (shared knot columns)
  A.makeCompressed();
  Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu;
  lu.compute(A);
  if (lu.info() != Eigen::Success)
    throw std::invalid_argument("spline route: singular spline system (knots too irregular?)");
  const Eigen::MatrixX2d u = lu.solve(rhs);
  if (lu.info() != Eigen::Success || !u.allFinite())
    throw std::invalid_argument("spline route: spline system could not be solved");

  lat_coef_.resize(n - 1);
  lon_coef_.resize(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const Eigen::Index a = static_cast<Eigen::Index>(2 * i), b = a + 2;
    std::array<double, 6>* out[2] = {&lat_coef_[i], &lon_coef_[i]};
    for (int c = 0; c < 2; ++c) {
      *out[c] =
          QuinticCoefficients(h[i], y(i, c), u(a, c) / H[i], u(a + 1, c) / (H[i] * H[i]),
                              y(i + 1, c), u(b, c) / H[i + 1], u(b + 1, c) / (H[i + 1] * H[i + 1]));
    }
  }
}

RouteJet SplineRoute::EvaluateInterval(std::size_t i, double p) const {
  const Jet<3> t = Jet<3>::Variable(p - knots_[i]);
  return SurfacePointFromGeodetic(ell_, PolyJet(lat_coef_[i], t), PolyJet(lon_coef_[i], t));
}

RouteJet SplineRoute::Evaluate(double p) const {
  p = std::clamp(p, 0.0, knots_.back());
  // Interval i with knots_[i] <= p < knots_[i+1] (the last one up to and including p_end). At an
  // interior knot this takes the interval to the right, where t = 0 reproduces the waypoint
  // exactly; the spline is C4 there, so the choice does not matter otherwise.
  const auto it = std::upper_bound(knots_.begin(), knots_.end(), p);
  const std::ptrdiff_t i = std::clamp<std::ptrdiff_t>(
      it - knots_.begin() - 1, 0, static_cast<std::ptrdiff_t>(knots_.size()) - 2);
  return EvaluateInterval(static_cast<std::size_t>(i), p);
}

double SplineRoute::p_end() const { return knots_.back(); }

double SplineRoute::FeatureScale() const {
  double h = knots_.back();
  for (std::size_t i = 0; i + 1 < knots_.size(); ++i) h = std::min(h, knots_[i + 1] - knots_[i]);
  return h;
}

std::string SplineRoute::Describe() const {
  const LatLon &a = waypoints_.front(), &b = waypoints_.back();
  return fmt::format(
      "quintic spline through {} waypoints from ({:.6f}, {:.6f}) deg to ({:.6f}, {:.6f}) deg, "
      "p in [0, {:.6g}] m (chord length)",
      waypoints_.size(), a.lat * kDegPerRad, a.lon * kDegPerRad, b.lat * kDegPerRad,
      b.lon * kDegPerRad, p_end());
}

}  // namespace acsroute
