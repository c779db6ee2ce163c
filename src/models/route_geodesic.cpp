/// @file route_geodesic.cpp
/// GeodesicRoute: the shortest path on the ellipsoid between two points, by arc length.
///
/// Method.
/// - Geodesic equation of the implicit surface F(x) = x^T G x - 1 = 0, G = diag(1/a^2, 1/a^2,
///   1/b^2), for a unit-speed curve: x'' = -lambda G x with lambda = (x'^T G x') / |G x|^2, i.e.
///   the acceleration is normal to the surface and just large enough to keep x'^T G x = 0
///   (the normalisation grad F = 2 G x cancels). Along solutions |x'| and F are constant.
/// - Taylor-mode integration: about a node, the coefficients x_k of x(s) follow recursively from
///   the equation (coefficient k of the right-hand side needs x_0..x_{k+1} only), order
///   kOrder = 12, nodes every <= kMaxNodeStep = 40 km (on larger bodies 6.25e-3 a). Truncation
///   error per node step h: ~ |x| (h / R)^13 with a convergence radius R of the order of the Earth
///   radius (the series is entire on a sphere), i.e. ~ 6.4e6 m * (0.0063)^13 ~ 1e-22 m: the
///   solution is exact to rounding. The state is accumulated in double-double (see Shoot), so
///   rounding does not accumulate over the steps either: end points to ~1e-8 m after 20000 km.
/// - Shooting: unknowns are the initial direction angle alpha in the tangent plane at `from`
///   (measured from the projection of the chord to `to`, so the great circle of a sphere is
///   alpha = 0) and the length L; Newton on the 3-vector miss distance at the end (least squares
///   with a finite-difference Jacobian), from the spherical guess alpha = 0, L = R * central
///   angle, to a miss < kShootTol = 1e-7 m.
/// - Evaluate(p) evaluates the stored series of the node nearest to p (|p - s_j| <= 20 km) and its
///   first three derivatives, so the returned derivatives are those of the returned function.
///
/// Uniqueness. On the oblate ellipsoid the shortest geodesic is unique except for end points on
/// the cut locus of `from`, a segment of the "antipodal" parallel centred on the antipode whose
/// half-length is about pi f (in angle on the auxiliary sphere of reduced latitude, x/a, y/a,
/// z/b, on which antipodes of the ellipsoid map to antipodes); near it and near the conjugate
/// points at its ends the shooting problem is ill-conditioned. Criterion: reject `to` if its
/// auxiliary-sphere angle from the antipode of `from` is below 2 pi f + 0.01 rad (1.8 deg,
/// ~ 200 km for WGS-84; 0.57 deg on a sphere, where only the exact antipode is ambiguous).

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "acsroute/math/angles.hpp"
#include "acsroute/models/route.hpp"

