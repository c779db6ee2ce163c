#pragma once
/// @file controller.hpp
/// The attitude controller's configuration: the gains of law (7) and how it is implemented
/// (sample rate, feed-forward of the environment). Part of the mission model: the gain design
/// (analysis) chooses these values, the simulation flies them. Layer: models.

namespace acsroute {

/// Law (7) and its implementation.
struct ControllerOptions {
  double k_a = 1e-2;      ///< [N m] attitude gain k_a (> 0)
  double k_omega = 5e-2;  ///< [N m s] rate gain k_omega (> 0)
  /// The controller knows M_ext (feed-forward of the environmental torques); the paper's case
  /// 3.2 (default) leaves it unknown.
  bool disturbances_known = false;
  /// [Hz] control rate with zero-order hold of the wheel torques; 0: continuous (the law at every
  /// integrator stage).
  double rate = 10.0;
  void Validate() const;  ///< throws std::invalid_argument naming the field
};

}  // namespace acsroute
