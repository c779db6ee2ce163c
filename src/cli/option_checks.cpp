#include "option_checks.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <string_view>
#include <system_error>

#include "acsroute/io/json_reader.hpp"

namespace acsroute::cli {
namespace {

// The argument for "found ...": quoted when it is not a number, cut when long.
std::string Found(const std::string& text) { return fmt::format("'{}'", CutForMessage(text)); }

}  // namespace

CLI::Validator NumberIn(const Range& range, const std::string& unit) {
  const std::string expected = unit.empty() ? range.Describe() : range.Describe() + " " + unit;
  return CLI::Validator(
      [range, expected](std::string& text) -> std::string {
        double v = 0;
        const char* end = text.data() + text.size();
        const auto [ptr, ec] = std::from_chars(text.data(), end, v);
        if (ec == std::errc::result_out_of_range && ptr == end)  // 1e999
          return fmt::format("expected {}, found {}", expected, CutForMessage(text));
        if (ec != std::errc() || ptr != end || text.empty())
          return fmt::format("expected {}, found {}", expected, Found(text));
        if (!std::isfinite(v) || !range.Contains(v))
          return fmt::format("expected {}, found {}", expected, text);
        return "";
      },
      expected);
}

CLI::Validator IntegerIn(const Range& range) {
  std::string expected = range.Describe();
  if (expected.rfind("a number", 0) == 0) expected.replace(0, 8, "an integer");
  return CLI::Validator(
      [range, expected](std::string& text) -> std::string {
        long long v = 0;
        const char* end = text.data() + text.size();
        const auto [ptr, ec] = std::from_chars(text.data(), end, v);
        if (ec == std::errc::result_out_of_range && ptr == end)
          return fmt::format("expected {}, found {}", expected, CutForMessage(text));
        // A leading zero is refused: CLI11 then reads the text with base 0, "010" as octal 8.
        const bool leading_zero = text.size() > 1 && (text[0] == '0' || text.rfind("-0", 0) == 0);
        if (ec != std::errc() || ptr != end || text.empty() || leading_zero)
          return fmt::format("expected {}, found {}", expected, Found(text));
        if (!range.Contains(static_cast<double>(v)))
          return fmt::format("expected {}, found {}", expected, text);
        return "";
      },
      expected);
}

void AddWorkersOption(CLI::App& app, std::string& workers) {
  app.add_option("--workers", workers,
                 "run the --threads workers as forked processes (each with its own solver "
                 "state, so Ipopt solves run in parallel) or as threads of this process (Ipopt "
                 "3.11 is not thread-safe: its solves then take turns)")
      ->check(CLI::IsMember({"process", "thread"}))
      ->capture_default_str();
}

}  // namespace acsroute::cli
