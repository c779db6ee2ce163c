#include "acsroute/io/input_error.hpp"

#include <fmt/format.h>

#include <utility>

namespace acsroute {
namespace {
// fmt rather than std::string's operator+: GCC 12 warns (-Wrestrict) on chains of the latter.
std::string Message(const std::string& file, std::size_t line, std::size_t column,
                    const std::string& path, const std::string& detail) {
  const std::string where = line > 0 ? fmt::format("{}:{}:{}", file, line, column) : file;
  return path.empty() ? fmt::format("{}: {}", where, detail)
                      : fmt::format("{}: {}: {}", where, path, detail);
}
std::string ExpectedFound(const std::string& expected, const std::string& found) {
  return fmt::format("expected {}, found {}", expected, found);
}
}  // namespace

InputError::InputError(std::string file, std::string json_path, std::size_t line,
                       std::size_t column, std::string detail)
    : std::runtime_error(Message(file, line, column, json_path, detail)),
      file_(std::move(file)),
      json_path_(std::move(json_path)),
      line_(line),
      column_(column),
      detail_(std::move(detail)) {}

InputError::InputError(std::string file, std::string json_path, std::string expected,
                       std::string found)
    : InputError(std::move(file), std::move(json_path), 0, 0, ExpectedFound(expected, found)) {}

InputError InputError::Detail(std::string file, std::string json_path, std::string detail) {
  return InputError(std::move(file), std::move(json_path), 0, 0, std::move(detail));
}

InputError InputError::At(std::string file, std::size_t line, std::size_t column,
                          std::string json_path, const std::string& expected,
                          const std::string& found) {
  return InputError(std::move(file), std::move(json_path), line, column,
                    ExpectedFound(expected, found));
}

InputError InputError::DetailAt(std::string file, std::size_t line, std::size_t column,
                                std::string json_path, std::string detail) {
  return InputError(std::move(file), std::move(json_path), line, column, std::move(detail));
}

}  // namespace acsroute
