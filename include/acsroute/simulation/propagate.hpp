#pragma once
/// @file propagate.hpp
/// Open-loop attitude propagation (issue 15, `acsroute propagate`): the plant of dynamics.hpp
/// (rigid body with reaction wheels) from a given initial attitude and rate, under the
/// environmental torques of disturbances.hpp (gravity gradient and aerodynamics, with the
/// plant's true inertia J + dJ) and no control: the motors apply no torque (tau = 0), so the
/// wheels hold their initial momenta. No route and no reference motion are needed. Fixed-step
/// RK4; output rows are streamed through a callback and the run keeps O(1) state whatever its
/// span. Layer: simulation. Method and frames: docs/propagation.md.
///
/// Frames (math/notation.hpp): I inertial, B body, and L the local-vertical local-horizontal
/// frame of the satellite's orbit (LVLH, the convention of NASA 42 and of CCSDS attitude
/// messages), at the satellite state p = p_IoS_I, v = v_IoS_I:
///   z_L = -p / |p|                  towards the Earth's centre (nadir, geocentric)
///   y_L = -(p x v) / |p x v|        along the negative orbit normal
///   x_L = y_L x z_L                 completes the right-handed triad; along v on a circle
/// L turns relative to I at w_IL_I = (p x v) / |p|^2 (two-body motion keeps the orbit normal
/// fixed): on a circular orbit w_IL_L = (0, -n, 0), n the mean motion.

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <string>

#include "acsroute/math/range.hpp"
#include "acsroute/math/work_limits.hpp"
#include "acsroute/models/disturbances.hpp"
#include "acsroute/models/earth.hpp"
#include "acsroute/models/orbit.hpp"
#include "acsroute/models/spacecraft.hpp"
#include "acsroute/simulation/dynamics.hpp"

namespace acsroute {

/// The frame F an initial attitude (q_FB) and rate (w_FB_B) are given relative to.
enum class AttitudeFrame { kInertial, kLvlh };
/// "inertial" or "lvlh" (the scenario's "propagation.frame" values).
const char* AttitudeFrameName(AttitudeFrame frame);

/// R_IL: the LVLH frame of the orbit state s (columns x_L, y_L, z_L in I; see the file comment).
/// Throws std::invalid_argument when p and v are parallel (no orbit plane).
Eigen::Matrix3d LvlhRotation_IL(const OrbitState& s);
/// w_IL_I = (p x v) / |p|^2 [rad/s]: the LVLH frame's angular velocity relative to I, in I.
Eigen::Vector3d LvlhRate_IL_I(const OrbitState& s);

/// Euler-angle sequences of a rotation R_BF (B components from F components), both written with
/// the angles indexed by the axis they turn about, (a1, a2, a3) about x, y, z, and the paper's
/// passive elementary rotations Rk (rows are the new axes):
///   k231: R_BF = R1(a1) R3(a3) R2(a2)   first a2 about y, then a3 about z, then a1 about x
///         (the paper's sec. 3.2 sequence, EulerAngles231 of simulation.hpp)
///   k321: R_BF = R1(a1) R2(a2) R3(a3)   yaw a3 about z, pitch a2 about y, roll a1 about x
enum class EulerSequence { k231, k321 };
/// "231" or "321".
const char* EulerSequenceName(EulerSequence seq);
/// R_BF from the angles (a1, a2, a3) [rad] of `seq`.
Eigen::Matrix3d RotationFromEuler(EulerSequence seq, const Eigen::Vector3d& angles);
/// The angles (a1, a2, a3) [rad] of `seq` of R_BF (inverse of RotationFromEuler away from the
/// sequence's singularity: the middle angle in [-pi/2, pi/2], the others in (-pi, pi]).
Eigen::Vector3d EulerAngles(EulerSequence seq, const Eigen::Matrix3d& R_BF);

/// Options of an open-loop propagation (scenario section "propagation", docs/propagation.md).
struct PropagationOptions {
  /// The frame F of the initial attitude and rate. "propagation.frame" ("lvlh" | "inertial").
  AttitudeFrame frame = AttitudeFrame::kLvlh;
  /// Initial attitude q_FB (the rotation R_FB, B components to F components); identity: body
  /// axes along F's. "propagation.q_FB_wxyz" or "propagation.euler_deg" with
  /// "propagation.euler_sequence". Must be a unit quaternion (norm within 1e-6 of 1).
  Eigen::Quaterniond q_FB = Eigen::Quaterniond::Identity();
  /// [rad/s] initial rate of B relative to F, in B: w_FB_B. Zero with frame L: the body turns
  /// with the orbital frame (w_IB_B = R_BL w_IL_L). "propagation.rate_rad_s".
  Eigen::Vector3d w_FB_B = Eigen::Vector3d::Zero();
  /// [N m s] wheel momenta about their axes, one per wheel of the assembly, held constant
  /// (tau = 0); empty: all zero. "propagation.wheel_momenta_Nms".
  WheelVector wheel_momenta;
  /// [s] start time from the scenario epoch (the orbit and the Earth's rotation at t = start).
  /// "propagation.start_s".
  double start = 0.0;
  static constexpr Range kStartRange = Range::Closed(-1e9, 1e9);
  /// [s] span; NaN (key absent): one orbit period. "propagation.duration_s" (or --duration).
  double duration = NAN;
  static constexpr Range kDurationRange = Range::OpenClosed(0, 1e9);
  /// [s] RK4 step (the steps of each output interval are equal and at most this long). 0.1 s:
  /// RK4's local error (|w| h)^5 / 120 is 8e-13 per step at |w| = 0.1 rad/s, ~1e-7 rad over
  /// 1e5 steps of fast tumbling and rounding-level at orbital rates (n h ~ 1e-4).
  /// "propagation.step_s".
  double step = 0.1;
  static constexpr Range kStepRange = Range::Closed(1e-6, 100);
  /// [s] spacing of the output rows (the last row is at the span's end). 1 s.
  /// "propagation.output_interval_s".
  double output_interval = 1.0;
  static constexpr Range kOutputIntervalRange = Range::Closed(1e-3, 1e6);
  /// Caps on the run's work: Propagate checks work.max_simulation_steps ("limits.*").
  WorkLimits work;

