#include "acsroute/dynamics.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace acsroute {
namespace {

// A v for the wheel axes, written out: with a runtime column count Eigen may route the product
// through its general kernels; this loop is what we want for N <= 8 and never allocates.
Eigen::Vector3d AxesTimes(const WheelAxes& A, const WheelVector& v) {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (int j = 0; j < A.cols(); ++j) s += A.col(j) * v[j];
  return s;
}

[[noreturn]] void ThrowSizeMismatch(const char* where, const char* what, Eigen::Index got,
                                    Eigen::Index wheels) {
  throw std::invalid_argument(
      fmt::format("{}: {} has {} entries for {} wheels", where, what, got, wheels));
}

WheelAssembly UniformLimits(const WheelAxes& axes, const Wheels& w) {
  WheelAssembly a;
  a.axes_B = axes;
  const Eigen::Index n = axes.cols();
  a.max_torque = WheelVector::Constant(n, w.max_torque);
  a.min_torque = WheelVector::Constant(n, w.min_torque);
  a.max_momentum = WheelVector::Constant(n, w.max_momentum);
  return a;
}

}  // namespace

WheelAssembly WheelAssembly::ThreeAxis(const Wheels& w) {
  return UniformLimits(WheelAxes(Eigen::Matrix3d::Identity()), w);
}

WheelAssembly WheelAssembly::Custom(const Wheels& w, const WheelAxes& axes_B) {
  return UniformLimits(axes_B, w);
}

WheelAssembly WheelAssembly::Pyramid4(const Wheels& w, double elevation) {
  WheelAxes axes(3, 4);
  const double cb = std::cos(elevation), sb = std::sin(elevation);
  for (int j = 0; j < 4; ++j) {
    const double az = j * M_PI / 2;
    axes.col(j) = Eigen::Vector3d(cb * std::cos(az), cb * std::sin(az), sb);
  }
  return UniformLimits(axes, w);
}

void WheelAssembly::Validate() const {
  const Eigen::Index n = axes_B.cols();
  if (n < 1 || n > kMaxWheels)
    throw std::invalid_argument(
        fmt::format("wheels: {} wheels: must be between 1 and {}", n, kMaxWheels));
  if (max_torque.size() != n) ThrowSizeMismatch("wheels", "max_torque", max_torque.size(), n);
  if (min_torque.size() != n) ThrowSizeMismatch("wheels", "min_torque", min_torque.size(), n);
  if (max_momentum.size() != n) ThrowSizeMismatch("wheels", "max_momentum", max_momentum.size(), n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const double norm = axes_B.col(j).norm();
    // Axes come from a file or from cos/sin: 1e-9 admits any rounding, no real misalignment.
    if (!(std::abs(norm - 1.0) <= 1e-9))
      throw std::invalid_argument(
          fmt::format("wheels: axis {} has norm {}: must be a unit vector", j, norm));
    if (!(max_torque[j] > 0.0))
      throw std::invalid_argument(
          fmt::format("wheels: max_torque[{}] = {} N m: must be > 0", j, max_torque[j]));
    if (!(min_torque[j] >= 0.0 && min_torque[j] < max_torque[j]))
      throw std::invalid_argument(
          fmt::format("wheels: min_torque[{}] = {} N m: must be >= 0 and < max_torque = {} N m", j,
                      min_torque[j], max_torque[j]));
    if (!(max_momentum[j] > 0.0))
      throw std::invalid_argument(
          fmt::format("wheels: max_momentum[{}] = {} N m s: must be > 0", j, max_momentum[j]));
  }
  if (!(quantization >= 0.0 && std::isfinite(quantization)))
    throw std::invalid_argument(
        fmt::format("wheels: quantization = {} N m: must be >= 0", quantization));
  // The allocation inverts A A^T; with unit columns its eigenvalues lie in [0, n], and a smallest
  // one this close to 0 means the axes (nearly) lie in a plane.
  const Eigen::Matrix3d AAt = axes_B * axes_B.transpose();
  const double lambda_min = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(AAt).eigenvalues()[0];
  if (!(lambda_min > 1e-6))
    throw std::invalid_argument(fmt::format(
        "wheels: the axes do not span R^3 (smallest eigenvalue of A A^T = {:.3g})", lambda_min));
}

PlantVector Pack(const PlantState& x) {
  PlantVector v(7 + x.h.size());
  v[0] = x.q_IB.w();
  v[1] = x.q_IB.x();
  v[2] = x.q_IB.y();
  v[3] = x.q_IB.z();
  v.segment<3>(4) = x.w_IB_B;
  v.tail(x.h.size()) = x.h;
  return v;
}

