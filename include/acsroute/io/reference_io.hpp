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

/// The reference maxima every output of a reference reports (`reference --json` and the
/// screen's "reference"): duration_s, samples, max_reference_rate_rad_s,
/// max_reference_acceleration_rad_s2, max_off_nadir_deg, min_sin_zeta. Non-finite numbers are
/// null.
nlohmann::json ReferenceMaximaJson(const ReferenceSummary& summary);

/// A geometry failure: kind (GeometryFailureName), t_s, p (route parameter), message.
nlohmann::json GeometryFailureJson(const GeometryFailure& failure);

/// The summary as JSON. Keys (stable, documented in docs/cli.md): those of ReferenceMaximaJson
/// and scenario, route, route_length_m, max_image_velocity_residual_m_s,
/// image_velocity_residual_relative, min_range_m, max_range_m, geometry_ok, geometry_failure
/// (null, or GeometryFailureJson with value and limit in SI).
nlohmann::json ReferenceSummaryJson(const Scenario& scenario, const ReferenceTrajectory& traj);

/// Writes the time series as CSV (csv.hpp dialect: shortest round-trip numbers): t_s, p, lat_deg,
/// lon_deg (geodetic, of the target), q_IR_w, q_IR_x, q_IR_y, q_IR_z, w_IR_R_{x,y,z}_rad_s,
/// wdot_IR_R_{x,y,z}_rad_s2, range_m, off_nadir_deg, sin_zeta. The file appears complete or not at
/// all (AtomicFile). Throws std::runtime_error "PATH: cannot open file for writing: REASON" (or a
/// write failure).
void WriteReferenceCsv(const std::filesystem::path& path, const Scenario& scenario,
                       const ReferenceTrajectory& traj);

/// q_XY in JSON/CSV order [w, x, y, z] from a rotation matrix: the one place where Eigen's
/// x,y,z,w storage meets the file order. Sign chosen with w >= 0.
std::array<double, 4> QuaternionWxyz(const Eigen::Matrix3d& R_XY);

/// q_XY in the CCSDS ADM order [Q1, Q2, Q3, QC] (vector part, then the scalar; CCSDS 504.0-B-2
/// table 3-3) from a quaternion of the rotation R_XY, normalised, sign chosen with QC >= 0 (the
/// standard's recommendation, 3.2.5.3.1). The other place where Eigen's storage meets a file
/// order (the AEM's, and CZML's unitQuaternion [x, y, z, w], io/czml.hpp); the component values
/// are those of Eigen's (Hamilton) q_XY.
std::array<double, 4> QuaternionQ123C(const Eigen::Quaterniond& q_XY);

}  // namespace acsroute
