#pragma once
/// @file dynamics.hpp
/// The plant: a rigid body with reaction wheels (total-angular-momentum form), unit-quaternion
/// attitude, wheel momenta as state, and the wheel actuator model (torque saturation, deadband,
/// optional quantization, momentum saturation). Layer: disturbances/dynamics.
///
/// Equations (B components; J the body's inertia with the wheels locked, about the centre of
/// mass; A = [a_1 ... a_N] the unit spin axes of the wheels in B; h_j the wheel momenta about
/// their axes relative to the body):
///   H_B = J w + A h                          total angular momentum in B
///   dH_B/dt = M_ext_B - w x H_B              (Euler, in the rotating frame B)
///   dh/dt = tau                              motor torque on each wheel
///   => J dw/dt = M_ext_B - w x (J w + A h) - A tau
///   dq_IB/dt = q_IB * (0, w) / 2              quaternion kinematics (w = w_IB_B)
/// The control torque on the body in the paper's sense (K' + w x K = M_ext + M_ctrl, K = J w) is
/// therefore M_ctrl = -A tau - w x A h; the allocator inverts this.

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <string>

#include "acsroute/spacecraft.hpp"

namespace acsroute {

/// Most wheels an assembly may have (fixed capacity: no heap allocation in the step).
inline constexpr int kMaxWheels = 8;
using WheelVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxWheels, 1>;
using WheelAxes = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxWheels>;

/// N reaction wheels with per-wheel limits.
struct WheelAssembly {
  WheelAxes axes_B;           ///< unit spin axes in B, one column per wheel
  WheelVector max_torque;     ///< [N m] per wheel
  WheelVector min_torque;     ///< [N m] per wheel: |command| below it gives 0 (deadband; 0: none)
  WheelVector max_momentum;   ///< [N m s] per wheel
  double quantization = 0.0;  ///< [N m] command quantum (0: none); commands round to multiples

  int size() const { return static_cast<int>(axes_B.cols()); }
  /// One wheel per body axis (A = identity) with the spacecraft's limits.
  static WheelAssembly ThreeAxis(const Wheels& w);
  /// Four wheels in a pyramid about body z: axis j = (cos b cos(j pi/2), cos b sin(j pi/2), sin b),
  /// j = 0..3, with elevation b = `elevation` [rad] (35.26 deg = atan(1/sqrt(2)) gives
  /// A A^T = 4/3 I, equal capability on all axes), each with the spacecraft's per-wheel limits.
  /// The null space of A is spanned by (1, -1, 1, -1).
  /// Wheels along arbitrary unit spin axes (columns of axes_B, 1..kMaxWheels), each with the
  /// spacecraft's per-wheel limits. Call Validate() before use.
  static WheelAssembly Custom(const Wheels& w, const WheelAxes& axes_B);
  static WheelAssembly Pyramid4(const Wheels& w, double elevation);
  /// Throws std::invalid_argument (naming the wheel and value) unless 1..kMaxWheels unit columns
  /// (to 1e-9) spanning R^3 (smallest eigenvalue of A A^T > 1e-6), limit vectors of that size
  /// with max_torque > 0, 0 <= min_torque < max_torque, max_momentum > 0, and quantization >= 0.
  /// Not called by the per-step functions: validate once when the assembly is built.
  void Validate() const;
};

/// Plant state. As a flat vector (for the integrators): [q_w, q_x, q_y, q_z, w_x, w_y, w_z,
/// h_1..h_N].
using PlantVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 7 + kMaxWheels, 1>;
struct PlantState {
  Eigen::Quaterniond q_IB = Eigen::Quaterniond::Identity();  ///< attitude, R_IB
  Eigen::Vector3d w_IB_B = Eigen::Vector3d::Zero();          ///< [rad/s]
  WheelVector h;  ///< [N m s] wheel momenta about their axes, relative to the body
};

PlantVector Pack(const PlantState& x);
/// Inverse of Pack for n wheels; the quaternion is renormalised (RK4 leaves it off the unit
/// sphere by O(h^5)). Throws std::invalid_argument unless v.size() == 7 + n.
PlantState Unpack(const PlantVector& v, int n);

/// Time derivative of the plant state (same layout).
struct PlantRates {
  Eigen::Vector4d q_dot_wxyz = Eigen::Vector4d::Zero();  ///< dq/dt, components (w, x, y, z)
  Eigen::Vector3d w_dot_B = Eigen::Vector3d::Zero();     ///< [rad/s^2]
  WheelVector h_dot;                                     ///< [N m] = tau
};

/// Rates of the plant for given motor torques tau [N m] (per wheel) and external torque in B.
/// J_B: the true inertia (J_B.inverse() precomputed by the caller: J_inv_B). x.q_IB is taken
/// as given (unit, as Unpack returns it). No heap allocation. Throws std::invalid_argument if
/// x.h or tau does not have one entry per column of axes_B.
PlantRates PlantDerivative(const Eigen::Matrix3d& J_B, const Eigen::Matrix3d& J_inv_B,
                           const WheelAxes& axes_B, const PlantState& x, const WheelVector& tau,
                           const Eigen::Vector3d& M_ext_B);

/// The derivative as a flat vector in Pack's layout.
PlantVector PackRates(const PlantRates& r);

/// Total angular momentum in I [N m s]: R_IB (J w + A h).
Eigen::Vector3d TotalMomentum_I(const Eigen::Matrix3d& J_B, const WheelAxes& axes_B,
                                const PlantState& x);
/// Rotational kinetic energy of the body alone, w.J w / 2 [J] (with h = 0 and no motor torque
/// the body is torque-free and this is conserved).
double BodyKineticEnergy(const Eigen::Matrix3d& J_B, const PlantState& x);

/// What the actuator does with a commanded control torque (the paper's M_ctrl) on the body.
struct ActuatorOutput {
  WheelVector tau_command;  ///< [N m] ideal motor torques (least-norm allocation)
  WheelVector tau;          ///< [N m] motor torques after quantization, deadband, saturations
  Eigen::Vector3d applied_B = Eigen::Vector3d::Zero();  ///< [N m] M_ctrl actually applied
  Eigen::Vector3d lost_B = Eigen::Vector3d::Zero();     ///< [N m] commanded - applied
  bool torque_saturated = false;                        ///< some |tau| clipped at max_torque
  bool in_deadband = false;         ///< some nonzero command zeroed by the deadband
  bool momentum_saturated = false;  ///< some wheel at max momentum refused a torque
};

/// Allocates M_ctrl_B to the wheels: solves -A tau = M_ctrl + w x A h by least norm
/// (tau = -A^+ (M_ctrl + w x A h), A^+ = A^T (A A^T)^-1), then per wheel in this order:
/// quantization (if set: round to the nearest multiple), deadband (|tau_j| < min_torque -> 0;
/// in_deadband only if the value reaching it was nonzero, so a command that quantization rounded
/// to 0 is not flagged), saturation at +-max_torque, and momentum saturation (a wheel with
/// |h_j| >= max_momentum gets no torque of the sign of h_j, i.e. none that would increase |h_j|;
/// unloading torques pass). Returns what is applied: applied_B = -A tau - w x A h,
/// lost_B = M_ctrl_B - applied_B. w_IB_B [rad/s], h [N m s]. Expects a validated assembly; no
/// heap allocation. Throws std::invalid_argument if h does not have one entry per wheel.
ActuatorOutput AllocateWheelTorques(const WheelAssembly& wheels, const Eigen::Vector3d& M_ctrl_B,
                                    const Eigen::Vector3d& w_IB_B, const WheelVector& h);

}  // namespace acsroute