  /// Throws std::invalid_argument naming the scenario key unless every number is in its range
  /// ("propagation.step_s = 0: expected a number in [1e-06, 100]"), q_FB is a finite unit
  /// quaternion and w_FB_B and the wheel momenta are finite. duration may be NaN (one orbit).
  void Validate() const;
  /// RK4 steps of a propagation over `span` [s]: per whole output interval
  /// ceil(output_interval / step), plus ceil(rest / step) for the last partial one. A double:
  /// finite or +inf for any input.
  double EstimateSteps(double span) const;
  /// Throws WorkLimitError unless EstimateSteps(span) <= work.max_simulation_steps ("the
  /// propagation would take 6e+10 RK4 steps (span 6000 s / propagation.step_s 1e-07 s); the
  /// limit is 1e+07 (limits.max_simulation_steps): ...").
  void CheckSteps(double span) const;
};

/// What the propagation needs of the mission: the Earth (rotation, ellipsoid for the air
/// density, mu), the orbit, the satellite (nominal inertia J_B, the wheel assembly) and the
/// disturbances (the plant's inertia is J + dJ; the inertia-error torque of sec. 3.2 belongs to
/// a controller and is absent here).
struct PropagationModel {
  const EarthModel& earth;
  const Orbit& orbit;
  const Spacecraft& spacecraft;
  const DisturbanceModel& disturbances;
};

/// One output row.
struct PropagationRow {
  double t = 0;                                              ///< [s] from the epoch
  Eigen::Quaterniond q_IB = Eigen::Quaterniond::Identity();  ///< attitude R_IB
  Eigen::Vector3d w_IB_B = Eigen::Vector3d::Zero();          ///< [rad/s]
  /// [rad] 3-2-1 angles (roll a1, pitch a2, yaw a3) of R_BL, the attitude relative to LVLH
  Eigen::Vector3d euler_321_BL = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_LB_B = Eigen::Vector3d::Zero();  ///< [rad/s] rate relative to LVLH, in B
  WheelVector h;                                     ///< [N m s] wheel momenta (constant)
  Eigen::Vector3d H_I = Eigen::Vector3d::Zero();     ///< [N m s] total momentum R_IB (J w + A h)
  double kinetic_energy = 0;                         ///< [J] body's w.J w / 2 (J: true inertia)
  Eigen::Vector3d gravity_gradient_B = Eigen::Vector3d::Zero();  ///< [N m]
  Eigen::Vector3d aerodynamic_B = Eigen::Vector3d::Zero();       ///< [N m]
};

/// What a propagation did. max_rate is taken over every step's end (and the start); the drifts
/// of H_I and E are sampled at the output instants and the end.
struct PropagationSummary {
  double t_start = 0, t_end = 0;  ///< [s] from the epoch
  long steps = 0;                 ///< RK4 steps taken
  long rows = 0;                  ///< output rows produced
  PlantState initial, final;      ///< the state at t_start and at t_end
  double max_rate = 0;            ///< [rad/s] max |w_IB_B|
  /// [N m s] total angular momentum R_IB (J w + A h) (J the true inertia) at the start and end
  Eigen::Vector3d H0_I = Eigen::Vector3d::Zero(), H_final_I = Eigen::Vector3d::Zero();
  double max_momentum_drift = 0;  ///< [N m s] max |H_I(t) - H_I(t_start)|
  /// [J] the body's kinetic energy w.J w / 2 at the start and end, and max |E(t) - E(t_start)|
  double energy0 = 0, energy_final = 0, max_energy_drift = 0;
  PropagationRow final_row;  ///< the row at t_end (also when no callback is given)
};

/// The initial plant state of `options` at its start time: R_IB = R_IF R_FB (R_IF = I or
/// R_IL(start)), w_IB_B = w_FB_B + R_BF w_IF_F, h = options.wheel_momenta (zero if empty).
/// Throws std::invalid_argument if the momenta do not have one entry per wheel.
PlantState InitialPropagationState(const PropagationModel& model, const PropagationOptions& o);

/// Propagates the plant open loop over [start, start + duration] (duration NaN: one orbit
/// period). The external torque at every RK4 stage is EnvironmentalTorques(...).total_B() with
/// the stage's attitude and the environment at the stage time (the same torque the closed-loop
/// simulation applies), evaluated once per RK4 time; on a circular orbit the air density there
/// is interpolated between exact values 1 s apart (< 3e-13 relative, docs/propagation.md). The
/// wheels' motor torques are zero. `on_row` (optional) receives a row
/// at start, every output interval and at the end; nothing grows with the span. Throws
/// std::invalid_argument on invalid options and WorkLimitError before the first step when the
/// run would exceed options.work.max_simulation_steps.
PropagationSummary Propagate(const PropagationModel& model, const PropagationOptions& options,
                             const std::function<void(const PropagationRow&)>& on_row = {});

}  // namespace acsroute
