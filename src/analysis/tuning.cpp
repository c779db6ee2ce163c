// Gain design for law (7): analytic bounds (sec. 3.3) mapped to imaging quantities (sec. 3.4),
// optimised with NLopt (grid-seeded multistart COBYLA) and Ipopt (smooth epigraph formulation
// with exact first derivatives). Derivations in docs/tuning.md.
#include "acsroute/analysis/tuning.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <coin/IpIpoptApplication.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpTNLP.hpp>
#include <cstdlib>
#include <limits>
#include <mutex>
#include <nlopt.hpp>
#include <stdexcept>

#include "acsroute/math/angles.hpp"
#include "acsroute/models/earth.hpp"

namespace acsroute {
namespace {

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// Sign patterns of the box vertices up to an overall sign (|S (-a)| = |S a|).
constexpr double kVertex[4][3] = {{1, 1, 1}, {1, 1, -1}, {1, -1, 1}, {1, -1, -1}};

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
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

// ------------------------------------------------------------------------------------------------
void TuningOptions::Validate() const {
  CheckInRange("tuning.safety_factor", safety_factor, kSafetyFactorRange);
  CheckInRange("tuning.bandwidth_fraction", bandwidth_fraction, kBandwidthFractionRange);
  CheckInRange("tuning.zeta_min", zeta_min, kZetaRange);
  CheckInRange("tuning.zeta_max", zeta_max, kZetaRange);
  CheckInRange("tuning.k_a_min_Nm", k_a_min, kGainBoundRange);
  CheckInRange("tuning.k_a_max_Nm", k_a_max, kGainBoundRange);
  CheckInRange("tuning.k_omega_min_Nms", k_omega_min, kGainBoundRange);
  CheckInRange("tuning.k_omega_max_Nms", k_omega_max, kGainBoundRange);
  CheckInRange("tuning.agreement_tol", agreement_tol, kAgreementTolRange);
  CheckInRange("tuning.sensitivity_interval_s", sensitivity_interval, kSensitivityIntervalRange);
  // The cross-field rules, worded as the scenario loader words them.
  if (zeta_max < zeta_min)
    throw std::invalid_argument(
        fmt::format("tuning.zeta_max = {}: expected a value >= zeta_min = {}", zeta_max, zeta_min));
  if (k_a_max <= k_a_min)
    throw std::invalid_argument(fmt::format(
        "tuning.k_a_max_Nm = {}: expected a value > k_a_min_Nm = {}", k_a_max, k_a_min));
  if (k_omega_max <= k_omega_min)
    throw std::invalid_argument(
        fmt::format("tuning.k_omega_max_Nms = {}: expected a value > k_omega_min_Nms = {}",
                    k_omega_max, k_omega_min));
  if (solver != "nlopt" && solver != "ipopt" && solver != "both")
    throw std::invalid_argument(
        fmt::format("tuning.solver = \"{}\": expected \"nlopt\", \"ipopt\" or \"both\"", solver));
}

// ------------------------------------------------------------------------------------------------
TuningProblem BuildTuningProblem(const MissionModel& mission, const ReferenceGenerator& gen,
                                 const ReferenceTrajectory& ref, const FeasibilityResult& screen,
                                 const TuningOptions& options) {
  const Spacecraft& spacecraft = mission.spacecraft;
  const DisturbanceModel& disturbances = mission.disturbances;
  const ControllerOptions& control = mission.control;
  const double target_displacement = mission.targets.max_displacement;
  const double target_dV = mission.targets.max_image_velocity_error;
  const double required_margin = mission.targets.required_margin;
  options.Validate();
  if (ref.samples.size() < 2)
    throw std::invalid_argument("BuildTuningProblem: the reference has fewer than two samples");
  if (!(target_displacement > 0) || !(target_dV > 0) || !(required_margin >= 0))
    throw std::invalid_argument("BuildTuningProblem: targets must be > 0 and the margin >= 0");
  TuningProblem pb;
  pb.options = options;
  const Eigen::Matrix3d& J = spacecraft.J_B;
  pb.J_axis = J.diagonal();
  const WheelAssembly& wheels = spacecraft.wheels;
  wheels.Validate();
  const int nw = wheels.size();
  const WheelMatrix P = DistributionMatrix(wheels);
  pb.max_torque = wheels.max_torque;
  pb.feedback_to_wheel = P.cwiseAbs();
  pb.feedforward_torque = WheelVector::Zero(nw);
  for (int j = 0; j < nw; ++j) pb.wheel_names.push_back(WheelName(wheels, j));
  pb.focal_length = spacecraft.camera.focal_length;
  pb.image_velocity = spacecraft.camera.image_velocity;
  pb.control_rate = control.rate;
  pb.target_displacement = target_displacement / (1.0 + required_margin);
  pb.target_dV = target_dV / (1.0 + required_margin);

  // Feed-forward of law (7) along the reference = the exact wheel torque of the screen minus the
  // part that compensates the environment, unless the controller knows it (then it is in the
  // feed-forward). The unknown environment is what the feedback must reject: the envelope.
  const FeasibilitySeries& se = screen.series;
  const std::size_t n = se.t.size();
  std::vector<Eigen::Vector3d> ff(n);
  for (std::size_t k = 0; k < n; ++k) {
    ff[k] = se.wheel_torque_B[k];
    if (!control.disturbances_known) ff[k] += se.disturbance_B[k];
    // Per wheel: the motor torques -P ff of the least-norm distribution (the simulation's).
    pb.feedforward_torque = pb.feedforward_torque.cwiseMax((P * ff[k]).cwiseAbs());
    if (!control.disturbances_known)
      pb.envelope_environment = pb.envelope_environment.cwiseMax(se.disturbance_B[k].cwiseAbs());
  }
  // Zero-order hold: between updates the commanded feed-forward lags the needed one by up to
  // |dM_ff/dt| T (central differences on the screen's grid, docs/tuning.md).
  if (control.rate > 0 && n >= 3) {
    const double T = 1.0 / control.rate;
    for (std::size_t k = 1; k + 1 < n; ++k) {
      const Eigen::Vector3d rate = (ff[k + 1] - ff[k - 1]) / (se.t[k + 1] - se.t[k - 1]);
      pb.envelope_zoh = pb.envelope_zoh.cwiseMax(rate.cwiseAbs() * T);
    }
  }
  // Inertia error: the feed-forward uses J while the body has J + dJ (sec. 3.2, M_in), on the
  // reference (w_rel = 0, A = I).
  const Eigen::Matrix3d& R_BC = spacecraft.camera.R_BC;
  const double dt_ref = ref.samples.size() > 1 ? ref.samples[1].t - ref.samples[0].t : 1.0;
  const std::size_t stride = std::max<std::size_t>(
      1,
      static_cast<std::size_t>(std::lround(options.sensitivity_interval / std::max(dt_ref, 1e-9))));
  for (std::size_t k = 0; k < ref.samples.size(); ++k) {
    const ReferenceSample& r = ref.samples[k];
    const Eigen::Vector3d w = R_BC * r.w_IR_R, wdot = R_BC * r.wdot_IR_R;
    const Eigen::Vector3d Min =
        InertiaErrorTorque_B(disturbances.inertia_error_B, w, Eigen::Vector3d::Zero(),
                             Eigen::Matrix3d::Identity(), w, wdot);
    pb.envelope_inertia_error = pb.envelope_inertia_error.cwiseMax(Min.cwiseAbs());
    if (k % stride == 0 || k + 1 == ref.samples.size())
      pb.sensitivities.push_back(ComputeImagingSensitivity(gen.earth(), gen.camera(), r));
  }
  pb.M_max = options.safety_factor *
             (pb.envelope_environment + pb.envelope_inertia_error + pb.envelope_zoh);
  return pb;
}

// ------------------------------------------------------------------------------------------------
namespace {

/// Per-axis bounds and their log-derivatives with respect to z = (ln k_a, ln k_w).
struct AxisState {
  Eigen::Vector3d a = Eigen::Vector3d::Zero(), w = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 3, 2> da = Eigen::Matrix<double, 3, 2>::Zero();  // d a_i / d z
  Eigen::Matrix<double, 3, 2> dw = Eigen::Matrix<double, 3, 2>::Zero();
  Eigen::Vector3d zeta = Eigen::Vector3d::Zero(), w_n = Eigen::Vector3d::Zero();
};

AxisState Axes(const TuningProblem& pb, double k_a, double k_w) {
  AxisState s;
  for (int i = 0; i < 3; ++i) {
    const double J = pb.J_axis[i], M = pb.M_max[i];
    s.zeta[i] = k_w / (2.0 * std::sqrt(2.0 * k_a * J));
    s.w_n[i] = std::sqrt(2.0 * k_a / J);
    const LoopFactors lf = ComputeLoopFactors(s.zeta[i]);
    // a = M f / (2 k_a), w = M g / sqrt(2 J k_a); ln zeta = ln k_w - ln k_a / 2 + const.
    s.a[i] = M * lf.f / (2.0 * k_a);
    s.w[i] = M * lf.g / std::sqrt(2.0 * J * k_a);
    s.da(i, 0) = s.a[i] * (-1.0 - 0.5 * lf.dlnf_dlnzeta);
    s.da(i, 1) = s.a[i] * lf.dlnf_dlnzeta;
    s.dw(i, 0) = s.w[i] * (-0.5 - 0.5 * lf.dlng_dlnzeta);
    s.dw(i, 1) = s.w[i] * lf.dlng_dlnzeta;
  }
  return s;
}

// Per-sample pieces, each a bound that the constraint compares with its target.
double VertexDisplacement(const ImagingSensitivity& s, int v, const Eigen::Vector3d& a,
                          Eigen::RowVector3d* grad_a) {
  const Eigen::Vector3d av(kVertex[v][0] * a[0], kVertex[v][1] * a[1], kVertex[v][2] * a[2]);
  const Eigen::Vector3d d = s.S_B * av;
  const double norm = d.norm();
  if (grad_a) {
    // d|d|/da = (d/|d|)^T S diag(v).
    *grad_a =
        norm > 0 ? Eigen::RowVector3d(d.transpose() * s.S_B / norm) : Eigen::RowVector3d::Zero();
    for (int i = 0; i < 3; ++i) (*grad_a)[i] *= kVertex[v][i];
  }
  return norm;
}

double SampleDV(const ImagingSensitivity& s, int j, const Eigen::Vector3d& a,
                const Eigen::Vector3d& w) {
  return s.G_psi.row(j).cwiseAbs().dot(a) + s.G_w.row(j).cwiseAbs().dot(w);
}

// Torque budget of wheel j, normalised, with its derivatives in z: the feed-forward plus the
// feedback bound sum_i |P_ji| (2 k_a a_i + k_w w_i); d(2 k_a a)/dz = 2 k_a a e_x + 2 k_a da/dz
// and d(k_w w)/dz = k_w w e_y + k_w dw/dz. For three wheels along the body axes |P| = I.
ConstraintGradient TorqueRow(const TuningProblem& pb, const AxisState& s, double k_a, double k_w,
                             int j) {
  double fa = 0, fw = 0, dx = 0, dy = 0;
  for (int i = 0; i < 3; ++i) {
    const double p = pb.feedback_to_wheel(j, i);
    const double ta = 2.0 * k_a * s.a[i], tw = k_w * s.w[i];
    fa += p * ta;
    fw += p * tw;
    dx += p * (ta + 2.0 * k_a * s.da(i, 0) + k_w * s.dw(i, 0));
    dy += p * (2.0 * k_a * s.da(i, 1) + tw + k_w * s.dw(i, 1));
  }
  const double M = pb.max_torque[j];
  // value + 1 = (feed-forward + attitude part + rate part) / M, summed in that order.
  return {(pb.feedforward_torque[j] + fa + fw) / M - 1.0, dx / M, dy / M};
}

// The torque bound of wheel j [N m]: feed-forward plus the feedback bound (as TorqueRow).
double WheelTorqueBound(const TuningProblem& pb, const AxisState& s, double k_a, double k_w,
                        int j) {
  double fa = 0, fw = 0;
  for (int i = 0; i < 3; ++i) {
    fa += pb.feedback_to_wheel(j, i) * (2.0 * k_a * s.a[i]);
    fw += pb.feedback_to_wheel(j, i) * (k_w * s.w[i]);
  }
  return pb.feedforward_torque[j] + fa + fw;
}

// Constraint layout: displacement, dV_along, dV_cross, one torque row per wheel, bandwidth,
// zeta_min, zeta_max.
constexpr int kFirstTorque = 3;
int NumWheels(const TuningProblem& pb) { return static_cast<int>(pb.max_torque.size()); }
int NumConstraints(const TuningProblem& pb) { return 6 + NumWheels(pb); }
int BandwidthRow(const TuningProblem& pb) { return kFirstTorque + NumWheels(pb); }
bool IsTorqueRow(const TuningProblem& pb, int k) {
  return k >= kFirstTorque && k < kFirstTorque + NumWheels(pb);
}

}  // namespace

namespace {
// Wheel j's name (WheelName, kept in the problem; "1".."N" for a problem built without names).
std::string ProblemWheelName(const TuningProblem& problem, int j) {
  return j < static_cast<int>(problem.wheel_names.size()) ? problem.wheel_names[j]
                                                          : std::to_string(j + 1);
}
}  // namespace

std::vector<std::string> ConstraintNames(const TuningProblem& problem) {
  std::vector<std::string> names = {"displacement", "dV_along", "dV_cross"};
  for (int j = 0; j < NumWheels(problem); ++j)
    names.push_back("torque_" + ProblemWheelName(problem, j));
  for (const char* n : {"bandwidth", "zeta_min", "zeta_max"}) names.push_back(n);
  return names;
}

Prediction Predict(const TuningProblem& problem, double k_a, double k_omega) {
  Prediction p;
  p.k_a = k_a;
  p.k_omega = k_omega;
  const AxisState s = Axes(problem, k_a, k_omega);
  for (int i = 0; i < 3; ++i)
    p.axes[i] = ComputeAxisBounds(problem.J_axis[i], k_a, k_omega, problem.M_max[i]);
  p.max_attitude_error = s.a.norm();
  p.max_rate_error = s.w.norm();
  for (const ImagingSensitivity& se : problem.sensitivities) {
    for (int v = 0; v < 4; ++v)
      p.max_displacement = std::max(p.max_displacement, VertexDisplacement(se, v, s.a, nullptr));
    p.max_dV_along = std::max(p.max_dV_along, SampleDV(se, 0, s.a, s.w));
    p.max_dV_cross = std::max(p.max_dV_cross, SampleDV(se, 1, s.a, s.w));
    // sec. 3.4 simple forms: |dr| ~ rho |dpsi|, |dV2| ~ f |dpsi| (|w0| + |W_E|) + f |dw|,
    // |dV3| ~ the same + V |dpsi|.
    p.max_displacement_paper = std::max(p.max_displacement_paper, se.range * s.a.norm());
    const double common = problem.focal_length * (s.a.norm() * se.w_ref_plus_earth + s.w.norm());
    p.max_dV_along_paper = std::max(p.max_dV_along_paper, common);
    p.max_dV_cross_paper =
        std::max(p.max_dV_cross_paper, common + problem.image_velocity * s.a.norm());
  }
  p.torque = WheelVector::Zero(NumWheels(problem));
  for (int j = 0; j < NumWheels(problem); ++j)
    p.torque[j] = WheelTorqueBound(problem, s, k_a, k_omega, j);
  p.bandwidth = s.w_n.maxCoeff();
  p.zeta_min = s.zeta.minCoeff();
  p.zeta_max = s.zeta.maxCoeff();
  return p;
}

std::vector<double> ConstraintValues(const TuningProblem& problem, const Prediction& p) {
  std::vector<double> c(NumConstraints(problem));
  c[0] = p.max_displacement / problem.target_displacement - 1.0;
  c[1] = p.max_dV_along / problem.target_dV - 1.0;
  c[2] = p.max_dV_cross / problem.target_dV - 1.0;
  for (int j = 0; j < NumWheels(problem); ++j)
    c[kFirstTorque + j] = p.torque[j] / problem.max_torque[j] - 1.0;
  const int b = BandwidthRow(problem);
  c[b] =
      problem.control_rate > 0
          ? p.bandwidth / (problem.options.bandwidth_fraction * 2.0 * kPi * problem.control_rate) -
                1.0
          : -1.0;
  c[b + 1] = problem.options.zeta_min / p.zeta_min - 1.0;
  c[b + 2] = p.zeta_max / problem.options.zeta_max - 1.0;
  return c;
}

std::vector<ConstraintGradient> ConstraintGradients(const TuningProblem& problem, double k_a,
                                                    double k_omega) {
  const AxisState s = Axes(problem, k_a, k_omega);
  std::vector<ConstraintGradient> out(NumConstraints(problem));
  // Active sample of each max (the derivative of the max where the argmax is unique).
  double best_d = -1, best_v[2] = {-1, -1};
  for (const ImagingSensitivity& se : problem.sensitivities) {
    for (int v = 0; v < 4; ++v) {
      Eigen::RowVector3d ga;
      const double d = VertexDisplacement(se, v, s.a, &ga);
      if (d > best_d) {
        best_d = d;
        const Eigen::RowVector2d g = ga * s.da / problem.target_displacement;
        out[0] = {d / problem.target_displacement - 1.0, g[0], g[1]};
      }
    }
    for (int j = 0; j < 2; ++j) {
      const double v = SampleDV(se, j, s.a, s.w);
      if (v > best_v[j]) {
        best_v[j] = v;
        const Eigen::RowVector2d g =
            (se.G_psi.row(j).cwiseAbs() * s.da + se.G_w.row(j).cwiseAbs() * s.dw) /
            problem.target_dV;
        out[1 + j] = {v / problem.target_dV - 1.0, g[0], g[1]};
      }
    }
  }
  for (int j = 0; j < NumWheels(problem); ++j)
    out[kFirstTorque + j] = TorqueRow(problem, s, k_a, k_omega, j);
  // bandwidth: w_n = sqrt(2 k_a / J_min) -> d/dln k_a = w_n / 2.
  const int b = BandwidthRow(problem);
  if (problem.control_rate > 0) {
    const double lim = problem.options.bandwidth_fraction * 2.0 * kPi * problem.control_rate;
    const double wn = s.w_n.maxCoeff();
    out[b] = {wn / lim - 1.0, 0.5 * wn / lim, 0.0};
  } else {
    out[b] = {-1.0, 0.0, 0.0};
  }
  // zeta = k_omega / (2 sqrt(2 k_a J)): d ln zeta = (-1/2, 1).
  const double zmin = s.zeta.minCoeff(), zmax = s.zeta.maxCoeff();
  const double cmin = problem.options.zeta_min / zmin;
  out[b + 1] = {cmin - 1.0, 0.5 * cmin, -cmin};
  const double cmax = zmax / problem.options.zeta_max;
  out[b + 2] = {cmax - 1.0, -0.5 * cmax, cmax};
  return out;
}

// ------------------------------------------------------------------------------------------------
// NLopt: a 24 x 24 scan of the log box (robust to the damping-regime switch, which is the line
// zeta = 1 in log space), then LN_COBYLA from the three best distinct scan points. COBYLA is
// derivative-free, so the kinks of the maxima over samples do not trouble it.
namespace {

struct NloptData {
  const TuningProblem* pb;
  int mode;  // 0: targets as constraints, objective ln k_a + ln k_w; 1: min displacement;
             // 2: min blur; 3: min max(displacement, blur) (targets as objective)
  int evaluations = 0;
  bool skip_torque = false;  // the feed-forward alone exceeds the budget: gains cannot help
};

double Violation(const TuningProblem& pb, const std::vector<double>& c, int mode,
                 bool skip_torque = false) {
  double v = 0;
  for (int k = (mode == 0 ? 0 : kFirstTorque); k < NumConstraints(pb); ++k)
    if (!(skip_torque && IsTorqueRow(pb, k))) v = std::max(v, c[k]);
  return v;
}

double ModeObjective(const TuningProblem& pb, const Prediction& p, int mode, double x, double y) {
  switch (mode) {
    case 0:
      return x + y;
    case 1:
      return p.max_displacement / pb.target_displacement;
    case 2:
      return std::max(p.max_dV_along, p.max_dV_cross) / pb.target_dV;
    default:
      return std::max(p.max_displacement / pb.target_displacement,
                      std::max(p.max_dV_along, p.max_dV_cross) / pb.target_dV);
  }
}

double NloptObjective(unsigned, const double* z, double*, void* data) {
  auto* d = static_cast<NloptData*>(data);
  ++d->evaluations;
  const Prediction p = Predict(*d->pb, std::exp(z[0]), std::exp(z[1]));
  return ModeObjective(*d->pb, p, d->mode, z[0], z[1]);
}

void NloptConstraints(unsigned m, double* result, unsigned, const double* z, double*, void* data) {
  auto* d = static_cast<NloptData*>(data);
  const Prediction p = Predict(*d->pb, std::exp(z[0]), std::exp(z[1]));
  const std::vector<double> c = ConstraintValues(*d->pb, p);
  const int first = d->mode == 0 ? 0 : kFirstTorque;
  for (unsigned k = 0; k < m; ++k) {
    const int idx = first + static_cast<int>(k);
    result[k] = d->skip_torque && IsTorqueRow(*d->pb, idx) ? -1.0 : c[idx];
  }
}

struct NloptRun {
  double x = 0, y = 0, objective = 0, violation = 0;
  nlopt::result status = nlopt::FAILURE;
  int evaluations = 0;
};

NloptRun RunNlopt(const TuningProblem& pb, int mode, bool skip_torque = false) {
  const TuningOptions& o = pb.options;
  const double x0 = std::log(o.k_a_min), x1 = std::log(o.k_a_max);
  const double y0 = std::log(o.k_omega_min), y1 = std::log(o.k_omega_max);
  NloptData data{&pb, mode, 0, skip_torque};
  // Scan: rank by (violation, objective) lexicographically with violation rounded at 1e-12.
  constexpr int kScan = 24;
  struct Cand {
    double x, y, viol, obj;
  };
  std::vector<Cand> cands;
  for (int i = 0; i < kScan; ++i)
    for (int j = 0; j < kScan; ++j) {
      const double x = x0 + (x1 - x0) * (i + 0.5) / kScan, y = y0 + (y1 - y0) * (j + 0.5) / kScan;
      const Prediction p = Predict(pb, std::exp(x), std::exp(y));
      ++data.evaluations;
      cands.push_back(
          {x, y, Violation(pb, ConstraintValues(pb, p), mode), ModeObjective(pb, p, mode, x, y)});
    }
  std::sort(cands.begin(), cands.end(), [](const Cand& a, const Cand& b) {
    if (a.viol > 1e-12 || b.viol > 1e-12) return a.viol < b.viol;
    return a.obj < b.obj;
  });
  const unsigned m = static_cast<unsigned>(NumConstraints(pb) - (mode == 0 ? 0 : kFirstTorque));
  NloptRun best;
  bool have = false;
  const double cell = (x1 - x0) / kScan;
  std::vector<Cand> starts;
  for (const Cand& c : cands) {
    bool distinct = true;
    for (const Cand& s : starts)
      if (std::abs(s.x - c.x) < 2.5 * cell && std::abs(s.y - c.y) < 2.5 * cell) distinct = false;
    if (distinct) starts.push_back(c);
    if (starts.size() == 3) break;
  }
  for (const Cand& st : starts) {
    nlopt::opt opt(nlopt::LN_COBYLA, 2);
    opt.set_lower_bounds({x0, y0});
    opt.set_upper_bounds({x1, y1});
    opt.set_min_objective(NloptObjective, &data);
    opt.add_inequality_mconstraint(NloptConstraints, &data, std::vector<double>(m, 1e-10));
    opt.set_initial_step(0.5 * cell);
    opt.set_xtol_abs(1e-9);
    opt.set_ftol_abs(1e-12);
    opt.set_maxeval(3000);
    std::vector<double> z = {st.x, st.y};
    double fz = 0;
    nlopt::result res;
    try {
      res = opt.optimize(z, fz);
    } catch (const std::exception&) {
      res = nlopt::FAILURE;
    }
    const Prediction p = Predict(pb, std::exp(z[0]), std::exp(z[1]));
    const double viol = Violation(pb, ConstraintValues(pb, p), mode, skip_torque);
    const double obj = ModeObjective(pb, p, mode, z[0], z[1]);
    const bool better = !have || (viol <= 1e-8 && best.violation > 1e-8) ||
                        ((viol <= 1e-8) == (best.violation <= 1e-8) &&
                         (viol <= 1e-8 ? obj < best.objective : viol < best.violation));
    if (better) {
      best = {z[0], z[1], obj, viol, res, 0};
      have = true;
    }
  }
  best.evaluations = data.evaluations;
  return best;
}

const char* NloptStatusText(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS:
      return "success";
    case nlopt::STOPVAL_REACHED:
      return "stopval reached";
    case nlopt::FTOL_REACHED:
      return "ftol reached";
    case nlopt::XTOL_REACHED:
      return "xtol reached";
    case nlopt::MAXEVAL_REACHED:
      return "max evaluations reached";
    case nlopt::MAXTIME_REACHED:
      return "max time reached";
    case nlopt::ROUNDOFF_LIMITED:
      return "roundoff limited";
    case nlopt::FORCED_STOP:
      return "forced stop";
    case nlopt::INVALID_ARGS:
      return "invalid arguments";
    case nlopt::OUT_OF_MEMORY:
      return "out of memory";
    default:
      return "failure";
  }
}

}  // namespace

SolverResult SolveWithNlopt(const TuningProblem& problem) {
  const auto t0 = std::chrono::steady_clock::now();
  const NloptRun r = RunNlopt(problem, 0);
  SolverResult out;
  out.solver = "nlopt";
  out.k_a = std::exp(r.x);
  out.k_omega = std::exp(r.y);
  out.objective = r.x + r.y;
  out.max_violation = r.violation;
  out.iterations = r.evaluations;
  out.success = r.status > 0 && r.violation <= 1e-8;
  out.termination = out.success    ? SolverTermination::kConverged
                    : r.status > 0 ? SolverTermination::kNoFeasiblePoint
                                   : SolverTermination::kSolverFailure;
  out.status = fmt::format("LN_COBYLA multistart: {}{}", NloptStatusText(r.status),
                           r.violation > 1e-8 ? " (no feasible point)" : "");
  out.time_s = Seconds(t0);
  return out;
}

// ------------------------------------------------------------------------------------------------
// Ipopt: min x + y over z = (x, y) = (ln k_a, ln k_w) in the log box, subject to one smooth
// constraint per (sample, vertex) for the displacement, per (sample, direction) for the blur,
// the three torque budgets, and the bandwidth and damping range in their exact linear log form.
// Only the samples that can be active are passed (exchange method: after each solve, every
// sample is checked, and the near-active ones are added if any is violated), so the NLP stays
// small.
namespace {

using Ipopt::Index;
using Ipopt::Number;

struct SampleRef {
  int kind;    // 0 displacement, 1 dV along, 2 dV cross
  int sample;  // index into sensitivities
  int vertex;  // displacement only
};

class TuningNlp final : public Ipopt::TNLP {
 public:
  TuningNlp(const TuningProblem& pb, std::vector<SampleRef> samples, double x_start, double y_start)
      : pb_(pb), samples_(std::move(samples)), x0_(x_start), y0_(y_start) {}

