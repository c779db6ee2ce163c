// Analytic error bounds of one linearised axis (paper sec. 3.3); derivations in docs/bounds.md.
#include "acsroute/analysis/bounds.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace acsroute {
namespace {

void RequirePositive(const char* fn, const char* name, double v, const char* unit) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw std::invalid_argument(fmt::format("{}: {} = {}: must be > 0 [{}]", fn, name, v, unit));
}

void RequireAxis(const char* fn, double J, double k_a, double k_w) {
  RequirePositive(fn, "J", J, "kg m^2");
  RequirePositive(fn, "k_a", k_a, "N m");
  RequirePositive(fn, "k_w", k_w, "N m s");
}

void RequireTorque(const char* fn, double M_max) {
  if (!(M_max >= 0.0) || !std::isfinite(M_max))
    throw std::invalid_argument(fmt::format("{}: M_max = {}: must be >= 0 [N m]", fn, M_max));
}

DampingRegime Classify(double k_a, double J, double k_w) {
  const double c = 8.0 * k_a * J;
  const double d = std::fma(k_w, k_w, -c);  // discriminant k_w^2 - 8 k_a J [N^2 m^2 s^2]
  if (std::abs(d) <= kCriticalDampingRelTol * c) return DampingRegime::kCritical;
  return d > 0.0 ? DampingRegime::kOverdamped : DampingRegime::kUnderdamped;
}

// Per-regime parameters of h'' + 2 gamma h' + theta^2 h = delta / J (paper's notation,
// dimensional: gamma = k_w / (2 J) [1/s], theta = w_n [rad/s]); nu = psi (underdamped) or
// phi (overdamped) [1/s], 0 when critical; lambda_slow = theta^2 / (gamma + phi) [1/s] (the
// stable form of gamma - phi) when overdamped, gamma otherwise.
struct Modes {
  DampingRegime regime;
  double gamma, theta, nu, lambda_slow;
};

Modes MakeModes(double J, double k_a, double k_w) {
  Modes m{};
  m.regime = Classify(k_a, J, k_w);
  m.gamma = k_w / (2.0 * J);
  m.theta = std::sqrt(2.0 * k_a / J);
  const double d = std::fma(k_w, k_w, -8.0 * k_a * J);
  m.nu = m.regime == DampingRegime::kCritical ? 0.0 : std::sqrt(std::abs(d)) / (2.0 * J);
  m.lambda_slow =
      m.regime == DampingRegime::kOverdamped ? m.theta * m.theta / (m.gamma + m.nu) : m.gamma;
  return m;
}

// 1 / tanh(x) for x > 0.
double Coth(double x) { return 1.0 / std::tanh(x); }

}  // namespace

const char* ToString(DampingRegime regime) {
  switch (regime) {
    case DampingRegime::kUnderdamped:
      return "underdamped";
    case DampingRegime::kCritical:
      return "critical";
    case DampingRegime::kOverdamped:
      return "overdamped";
  }
  return "?";
}

DampingRegime ClassifyDamping(double J, double k_a, double k_w) {
  RequireAxis("ClassifyDamping", J, k_a, k_w);
  return Classify(k_a, J, k_w);
}

PaperBounds PaperAxisBounds(double J, double k_a, double k_w, double M_max) {
  RequireAxis("PaperAxisBounds", J, k_a, k_w);
  RequireTorque("PaperAxisBounds", M_max);
  const double c = 8.0 * k_a * J;
  PaperBounds b;
  switch (Classify(k_a, J, k_w)) {
    case DampingRegime::kOverdamped: {  // paper sec. 3.3 case 1, dimension form
      const double s = std::sqrt(k_w * k_w - c);
      b.attitude = M_max / (2.0 * k_a);
      b.rate = 2.0 * M_max / std::sqrt(2.0 * J * k_a) *
               std::pow((k_w + s) / (k_w - s), -k_w / (2.0 * s));
      break;
    }
    case DampingRegime::kUnderdamped: {  // case 2
      const double q = std::sqrt(c - k_w * k_w);
      const double coth = Coth(std::numbers::pi * k_w / (2.0 * q));
      b.attitude = M_max * coth / (2.0 * k_a);
      b.rate = M_max / std::sqrt(2.0 * J * k_a) *
               std::exp(-k_w / q * std::acos(k_w / std::sqrt(c))) * (1.0 + coth);
      break;
    }
    case DampingRegime::kCritical:  // case 3
      b.attitude = M_max / (2.0 * k_a);
      b.rate = 4.0 * M_max / (std::numbers::e * k_w);
      break;
  }
  return b;
}

