#pragma once
/// @file scenario.hpp
/// The scenario file (JSON): everything a run needs, loaded and validated once. The format is
/// documented key by key in docs/scenario-format.md. Layer: io.

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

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

/// Parses a JSON text, throwing InputError "FILE: invalid JSON at line L, column C: ..." on a
/// syntax error. Shared by every reader of user JSON.
nlohmann::json ParseJsonText(const std::string& text, const std::string& file);
/// Reads a user's input file whole. Throws InputError "FILE: cannot open file (it is a
/// directory)", "FILE: cannot open file" or "FILE: cannot read file". Shared by every reader of
/// input files (scenarios, route sets, results.jsonl on resume).
std::string ReadTextFile(const std::filesystem::path& path);
/// Reads a file (ReadTextFile) and parses it (InputError if missing/unreadable: "FILE: cannot open
/// file"). Both readers also reject a key repeated within one object ("FILE: PATH: duplicate key
/// 'k'"): plain JSON would silently keep the last one.
nlohmann::json ReadJsonFile(const std::filesystem::path& path);

/// Short phrase naming a JSON value for the "found ..." part of an InputError:
/// `a string "6"`, `a number -6`, `a boolean true`, `null`, `an array [1,2]` (or
/// `an array of N elements` when long), `an object`.
std::string DescribeJsonValue(const nlohmann::json& value);

}  // namespace acsroute
