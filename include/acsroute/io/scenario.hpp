#pragma once
/// @file scenario.hpp
/// The scenario file (JSON): everything a run needs, loaded and validated once. The format is
/// documented key by key in docs/scenario-format.md. Layer: io.

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "acsroute/io/json_reader.hpp"  // ParseJsonText, ReadJsonFile, DescribeJsonValue
#include "acsroute/pipeline/scenario.hpp"

namespace acsroute {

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

}  // namespace acsroute
