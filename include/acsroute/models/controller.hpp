#pragma once
/// @file controller.hpp
/// The attitude controller's configuration: the gains of law (7) and how it is implemented
/// (sample rate, feed-forward of the environment). Part of the mission model: the gain design
/// (analysis) chooses these values, the simulation flies them. Layer: models.

#include "acsroute/math/range.hpp"

namespace acsroute {

/// Law (7) and its implementation.
struct ControllerOptions {
  double k_a = 1e-2;      ///< [N m] attitude gain k_a, "control.k_a_Nm"
  double k_omega = 5e-2;  ///< [N m s] rate gain k_omega, "control.k_omega_Nms"
  static constexpr Range kGainRange = Range::Above(0);  ///< of k_a and k_omega
  /// The controller knows M_ext (feed-forward of the environmental torques); the paper's case
  /// 3.2 (default) leaves it unknown.
  bool disturbances_known = false;
  /// [Hz] control rate with zero-order hold of the wheel torques; 0: continuous (the law at every
  /// integrator stage). "control.rate_Hz".
  double rate = 10.0;
  static constexpr Range kRateRange = Range::Closed(0, 1e4);
  /// Throws std::invalid_argument naming the scenario key unless every number is finite and in
  /// its range ("control.rate_Hz = -1: expected a number in [0, 10000]").
  void Validate() const;
};

}  // namespace acsroute
