#pragma once
/// @file bounds.hpp
/// Analytic bounds on the attitude and rate errors of one axis of the linearised closed loop
/// (paper eq. (8) with M_dist, sec. 3.2-3.3, Mashtakov & Tkachev, Keldysh preprint 18, 2016):
///
///     J a'' + k_w a' + 2 k_a a = M(t),   |M(t)| <= M_max,   a(0) = a'(0) = 0,
///
/// J = J_ii [kg m^2] the principal moment of the axis, k_a [N m] and k_w [N m s] the PD gains,
/// a [rad] the attitude error (paper's alpha_i), a' [rad/s] the rate error (paper's omega_i).
/// By the convolution a(t) = int_0^t h_a(t - p) M(p) dp, sup_t |a(t)| over all admissible
/// M is M_max ||h_a||_1 (approached by the bang-bang input M_max sign(h_a(T - t)) as T grows),
/// and likewise for a' with h_a'. Those suprema are the "tight" bounds here; docs/bounds.md
/// shows that the paper's closed forms equal them in all three regimes. All functions are
/// pure; ComputeAxisBounds and PaperAxisBounds cost a few transcendental calls. Layer: analysis.

#include <vector>

namespace acsroute {

/// Damping regime of J a'' + k_w a' + 2 k_a a = 0 (paper's cases 1-3 of sec. 3.2).
enum class DampingRegime {
  kUnderdamped,  ///< k_w^2 < 8 k_a J (paper case 2, gamma^2 < theta^2)
  kCritical,     ///< k_w^2 = 8 k_a J within kCriticalDampingRelTol (paper case 3)
  kOverdamped,   ///< k_w^2 > 8 k_a J (paper case 1, gamma^2 > theta^2)
};

/// "underdamped", "critical", "overdamped".
const char* ToString(DampingRegime regime);

/// Relative band |k_w^2 - 8 k_a J| <= kCriticalDampingRelTol * 8 k_a J classified as critical.
/// Rounding of k_w^2 - 8 k_a J is a few 1e-16 relative, so the band must be wider than that;
/// inside it, the critical formulas differ from the exact ones by at most ~tol/3 relative
/// (the rate factor is 2 exp(-(1 + x/3 + ...)) with x = 1 - 1/zeta^2, |x| <= tol; the attitude
/// bound is constant on the overdamped side and off by ~2 exp(-pi/sqrt(tol)) on the other),
/// i.e. below the 1e-10 accuracy the bounds are computed to.
inline constexpr double kCriticalDampingRelTol = 1e-10;

/// Which output of the loop an impulse response or a bound refers to.
enum class BoundOutput {
  kAttitude,  ///< a [rad]
  kRate,      ///< a' [rad/s]
};

/// Classifies the damping of one axis. J [kg m^2], k_a [N m], k_w [N m s], all > 0 and finite.
/// Throws std::invalid_argument naming the argument otherwise.
DampingRegime ClassifyDamping(double J, double k_a, double k_w);

/// Bounds on one axis. *_paper: the paper's dimensional closed forms as printed (sec. 3.3);
/// *_tight: M_max times the L1 norm of the impulse response (the supremum over all
/// |M(t)| <= M_max and all t), evaluated by closed forms re-derived in docs/bounds.md, written
/// to stay accurate next to critical damping, and checked against quadrature in the tests.
struct AxisBounds {
  DampingRegime regime = DampingRegime::kCritical;
  double w_n = 0.0;             ///< [rad/s] natural frequency sqrt(2 k_a / J)
  double zeta = 0.0;            ///< [-] damping ratio k_w / (2 sqrt(2 k_a J))
  double attitude_paper = 0.0;  ///< [rad] paper's bound on |a|
  double rate_paper = 0.0;      ///< [rad/s] paper's bound on |a'|
  double attitude_tight = 0.0;  ///< [rad] M_max ||h_a||_1
  double rate_tight = 0.0;      ///< [rad/s] M_max ||h_a'||_1
};

/// Paper's and tight bounds for one axis. J [kg m^2] > 0, k_a [N m] > 0, k_w [N m s] > 0,
/// M_max [N m] >= 0, all finite. Throws std::invalid_argument naming the offending argument,
/// e.g. "ComputeAxisBounds: k_a = -1: must be > 0 [N m]".
AxisBounds ComputeAxisBounds(double J, double k_a, double k_w, double M_max);

/// The paper's dimensional bounds only (sec. 3.3, the three "dimension form" displays).
struct PaperBounds {
  double attitude = 0.0;  ///< [rad]
  double rate = 0.0;      ///< [rad/s]
};

/// Paper's formulas transcribed literally (pow of the ratio, arccos), so that reports can
/// show them; they lose accuracy within ~1e-6 relative of critical damping, where the tight
/// values do not. Arguments and throws as ComputeAxisBounds.
PaperBounds PaperAxisBounds(double J, double k_a, double k_w, double M_max);

/// Impulse response of the loop at t [s] >= 0: a(t) [rad] or a'(t) [rad/s] after a torque
/// impulse of 1 N m s at t = 0 (units rad/(N m s) and rad/(N m s^2)). Closed forms per regime
/// (docs/bounds.md eq. (B1)-(B3)); the regime is ClassifyDamping's. Throws as ClassifyDamping,
/// and std::invalid_argument for t < 0.
double ImpulseResponse(double J, double k_a, double k_w, BoundOutput output, double t);

/// The sign changes of ImpulseResponse in (0, t_end) [s], ascending (analytic: k pi / psi for
/// h_a and (atan2(psi, gamma) + k pi) / psi for h_a' when underdamped; the single maximum of
/// h_a for h_a' otherwise; none for h_a otherwise). Throws as ClassifyDamping, and
/// std::invalid_argument unless 0 <= t_end < inf.
std::vector<double> ImpulseResponseSignChanges(double J, double k_a, double k_w, BoundOutput output,
                                               double t_end);

/// [s] horizon 40 / lambda_slow (lambda_slow = zeta w_n unless overdamped, where it is the
/// slow pole w_n (zeta - sqrt(zeta^2 - 1))) beyond which int |h| is below ~1e-13 of ||h||_1
/// (docs/bounds.md, "Tail"). Throws as ClassifyDamping.
double ImpulseResponseTailHorizon(double J, double k_a, double k_w);

/// int_0^t_end |h(t)| dt by adaptive Gauss-Kronrod (7/15) on the intervals between the analytic
/// sign changes, each refined until |K15 - G7| <= rel_tol |K15|. t_end [s] <= 0 means
/// ImpulseResponseTailHorizon. Result in rad/(N m) (attitude) or rad/(N m s) (rate). For tests
/// and reports (~1e3-1e4 evaluations of h); ComputeAxisBounds does not call it. Throws as
/// ClassifyDamping, and std::invalid_argument for rel_tol <= 0.
double ImpulseResponseL1Numerical(double J, double k_a, double k_w, BoundOutput output,
                                  double t_end = 0.0, double rel_tol = 1e-13);

}  // namespace acsroute
