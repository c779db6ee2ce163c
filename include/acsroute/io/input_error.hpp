#pragma once
/// @file input_error.hpp
/// The one error type for bad user input (scenario files, route files, CLI arguments). Its
/// message names the file, the JSON path, what was expected and what was found; the CLI maps it
/// to exit code 2. Layer: io.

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

  const std::string& file() const { return file_; }
  const std::string& json_path() const { return json_path_; }

 private:
  InputError(std::string file, std::string json_path, std::string message, int);
  std::string file_, json_path_;
};

}  // namespace acsroute