  double x_opt = 0, y_opt = 0;
  Ipopt::SolverReturn status = Ipopt::INTERNAL_ERROR;

  // Fixed rows after the samples: one torque row per wheel, bandwidth (if any), zeta_min,
  // zeta_max.
  Index FixedRows() const { return NumWheels(pb_) + (pb_.control_rate > 0 ? 1 : 0) + 2; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = 2;
    m = static_cast<Index>(samples_.size()) + FixedRows();
    nnz_jac_g = 2 * m;
    nnz_h_lag = 0;  // limited-memory Hessian
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    const TuningOptions& o = pb_.options;
    x_l[0] = std::log(o.k_a_min);
    x_u[0] = std::log(o.k_a_max);
    x_l[1] = std::log(o.k_omega_min);
    x_u[1] = std::log(o.k_omega_max);
    for (Index k = 0; k < m; ++k) {
      g_l[k] = -2e19;
      g_u[k] = 0.0;
    }
    return true;
  }
  bool get_starting_point(Index, bool init_x, Number* x, bool init_z, Number*, Number*, Index,
                          bool init_lambda, Number*) override {
    if (!init_x || init_z || init_lambda) return false;
    x[0] = x0_;
    x[1] = y0_;
    return true;
  }
  bool eval_f(Index, const Number* x, bool, Number& f) override {
    f = x[0] + x[1];
    return true;
  }
  bool eval_grad_f(Index, const Number*, bool, Number* g) override {
    g[0] = g[1] = 1.0;
    return true;
  }
  bool eval_g(Index, const Number* x, bool, Index m, Number* g) override {
    Rows(x, g, nullptr, m);
    return true;
  }
  bool eval_jac_g(Index, const Number* x, bool, Index m, Index, Index* row, Index* col,
                  Number* v) override {
    if (v == nullptr) {
      for (Index k = 0; k < m; ++k) {
        row[2 * k] = row[2 * k + 1] = k;
        col[2 * k] = 0;
        col[2 * k + 1] = 1;
      }
      return true;
    }
    Rows(x, nullptr, v, m);
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn s, Index, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    status = s;
    x_opt = x[0];
    y_opt = x[1];
  }

