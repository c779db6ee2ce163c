#pragma once
/// @file integrators.hpp
/// Explicit one-step integrators for x' = f(t, x) over an Eigen column vector type Vec (a
/// fixed-size vector such as Eigen::Matrix<double, 6, 1>, or a fixed-capacity one such as
/// PlantVector; neither allocates). Header-only. Layer: math.
///
/// f is any callable f(double t, const Vec& x) returning a Vec (or an Eigen expression that
/// converts to one). Stage arguments are materialised as Vec before f is called, so a generic
/// lambda taking `const auto&` sees a Vec, never an expression template.
///
/// Methods:
///   Rk4Step                 classical Runge-Kutta of order 4, one step of size h.
///   IntegrateDormandPrince  embedded Runge-Kutta 5(4) of Dormand and Prince (DOPRI5) with
///                           local extrapolation (the 5th-order solution is propagated), FSAL,
///                           and step-size control; Hairer, Norsett, Wanner, Solving Ordinary
///                           Differential Equations I, 2nd ed., sec. II.4 (error norm and
///                           step-size rule) and sec. II.5 (the coefficients).

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>

namespace acsroute {

/// One classical RK4 step from (t, x) with step h: returns x(t + h) with local error O(h^5),
/// global error O(h^4). Four evaluations of f.
template <class Vec, class F>
Vec Rk4Step(F&& f, double t, const Vec& x, double h) {
  const double h2 = 0.5 * h;
  const Vec k1 = f(t, x);
  const Vec x2 = x + h2 * k1;
  const Vec k2 = f(t + h2, x2);
  const Vec x3 = x + h2 * k2;
  const Vec k3 = f(t + h2, x3);
  const Vec x4 = x + h * k3;
  const Vec k4 = f(t + h, x4);
  return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

/// Step-size control of IntegrateDormandPrince. Times in s (or the problem's time unit).
struct DormandPrinceOptions {
  double rel_tol = 1e-10;      ///< [-] relative tolerance per component
  double abs_tol = 1e-12;      ///< [state units] absolute tolerance per component
  double h_initial = 0.1;      ///< first trial step (clipped to h_max and to the interval)
  double h_min = 1e-9;         ///< the integration fails when the controller wants a smaller step
  double h_max = 10;           ///< largest step
  int max_steps = 10'000'000;  ///< most step attempts (accepted + rejected)
};

/// What one IntegrateDormandPrince run did.
template <class Vec>
struct DormandPrinceResult {
  Vec x;                    ///< state at t
  double t = 0.0;           ///< final time (= t1)
  long accepted_steps = 0;  ///< steps whose error estimate was within the tolerance
  long rejected_steps = 0;  ///< steps retried with a smaller h
  long evaluations = 0;     ///< calls of f (6 per attempt + 1, thanks to FSAL)
  double h_next = 0.0;      ///< step the controller proposed last (to continue from t)
};

/// Observer that does nothing (the default of IntegrateDormandPrince).
struct NoStepObserver {
  template <class Vec>
  void operator()(double, const Vec&) const {}
};

namespace integrators_detail {

// Error messages are built with snprintf to keep this header free of a formatting library.
template <class E, class... Args>
[[noreturn]] void Fail(const char* fmt_text, Args... args) {
  char buf[200];
  std::snprintf(buf, sizeof buf, fmt_text, args...);
  throw E(buf);
}

// Dormand-Prince 5(4) coefficients (HNW I, sec. II.5). c_i are the stage times, a_ij the
// stage weights, b_i the 5th-order weights (= row 7 of a: FSAL) and e_i = b_i - bhat_i the
// difference to the embedded 4th-order weights bhat_i.
inline constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
inline constexpr double a21 = 1.0 / 5;
inline constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
inline constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
inline constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561,
                        a54 = -212.0 / 729;
inline constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247,
                        a64 = 49.0 / 176, a65 = -5103.0 / 18656;
inline constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784,
                        b6 = 11.0 / 84;
// bhat = (5179/57600, 0, 7571/16695, 393/640, -92097/339200, 187/2100, 1/40).
inline constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920,
                        e5 = -17253.0 / 339200, e6 = 22.0 / 525, e7 = -1.0 / 40;

}  // namespace integrators_detail

/// Integrates x' = f(t, x) from (t0, x0) to t1 >= t0 by Dormand-Prince 5(4).
///
/// Each attempted step of size h gives the 5th-order x_new and the error estimate
/// err = sqrt(mean_i ((x_new - xhat_new)_i / (abs_tol + rel_tol max(|x_i|, |x_new_i|)))^2),
/// xhat the embedded 4th-order solution. err <= 1 accepts the step. The next step is
/// h * min(5, max(0.2, 0.9 err^(-1/5))), at most h_max, and not larger than h right after a
/// rejection (HNW I, sec. II.4). The last step is shortened to land on t1 exactly.
/// `observer(t, x)` is called after every accepted step (not at t0).
///
/// Throws std::invalid_argument for inconsistent options or t1 < t0, and std::runtime_error
/// naming t when the controller wants a step below h_min (after a rejected or an accepted step:
/// a singularity, or stiffness), when the step no longer changes t in floating point (h_min
/// below the rounding of t), or when more than max_steps attempts are needed.
template <class Vec, class F, class Obs = NoStepObserver>
DormandPrinceResult<Vec> IntegrateDormandPrince(F&& f, double t0, const Vec& x0, double t1,
                                                const DormandPrinceOptions& opt = {},
                                                Obs&& observer = Obs{}) {
  namespace d = integrators_detail;
  if (!(opt.rel_tol >= 0.0 && opt.abs_tol >= 0.0 && opt.rel_tol + opt.abs_tol > 0.0))
    d::Fail<std::invalid_argument>(
        "IntegrateDormandPrince: rel_tol = %g, abs_tol = %g: must be >= 0, not both 0", opt.rel_tol,
        opt.abs_tol);
  if (!(opt.h_min > 0.0 && opt.h_max >= opt.h_min))
    d::Fail<std::invalid_argument>(
        "IntegrateDormandPrince: h_min = %g, h_max = %g: need 0 < h_min <= h_max", opt.h_min,
        opt.h_max);
  if (!(opt.h_initial > 0.0))
    d::Fail<std::invalid_argument>("IntegrateDormandPrince: h_initial = %g: must be > 0",
                                   opt.h_initial);
  if (!(t1 >= t0))
    d::Fail<std::invalid_argument>("IntegrateDormandPrince: t1 = %g < t0 = %g", t1, t0);

  constexpr double kSafety = 0.9, kFacMin = 0.2, kFacMax = 5.0;
  DormandPrinceResult<Vec> res;
  res.x = x0;
  res.t = t0;
  double t = t0;
  Vec& x = res.x;
  double h = std::min(opt.h_initial, opt.h_max);
  res.h_next = h;
  if (t1 == t0) return res;

  Vec k1 = f(t, x);
  ++res.evaluations;
  bool rejected_last = false;
  const Eigen::Index n = x.size();
  while (t < t1) {
    if (res.accepted_steps + res.rejected_steps >= opt.max_steps)
      d::Fail<std::runtime_error>("IntegrateDormandPrince: max_steps = %d exceeded at t = %.12g",
                                  opt.max_steps, t);
    // Land on t1: also take the rest in one go when it exceeds h only by rounding, so that no
    // sliver step of ~1e-16 t follows.
    double hs = h;
    const bool last = t1 - t <= h * (1.0 + 1e-10);
    if (last) hs = t1 - t;

    // `using namespace` keeps the stage formulas readable as in the tableau.
    using namespace integrators_detail;
    const Vec y2 = x + hs * (a21 * k1);
    const Vec k2 = f(t + c2 * hs, y2);
    const Vec y3 = x + hs * (a31 * k1 + a32 * k2);
    const Vec k3 = f(t + c3 * hs, y3);
    const Vec y4 = x + hs * (a41 * k1 + a42 * k2 + a43 * k3);
    const Vec k4 = f(t + c4 * hs, y4);
    const Vec y5 = x + hs * (a51 * k1 + a52 * k2 + a53 * k3 + a54 * k4);
    const Vec k5 = f(t + c5 * hs, y5);
    const Vec y6 = x + hs * (a61 * k1 + a62 * k2 + a63 * k3 + a64 * k4 + a65 * k5);
    const Vec k6 = f(t + hs, y6);
    const Vec x_new = x + hs * (b1 * k1 + b3 * k3 + b4 * k4 + b5 * k5 + b6 * k6);
    const Vec k7 = f(t + hs, x_new);
    res.evaluations += 6;
    const Vec dx = hs * (e1 * k1 + e3 * k3 + e4 * k4 + e5 * k5 + e6 * k6 + e7 * k7);

    double sum = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double sc = opt.abs_tol + opt.rel_tol * std::max(std::abs(x[i]), std::abs(x_new[i]));
      const double r = dx[i] / sc;
      sum += r * r;
    }
    const double err = n > 0 ? std::sqrt(sum / double(n)) : 0.0;

    if (err <= 1.0) {  // accept (a NaN err fails the test and is rejected)
      t = last ? t1 : t + hs;
      x = x_new;
      k1 = k7;
      ++res.accepted_steps;
      observer(t, static_cast<const Vec&>(x));
      double fac = err > 0.0 ? kSafety * std::pow(err, -0.2) : kFacMax;
      fac = std::clamp(fac, kFacMin, rejected_last ? 1.0 : kFacMax);
      // A shortened last step says nothing about the step the solution allows: keep h.
      if (!last) h = std::min(opt.h_max, hs * fac);
      rejected_last = false;
    } else {
      ++res.rejected_steps;
      const double fac =
          std::isfinite(err) ? std::max(kFacMin, kSafety * std::pow(err, -0.2)) : kFacMin;
      h = hs * fac;
      rejected_last = true;
    }
    // Checked after accepted steps too: approaching a singularity, the controller shrinks h by
    // ~0.9 per accepted step and would otherwise creep below h_min (and below the rounding of
    // t, where the steps stop advancing) without a rejection.
    if (t < t1 && h < opt.h_min)
      d::Fail<std::runtime_error>(
          "IntegrateDormandPrince: step size %.3g below h_min = %g at t = %.12g", h, opt.h_min, t);
    if (t < t1 && !(t + h > t))
      d::Fail<std::runtime_error>(
          "IntegrateDormandPrince: step size %.3g lost in the rounding of t = %.17g", h, t);
    res.h_next = h;
  }
  res.t = t;
  return res;
}

}  // namespace acsroute
