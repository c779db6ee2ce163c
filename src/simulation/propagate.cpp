#include "acsroute/simulation/propagate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "acsroute/math/integrators.hpp"
#include "acsroute/simulation/simulation.hpp"

namespace acsroute {

const char* AttitudeFrameName(AttitudeFrame frame) {
  return frame == AttitudeFrame::kInertial ? "inertial" : "lvlh";
}

const char* EulerSequenceName(EulerSequence seq) {
  return seq == EulerSequence::k231 ? "231" : "321";
}

Eigen::Matrix3d LvlhRotation_IL(const OrbitState& s) {
  const Eigen::Vector3d n = s.p_IoS_I.cross(s.v_IoS_I);
  if (!(n.norm() > 0.0))
    throw std::invalid_argument("LVLH frame: position and velocity are parallel (no orbit plane)");
  Eigen::Matrix3d R;
  R.col(2) = -s.p_IoS_I.normalized();
  R.col(1) = -n.normalized();
  R.col(0) = R.col(1).cross(R.col(2));
  return R;
}

Eigen::Vector3d LvlhRate_IL_I(const OrbitState& s) {
  return s.p_IoS_I.cross(s.v_IoS_I) / s.p_IoS_I.squaredNorm();
}

Eigen::Matrix3d RotationFromEuler(EulerSequence seq, const Eigen::Vector3d& a) {
  if (seq == EulerSequence::k231) return RotationFromEuler231(a);
  // Passive elementary rotations: R1(a1) R2(a2) R3(a3), as the product of AngleAxis rotations
  // (active) transposed: R_BF = (Rz(a3) Ry(a2) Rx(a1))^T.
  const Eigen::Matrix3d active = (Eigen::AngleAxisd(a.z(), Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(a.y(), Eigen::Vector3d::UnitY()) *
                                  Eigen::AngleAxisd(a.x(), Eigen::Vector3d::UnitX()))
                                     .toRotationMatrix();
  return active.transpose();
}

Eigen::Vector3d EulerAngles(EulerSequence seq, const Eigen::Matrix3d& R) {
  if (seq == EulerSequence::k231) return EulerAngles231(R);
  // R1(a1) R2(a2) R3(a3): r01 = cos a2 sin a3, r00 = cos a2 cos a3, r02 = -sin a2,
  // r12 = sin a1 cos a2, r22 = cos a1 cos a2.
  const double a2 = std::asin(std::clamp(-R(0, 2), -1.0, 1.0));
  const double a3 = std::atan2(R(0, 1), R(0, 0));
  const double a1 = std::atan2(R(1, 2), R(2, 2));
  return {a1, a2, a3};
}

void PropagationOptions::Validate() const {
  CheckInRange("propagation.start_s", start, kStartRange);
  if (!std::isnan(duration)) CheckInRange("propagation.duration_s", duration, kDurationRange);
  CheckInRange("propagation.step_s", step, kStepRange);
  CheckInRange("propagation.output_interval_s", output_interval, kOutputIntervalRange);
  const double qn = q_FB.coeffs().norm();
  if (!q_FB.coeffs().allFinite() || std::abs(qn - 1.0) > 1e-6)
    throw std::invalid_argument(fmt::format(
        "propagation.q_FB_wxyz: expected a unit quaternion (norm within 1e-6 of 1), norm {}", qn));
  if (!w_FB_B.allFinite())
    throw std::invalid_argument("propagation.rate_rad_s: expected finite numbers");
  if (!wheel_momenta.allFinite())
    throw std::invalid_argument("propagation.wheel_momenta_Nms: expected finite numbers");
  work.Validate();
}

double PropagationOptions::EstimateSteps(double span) const {
  const double whole = std::floor(span / output_interval + 1e-9);
  const double rest = span - whole * output_interval;
  const double per = std::max(1.0, std::ceil(output_interval / step - 1e-9));
  const double last = rest > 1e-9 * output_interval ? std::ceil(rest / step - 1e-9) : 0.0;
  return whole * per + last;
}

void PropagationOptions::CheckSteps(double span) const {
  CheckWork("the propagation", EstimateSteps(span), "RK4 steps",
            fmt::format("span {:.6g} s / propagation.step_s {:.6g} s", span, step),
            work.max_simulation_steps, "limits.max_simulation_steps",
            "raise propagation.step_s, shorten propagation.duration_s or raise the limit");
}

PlantState InitialPropagationState(const PropagationModel& m, const PropagationOptions& o) {
  const int nw = m.spacecraft.wheels.size();
  PlantState x;
  if (o.wheel_momenta.size() == 0) {
    x.h = WheelVector::Zero(nw);
  } else if (o.wheel_momenta.size() != nw) {
    throw std::invalid_argument(fmt::format(
        "propagation.wheel_momenta_Nms: {} momenta for {} wheels", o.wheel_momenta.size(), nw));
  } else {
    x.h = o.wheel_momenta;
  }
  const Eigen::Matrix3d R_FB = o.q_FB.normalized().toRotationMatrix();
  Eigen::Matrix3d R_IF = Eigen::Matrix3d::Identity();
  Eigen::Vector3d w_IF_I = Eigen::Vector3d::Zero();
  if (o.frame == AttitudeFrame::kLvlh) {
    const OrbitState s = m.orbit.StateAt(o.start);
    R_IF = LvlhRotation_IL(s);
    w_IF_I = LvlhRate_IL_I(s);
  }
  const Eigen::Matrix3d R_IB = R_IF * R_FB;
  x.q_IB = Eigen::Quaterniond(R_IB).normalized();
  x.w_IB_B = o.w_FB_B + R_IB.transpose() * w_IF_I;
  return x;
}

PropagationSummary Propagate(const PropagationModel& m, const PropagationOptions& options,
                             const std::function<void(const PropagationRow&)>& on_row) {
  options.Validate();
  m.spacecraft.wheels.Validate();
  const double span = std::isnan(options.duration) ? m.orbit.period() : options.duration;
  CheckInRange("propagation.duration_s", span, PropagationOptions::kDurationRange);
  options.CheckSteps(span);

  const EarthModel& earth = m.earth;
  const Orbit& orbit = m.orbit;
  const DisturbanceModel& dist = m.disturbances;
  const WheelAxes& axes = m.spacecraft.wheels.axes_B;
  const int nw = m.spacecraft.wheels.size();
  // The plant has J + dJ. EnvironmentalTorques adds dJ to the J it is given, so it gets the
  // nominal J (the gravity gradient then acts on J + dJ, once), as in Simulate.
  const Eigen::Matrix3d& J_nom = m.spacecraft.J_B;
  const Eigen::Matrix3d J_true = J_nom + dist.inertia_error_B;
  const Eigen::Matrix3d J_true_inv = J_true.inverse();
  const WheelVector tau = WheelVector::Zero(nw);

  PropagationSummary sum;
  sum.t_start = options.start;
  sum.t_end = options.start + span;
  PlantState x = InitialPropagationState(m, options);
  sum.initial = x;
  sum.H0_I = TotalMomentum_I(J_true, axes, x);
  sum.energy0 = BodyKineticEnergy(J_true, x);
  sum.max_rate = x.w_IB_B.norm();

  // The attitude-independent environment depends on t only: RK4 needs it at t, t + h/2 (twice)
  // and t + h, and the next step starts at t + h, so two cached times halve the work.
  struct EnvCache {
    double t = NAN;
    EnvironmentState env;
  };
  std::array<EnvCache, 2> env_cache;
  int env_next = 0;
  auto environment = [&](double t) -> const EnvironmentState& {
    for (const EnvCache& c : env_cache)
      if (c.t == t) return c.env;
    EnvCache& c = env_cache[env_next];
    env_next ^= 1;
    const OrbitState os = orbit.StateAt(t);
    c.t = t;
    c.env = EnvironmentAt(dist, earth, os.p_IoS_I, os.v_IoS_I, t);
    return c.env;
  };
  auto rates = [&](double t, const PlantVector& v) {
    const PlantState s = Unpack(v, nw);
    const Eigen::Matrix3d R_BI = s.q_IB.toRotationMatrix().transpose();
    const Eigen::Vector3d M =
        EnvironmentalTorques(dist, earth, J_nom, R_BI, environment(t)).total_B();
    return PackRates(PlantDerivative(J_true, J_true_inv, axes, s, tau, M));
  };

  auto make_row = [&](double t, const PlantState& s) {
    PropagationRow row;
    row.t = t;
    row.q_IB = s.q_IB;
    row.w_IB_B = s.w_IB_B;
    const OrbitState os = orbit.StateAt(t);
    const Eigen::Matrix3d R_IB = s.q_IB.toRotationMatrix();
    const Eigen::Matrix3d R_BL = R_IB.transpose() * LvlhRotation_IL(os);
    row.euler_321_BL = EulerAngles(EulerSequence::k321, R_BL);
    row.w_LB_B = s.w_IB_B - R_IB.transpose() * LvlhRate_IL_I(os);
    row.h = s.h;
    row.H_I = TotalMomentum_I(J_true, axes, s);
    row.kinetic_energy = BodyKineticEnergy(J_true, s);
    const DisturbanceTorques d =
        EnvironmentalTorques(dist, earth, J_nom, R_IB.transpose(),
                             EnvironmentAt(dist, earth, os.p_IoS_I, os.v_IoS_I, t));
    row.gravity_gradient_B = d.gravity_gradient_B;
    row.aerodynamic_B = d.aerodynamic_B;
    return row;
  };
  auto emit = [&](double t, const PlantState& s) {
    ++sum.rows;
    if (on_row) on_row(make_row(t, s));
  };

  auto track = [&](const PlantState& s) {
    sum.max_rate = std::max(sum.max_rate, s.w_IB_B.norm());
    sum.max_momentum_drift =
        std::max(sum.max_momentum_drift, (TotalMomentum_I(J_true, axes, s) - sum.H0_I).norm());
    sum.max_energy_drift =
        std::max(sum.max_energy_drift, std::abs(BodyKineticEnergy(J_true, s) - sum.energy0));
  };

  // Whole output intervals of n_sub equal steps, then the rest of the span in equal steps.
  const double interval = options.output_interval;
  const double cap = WorkLimits::kCapRange.hi;
  const auto whole = static_cast<long>(std::clamp(std::floor(span / interval + 1e-9), 0.0, cap));
  const double rest = span - static_cast<double>(whole) * interval;
  const auto n_sub =
      static_cast<long>(std::clamp(std::ceil(interval / options.step - 1e-9), 1.0, cap));
  const auto n_last =
      rest > 1e-9 * interval
          ? static_cast<long>(std::clamp(std::ceil(rest / options.step - 1e-9), 1.0, cap))
          : 0L;
  const double t0 = options.start;
  PlantVector v = Pack(x);
  emit(t0, x);
  auto run = [&](double t_from, long n, double h) {
    for (long j = 0; j < n; ++j) {
      v = Rk4Step(rates, t_from + static_cast<double>(j) * h, v, h);
      x = Unpack(v, nw);
      v = Pack(x);  // back on the unit sphere after every step, as Simulate does
      track(x);
    }
    sum.steps += n;
  };
  for (long k = 0; k < whole; ++k) {
    const double tk = t0 + static_cast<double>(k) * interval;
    run(tk, n_sub, interval / static_cast<double>(n_sub));
    if (k + 1 < whole || n_last > 0) emit(t0 + static_cast<double>(k + 1) * interval, x);
  }
  if (n_last > 0)
    run(t0 + static_cast<double>(whole) * interval, n_last, rest / static_cast<double>(n_last));
  emit(sum.t_end, x);
  sum.final = x;
  sum.final_row = make_row(sum.t_end, x);
  sum.H_final_I = TotalMomentum_I(J_true, axes, x);
  sum.energy_final = BodyKineticEnergy(J_true, x);
  return sum;
}

}  // namespace acsroute