PlantState Unpack(const PlantVector& v, int n) {
  if (n < 0 || v.size() != 7 + n)
    throw std::invalid_argument(
        fmt::format("Unpack: vector of size {} for {} wheels: expected {}", v.size(), n, 7 + n));
  PlantState x;
  x.q_IB = Eigen::Quaterniond(v[0], v[1], v[2], v[3]).normalized();
  x.w_IB_B = v.segment<3>(4);
  x.h = v.tail(n);
  return x;
}

PlantRates PlantDerivative(const Eigen::Matrix3d& J_B, const Eigen::Matrix3d& J_inv_B,
                           const WheelAxes& axes_B, const PlantState& x, const WheelVector& tau,
                           const Eigen::Vector3d& M_ext_B) {
  const Eigen::Index n = axes_B.cols();
  if (x.h.size() != n) [[unlikely]]
    ThrowSizeMismatch("PlantDerivative", "h", x.h.size(), n);
  if (tau.size() != n) [[unlikely]]
    ThrowSizeMismatch("PlantDerivative", "tau", tau.size(), n);
  const Eigen::Vector3d& w = x.w_IB_B;
  const Eigen::Vector3d H_B = J_B * w + AxesTimes(axes_B, x.h);
  PlantRates r;
  r.w_dot_B = J_inv_B * (M_ext_B - w.cross(H_B) - AxesTimes(axes_B, tau));
  // Hamilton product q * (0, w) / 2: scalar -q_v.w / 2, vector (q_w w + q_v x w) / 2.
  const Eigen::Vector3d qv = x.q_IB.vec();
  const double qw = x.q_IB.w();
  r.q_dot_wxyz[0] = -0.5 * qv.dot(w);
  r.q_dot_wxyz.tail<3>() = 0.5 * (qw * w + qv.cross(w));
  r.h_dot = tau;
  return r;
}

PlantVector PackRates(const PlantRates& r) {
  PlantVector v(7 + r.h_dot.size());
  v.head<4>() = r.q_dot_wxyz;
  v.segment<3>(4) = r.w_dot_B;
  v.tail(r.h_dot.size()) = r.h_dot;
  return v;
}

Eigen::Vector3d TotalMomentum_I(const Eigen::Matrix3d& J_B, const WheelAxes& axes_B,
                                const PlantState& x) {
  if (x.h.size() != axes_B.cols())
    ThrowSizeMismatch("TotalMomentum_I", "h", x.h.size(), axes_B.cols());
  return x.q_IB * (J_B * x.w_IB_B + AxesTimes(axes_B, x.h));
}

double BodyKineticEnergy(const Eigen::Matrix3d& J_B, const PlantState& x) {
  return 0.5 * x.w_IB_B.dot(J_B * x.w_IB_B);
}

ActuatorOutput AllocateWheelTorques(const WheelAssembly& wheels, const Eigen::Vector3d& M_ctrl_B,
                                    const Eigen::Vector3d& w_IB_B, const WheelVector& h) {
  const WheelAxes& A = wheels.axes_B;
  const Eigen::Index n = A.cols();
  if (h.size() != n) [[unlikely]]
    ThrowSizeMismatch("AllocateWheelTorques", "h", h.size(), n);
  const Eigen::Vector3d gyro_B = w_IB_B.cross(AxesTimes(A, h));  // w x A h
  // Least norm of -A tau = M_ctrl + w x A h: tau = -A^T (A A^T)^-1 (M_ctrl + w x A h). A A^T is
  // 3x3 symmetric positive definite when the axes span R^3 (Validate), so Cholesky suffices.
  Eigen::Matrix3d AAt = Eigen::Matrix3d::Zero();
  for (Eigen::Index j = 0; j < n; ++j) AAt.noalias() += A.col(j) * A.col(j).transpose();
  const Eigen::Vector3d y = AAt.llt().solve(M_ctrl_B + gyro_B);

  ActuatorOutput out;
  out.tau_command.resize(n);
  out.tau.resize(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const double cmd = -A.col(j).dot(y);
    out.tau_command[j] = cmd;
    double t = cmd;
    if (wheels.quantization > 0.0) t = wheels.quantization * std::round(t / wheels.quantization);
    if (std::abs(t) < wheels.min_torque[j]) {
      if (t != 0.0) out.in_deadband = true;
      t = 0.0;
    }
    if (std::abs(t) > wheels.max_torque[j]) {
      t = std::copysign(wheels.max_torque[j], t);
      out.torque_saturated = true;
    }
    // A full wheel refuses only the torque that would fill it further; unloading is allowed.
    if (std::abs(h[j]) >= wheels.max_momentum[j] && t * h[j] > 0.0) {
      t = 0.0;
      out.momentum_saturated = true;
    }
    out.tau[j] = t;
  }
  out.applied_B = -AxesTimes(A, out.tau) - gyro_B;
  out.lost_B = M_ctrl_B - out.applied_B;
  return out;
}

}  // namespace acsroute
