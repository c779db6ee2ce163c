#pragma once
/// @file spacecraft.hpp
/// The satellite: inertia, body-fixed push-broom camera, reaction wheels. Layer: models.

#include <Eigen/Dense>

#include "acsroute/math/range.hpp"
#include "acsroute/models/wheels.hpp"

namespace acsroute {

/// Push-broom camera rigidly fixed to the body (paper sec. 1.2-1.3).
struct Camera {
  double focal_length = 6.0;     ///< [m] f
  double image_velocity = 0.05;  ///< [m/s] V, required speed of the central image point along -y_C
  /// R_BC (the paper's G): camera components to body components. Camera x is the boresight.
  Eigen::Matrix3d R_BC = Eigen::Matrix3d::Identity();
};

struct Spacecraft {
  /// [kg m^2] inertia tensor about the centre of mass in B (symmetric positive definite). The
  /// paper calls B principal but gives small products of inertia; we keep J as given.
  Eigen::Matrix3d J_B = Eigen::Vector3d(0.7, 0.579, 0.5).asDiagonal();
  /// [kg m^2] admissible entries of J_B and of its uncertainty dJ ("satellite.inertia_kg_m2",
  /// "disturbances.inertia_error_kg_m2"): |J_ij| <= 1e9, ten times the International Space
  /// Station's largest principal moment (~1e8 kg m^2), so that every spacecraft fits and the
  /// eigenvalues (at most 3e9) and every product with rates stay far from overflow.
  static constexpr Range kInertiaEntryRange = Range::Closed(-1e9, 1e9);
  Camera camera;
  /// The reaction-wheel assembly: the one wheel model that the feasibility screen, the gain
  /// design and the simulation all use (default: three wheels along the body axes).
  WheelAssembly wheels = WheelAssembly::ThreeAxis(Wheels{});
  /// [N m s] total angular momentum (body + wheels) at the imaging start, in I; zero: the wheels
  /// start holding exactly -J w of the body.
  Eigen::Vector3d initial_total_momentum_I = Eigen::Vector3d::Zero();
};

}  // namespace acsroute