 private:
  // Values (g) and Jacobian (jac, row-major m x 2) of every row; either may be null.
  void Rows(const Number* z, Number* g, Number* jac, Index m) const {
    const double k_a = std::exp(z[0]), k_w = std::exp(z[1]);
    const AxisState s = Axes(pb_, k_a, k_w);
    Index k = 0;
    auto put = [&](double value, double dx, double dy) {
      if (g) g[k] = value;
      if (jac) {
        jac[2 * k] = dx;
        jac[2 * k + 1] = dy;
      }
      ++k;
    };
    for (const SampleRef& r : samples_) {
      const ImagingSensitivity& se = pb_.sensitivities[r.sample];
      if (r.kind == 0) {
        // (|S D_v a| / D)^2 - 1: smooth (the norm itself is not at a = 0).
        const Eigen::Vector3d av(kVertex[r.vertex][0] * s.a[0], kVertex[r.vertex][1] * s.a[1],
                                 kVertex[r.vertex][2] * s.a[2]);
        const Eigen::Vector3d d = se.S_B * av;
        const double D2 = pb_.target_displacement * pb_.target_displacement;
        Eigen::RowVector3d gd = 2.0 * d.transpose() * se.S_B / D2;
        for (int i = 0; i < 3; ++i) gd[i] *= kVertex[r.vertex][i];
        const Eigen::RowVector2d gz = gd * s.da;
        put(d.squaredNorm() / D2 - 1.0, gz[0], gz[1]);
      } else {
        const int j = r.kind - 1;
        const Eigen::RowVector3d ca = se.G_psi.row(j).cwiseAbs(), cw = se.G_w.row(j).cwiseAbs();
        const Eigen::RowVector2d gz = (ca * s.da + cw * s.dw) / pb_.target_dV;
        put((ca.dot(s.a) + cw.dot(s.w)) / pb_.target_dV - 1.0, gz[0], gz[1]);
      }
    }
    for (int j = 0; j < NumWheels(pb_); ++j) {
      const ConstraintGradient t = TorqueRow(pb_, s, k_a, k_w, j);
      put(t.value, t.d_ln_k_a, t.d_ln_k_omega);
    }
    const double Jmin = pb_.J_axis.minCoeff(), Jmax = pb_.J_axis.maxCoeff();
    if (pb_.control_rate > 0) {
      // ln w_n,max - ln limit = (ln 2 + x - ln J_min)/2 - ln limit: linear.
      const double lim = pb_.options.bandwidth_fraction * 2.0 * kPi * pb_.control_rate;
      put(0.5 * (std::log(2.0) + z[0] - std::log(Jmin)) - std::log(lim), 0.5, 0.0);
    }
    // ln zeta_i = y - x/2 - ln(2 sqrt(2 J_i)): the smallest at J_max, the largest at J_min.
    const double lz_min = z[1] - 0.5 * z[0] - std::log(2.0 * std::sqrt(2.0 * Jmax));
    const double lz_max = z[1] - 0.5 * z[0] - std::log(2.0 * std::sqrt(2.0 * Jmin));
    put(std::log(pb_.options.zeta_min) - lz_min, 0.5, -1.0);
    put(lz_max - std::log(pb_.options.zeta_max), -0.5, 1.0);
    (void)m;
  }

