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

#include "acsroute/models/spacecraft.hpp"
#include "acsroute/models/wheels.hpp"

namespace acsroute {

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
/// x.h or tau does not have one entry per column of axes_B. The paper's eq. (6) with wheels
/// (first two lines; the quaternion q_IB in place of the DCM D = R_BI).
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

}  // namespace acsroute
