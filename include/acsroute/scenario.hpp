#pragma once
/// @file scenario.hpp
/// The scenario file (JSON): everything a run needs, loaded and validated once. The format is
/// documented key by key in docs/scenario-format.md. Layer: io.

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "acsroute/disturbances.hpp"
#include "acsroute/earth.hpp"
#include "acsroute/guidance.hpp"
#include "acsroute/orbit.hpp"
#include "acsroute/route.hpp"
#include "acsroute/simulation.hpp"
#include "acsroute/spacecraft.hpp"
#include "acsroute/tuning.hpp"

namespace acsroute {

/// Geometry limits of the imaging (section "limits").
struct Limits {
  double max_off_nadir = 45.0 * M_PI / 180.0;  ///< [rad] "max_off_nadir_deg"
  double min_sin_zeta = std::sqrt(3.0) / 2.0;  ///< [-] "min_sin_zeta"
};

/// Image-quality requirements (section "targets"), converted once to SI.
struct Targets {
  double max_displacement = 15.0;  ///< [m] pointing: ground displacement (the paper's 15 m)
  /// [m/s] blur: image-velocity error in the focal plane, given directly or as smear in pixels
  /// (smear_px * pixel_pitch / exposure, exposure = tdi_stages * line_period).
  double max_image_velocity_error = 1e-3;
  double required_margin = 0.0;  ///< [-] the bounds must meet target / (1 + margin)
  bool given = false;            ///< the section was present
};

/// Imaging span and sampling (section "imaging").
struct Imaging {
  double start = 0.0;            ///< [s] "start_s", from the epoch
  double duration = NAN;         ///< [s] "duration_s"; NaN (key absent): until the route ends
  double sample_interval = 0.1;  ///< [s] "sample_interval_s"
  double step = 0.1;             ///< [s] "step_s", RK4 step of the p-equation
};

struct Scenario {
  std::string name;         ///< "name"; defaults to the file stem
  std::string description;  ///< "description"
  std::string source;       ///< the file it was loaded from, as given
  EarthModel earth;
  Orbit orbit = Orbit::Circular(3.986004418e14, 7.0e6, 0.0, 0.0, 0.0);
  Spacecraft spacecraft;
  std::shared_ptr<const Route> route;
  Imaging imaging;
  Limits limits;
  DisturbanceModel disturbances;     ///< section "disturbances" (docs/scenario-format.md)
  Targets targets;                   ///< section "targets" (pointing and blur requirements)
  ControllerOptions control;         ///< section "control"
  bool control_gains_given = false;  ///< k_a_Nm and k_omega_Nms were given
  TuningOptions tuning;              ///< section "tuning" (gain design options)
  SimulationOptions simulation;      ///< section "simulation"
  WheelAssembly wheel_assembly;      ///< from satellite.wheels and simulation.wheels

  /// Reference synthesis options from imaging + limits.
  ReferenceOptions reference_options() const;
  /// A generator bound to this scenario's models (the scenario must outlive it).
  ReferenceGenerator reference_generator() const {
    return ReferenceGenerator(earth, orbit, spacecraft.camera, *route);
  }
};

/// Loads and validates a scenario file. Relative route files (GeoJSON) resolve against the
/// scenario's directory. Throws InputError (file, JSON path, expected, found) for: unreadable
/// file or invalid JSON (with line:column), wrong type, missing required key, unknown key,
/// non-finite number, out-of-range value, inertia not symmetric positive definite or violating
/// the triangle inequality J_ii <= J_jj + J_kk, orbit reaching below the surface, f <= 0,
/// V <= 0, too few waypoints, missing or malformed route file.
Scenario LoadScenario(const std::filesystem::path& path);

/// Same, from an already parsed document; `file` is used in messages, `base_dir` resolves
/// relative route files.
Scenario ParseScenario(const nlohmann::json& doc, const std::string& file,
                       const std::filesystem::path& base_dir);

/// Parses a JSON text, throwing InputError "FILE: invalid JSON at line L, column C: ..." on a
/// syntax error. Shared by every reader of user JSON.
nlohmann::json ParseJsonText(const std::string& text, const std::string& file);
/// Reads a file and parses it (InputError if missing/unreadable: "FILE: cannot open file").
/// Both readers also reject a key repeated within one object ("FILE: PATH: duplicate key 'k'"):
/// plain JSON would silently keep the last one.
nlohmann::json ReadJsonFile(const std::filesystem::path& path);

/// Short phrase naming a JSON value for the "found ..." part of an InputError:
/// `a string "6"`, `a number -6`, `a boolean true`, `null`, `an array [1,2]` (or
/// `an array of N elements` when long), `an object`.
std::string DescribeJsonValue(const nlohmann::json& value);

}  // namespace acsroute