AxisBounds ComputeAxisBounds(double J, double k_a, double k_w, double M_max) {
  RequireAxis("ComputeAxisBounds", J, k_a, k_w);
  RequireTorque("ComputeAxisBounds", M_max);
  AxisBounds b;
  const double c = 8.0 * k_a * J;
  b.regime = Classify(k_a, J, k_w);
  b.w_n = std::sqrt(2.0 * k_a / J);
  b.zeta = k_w / std::sqrt(c);
  const PaperBounds p = PaperAxisBounds(J, k_a, k_w, M_max);
  b.attitude_paper = p.attitude;
  b.rate_paper = p.rate;

  // ||h_a||_1 = f(zeta) / (2 k_a), ||h_a'||_1 = g(zeta) / sqrt(2 J k_a) (docs eq. (T1)-(T3)).
  // x = |k_w^2 - 8 k_a J| / k_w^2 enters only through atan(u)/u, atanh(r)/r (u, r = sqrt(x)),
  // which are well conditioned as x -> 0, unlike the paper's pow((k_w+s)/(k_w-s), -k_w/(2s)).
  const double d = std::fma(k_w, k_w, -c);
  const double static_attitude = M_max / (2.0 * k_a);
  const double rate_scale = M_max / std::sqrt(2.0 * J * k_a);
  switch (b.regime) {
    case DampingRegime::kOverdamped: {
      const double r = std::sqrt(d) / k_w;  // sqrt(1 - 1/zeta^2) = phi / gamma
      b.attitude_tight = static_attitude;
      b.rate_tight = rate_scale * 2.0 * std::exp(-std::atanh(r) / r);
      break;
    }
    case DampingRegime::kUnderdamped: {
      const double u = std::sqrt(-d) / k_w;  // sqrt(1 - zeta^2) / zeta = psi / gamma
      const double coth = Coth(std::numbers::pi / (2.0 * u));
      b.attitude_tight = static_attitude * coth;
      b.rate_tight = rate_scale * std::exp(-std::atan(u) / u) * (1.0 + coth);
      break;
    }
    case DampingRegime::kCritical:
      b.attitude_tight = static_attitude;
      b.rate_tight = rate_scale * 2.0 / std::numbers::e;
      break;
  }
  return b;
}

namespace {

double EvalImpulse(const Modes& m, double J, BoundOutput output, double t) {
  // g solves g'' + 2 gamma g' + theta^2 g = delta(t); h_a = g / J, h_a' = g' / J.
  double g = 0.0, dg = 0.0;
  switch (m.regime) {
    case DampingRegime::kUnderdamped: {  // (B2)
      const double e = std::exp(-m.gamma * t), s = std::sin(m.nu * t), co = std::cos(m.nu * t);
      g = e * s / m.nu;
      dg = e * (co - m.gamma / m.nu * s);
      break;
    }
    case DampingRegime::kOverdamped: {  // (B1), as e^{-lambda_s t} (1 - e^{-2 phi t}) / (2 phi):
      // no overflow of cosh(phi t) in the long tail, no cancellation as phi -> 0.
      const double es = std::exp(-m.lambda_slow * t);
      const double one_minus = -std::expm1(-2.0 * m.nu * t);
      g = es * one_minus / (2.0 * m.nu);
      dg = es * (1.0 - one_minus) - m.lambda_slow * g;
      break;
    }
    case DampingRegime::kCritical: {  // (B3)
      const double e = std::exp(-m.gamma * t);
      g = t * e;
      dg = e * (1.0 - m.gamma * t);
      break;
    }
  }
  return (output == BoundOutput::kAttitude ? g : dg) / J;
}

}  // namespace

double ImpulseResponse(double J, double k_a, double k_w, BoundOutput output, double t) {
  RequireAxis("ImpulseResponse", J, k_a, k_w);
  if (!(t >= 0.0))
    throw std::invalid_argument(fmt::format("ImpulseResponse: t = {}: must be >= 0 [s]", t));
  return EvalImpulse(MakeModes(J, k_a, k_w), J, output, t);
}

