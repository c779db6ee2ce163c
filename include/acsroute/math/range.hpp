#pragma once
/// @file range.hpp
/// An interval of admissible values for a number option, declared once next to the option's
/// field and used both by the scenario loader and by the options' Validate(), so that the two
/// cannot disagree. Layer: math.

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>

namespace acsroute {

/// A set of admissible values for a number: an interval with open or closed ends, either end
/// possibly infinite. Printed as in "expected a number > 0" or "a number in [1, 100]".
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_closed = true, hi_closed = true;

  /// Every number.
  static constexpr Range Any() { return {}; }
  /// (lo, inf): "a number > lo".
  static constexpr Range Above(double lo) {
    return {lo, std::numeric_limits<double>::infinity(), false, true};
  }
  /// [lo, inf): "a number >= lo".
  static constexpr Range AtLeast(double lo) {
    return {lo, std::numeric_limits<double>::infinity(), true, true};
  }
  /// [lo, hi].
  static constexpr Range Closed(double lo, double hi) { return {lo, hi, true, true}; }
  /// (lo, hi).
  static constexpr Range Open(double lo, double hi) { return {lo, hi, false, false}; }
  /// [lo, hi).
  static constexpr Range ClosedOpen(double lo, double hi) { return {lo, hi, true, false}; }
  /// (lo, hi].
  static constexpr Range OpenClosed(double lo, double hi) { return {lo, hi, false, true}; }

  /// Whether `v` lies in the interval (NaN never does). Infinite values pass a range with an
  /// infinite end: callers that need a finite number check that themselves.
  constexpr bool Contains(double v) const {
    return (lo_closed ? v >= lo : v > lo) && (hi_closed ? v <= hi : v < hi);
  }

  /// The expected part of a message: "a number", "a number > 0", "a number <= 5",
  /// "a number in [1, 100]", "a number in (0, 90)".
  std::string Describe() const {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    if (lo == -kInf && hi == kInf) return "a number";
    if (hi == kInf) return fmt::format("a number {} {}", lo_closed ? ">=" : ">", lo);
    if (lo == -kInf) return fmt::format("a number {} {}", hi_closed ? "<=" : "<", hi);
    return fmt::format("a number in {}{}, {}{}", lo_closed ? "[" : "(", lo, hi,
                       hi_closed ? "]" : ")");
  }
};

/// Throws std::invalid_argument "NAME = VALUE: expected RANGE" (e.g. "tuning.safety_factor =
/// 0.5: expected a number in [1, 100]") unless `value` is finite and in `range`. `name` is the
/// option's key in the scenario file, so that the message points at what to edit.
inline void CheckInRange(std::string_view name, double value, const Range& range) {
  if (std::isfinite(value) && range.Contains(value)) return;
  throw std::invalid_argument(fmt::format("{} = {}: expected {}", name, value, range.Describe()));
}

}  // namespace acsroute
