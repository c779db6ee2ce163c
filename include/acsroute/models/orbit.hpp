#pragma once
/// @file orbit.hpp
/// Two-body orbit of the satellite's centre of mass S about the Earth's centre Io, in frame I.
/// Circular orbits (the paper's case, sec. 4) and Keplerian ellipses. Layer: models.

#include <Eigen/Dense>

#include "acsroute/math/jet.hpp"

namespace acsroute {

/// Position and velocity of the satellite in I at one instant.
struct OrbitState {
  Eigen::Vector3d p_IoS_I = Eigen::Vector3d::Zero();  ///< [m]
  Eigen::Vector3d v_IoS_I = Eigen::Vector3d::Zero();  ///< [m/s] inertial velocity
};

/// Classical elements at the scenario epoch t = 0. Angles in radians.
struct KeplerElements {
  double semi_major_axis = 7.0e6;  ///< [m]
  double eccentricity = 0.0;       ///< [-], 0 <= e < 1
  double inclination = 0.0;        ///< [rad]
  double raan = 0.0;               ///< [rad] right ascension of the ascending node
  double arg_perigee = 0.0;        ///< [rad]
  double mean_anomaly = 0.0;       ///< [rad] at t = 0
};

class Orbit {
 public:
  /// Circular orbit of radius [m]; arg_latitude0 is the argument of latitude at t = 0 [rad].
  static Orbit Circular(double mu, double radius, double inclination, double raan,
                        double arg_latitude0);
  /// Keplerian ellipse; throws std::invalid_argument unless 0 <= e < 1, a > 0, mu > 0.
  static Orbit Keplerian(double mu, const KeplerElements& el);

  /// State at t [s from the epoch]. Kepler's equation is solved to rounding.
  OrbitState StateAt(double t) const;

  /// p_IoS_I(t + dt) as a series in dt to order N, from the two-body equation
  /// r'' = -mu r / |r|^3 by Taylor-mode recursion (exact derivatives of the analytic orbit).
  template <int N>
  VJet<N> PositionJet(double t) const;

  double mu() const { return mu_; }
  double mean_motion() const { return n_; }  ///< [rad/s]
  double period() const;                     ///< [s]
  const KeplerElements& elements() const { return el_; }
  /// Smallest distance from the Earth's centre along the orbit [m] (perigee radius).
  double perigee_radius() const { return el_.semi_major_axis * (1.0 - el_.eccentricity); }

 private:
  double mu_ = 3.986004418e14;
  double n_ = 0.0;
  KeplerElements el_;
  Eigen::Matrix3d R_IP_;  // perifocal (x to perigee, z along the orbit normal) to I
};

template <int N>
VJet<N> Orbit::PositionJet(double t) const {
  const OrbitState s = StateAt(t);
  VJet<N> r;
  r.c[0] = s.p_IoS_I;
  if constexpr (N >= 1) r.c[1] = s.v_IoS_I;
  // Coefficient k+2 of r follows from coefficient k of the acceleration, which involves only
  // coefficients <= k of r: fill order by order.
  for (int k = 0; k + 2 <= N; ++k) {
    const Jet<N> rr = Dot(r, r);
    const Jet<N> inv_r3 = 1.0 / (rr * sqrt(rr));
    const VJet<N> acc = (-mu_ * inv_r3) * r;
    r.c[k + 2] = acc.c[k] / double((k + 1) * (k + 2));
  }
  return r;
}

}  // namespace acsroute
