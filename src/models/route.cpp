#include "acsroute/models/route.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "acsroute/math/angles.hpp"

namespace acsroute {
namespace {

double Simpson(const Route& r, double a, double fa, double b, double fb, double m, double fm,
               double whole, double tol, int depth) {
  const double lm = 0.5 * (a + m), rm = 0.5 * (m + b);
  const double flm = r.Tangent(lm).norm(), frm = r.Tangent(rm).norm();
  const double left = (m - a) / 6 * (fa + 4 * flm + fm);
  const double right = (b - m) / 6 * (fm + 4 * frm + fb);
  if (depth <= 0 || std::abs(left + right - whole) <= 15 * tol)
    return left + right + (left + right - whole) / 15;
  return Simpson(r, a, fa, m, fm, lm, flm, left, tol / 2, depth - 1) +
         Simpson(r, m, fm, b, fb, rm, frm, right, tol / 2, depth - 1);
}

}  // namespace

double Route::Length(double p0, double p1) const {
  if (p1 == p0) return 0.0;
  const double fa = Tangent(p0).norm(), fb = Tangent(p1).norm();
  const double m = 0.5 * (p0 + p1), fm = Tangent(m).norm();
  const double whole = (p1 - p0) / 6 * (fa + 4 * fm + fb);
  // 1 mm absolute on any route: far below anything a planner reads.
  return std::abs(Simpson(*this, p0, fa, p1, fb, m, fm, whole, 1e-3, 40));
}

PaperRoute::PaperRoute(const Ellipsoid& ell, double alpha, double k, double l, double p_begin,
                       double p_end)
    : ell_(ell), alpha_(alpha), k_(k), l_(l), p_begin_(p_begin), p_end_(p_end) {
  if (!(k > 0.0)) throw std::invalid_argument("paper route: k must be > 0");
  const double p_max = kPi / k;
  if (!(p_begin > 0.0 && p_begin < p_end && p_end < p_max))
    throw std::invalid_argument(
        fmt::format("paper route: need 0 < p_begin < p_end < pi/k = {:.6g}, got p_begin = {:.6g}, "
                    "p_end = {:.6g}",
                    p_max, p_begin, p_end));
}

double PaperRoute::FeatureScale() const { return 1.0 / std::max(k_, std::abs(l_)); }

RouteJet PaperRoute::Evaluate(double p) const {
  using J = Jet<3>;
  const J pj = J::Variable(p);
  const J phi = kPi / 2 - k_ * pj;                        // eq. (13)
  const J lambda = alpha_ * sin(l_ * pj) / sin(k_ * pj);  // eq. (13)
  J sphi, cphi, slam, clam;
  SinCos(phi, &sphi, &cphi);
  SinCos(lambda, &slam, &clam);
  const double a2 = ell_.a * ell_.a, b2 = ell_.b() * ell_.b();
  const J h = 1.0 / sqrt(cphi * cphi / a2 + sphi * sphi / b2);  // sec. 4, h(phi)
  const J x = h * clam * cphi, y = h * slam * cphi, z = h * sphi;
  RouteJet r;
  for (int i = 0; i <= 3; ++i) r.c[i] = Eigen::Vector3d(x.c[i], y.c[i], z.c[i]);
  return r;
}

std::string PaperRoute::Describe() const {
  return fmt::format("paper family (13): alpha={}, k={}, l={}, p in [{:.6g}, {:.6g}]", alpha_, k_,
                     l_, p_begin_, p_end_);
}

}  // namespace acsroute
