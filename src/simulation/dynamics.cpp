#include "acsroute/simulation/dynamics.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace acsroute {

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
    ThrowWheelSizeMismatch("PlantDerivative", "h", x.h.size(), n);
  if (tau.size() != n) [[unlikely]]
    ThrowWheelSizeMismatch("PlantDerivative", "tau", tau.size(), n);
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
    ThrowWheelSizeMismatch("TotalMomentum_I", "h", x.h.size(), axes_B.cols());
  return x.q_IB * (J_B * x.w_IB_B + AxesTimes(axes_B, x.h));
}

double BodyKineticEnergy(const Eigen::Matrix3d& J_B, const PlantState& x) {
  return 0.5 * x.w_IB_B.dot(J_B * x.w_IB_B);
}

}  // namespace acsroute