  const TuningProblem& pb_;
  std::vector<SampleRef> samples_;
  double x0_, y0_;
};

const char* IpoptStatusText(Ipopt::SolverReturn s) {
  switch (s) {
    case Ipopt::SUCCESS:
      return "Optimal Solution Found (KKT conditions met to tol)";
    case Ipopt::STOP_AT_ACCEPTABLE_POINT:
      return "Solved To Acceptable Level";
    case Ipopt::LOCAL_INFEASIBILITY:
      return "Converged to a locally infeasible point (targets unreachable)";
    case Ipopt::MAXITER_EXCEEDED:
      return "Maximum Number of Iterations Exceeded";
    case Ipopt::STOP_AT_TINY_STEP:
      return "Search Direction is becoming Too Small";
    case Ipopt::DIVERGING_ITERATES:
      return "Iterates diverging";
    case Ipopt::RESTORATION_FAILURE:
      return "Restoration Failed";
    case Ipopt::ERROR_IN_STEP_COMPUTATION:
      return "Error in step computation";
    case Ipopt::INVALID_NUMBER_DETECTED:
      return "Invalid number in NLP function or derivative detected";
    default:
      return "Ipopt failure";
  }
}

// Adds the samples that can be active at (k_a, k_w): for each family (displacement per vertex,
// blur per direction), the local maxima in time whose value is within 10% of the family
// maximum. The exchange loop in SolveWithIpopt calls it again whenever a solution violates the
// constraint of a sample outside the set.
void AddNearActive(const TuningProblem& pb, double k_a, double k_w, std::vector<SampleRef>* set) {
  const AxisState s = Axes(pb, k_a, k_w);
  const int n = static_cast<int>(pb.sensitivities.size());
  auto add = [&](SampleRef r) {
    for (const SampleRef& q : *set)
      if (q.kind == r.kind && q.sample == r.sample && q.vertex == r.vertex) return;
    set->push_back(r);
  };
  // 6 families: 4 displacement vertices, 2 blur directions.
  std::vector<double> val(n);
  for (int fam = 0; fam < 6; ++fam) {
    double vmax = 0;
    for (int k = 0; k < n; ++k) {
      const ImagingSensitivity& se = pb.sensitivities[k];
      val[k] =
          fam < 4 ? VertexDisplacement(se, fam, s.a, nullptr) : SampleDV(se, fam - 4, s.a, s.w);
      vmax = std::max(vmax, val[k]);
    }
    if (!(vmax > 0)) continue;
    for (int k = 0; k < n; ++k) {
      const bool local_max =
          (k == 0 || val[k] >= val[k - 1]) && (k + 1 == n || val[k] >= val[k + 1]);
      if (local_max && val[k] >= 0.9 * vmax)
        add(fam < 4 ? SampleRef{0, k, fam} : SampleRef{fam - 3, k, 0});
    }
  }
}

}  // namespace

SolverResult SolveWithIpopt(const TuningProblem& problem) {
  const auto t0 = std::chrono::steady_clock::now();
  const TuningOptions& o = problem.options;
  SolverResult out;
  out.solver = "ipopt";
  // Independent start (not NLopt's answer): the pointing target met with f = 1 on the worst
  // axis, i.e. k_a = M_max / (2 a_target) with a_target = D / max range, at zeta = 0.7.
  double max_range = 0;
  for (const ImagingSensitivity& s : problem.sensitivities)
    max_range = std::max(max_range, s.range);
  const double a_target = problem.target_displacement / std::max(max_range, 1.0);
  double k_a0 = std::max(problem.M_max.maxCoeff(), 1e-12) / (2.0 * a_target);
  k_a0 = std::clamp(k_a0, o.k_a_min * 10, o.k_a_max / 10);
  double k_w0 = 2.0 * 0.7 * std::sqrt(2.0 * k_a0 * problem.J_axis.maxCoeff());
  k_w0 = std::clamp(k_w0, o.k_omega_min * 10, o.k_omega_max / 10);

  // One Ipopt solve at a time in the process: its linear solver MUMPS (Debian's sequential
  // build, fake-MPI global state) is not thread-safe, and batch/gains evaluate candidates on
  // several threads (coin-or/Ipopt#733; Ipopt >= 3.14 takes this lock itself). A solve takes
  // milliseconds, so the lock costs little.
  static std::mutex ipopt_mutex;
  const std::lock_guard<std::mutex> ipopt_lock(ipopt_mutex);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Options()->SetNumericValue("tol", 1e-10);
  app->Options()->SetNumericValue("constr_viol_tol", 1e-10);
  app->Options()->SetIntegerValue("max_iter", 200);
  // Ipopt relaxes g <= 0 by bound_relax_factor (default 1e-8) internally; 1e-11 keeps the
  // returned point within the 1e-8 acceptance threshold with room to spare.
  app->Options()->SetNumericValue("bound_relax_factor", 1e-11);
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    out.status = "Ipopt initialisation failed";
    out.time_s = Seconds(t0);
    return out;
  }
  std::vector<SampleRef> set;
  AddNearActive(problem, k_a0, k_w0, &set);
  double x = std::log(k_a0), y = std::log(k_w0);
  Ipopt::SolverReturn status = Ipopt::INTERNAL_ERROR;
  int iterations = 0;
  for (int round = 0; round < 8; ++round) {
    Ipopt::SmartPtr<TuningNlp> nlp = new TuningNlp(problem, set, x, y);
    app->OptimizeTNLP(nlp);
    if (Ipopt::IsValid(app->Statistics())) iterations += app->Statistics()->IterationCount();
    status = nlp->status;
    x = nlp->x_opt;
    y = nlp->y_opt;
    // Exchange-method termination: the solution of the subset problem is optimal for the full
    // one when it meets the constraints of every sample (a relaxation's optimum that is feasible
    // for the original). Otherwise add the samples near-active there and solve again.
    const std::vector<double> all =
        ConstraintValues(problem, Predict(problem, std::exp(x), std::exp(y)));
    if (std::max({all[0], all[1], all[2]}) <= 1e-10) break;
    const std::size_t before = set.size();
    AddNearActive(problem, std::exp(x), std::exp(y), &set);
    if (set.size() == before) break;  // nothing new to add: the violation is the NLP's own
  }
  out.k_a = std::exp(x);
  out.k_omega = std::exp(y);
  out.objective = x + y;
  const std::vector<double> c = ConstraintValues(problem, Predict(problem, out.k_a, out.k_omega));
  out.max_violation = std::max(0.0, *std::max_element(c.begin(), c.end()));
  out.iterations = iterations;
  out.status = IpoptStatusText(status);
  const bool converged = status == Ipopt::SUCCESS || status == Ipopt::STOP_AT_ACCEPTABLE_POINT;
  out.success = converged && out.max_violation <= 1e-8;
  out.termination = out.success ? SolverTermination::kConverged
                    : converged || status == Ipopt::LOCAL_INFEASIBILITY
                        ? SolverTermination::kNoFeasiblePoint
                        : SolverTermination::kSolverFailure;
  out.time_s = Seconds(t0);
  return out;
}

