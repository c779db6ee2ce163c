#pragma once
/// @file czml.hpp
/// CZML (Cesium Language, version 1.0) for CesiumJS: the satellite's position and body attitude
/// in the Earth-fixed frame E, the route, the observation point's track(s) and each feasibility
/// check's worst point, as one JSON array of packets (`reference`, `check`, `simulate`,
/// `run --czml`). docs/czml.md states the conventions: positions are Cartesian metres in E
/// (CZML's FIXED frame; a dated scenario's E is the ITRS, which Cesium's FIXED stands for), the
/// orientation is q_EB (it takes body components to E components, as Cesium's entity
/// orientation does), times are seconds from an ISO 8601 UTC epoch: the scenario's `epoch_utc`
/// (dated) or the nominal kCzmlUndatedEpoch (undated: there is no real date). Layer: io.

#include <Eigen/Geometry>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "acsroute/analysis/feasibility.hpp"
#include "acsroute/guidance/guidance.hpp"
#include "acsroute/io/aem.hpp"
#include "acsroute/io/geojson_output.hpp"
#include "acsroute/io/scenario.hpp"
#include "acsroute/models/earth.hpp"
#include "acsroute/models/orbit.hpp"
#include "acsroute/models/spacecraft.hpp"

namespace acsroute {

/// The nominal UTC epoch an undated scenario's t = 0 is written at (J2000.0's calendar day and
/// hour, 2000-01-01 12:00 UTC). The scenario has no date: only Cesium's clock display and its
/// Sun lighting depend on this choice, not where anything is drawn (positions are Earth-fixed).
inline constexpr const char* kCzmlUndatedEpoch = "2000-01-01T12:00:00Z";

/// The satellite at one instant, in the Earth-fixed frame E.
struct EarthFixedSatelliteState {
  double t = 0.0;                                            ///< [s] from the scenario epoch
  Eigen::Vector3d p_EoS_E = Eigen::Vector3d::Zero();         ///< [m] satellite position in E
  Eigen::Quaterniond q_EB = Eigen::Quaterniond::Identity();  ///< R_EB: B components to E
};

/// The satellite's state in E at t [s] from its inertial position p_IoS_I [m] and body attitude
/// q_IB: p_EoS_E = R_EI(t) p_IoS_I and R_EB = R_EI(t) R_IB with R_EI = earth.R_IE(t)^T (the same
/// Earth model the reference and the simulation use; q_EB normalised).
EarthFixedSatelliteState EarthFixedState(const EarthModel& earth, double t,
                                         const Eigen::Vector3d& p_IoS_I,
                                         const Eigen::Quaterniond& q_IB);

/// The satellite the reference asks for at every reference sample: ReferenceSample::p_IoS_I and
/// the reference body attitude R_IB = R_IR R_BC^T (ReferenceBodyAttitude), taken to E.
std::vector<EarthFixedSatelliteState> ReferenceSatelliteStates(const ReferenceTrajectory& traj,
                                                               const EarthModel& earth,
                                                               const Camera& camera);

/// The simulated satellite: the plant's attitude states (SimulatedBodyAttitude of each output
/// row) with the position of `orbit` at the same times (the orbit the simulation flew:
/// Orbit::StateAt, as the plant evaluates it), taken to E.
std::vector<EarthFixedSatelliteState> SimulatedSatelliteStates(
    const std::vector<BodyAttitudeState>& attitude, const EarthModel& earth, const Orbit& orbit);

/// What the satellite's attitude in a CZML file is.
enum class CzmlAttitudeSource { kReference, kSimulation };

/// What a CZML document shows besides the route.
struct CzmlContent {
  std::vector<EarthFixedSatelliteState> satellite;  ///< the satellite (empty: no satellite)
  CzmlAttitudeSource attitude_source = CzmlAttitudeSource::kReference;
  std::optional<GroundTrace> reference;        ///< the reference's observation point
  std::optional<GroundTrace> simulated;        ///< the simulated observation point
  const std::vector<Check>* checks = nullptr;  ///< worst points (checks with a worst point)
};

/// The CZML epoch: the scenario's epoch_utc "YYYY-MM-DDThh:mm:ss.fffffffffZ" (dated) or
/// kCzmlUndatedEpoch (undated).
std::string CzmlEpoch(const Scenario& scenario);

/// The ISO 8601 UTC text of scenario time t [s] on the CZML time axis (CzmlEpoch + t SI
/// seconds, through TAI: a leap second in between counts, as Cesium's JulianDate counts it),
/// with microseconds. Throws std::invalid_argument for a non-finite t.
std::string CzmlTime(const Scenario& scenario, double t);

/// The CZML document, a JSON array of packets:
/// - "document": version "1.0", name and description (what the file holds, its frame, its time
///   axis and, undated, that the epoch is nominal), clock (interval, currentTime at the start).
/// - "satellite" (when content.satellite is not empty): availability; position {epoch,
///   referenceFrame "FIXED", interpolation LAGRANGE degree 5, cartesian [t, x, y, z, ...]} with
///   t [s] from the epoch and p_EoS_E [m]; orientation {epoch, interpolation LINEAR,
///   unitQuaternion [t, x, y, z, w, ...]} of q_EB (scalar last, w >= 0); point, label, path.
/// - "observation-point": the observation point of the attitude source (the simulated track for
///   a simulation, else the reference's), sampled position in FIXED.
/// - "route": polyline of RouteGroundPoints (positions cartesian in E [m], clamped to ground).
/// - "reference-track", "simulated-track": polylines of the traces.
/// - "check-NAME" for each check with a worst point (Check::worst_p_EoT_E nonzero): constant
///   position in E, point, label "NAME", description with value, limit, unit, margin, passed,
///   hard, t and UTC (non-finite numbers as "n/a").
/// Times repeat nowhere: a sample whose time does not increase is left out. Throws
/// std::invalid_argument if a satellite or track sample is not finite or out of time order.
nlohmann::json CzmlDocument(const Scenario& scenario, const CzmlContent& content);

/// Writes CzmlDocument (compact, one packet per line) to `path` atomically (WriteFileAtomic).
/// Throws std::runtime_error "PATH: cannot open file for writing: REASON" and as CzmlDocument.
void WriteCzml(const std::filesystem::path& path, const Scenario& scenario,
               const CzmlContent& content);

}  // namespace acsroute
