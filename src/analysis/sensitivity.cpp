// The two building blocks of the gain design: the loop factors f(zeta), g(zeta) of the
// closed-loop error bounds (sec. 3.3) and the imaging sensitivities that map attitude and rate
// errors to ground displacement and image-velocity error (sec. 3.4). Derivations in
// docs/tuning.md.
#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "acsroute/analysis/tuning.hpp"
#include "acsroute/models/earth.hpp"

namespace acsroute {
namespace {

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

}  // namespace

// ------------------------------------------------------------------------------------------------
// Loop factors f(zeta), g(zeta) of docs/bounds.md (T0)-(T3), with x = 1 - 1/zeta^2:
//   f = 1 + c(x),  g = exp(-h(x)) (2 + c(x)),
//   h = atanh(sqrt x)/sqrt x (x > 0), atan(sqrt -x)/sqrt -x (x < 0), series 1 + x/3 + x^2/5 + ...
//   c = coth(pi/(2u)) - 1 = 2/(exp(pi/u) - 1), u = sqrt(-x), for x < 0 (underdamped), else 0.
// dx/dln zeta = 2/zeta^2; h' = (1/(1 - x) - h)/(2x) on both sides (docs/tuning.md, "Loop
// factors"); c' = (e^q) q / (x (e^q - 1)^2) with q = pi/u.
LoopFactors ComputeLoopFactors(double zeta) {
  if (!(zeta > 0) || !std::isfinite(zeta))
    throw std::invalid_argument(fmt::format("ComputeLoopFactors: zeta = {}: must be > 0", zeta));
  const double x = 1.0 - 1.0 / (zeta * zeta);
  double h, dh;
  if (std::abs(x) < 1e-3) {
    // Truncation after x^5 (h) and x^4 (h'): remainders x^6/13 < 1e-18 and 6 x^5/13 < 5e-16.
    h = 1 + x * (1.0 / 3 + x * (1.0 / 5 + x * (1.0 / 7 + x * (1.0 / 9 + x / 11))));
    dh = 1.0 / 3 + x * (2.0 / 5 + x * (3.0 / 7 + x * (4.0 / 9 + x * 5.0 / 11)));
  } else {
    if (x > 0) {
      const double s = std::sqrt(x);
      // atanh(s) = ln((1 + s)/(1 - s))/2 with 1 - s = (1 - x)/(1 + s) = 1/(zeta^2 (1 + s)):
      // accurate for large zeta where s -> 1.
      const double one_minus_s = 1.0 / (zeta * zeta * (1.0 + s));
      h = 0.5 * std::log((1.0 + s) / one_minus_s) / s;
    } else {
      const double s = std::sqrt(-x);
      h = std::atan(s) / s;
    }
    dh = (zeta * zeta - h) / (2.0 * x);  // 1/(1 - x) = zeta^2
  }
  double c = 0.0, dc = 0.0;
  if (x < 0) {
    const double u = std::sqrt(-x), q = kPi / u;
    if (q < 700.0) {  // beyond, c < 2 e^-700: zero in double
      const double em = std::expm1(q);
      c = 2.0 / em;
      dc = (em + 1.0) * q / (x * em * em);
    }
  }
  const double dx = 2.0 / (zeta * zeta);
  LoopFactors lf;
  lf.f = 1.0 + c;
  lf.g = std::exp(-h) * (2.0 + c);
  lf.dlnf_dlnzeta = dc / (1.0 + c) * dx;
  lf.dlng_dlnzeta = (-dh + dc / (2.0 + c)) * dx;
  return lf;
}

// ------------------------------------------------------------------------------------------------
ImagingSensitivity ComputeImagingSensitivity(const EarthModel& earth, const Camera& camera,
                                             const ReferenceSample& r) {
  ImagingSensitivity s;
  s.t = r.t;
  s.range = r.range;
  const double f = camera.focal_length, rho = r.range;
  const Eigen::Matrix3d R_IE = earth.R_IE(r.t);
  const Eigen::Vector3d e1 = r.R_IR.col(0);
  const Eigen::Vector3d n_I = R_IE * SurfaceNormal(earth.ellipsoid, r.p_EoT_E);
  // On the reference the camera frame is R, so R_IB = R_IR R_CB.
  const Eigen::Matrix3d R_IB = r.R_IR * camera.R_BC.transpose();
  // sec. 3.4, dr_s = 0: r_p = r_s + l e1 on the surface. A rotation dpsi turns e1 by
  // de1 = dpsi x e1 (eq. (9)) and the point slides along e1 to stay on the surface (n . dr = 0):
  // dr = l (I - e1 n^T/(n . e1)) de1 = -l P [e1]x dpsi.
  const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - e1 * n_I.transpose() / n_I.dot(e1);
  const Eigen::Matrix3d S_I = -rho * P * Skew(e1);
  s.S_B = S_I * R_IB;
  const Eigen::Vector3d w_I = r.R_IR * r.w_IR_R;
  const Eigen::Vector3d W_E = earth.w_IE_I();
  const Eigen::Vector3d r_p0 = R_IE * r.p_EoT_E;
  const Eigen::Vector3d v_rel0 = W_E.cross(r_p0) - r.v_IoS_I - w_I.cross(r.p_ST_I);
  // dV_i = f/rho [((W_E - w) x dr, e_i) + (V_rel0, dpsi x e_i) - (V_rel0, e_i)(e1, dr)/rho
  //        - (dw x rho e1, e_i)] (sec. 3.4; the rate error dw = w_DB in I rotates the line of
  // sight, which gives -f (e1 x e_i, dw)).
  const Eigen::Matrix3d Wx = Skew(W_E - w_I);
  for (int j = 0; j < 2; ++j) {
    const Eigen::Vector3d ei = r.R_IR.col(j + 1);
    const Eigen::RowVector3d g_I = f / rho * (ei.transpose() * Wx * S_I) +
                                   f / rho * ei.cross(v_rel0).transpose() -
                                   f * v_rel0.dot(ei) / (rho * rho) * (e1.transpose() * S_I);
    s.G_psi.row(j) = g_I * R_IB;
    s.G_w.row(j) = -f * e1.cross(ei).transpose() * R_IB;
  }
  s.w_ref_plus_earth = w_I.norm() + W_E.norm();
  return s;
}

}  // namespace acsroute
