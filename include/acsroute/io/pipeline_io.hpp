#pragma once
/// @file pipeline_io.hpp
/// Output of the pipeline (tune, run, batch, gains): JSON with stable keys and units in their
/// names (docs/cli.md, "tune --json"), and a human summary. Layer: io.

#include <nlohmann/json.hpp>
#include <string>

#include "acsroute/io/scenario.hpp"
#include "acsroute/pipeline/pipeline.hpp"

namespace acsroute {

/// Prediction keys: max_displacement_m, max_image_velocity_error_along_m_s,
/// max_image_velocity_error_cross_m_s, max_attitude_error_rad, max_rate_error_rad_s, the paper's
/// simple forms (*_paper), per body axis: natural_frequency_rad_s, damping_ratio,
/// damping_regime, attitude_error_bound_rad, rate_error_bound_rad_s,
/// attitude_error_bound_paper_rad, rate_error_bound_paper_rad_s, torque_bound_Nm; and
/// bandwidth_rad_s.
nlohmann::json PredictionJson(const Prediction& p);

/// Keys: feasible, k_a_Nm, k_omega_Nms, binding_constraint (first active constraint or ""),
/// binding_constraints, solvers (array of {solver, success, k_a_Nm, k_omega_Nms, objective,
/// status, iterations, time_s, max_violation}; time_s only if `timing`), solvers_agree,
/// agreement, verdict, best_achievable (null or {max_displacement_m,
/// max_image_velocity_error_m_s, displacement_limited_by, blur_limited_by}).
nlohmann::json TuningJson(const TuningResult& t, bool timing);

/// The whole result. Keys: scenario, verdict, reasons, gains_source, k_a_Nm, k_omega_Nms,
/// feasible (the verdict is "feasible"), binding_constraint, tuning (TuningJson or null),
/// solvers (copied from tuning, [] when gains came from the scenario), predicted
/// (PredictionJson or null), simulated (null or {max_displacement_m,
/// max_image_velocity_error_along_m_s, max_image_velocity_error_cross_m_s,
/// max_attitude_error_rad (max rotation angle of the error), max_rate_error_rad_s (max |w_rel|),
/// attitude_error_by_axis_rad (3), rate_error_by_axis_rad_s (3), saturated_fraction,
/// deadband_fraction, momentum_saturated_fraction, failure}), confirmation (array of {quantity,
/// predicted, simulated, ratio, exceeded, note}), disturbance_envelope (per axis, N m:
/// environment_Nm, inertia_error_Nm, zoh_Nm, safety_factor, M_max_Nm, feedforward_torque_Nm),
/// targets ({max_displacement_m, max_image_velocity_error_m_s, required_margin}), check
/// (FeasibilityJson), timing_s ({check, tune, simulate}, only if `timing`).
/// Timings are left out unless asked, so the same input gives byte-identical JSON.
nlohmann::json PipelineResultJson(const Scenario& sc, const PipelineResult& r, bool timing);

}  // namespace acsroute
