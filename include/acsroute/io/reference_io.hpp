#pragma once
/// @file reference_io.hpp
/// Output of the reference motion: JSON summary (stable keys, units in names) and CSV time
/// series. Layer: io.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "acsroute/guidance/guidance.hpp"
#include "acsroute/io/scenario.hpp"

namespace acsroute {

/// The summary as JSON. Keys (stable, documented in docs/cli.md): scenario, route,
/// duration_s, route_length_m, max_off_nadir_deg, min_sin_zeta, max_reference_rate_rad_s,
/// max_reference_acceleration_rad_s2, max_image_velocity_residual_m_s,
/// image_velocity_residual_relative, min_range_m, max_range_m, samples, geometry_ok,
/// geometry_failure (null or {kind, t_s, p, value, limit, message}).
nlohmann::json ReferenceSummaryJson(const Scenario& scenario, const ReferenceTrajectory& traj);

/// Human-readable summary (several lines, ends with a newline).
std::string ReferenceSummaryText(const Scenario& scenario, const ReferenceTrajectory& traj);

/// Writes the time series as CSV: t_s, p, lat_deg, lon_deg (geodetic, of the target),
/// q_IR_w, q_IR_x, q_IR_y, q_IR_z, w_IR_R_{x,y,z}_rad_s, wdot_IR_R_{x,y,z}_rad_s2, range_m,
/// off_nadir_deg, sin_zeta. The file appears complete or not at all (written beside, renamed).
/// Throws InputError if the file cannot be written.
void WriteReferenceCsv(const std::filesystem::path& path, const Scenario& scenario,
                       const ReferenceTrajectory& traj);

/// q_XY in JSON/CSV order [w, x, y, z] from a rotation matrix: the one place where Eigen's
/// x,y,z,w storage meets the file order. Sign chosen with w >= 0.
std::array<double, 4> QuaternionWxyz(const Eigen::Matrix3d& R_XY);

}  // namespace acsroute
