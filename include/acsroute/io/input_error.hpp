#pragma once
/// @file input_error.hpp
/// The one error type for bad user input (scenario files, route files, CLI arguments). Its
/// message names the file, the JSON path, what was expected and what was found; the CLI maps it
/// to exit code 2. Layer: io.

#include <cstddef>
#include <stdexcept>
#include <string>

namespace acsroute {

class InputError : public std::runtime_error {
 public:
  /// file: path as the user gave it; json_path: e.g. "satellite.camera.focal_length_m"
  /// (empty for whole-file problems); expected/found: short phrases.
  /// what() = "FILE: JSON_PATH: expected EXPECTED, found FOUND".
  InputError(std::string file, std::string json_path, std::string expected, std::string found);
  /// Free-form message for problems that are not expected/found shaped (still names file/path):
  /// what() = "FILE: JSON_PATH: DETAIL".
  static InputError Detail(std::string file, std::string json_path, std::string detail);
  /// An error at a known place of the file's text (line and column 1-based, the column in
  /// UTF-8 code points): what() = "FILE:LINE:COLUMN: JSON_PATH: expected EXPECTED, found FOUND".
  static InputError At(std::string file, std::size_t line, std::size_t column,
                       std::string json_path, const std::string& expected,
                       const std::string& found);
  /// Same with a free-form detail: "FILE:LINE:COLUMN: JSON_PATH: DETAIL".
  static InputError DetailAt(std::string file, std::size_t line, std::size_t column,
                             std::string json_path, std::string detail);

  const std::string& file() const { return file_; }
  const std::string& json_path() const { return json_path_; }
  /// Line and column of the error in the file's text; 0 when the error is not tied to one.
  std::size_t line() const { return line_; }
  std::size_t column() const { return column_; }
  /// The message after "FILE: JSON_PATH: " ("expected ..., found ..." or the detail), for
  /// callers that name the place their own way (a batch entry).
  const std::string& detail() const { return detail_; }

 private:
  InputError(std::string file, std::string json_path, std::size_t line, std::size_t column,
             std::string detail);
  std::string file_, json_path_;
  std::size_t line_ = 0, column_ = 0;
  std::string detail_;
};

}  // namespace acsroute
