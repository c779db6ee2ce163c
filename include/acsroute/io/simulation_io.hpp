#pragma once
/// @file simulation_io.hpp
/// Output of the closed-loop simulation: JSON summary (stable keys, units in names) and a
/// streamed CSV time series (constant memory; the file appears complete or not at all).
/// Layer: io.

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "acsroute/io/scenario.hpp"
#include "acsroute/simulation/simulation.hpp"

namespace acsroute {

/// Keys: scenario, k_a_Nm, k_omega_Nms, max_attitude_error_rad (3, Euler 2-3-1 alpha1..3),
/// max_rate_error_rad_s (3, camera axes), max_displacement_m, max_image_velocity_error_along_m_s,
/// max_image_velocity_error_cross_m_s, saturated_fraction, deadband_fraction,
/// momentum_saturated_fraction, max_wheel_momentum_Nms (one per wheel), max_lost_torque_Nm,
/// steps, rejected_steps, duration_s, failure (null or message).
nlohmann::json SimulationSummaryJson(const Scenario& sc, const ControllerOptions& ctl,
                                     const SimulationSummary& s);
std::string SimulationSummaryText(const Scenario& sc, const ControllerOptions& ctl,
                                  const SimulationSummary& s);

/// Streams rows to `path` (written to path.partial, renamed by Finish()). Columns: t_s,
/// alpha1_rad, alpha2_rad, alpha3_rad, w_rel_x_rad_s, w_rel_y_rad_s, w_rel_z_rad_s,
/// displacement_m, dV_along_m_s, dV_cross_m_s, M_cmd_{x,y,z}_Nm, M_applied_{x,y,z}_Nm,
/// h_1..h_N_Nms, torque_saturated, in_deadband, momentum_saturated, lyapunov_J.
class SimulationCsvWriter {
 public:
  /// Throws InputError if the file cannot be opened.
  SimulationCsvWriter(const std::filesystem::path& path, int n_wheels);
  ~SimulationCsvWriter();  ///< removes the partial file if Finish() was not called
  SimulationCsvWriter(const SimulationCsvWriter&) = delete;
  SimulationCsvWriter& operator=(const SimulationCsvWriter&) = delete;
  void Write(const SimulationRow& row);
  /// Closes and moves the file into place; throws InputError on a write failure.
  void Finish();

 private:
  std::filesystem::path path_, tmp_;
  std::FILE* f_ = nullptr;
};

}  // namespace acsroute
