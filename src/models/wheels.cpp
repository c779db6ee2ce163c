#include "acsroute/models/wheels.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "acsroute/math/angles.hpp"

namespace acsroute {
namespace {

WheelAssembly UniformLimits(const WheelAxes& axes, const Wheels& w) {
  WheelAssembly a;
  a.axes_B = axes;
  const Eigen::Index n = axes.cols();
  a.max_torque = WheelVector::Constant(n, w.max_torque);
  a.min_torque = WheelVector::Constant(n, w.min_torque);
  a.max_momentum = WheelVector::Constant(n, w.max_momentum);
  return a;
}

// A A^T, 3 x 3 symmetric positive definite when the axes span R^3 (Validate): Cholesky suffices.
Eigen::Matrix3d AxesGram(const WheelAxes& A) {
  Eigen::Matrix3d AAt = Eigen::Matrix3d::Zero();
  for (Eigen::Index j = 0; j < A.cols(); ++j) AAt.noalias() += A.col(j) * A.col(j).transpose();
  return AAt;
}

// -A^T (A A^T)^-1 v: the least-norm tau of -A tau = v.
WheelVector LeastNormTorques(const WheelAxes& A, const Eigen::Vector3d& v) {
  const Eigen::Vector3d y = AxesGram(A).llt().solve(v);
  WheelVector tau(A.cols());
  for (Eigen::Index j = 0; j < A.cols(); ++j) tau[j] = -A.col(j).dot(y);
  return tau;
}

}  // namespace

void ThrowWheelSizeMismatch(const char* where, const char* what, Eigen::Index got,
                            Eigen::Index wheels) {
  throw std::invalid_argument(
      fmt::format("{}: {} has {} entries for {} wheels", where, what, got, wheels));
}

WheelMatrix DistributionMatrix(const WheelAssembly& wheels) {
  const WheelAxes& A = wheels.axes_B;
  const Eigen::Matrix3d inv = AxesGram(A).llt().solve(Eigen::Matrix3d::Identity());
  return A.transpose() * inv;
}

WheelVector CommandedWheelTorques(const WheelAssembly& wheels, const Eigen::Vector3d& M_ctrl_B,
                                  const Eigen::Vector3d& w_IB_B, const WheelVector& h) {
  const WheelAxes& A = wheels.axes_B;
  if (h.size() != A.cols()) [[unlikely]]
    ThrowWheelSizeMismatch("CommandedWheelTorques", "h", h.size(), A.cols());
  return LeastNormTorques(A, M_ctrl_B + w_IB_B.cross(AxesTimes(A, h)));
}

WheelVector WheelMomenta(const WheelAssembly& wheels, const Eigen::Vector3d& h_B) {
  return -LeastNormTorques(wheels.axes_B, h_B);
}

Eigen::Vector3d BodyAxisTorqueCapability(const WheelAssembly& wheels) {
  const WheelMatrix P = DistributionMatrix(wheels);
  Eigen::Vector3d cap;
  for (int i = 0; i < 3; ++i) {
    double use = 0;  // wheel utilisation per N m about e_i
    for (Eigen::Index j = 0; j < P.rows(); ++j)
      use = std::max(use, std::abs(P(j, i)) / wheels.max_torque[j]);
    cap[i] = use > 0 ? 1.0 / use : 0.0;
  }
  return cap;
}

std::string WheelName(const WheelAssembly& wheels, int j) {
  if (wheels.size() == 3 && wheels.axes_B == WheelAxes(Eigen::Matrix3d::Identity()))
    return std::string(1, "xyz"[j]);
  return std::to_string(j + 1);
}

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
    const double az = j * kPi / 2;
    axes.col(j) = Eigen::Vector3d(cb * std::cos(az), cb * std::sin(az), sb);
  }
  return UniformLimits(axes, w);
}

void WheelAssembly::Validate() const {
  const Eigen::Index n = axes_B.cols();
  if (n < 1 || n > kMaxWheels)
    throw std::invalid_argument(
        fmt::format("wheels: {} wheels: must be between 1 and {}", n, kMaxWheels));
  if (max_torque.size() != n) ThrowWheelSizeMismatch("wheels", "max_torque", max_torque.size(), n);
  if (min_torque.size() != n) ThrowWheelSizeMismatch("wheels", "min_torque", min_torque.size(), n);
  if (max_momentum.size() != n)
    ThrowWheelSizeMismatch("wheels", "max_momentum", max_momentum.size(), n);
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

ActuatorOutput AllocateWheelTorques(const WheelAssembly& wheels, const Eigen::Vector3d& M_ctrl_B,
                                    const Eigen::Vector3d& w_IB_B, const WheelVector& h) {
  const WheelAxes& A = wheels.axes_B;
  const Eigen::Index n = A.cols();
  if (h.size() != n) [[unlikely]]
    ThrowWheelSizeMismatch("AllocateWheelTorques", "h", h.size(), n);
  const Eigen::Vector3d gyro_B = w_IB_B.cross(AxesTimes(A, h));  // w x A h
  ActuatorOutput out;
  out.tau_command = LeastNormTorques(A, M_ctrl_B + gyro_B);
  out.tau.resize(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    double t = out.tau_command[j];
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
