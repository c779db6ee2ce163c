#include "acsroute/io/input_error.hpp"

#include <utility>

namespace acsroute {
namespace {
std::string Prefix(const std::string& file, const std::string& path) {
  return path.empty() ? file + ": " : file + ": " + path + ": ";
}
}  // namespace

InputError::InputError(std::string file, std::string json_path, std::string expected,
                       std::string found)
    : std::runtime_error(Prefix(file, json_path) + "expected " + expected + ", found " + found),
      file_(std::move(file)),
      json_path_(std::move(json_path)) {}

InputError::InputError(std::string file, std::string json_path, std::string message, int)
    : std::runtime_error(std::move(message)),
      file_(std::move(file)),
      json_path_(std::move(json_path)) {}

InputError InputError::Detail(std::string file, std::string json_path, std::string detail) {
  std::string msg = Prefix(file, json_path) + detail;
  return InputError(std::move(file), std::move(json_path), std::move(msg), 0);
}

}  // namespace acsroute
