#pragma once
/// @file propagation_io.hpp
/// Output of the open-loop propagation (`acsroute propagate`, docs/propagation.md): a JSON
/// summary (stable keys, units in names) and a streamed CSV time series (constant memory; the
/// file appears complete or not at all). Layer: io.

#include <filesystem>
#include <nlohmann/json.hpp>

#include "acsroute/io/atomic_file.hpp"
#include "acsroute/io/scenario.hpp"
#include "acsroute/simulation/propagate.hpp"

namespace acsroute {

/// Keys: scenario, frame ("lvlh" | "inertial"), gravity_gradient, aerodynamic (whether each
/// acts), start_s, end_s, duration_s, step_s, output_interval_s, steps, rows,
/// wheel_momenta_Nms (one per wheel), initial_q_IB_wxyz, initial_w_IB_B_rad_s, final_q_IB_wxyz,
/// final_w_IB_B_rad_s, final_euler_321_BL_rad (roll, pitch, yaw of R_BL), final_w_LB_B_rad_s,
/// max_rate_rad_s, H0_I_Nms, H_final_I_Nms, max_momentum_drift_Nms, kinetic_energy0_J,
/// kinetic_energy_final_J, max_energy_drift_J. Non-finite numbers are null.
nlohmann::json PropagationSummaryJson(const Scenario& sc, const PropagationOptions& options,
                                      const PropagationSummary& s);

/// Streams rows to `path` through an AtomicFile. Columns: t_s, q_IB_w, q_IB_x, q_IB_y, q_IB_z,
/// w_IB_B_{x,y,z}_rad_s, roll_rad, pitch_rad, yaw_rad (3-2-1 angles of R_BL, the attitude
/// relative to LVLH), w_LB_B_{x,y,z}_rad_s, H_I_{x,y,z}_Nms, kinetic_energy_J,
/// M_gg_{x,y,z}_Nm, M_aero_{x,y,z}_Nm (in B). Numbers in the CSV dialect of csv.hpp.
class PropagationCsvWriter {
 public:
  /// Opens the temporary and writes the header. Throws std::runtime_error "PATH: cannot open
  /// file for writing: REASON".
  explicit PropagationCsvWriter(const std::filesystem::path& path);
  /// Appends one row. Throws std::runtime_error on a write failure.
  void Write(const PropagationRow& row);
  /// Moves the finished file into place; without it the destructor removes the temporary.
  void Finish();

 private:
  AtomicFile file_;
};

}  // namespace acsroute
