#pragma once
/// @file wheels.hpp
/// The reaction-wheel assembly: spin axes in B with per-wheel limits, and the one distribution
/// of a body torque over the wheels that every part of acsroute uses (the feasibility screen,
/// the gain design and the simulation's actuator): the least-norm solution of -A tau = M + w x A h,
/// then quantization, deadband and saturations. Layer: models.

#include <Eigen/Dense>
#include <string>

namespace acsroute {

/// Limits shared by every wheel of an assembly (the scenario's satellite.wheels section); the
/// builders of WheelAssembly copy them to each wheel.
struct Wheels {
  double max_torque = 1e-3;    ///< [N m] M0, largest torque a wheel delivers
  double min_torque = 1e-7;    ///< [N m] smallest torque a wheel can realise (deadband)
  double max_momentum = 0.05;  ///< [N m s] wheel momentum capacity
};

/// Most wheels an assembly may have (fixed capacity: no heap allocation in the step).
inline constexpr int kMaxWheels = 8;
using WheelVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxWheels, 1>;
using WheelAxes = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxWheels>;

/// A v [same unit as v] for wheel axes A (3 x N) and per-wheel values v: the body vector of
/// wheel quantities (momenta, torques). Written out: with a runtime column count Eigen may route
/// the product through its general kernels; this loop never allocates for N <= kMaxWheels.
inline Eigen::Vector3d AxesTimes(const WheelAxes& A, const WheelVector& v) {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (int j = 0; j < A.cols(); ++j) s += A.col(j) * v[j];
  return s;
}

/// Throws std::invalid_argument "WHERE: WHAT has GOT entries for WHEELS wheels": the one message
/// for a per-wheel vector of the wrong size (wheels and plant functions).
[[noreturn]] void ThrowWheelSizeMismatch(const char* where, const char* what, Eigen::Index got,
                                         Eigen::Index wheels);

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

/// N x 3 matrices of the wheel assembly (one row per wheel).
using WheelMatrix = Eigen::Matrix<double, Eigen::Dynamic, 3, 0, kMaxWheels, 3>;

/// The least-norm distribution P = A^T (A A^T)^-1 (N x 3, A = axes_B): x = P v is the smallest
/// set of per-wheel values with A x = v. Every distribution of a body vector over the wheels in
/// acsroute is this one (torques and momenta; the screen, the gain design, the simulation).
WheelMatrix DistributionMatrix(const WheelAssembly& wheels);

/// Ideal motor torques [N m] for a commanded control torque M_ctrl_B [N m] on the body at rate
/// w_IB_B [rad/s] with wheel momenta h [N m s]: the least-norm solution of
/// -A tau = M_ctrl + w x A h (see dynamics.hpp for the equations), before any limit.
/// Throws std::invalid_argument unless h has one entry per wheel. No heap allocation.
WheelVector CommandedWheelTorques(const WheelAssembly& wheels, const Eigen::Vector3d& M_ctrl_B,
                                  const Eigen::Vector3d& w_IB_B, const WheelVector& h);

/// Wheel momenta [N m s] that hold the body-frame wheel momentum h_B = A h [N m s] by least norm,
/// h = P h_B (the simulation starts its wheels so, and least-norm torques keep them so).
WheelVector WheelMomenta(const WheelAssembly& wheels, const Eigen::Vector3d& h_B);

/// [N m] per body axis i: the largest torque about e_i that the least-norm distribution
/// delivers with every wheel within its max_torque, 1 / max_j (|P_ji| / max_torque_j). For three
/// wheels along the body axes it is their max_torque.
Eigen::Vector3d BodyAxisTorqueCapability(const WheelAssembly& wheels);

/// Name of wheel j in check and constraint names: "x", "y", "z" for three wheels along the body
/// axes (the paper's layout), else "1".."N".
std::string WheelName(const WheelAssembly& wheels, int j);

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