// ------------------------------------------------------------------------------------------------
namespace {

std::vector<std::string> Binding(const TuningProblem& pb, double k_a, double k_w, int first) {
  const std::vector<double> c = ConstraintValues(pb, Predict(pb, k_a, k_w));
  std::vector<std::string> names;
  // Active: within 1e-6 of its limit (the solvers stop at 1e-9..1e-10 in z; a constraint with a
  // log-slope of O(1) moves by the same amount).
  const std::vector<std::string> all = ConstraintNames(pb);
  for (int k = first; k < NumConstraints(pb); ++k)
    if (c[k] > -1e-6) names.push_back(all[k]);
  const TuningOptions& o = pb.options;
  auto at = [](double v, double b) { return std::abs(std::log(v / b)) < 1e-6; };
  if (at(k_a, o.k_a_min)) names.push_back("k_a_min");
  if (at(k_a, o.k_a_max)) names.push_back("k_a_max");
  if (at(k_w, o.k_omega_min)) names.push_back("k_omega_min");
  if (at(k_w, o.k_omega_max)) names.push_back("k_omega_max");
  return names;
}

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
  return s.empty() ? "none" : s;
}

}  // namespace

const char* SolverTerminationName(SolverTermination t) {
  switch (t) {
    case SolverTermination::kConverged:
      return "converged";
    case SolverTermination::kNoFeasiblePoint:
      return "no_feasible_point";
    case SolverTermination::kSolverFailure:
      return "solver_failure";
  }
  return "solver_failure";  // unreachable: every enumerator is handled above
}