std::vector<double> ImpulseResponseSignChanges(double J, double k_a, double k_w, BoundOutput output,
                                               double t_end) {
  RequireAxis("ImpulseResponseSignChanges", J, k_a, k_w);
  if (!(t_end >= 0.0) || !std::isfinite(t_end))  // infinitely many sign changes otherwise
    throw std::invalid_argument(
        fmt::format("ImpulseResponseSignChanges: t_end = {}: must be finite and >= 0 [s]", t_end));
  const Modes m = MakeModes(J, k_a, k_w);
  std::vector<double> out;
  switch (m.regime) {
    case DampingRegime::kUnderdamped: {
      const double period_half = std::numbers::pi / m.nu;
      // h_a ~ sin(psi t); h_a' ~ -sin(psi t - atan2(psi, gamma)).
      const double t0 =
          output == BoundOutput::kAttitude ? period_half : std::atan2(m.nu, m.gamma) / m.nu;
      for (int k = 0;; ++k) {
        const double t = t0 + k * period_half;
        if (!(t < t_end)) break;
        out.push_back(t);
      }
      break;
    }
    case DampingRegime::kOverdamped:
      if (output == BoundOutput::kRate) {
        const double t = std::atanh(m.nu / m.gamma) / m.nu;  // maximum of h_a
        if (t < t_end) out.push_back(t);
      }
      break;
    case DampingRegime::kCritical:
      if (output == BoundOutput::kRate && 1.0 / m.gamma < t_end) out.push_back(1.0 / m.gamma);
      break;
  }
  return out;
}

double ImpulseResponseTailHorizon(double J, double k_a, double k_w) {
  RequireAxis("ImpulseResponseTailHorizon", J, k_a, k_w);
  return 40.0 / MakeModes(J, k_a, k_w).lambda_slow;
}

namespace {

// Gauss-Kronrod 7/15 nodes and weights on [-1, 1] (QUADPACK qk15): kXgk[1,3,5,7] are the Gauss
// nodes, kWg their Gauss weights.
constexpr double kXgk[8] = {
    0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
    0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
    0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
    0.207784955007898467600689403773245, 0.0};
constexpr double kWgk[8] = {
    0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
    0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
    0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
    0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
constexpr double kWg[4] = {0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
                           0.381830050505118944950369775488975,
                           0.417959183673469387755102040816327};

template <class F>
// Integrates f over [a, b] to |K15 - G7| <= max(rel_tol |K15|, abs_density (b - a)); the
// absolute part keeps pieces next to a zero of f, where rounding of f (not the rule) dominates
// the difference, from being bisected down to the depth limit.
double AdaptiveGk15(const F& f, double a, double b, double rel_tol, double abs_density, int depth) {
  const double c = 0.5 * (a + b), h = 0.5 * (b - a);
  const double fc = f(c);
  double k = kWgk[7] * fc, g = kWg[3] * fc;
  for (int j = 0; j < 7; ++j) {
    const double f1 = f(c - h * kXgk[j]), f2 = f(c + h * kXgk[j]);
    k += kWgk[j] * (f1 + f2);
    if (j % 2 == 1) g += kWg[j / 2] * (f1 + f2);
  }
  k *= h;
  g *= h;
  // The integrand does not change sign on [a, b], so a relative test per piece gives a
  // relative error of the sum; |K15 - G7| overestimates the K15 error by orders of magnitude.
  if (std::abs(k - g) <= std::max(rel_tol * std::abs(k), abs_density * (b - a)) || depth >= 40)
    return k;
  return AdaptiveGk15(f, a, c, rel_tol, abs_density, depth + 1) +
         AdaptiveGk15(f, c, b, rel_tol, abs_density, depth + 1);
}

}  // namespace

double ImpulseResponseL1Numerical(double J, double k_a, double k_w, BoundOutput output,
                                  double t_end, double rel_tol) {
  RequireAxis("ImpulseResponseL1Numerical", J, k_a, k_w);
  RequirePositive("ImpulseResponseL1Numerical", "rel_tol", rel_tol, "-");
  if (!(t_end > 0.0)) t_end = ImpulseResponseTailHorizon(J, k_a, k_w);
  std::vector<double> knots{0.0};
  for (double t : ImpulseResponseSignChanges(J, k_a, k_w, output, t_end)) knots.push_back(t);
  knots.push_back(t_end);
  const Modes m = MakeModes(J, k_a, k_w);
  const auto abs_h = [&](double t) { return std::abs(EvalImpulse(m, J, output, t)); };
  // A first pass of one K15 per interval estimates ||h||_1 to a few per cent; spreading
  // rel_tol times it uniformly over [0, t_end] as an absolute tolerance adds at most
  // ~rel_tol ||h||_1 to the error.
  double estimate = 0.0;
  for (std::size_t i = 0; i + 1 < knots.size(); ++i)
    if (knots[i + 1] > knots[i])
      estimate += AdaptiveGk15(abs_h, knots[i], knots[i + 1], 1e300, 0.0, 0);
  const double abs_density = rel_tol * estimate / t_end;
  double sum = 0.0;
  for (std::size_t i = 0; i + 1 < knots.size(); ++i)
    if (knots[i + 1] > knots[i])
      sum += AdaptiveGk15(abs_h, knots[i], knots[i + 1], rel_tol, abs_density, 0);
  return sum;
}

}  // namespace acsroute