namespace acsroute {
namespace {

constexpr int kOrder = 12;             // Taylor order of the stored series
constexpr double kMaxNodeStep = 40e3;  // [m] node spacing bound on Earth-sized bodies
// [rad] the same bound as an angle at the centre, for larger bodies: the truncation error
// (h / R)^13 depends on h / R only, so the step grows with the body and the node count stays
// below 1.02 pi / 6.25e-3 + 1 = 514 for any size (40 km is 6.25e-3 rad of a 6400 km body).
constexpr double kMaxNodeAngle = 6.25e-3;
constexpr double kShootTol = 1e-7;     // [m] target miss distance of the shooting
constexpr double kShootAccept = 1e-6;  // [m] largest miss accepted if rounding stalls Newton
constexpr double kMinChord = 1e-3;     // [m] endpoints closer than this coincide

using Series = std::vector<Eigen::Vector3d>;

/// Taylor coefficients x_0..x_kOrder of the unit-speed geodesic through x0 with tangent v0,
/// g = diagonal of G. See the file comment for the equation.
void GeodesicSeries(const Eigen::Vector3d& g, const Eigen::Vector3d& x0, const Eigen::Vector3d& v0,
                    Series* x) {
  x->assign(kOrder + 1, Eigen::Vector3d::Zero());
  std::array<Eigen::Vector3d, kOrder + 1> gx;  // coefficients of G x
  std::array<double, kOrder + 1> B{}, lam{};   // |G x|^2 and lambda
  (*x)[0] = x0;
  (*x)[1] = v0;
  gx[0] = g.cwiseProduct(x0);
  gx[1] = g.cwiseProduct(v0);
  for (int k = 0; k + 2 <= kOrder; ++k) {
    // A = x'^T G x' (x' has coefficients (i+1) x_{i+1}), B = |G x|^2, lambda = A / B.
    double A = 0.0, Bk = 0.0;
    for (int i = 0; i <= k; ++i) {
      A += double((i + 1) * (k - i + 1)) * (*x)[i + 1].dot(gx[k - i + 1]);
      Bk += gx[i].dot(gx[k - i]);
    }
    B[k] = Bk;
    double l = A;
    for (int i = 1; i <= k; ++i) l -= B[i] * lam[k - i];
    lam[k] = l / B[0];
    Eigen::Vector3d acc = Eigen::Vector3d::Zero();
    for (int i = 0; i <= k; ++i) acc -= lam[i] * gx[k - i];
    (*x)[k + 2] = acc / double((k + 1) * (k + 2));
    gx[k + 2] = g.cwiseProduct((*x)[k + 2]);
  }
}

/// Increments of position and velocity of the series over t: x(t) - x_0 and x'(t) - x_1 (Horner,
/// without the constant terms, so that they can be added to a compensated state).
void SeriesIncrements(const Series& x, double t, Eigen::Vector3d* dpos, Eigen::Vector3d* dvel) {
  Eigen::Vector3d p = x[kOrder], v = kOrder * x[kOrder];
  for (int k = kOrder - 1; k >= 1; --k) {
    p = p * t + x[k];
    if (k >= 2) v = v * t + double(k) * x[k];
  }
  *dpos = p * t;
  *dvel = v * t;
}

/// A 3-vector as an unevaluated sum hi + lo (double-double), for accumulating many small
/// increments without the rounding of each sum (Knuth's two-sum, then renormalisation).
struct Compensated {
  Eigen::Vector3d hi = Eigen::Vector3d::Zero(), lo = Eigen::Vector3d::Zero();
  void Add(const Eigen::Vector3d& d) {
    for (int i = 0; i < 3; ++i) {
      const double s = hi[i] + d[i];
      const double bp = s - hi[i];
      const double err = (hi[i] - (s - bp)) + (d[i] - bp);
      const double l = lo[i] + err;
      hi[i] = s + l;
      lo[i] = l - (hi[i] - s);
    }
  }
};

/// Integrates the geodesic from x0 in direction cos(alpha) e1 + sin(alpha) e2 over length L in
/// n equal node steps; returns the end point, and the node series if nodes != nullptr.
/// Position and velocity are carried in double-double: with plain sums the rounding of x (1 ulp
/// ~ 1e-9 m) and of v (1e-16, i.e. ~1e-9 m after a quarter orbit) at each of up to 500 steps
/// accumulates to ~2e-7 m at the end, above the shooting tolerance. The series themselves are
/// computed from the rounded state (the low parts change them by a relative 1e-16).
Eigen::Vector3d Shoot(const Eigen::Vector3d& g, const Eigen::Vector3d& x0,
                      const Eigen::Vector3d& e1, const Eigen::Vector3d& e2, double alpha, double L,
                      int n, std::vector<Series>* nodes) {
  Compensated x, v;
  x.hi = x0;
  v.hi = std::cos(alpha) * e1 + std::sin(alpha) * e2;
  const double h = L / n;
  Series s;
  Eigen::Vector3d dx, dv;
  if (nodes) nodes->clear();
  for (int j = 0; j < n; ++j) {
    GeodesicSeries(g, x.hi, v.hi, &s);
    SeriesIncrements(s, h, &dx, &dv);
    x.Add(dx + v.lo * h);  // the series' linear term used v.hi only
    v.Add(dv);
    if (nodes) nodes->push_back(s);
  }
  if (nodes) {
    GeodesicSeries(g, x.hi, v.hi, &s);
    nodes->push_back(s);
  }
  return x.hi;
}

void CheckEndpoint(const char* name, const LatLon& q) {
  if (!std::isfinite(q.lat) || !std::isfinite(q.lon))
    throw std::invalid_argument(
        fmt::format("geodesic route: {} is not finite (lat = {}, lon = {})", name, q.lat, q.lon));
  if (std::abs(q.lat) > kPi / 2)
    throw std::invalid_argument(fmt::format(
        "geodesic route: {}: latitude {:.9g} deg outside [-90, 90]", name, q.lat * kDegPerRad));
}

}  // namespace

GeodesicRoute::GeodesicRoute(const Ellipsoid& ell, LatLon from, LatLon to)
    : ell_(ell), from_(from), to_(to) {
  CheckEndpoint("from", from);
  CheckEndpoint("to", to);
  const double a = ell.a, b = ell.b();
  const Eigen::Vector3d x0 = GeodeticToCartesian(ell, {from.lat, from.lon, 0.0});
  const Eigen::Vector3d x1 = GeodeticToCartesian(ell, {to.lat, to.lon, 0.0});
  if ((x1 - x0).norm() < kMinChord)
    throw std::invalid_argument("geodesic route: endpoints coincide");

  // Antipodal ambiguity, on the auxiliary sphere (see the file comment).
  const Eigen::Vector3d u0(x0.x() / a, x0.y() / a, x0.z() / b),
      u1(x1.x() / a, x1.y() / a, x1.z() / b);
  const double to_antipode = std::atan2(u0.cross(u1).norm(), -u0.dot(u1));
  const double min_to_antipode = 2 * kPi * ell.flattening + 0.01;
  if (to_antipode < min_to_antipode)
    throw std::invalid_argument(fmt::format(
        "geodesic route: endpoints nearly antipodal ({:.3f} deg from the antipode of 'from', "
        "need >= {:.3f} deg): the shortest geodesic is not unique or ill-conditioned",
        to_antipode * kDegPerRad, min_to_antipode * kDegPerRad));

  // Tangent basis at x0: e1 along the chord's projection (the great-circle direction on a
  // sphere), e2 completing it. Well defined at the poles too.
  const Eigen::Vector3d n0 = SurfaceNormal(ell, x0);
  const Eigen::Vector3d d = x1 - x0;
  // Projected twice: near antipodal points d is almost normal and one projection leaves a
  // normal residue ~ eps / angle(d, n0); a non-tangent start makes F and |x'| drift linearly.
  Eigen::Vector3d e1 = (d - d.dot(n0) * n0).normalized();
  e1 = (e1 - e1.dot(n0) * n0).normalized();
  const Eigen::Vector3d e2 = n0.cross(e1);
  const Eigen::Vector3d g(1 / (a * a), 1 / (a * a), 1 / (b * b));

  // Spherical start: central angle times the mean radius of the endpoints.
  double alpha = 0.0;
  double L = std::atan2(x0.cross(x1).norm(), x0.dot(x1)) * 0.5 * (x0.norm() + x1.norm());
  if (!std::isfinite(L))
    throw std::invalid_argument(
        fmt::format("geodesic route: length not finite on an ellipsoid with a = {} m", ell.a));
  // Fixed step count during the iteration (so the shooting map is one smooth function).
  const double node_step = std::max(kMaxNodeStep, kMaxNodeAngle * a);
  // The miss tolerances are Earth-sized too: on a larger body rounding of the coordinates alone
  // (1 ulp of a) exceeds 1e-7 m, so they grow with the body like the node step.
  const double scale = node_step / kMaxNodeStep;
  const double shoot_tol = kShootTol * scale, shoot_accept = kShootAccept * scale;
  const int n = std::max(1, static_cast<int>(std::ceil(1.02 * L / node_step)));

  double miss = 0.0, prev_miss = INFINITY;
  double best_alpha = alpha, best_L = L, best_miss = INFINITY;
  for (int it = 0; it < 30; ++it) {
    const Eigen::Vector3d end = Shoot(g, x0, e1, e2, alpha, L, n, nullptr);
    const Eigen::Vector3d r = end - x1;
    miss = r.norm();
    if (miss < best_miss) {
      best_miss = miss;
      best_alpha = alpha;
      best_L = L;
    }
    if (miss < shoot_tol) break;
    // Rounding floor reached (no halving of the miss any more): keep the best iterate.
    if (miss < shoot_accept && miss > 0.5 * prev_miss) break;
    prev_miss = miss;
    // Forward differences: second-order terms ~ L dalpha^2 and dL^2 / R, i.e. relative Jacobian
    // errors ~ 1e-6, which costs nothing in Newton's convergence from a guess within O(f).
    const double da = 1e-6, dL = 1e-6 * L;
    Eigen::Matrix<double, 3, 2> J;
    J.col(0) = (Shoot(g, x0, e1, e2, alpha + da, L, n, nullptr) - end) / da;
    J.col(1) = (Shoot(g, x0, e1, e2, alpha, L + dL, n, nullptr) - end) / dL;
    Eigen::Vector2d step = J.colPivHouseholderQr().solve(-r);
    // Safeguard against a wild first step: at most 0.2 rad in direction and 20 % in length.
    const double scale = std::min({1.0, 0.2 / std::max(std::abs(step(0)), 1e-300),
                                   0.2 * L / std::max(std::abs(step(1)), 1e-300)});
    alpha += scale * step(0);
    L += scale * step(1);
  }
  if (!(best_miss < shoot_accept))
    throw std::runtime_error(
        fmt::format("geodesic route: shooting did not converge (miss {:.3g} m)", best_miss));
  alpha = best_alpha;
  L = best_L;

  Shoot(g, x0, e1, e2, alpha, L, n, &nodes_);
  length_ = L;
  node_step_ = L / n;
}

RouteJet GeodesicRoute::Evaluate(double p) const {
  p = std::clamp(p, 0.0, length_);
  const long last = static_cast<long>(nodes_.size()) - 1;
  const long j = std::clamp(std::lround(p / node_step_), 0L, last);
  const double t = p - static_cast<double>(j) * node_step_;
  const Series& x = nodes_[static_cast<std::size_t>(j)];
  // Coefficient k of the series re-expanded about t: sum_m C(m, k) x_m t^(m-k), by Horner.
  RouteJet r;
  for (int k = 0; k <= 3; ++k) {
    double binom = 1.0;  // C(m, k) for m = kOrder, downdated as m decreases
    for (int i = 0; i < k; ++i) binom = binom * (kOrder - i) / (i + 1);
    Eigen::Vector3d acc = binom * x[kOrder];
    for (int m = kOrder - 1; m >= k; --m) {
      binom = binom * (m + 1 - k) / (m + 1);  // C(m, k) = C(m+1, k) (m+1-k) / (m+1)
      acc = acc * t + binom * x[m];
    }
    r.c[k] = acc;
  }
  return r;
}

std::string GeodesicRoute::Describe() const {
  return fmt::format("geodesic from ({:.6f}, {:.6f}) deg to ({:.6f}, {:.6f}) deg, length {:.3f} m",
                     from_.lat * kDegPerRad, from_.lon * kDegPerRad, to_.lat * kDegPerRad,
                     to_.lon * kDegPerRad, length_);
}

}  // namespace acsroute
