#include "acsroute/models/orbit.hpp"

#include <cmath>
#include <stdexcept>

#include "acsroute/math/angles.hpp"

namespace acsroute {
namespace {

Eigen::Matrix3d PerifocalToInertial(double raan, double inc, double argp) {
  return (Eigen::AngleAxisd(raan, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(inc, Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(argp, Eigen::Vector3d::UnitZ()))
      .toRotationMatrix();
}

}  // namespace

Orbit Orbit::Circular(double mu, double radius, double inclination, double raan,
                      double arg_latitude0) {
  KeplerElements el;
  el.semi_major_axis = radius;
  el.eccentricity = 0.0;
  el.inclination = inclination;
  el.raan = raan;
  el.arg_perigee = 0.0;  // on a circle the "perigee" is the ascending node: M = u
  el.mean_anomaly = arg_latitude0;
  return Keplerian(mu, el);
}

Orbit Orbit::Keplerian(double mu, const KeplerElements& el) {
  if (!(mu > 0.0)) throw std::invalid_argument("orbit: mu must be > 0");
  if (!(el.semi_major_axis > 0.0))
    throw std::invalid_argument("orbit: semi-major axis must be > 0");
  if (!(el.eccentricity >= 0.0 && el.eccentricity < 1.0))
    throw std::invalid_argument("orbit: eccentricity must be in [0, 1)");
  Orbit o;
  o.mu_ = mu;
  o.el_ = el;
  o.n_ = std::sqrt(mu / (el.semi_major_axis * el.semi_major_axis * el.semi_major_axis));
  o.R_IP_ = PerifocalToInertial(el.raan, el.inclination, el.arg_perigee);
  return o;
}

double Orbit::period() const { return 2.0 * kPi / n_; }

OrbitState Orbit::StateAt(double t) const {
  const double a = el_.semi_major_axis, e = el_.eccentricity;
  const double M = el_.mean_anomaly + n_ * t;
  // Kepler's equation E - e sin E = M by Newton from E = M (+ e sin M); quadratic convergence,
  // e < 1 keeps the derivative 1 - e cos E positive.
  // A circular orbit (e = 0, the common case) has E = M: the iteration would stop at once with
  // dE = 0, after two sines and a cosine that the integrator's every stage would pay for.
  double E = M;
  if (e != 0.0) E += e * std::sin(M);
  for (int it = 0; e != 0.0 && it < 30; ++it) {
    const double dE = (E - e * std::sin(E) - M) / (1.0 - e * std::cos(E));
    E -= dE;
    if (std::abs(dE) < 1e-15 * (1.0 + std::abs(E))) break;
  }
  const double cE = std::cos(E), sE = std::sin(E);
  const double sq = std::sqrt(1.0 - e * e);
  const Eigen::Vector3d p_P(a * (cE - e), a * sq * sE, 0.0);
  const double Edot = n_ / (1.0 - e * cE);
  const Eigen::Vector3d v_P(-a * sE * Edot, a * sq * cE * Edot, 0.0);
  return {R_IP_ * p_P, R_IP_ * v_P};
}

}  // namespace acsroute