const char* TuneOutcomeName(TuneOutcome o) {
  switch (o) {
    case TuneOutcome::kTargetsMet:
      return "targets_met";
    case TuneOutcome::kFeedForwardExceedsTorque:
      return "feed_forward_exceeds_torque";
    case TuneOutcome::kHardConstraintsViolated:
      return "hard_constraints_violated";
    case TuneOutcome::kTargetsUnreachable:
      return "targets_unreachable";
  }
  return "targets_unreachable";  // unreachable
}

TuningResult TuneGains(const TuningProblem& problem) {
  TuningResult res;
  // The torque budget cannot be met by any gains when the feed-forward alone exceeds it (the
  // feedback bound only adds to it): say so instead of letting the solvers search.
  int ff_axis = -1;  // the wheel whose feed-forward alone exceeds its limit the most
  for (int j = 0; j < NumWheels(problem); ++j)
    if (problem.feedforward_torque[j] >= problem.max_torque[j] &&
        (ff_axis < 0 || problem.feedforward_torque[j] / problem.max_torque[j] >
                            problem.feedforward_torque[ff_axis] / problem.max_torque[ff_axis]))
      ff_axis = j;
  if (ff_axis >= 0) {
    // Gains for the confirmation run: the softest that would meet the targets were the wheels
    // strong enough (the nominal design), else those minimising the bounds; never the stiffest
    // loop, which would only saturate the wheels harder.
    NloptRun both = RunNlopt(problem, 0, true);
    if (both.violation > 1e-8) both = RunNlopt(problem, 3, true);
    res.feasible = false;
    res.outcome = TuneOutcome::kFeedForwardExceedsTorque;
    res.solvers_agree = true;
    res.agreement = "solvers not run: no gains can meet the torque budget";
    res.k_a = std::exp(both.x);
    res.k_omega = std::exp(both.y);
    res.predicted = Predict(problem, res.k_a, res.k_omega);
    res.binding = {ConstraintNames(problem)[kFirstTorque + ff_axis]};
    res.verdict = fmt::format(
        "no gains can meet the torque budget: the feed-forward along the reference alone needs "
        "{:.4g} N m on wheel {} against {:.4g} N m available (route infeasible for "
        "torque); the gains shown are the softest that would meet the targets with enough torque",
        problem.feedforward_torque[ff_axis], ProblemWheelName(problem, ff_axis),
        problem.max_torque[ff_axis]);
    return res;
  }
  const std::string& which = problem.options.solver;
  if (which == "nlopt" || which == "both") res.solvers.push_back(SolveWithNlopt(problem));
  if (which == "ipopt" || which == "both") res.solvers.push_back(SolveWithIpopt(problem));
  const SolverResult* best = nullptr;
  for (const SolverResult& s : res.solvers)
    if (s.success && (!best || s.objective < best->objective)) best = &s;
  res.feasible = best != nullptr;
  if (res.solvers.size() == 2) {
    const SolverResult &a = res.solvers[0], &b = res.solvers[1];
    if (a.success && b.success) {
      const double dx = std::abs(std::log(a.k_a / b.k_a)),
                   dy = std::abs(std::log(a.k_omega / b.k_omega));
      res.solvers_agree =
          dx <= problem.options.agreement_tol && dy <= problem.options.agreement_tol;
      res.agreement = fmt::format(
          "NLopt and Ipopt {}: k_a differ by {:.2g}%, k_omega by {:.2g}% (tolerance {:.2g}%)",
          res.solvers_agree ? "agree" : "DISAGREE", 100 * std::expm1(dx), 100 * std::expm1(dy),
          100 * std::expm1(problem.options.agreement_tol));
    } else if (a.success != b.success) {
      res.solvers_agree = false;
      res.agreement =
          fmt::format("only {} found a feasible point ({}: {})", a.success ? "NLopt" : "Ipopt",
                      a.success ? "Ipopt" : "NLopt", a.success ? b.status : a.status);
    } else {
      res.solvers_agree = true;
      res.agreement = "neither solver found gains meeting the targets (they agree)";
    }
  } else {
    res.agreement = fmt::format("single solver ({})", which);
  }
  if (best) {
    res.outcome = TuneOutcome::kTargetsMet;
    res.k_a = best->k_a;
    res.k_omega = best->k_omega;
    res.binding = Binding(problem, res.k_a, res.k_omega, 0);
    res.predicted = Predict(problem, res.k_a, res.k_omega);
    res.verdict = fmt::format(
        "targets met: k_a = {:.4g} N m, k_omega = {:.4g} N m s (w_n {:.3g}-{:.3g} rad/s, zeta "
        "{:.3g}-{:.3g}); binding: {}",
        res.k_a, res.k_omega,
        res.predicted.axes[0].w_n < res.predicted.axes[2].w_n ? res.predicted.axes[0].w_n
                                                              : res.predicted.axes[2].w_n,
        res.predicted.bandwidth, res.predicted.zeta_min, res.predicted.zeta_max, Join(res.binding));
    return res;
  }
  // Unreachable: best pointing, best blur, and a compromise within the hard constraints.
  const NloptRun point = RunNlopt(problem, 1), blur = RunNlopt(problem, 2),
                 both = RunNlopt(problem, 3);
  const bool hard_ok = both.violation <= 1e-8;
  if (point.violation <= 1e-8) {
    res.best_displacement = Predict(problem, std::exp(point.x), std::exp(point.y)).max_displacement;
    res.best_displacement_binding = Join(Binding(problem, std::exp(point.x), std::exp(point.y), 3));
  }
  if (blur.violation <= 1e-8) {
    const Prediction p = Predict(problem, std::exp(blur.x), std::exp(blur.y));
    res.best_dV = std::max(p.max_dV_along, p.max_dV_cross);
    res.best_dV_binding = Join(Binding(problem, std::exp(blur.x), std::exp(blur.y), 3));
  }
  res.k_a = std::exp(both.x);
  res.k_omega = std::exp(both.y);
  res.predicted = Predict(problem, res.k_a, res.k_omega);
  const std::vector<double> c = ConstraintValues(problem, res.predicted);
  int worst = 0;
  for (int k = 0; k < NumConstraints(problem); ++k)
    if (c[k] > c[worst]) worst = k;
  const std::vector<std::string> names = ConstraintNames(problem);
  res.binding = {names[worst]};
  res.outcome = hard_ok ? TuneOutcome::kTargetsUnreachable : TuneOutcome::kHardConstraintsViolated;
  if (!hard_ok) {
    res.verdict = fmt::format(
        "no gains meet the hard constraints (torque budget, bandwidth, damping): the least "
        "violated is {} at {:+.3g}%",
        names[worst], 100 * c[worst]);
  } else {
    res.verdict = fmt::format(
        "targets unreachable within the torque budget, bandwidth and damping range: best "
        "displacement {:.4g} m (target {:.4g} m; limited by {}), best image-velocity error "
        "{:.4g} m/s (target {:.4g} m/s; limited by {})",
        res.best_displacement.value_or(0.0), problem.target_displacement,
        res.best_displacement_binding, res.best_dV.value_or(0.0), problem.target_dV,
        res.best_dV_binding);
  }
  return res;
}

}  // namespace acsroute
