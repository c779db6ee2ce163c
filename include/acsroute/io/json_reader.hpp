#pragma once
/// @file json_reader.hpp
/// Reading user JSON: parsing with line:column syntax errors and duplicate-key detection, and
/// typed, range-checked access to the members of an object whose every error names the file,
/// the JSON path, what was expected and what was found (InputError). The scenario loader, the
/// GeoJSON reader and the batch inputs share it. Layer: io.

#include <Eigen/Dense>
#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "acsroute/io/input_error.hpp"
#include "acsroute/math/range.hpp"

namespace acsroute {

/// Parses a JSON text, throwing InputError "FILE: invalid JSON at line L, column C: ..." on a
/// syntax error. Shared by every reader of user JSON.
nlohmann::json ParseJsonText(const std::string& text, const std::string& file);
/// Reads a user's input file whole. Throws InputError "FILE: cannot open file (it is a
/// directory)", "FILE: cannot open file" or "FILE: cannot read file". Shared by every reader of
/// input files (scenarios, route sets, results.jsonl on resume).
std::string ReadTextFile(const std::filesystem::path& path);
/// Reads a file and parses it (InputError if missing/unreadable: "FILE: cannot open file").
/// Both readers also reject a key repeated within one object ("FILE: PATH: duplicate key 'k'"):
/// plain JSON would silently keep the last one.
nlohmann::json ReadJsonFile(const std::filesystem::path& path);

/// Short phrase naming a JSON value for the "found ..." part of an InputError:
/// `a string "6"`, `a number -6`, `a boolean true`, `null`, `an array [1,2]` (or
/// `an array of N elements` when long), `an object`.
std::string DescribeJsonValue(const nlohmann::json& value);

/// JSON path of member `key` of the object at `path` ("a.b", or "b" at the top level).
std::string JsonPathJoin(const std::string& path, std::string_view key);
/// JSON path of element `i` of the array at `path` ("a.b[2]").
std::string JsonPathIndex(const std::string& path, std::size_t i);

/// Reads one JSON number at `path` (for messages): a number, finite, in `range`; else
/// InputError ("expected a number > 0, found -1").
double ReadNumber(const nlohmann::json& v, const std::string& file, const std::string& path,
                  const Range& range);
/// Reads an array of exactly n finite numbers; `what` names it in the expected part
/// ("a vector [x, y, z]" gives "expected a vector [x, y, z] (an array of 3 numbers)").
std::vector<double> ReadNumbers(const nlohmann::json& v, const std::string& file,
                                const std::string& path, std::size_t n, std::string_view what);
/// A 3x3 matrix written as three rows of three finite numbers.
Eigen::Matrix3d ReadMatrix3(const nlohmann::json& v, const std::string& file,
                            const std::string& path);

/// One JSON object of a document with its path; every accessor names the key in its errors.
/// Holds references to the JSON value and to the file name: both must outlive the section.
class Section {
 public:
  /// Throws InputError unless `j` is an object.
  Section(const nlohmann::json& j, std::string path, const std::string& file);

  const std::string& path() const { return path_; }
  /// JSON path of member `key` of this object.
  std::string PathOf(std::string_view key) const { return JsonPathJoin(path_, key); }
  const std::string& file() const { return file_; }

  /// Rejects any key not in `allowed` (with a did-you-mean suggestion).
  void AllowOnly(const std::vector<std::string>& allowed) const;
  /// After AllowOnly with the union of all variants: rejects keys of other variants, saying
  /// which variant is in force (`context`, e.g. "\"type\": \"circular\"").
  void AllowOnlyFor(const std::vector<std::string>& allowed, std::string_view context) const;

  bool Has(std::string_view key) const { return j_.contains(key); }
  /// The member `key`; InputError "expected key 'k' (required), found nothing" if absent.
  const nlohmann::json& Get(std::string_view key) const;

  /// The finite number `key` in `range` (required).
  double Number(std::string_view key, const Range& range) const;
  /// The finite number `key` in `range`, or `fallback` if absent (`fallback` is not checked).
  double Number(std::string_view key, const Range& range, double fallback) const;
  /// The finite number `key` in `range`, or nothing if absent.
  std::optional<double> OptionalNumber(std::string_view key, const Range& range) const;
  /// An angle written in degrees, `range_deg` in degrees, returned in radians (required).
  double Degrees(std::string_view key, const Range& range_deg) const;
  /// Same, `fallback_deg` [deg] if absent; the result in radians.
  double Degrees(std::string_view key, const Range& range_deg, double fallback_deg) const;

  /// A boolean, `fallback` if absent.
  bool Bool(std::string_view key, bool fallback) const;

  /// A string (required).
  std::string String(std::string_view key) const;
  /// A string, `fallback` if absent.
  std::string String(std::string_view key, const std::string& fallback) const;
  /// One of `choices` (with a did-you-mean suggestion); required when `fallback` is empty.
  std::string Choice(std::string_view key, const std::vector<std::string>& choices,
                     const std::optional<std::string>& fallback = std::nullopt) const;

  /// The object `key` (required).
  Section Child(std::string_view key) const;
  /// The object `key`, or nothing if absent.
  std::optional<Section> OptionalChild(std::string_view key) const;

  /// Exactly one of two alternative keys; returns the one present.
  std::string ExactlyOne(const std::string& a, const std::string& b) const;
  /// At most one of two alternative keys.
  void AtMostOne(const std::string& a, const std::string& b) const;

  /// An error at member `key`: "expected EXPECTED, found FOUND".
  InputError Error(std::string_view key, const std::string& expected,
                   const std::string& found) const;
  /// An error at member `key` (or at this object if `key` is empty) with a free-form detail.
  InputError Detail(std::string_view key, const std::string& detail) const;

 private:
  const nlohmann::json& j_;
  std::string path_;
  const std::string& file_;
};

}  // namespace acsroute
