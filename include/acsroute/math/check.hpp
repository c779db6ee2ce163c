#pragma once
/// @file check.hpp
/// Always-on checks of invariants (in the manner of Drake's DRAKE_THROW_UNLESS): unlike
/// assert() they stay in Release builds, and the comparison forms print both values, so a broken
/// invariant in a user's run says what it was and where. They throw std::logic_error: a failed
/// check is a bug or a caller's contract violation, not bad user input (that is InputError,
/// reported with the file and JSON path). Layer: math.
///
///   ACSROUTE_THROW_UNLESS(axes.cols() > 0);
///   ACSROUTE_CHECK_EQ(h.size(), axes.cols());  // "... check failed: h.size() == axes.cols()
///                                               //  (h.size() = 3, axes.cols() = 4)"

#include <fmt/format.h>

#include <stdexcept>
#include <string>

namespace acsroute::detail {

/// Throws std::logic_error "FILE:LINE: check failed: CONDITION[ (DETAIL)]".
[[noreturn]] inline void CheckFailed(const char* file, int line, const char* condition,
                                     const std::string& detail = {}) {
  throw std::logic_error(fmt::format("{}:{}: check failed: {}{}", file, line, condition,
                                     detail.empty() ? "" : " (" + detail + ")"));
}

}  // namespace acsroute::detail

/// Throws std::logic_error naming the condition, file and line unless `condition` holds.
#define ACSROUTE_THROW_UNLESS(condition)                                               \
  do {                                                                                 \
    if (!(condition)) ::acsroute::detail::CheckFailed(__FILE__, __LINE__, #condition); \
  } while (false)

/// Comparison checks: evaluate each operand once and print both values when the check fails.
#define ACSROUTE_CHECK_OP(a, op, b)                                                       \
  do {                                                                                    \
    const auto& acsroute_check_a_ = (a);                                                  \
    const auto& acsroute_check_b_ = (b);                                                  \
    if (!(acsroute_check_a_ op acsroute_check_b_))                                        \
      ::acsroute::detail::CheckFailed(                                                    \
          __FILE__, __LINE__, #a " " #op " " #b,                                          \
          fmt::format("{} = {}, {} = {}", #a, acsroute_check_a_, #b, acsroute_check_b_)); \
  } while (false)
#define ACSROUTE_CHECK_EQ(a, b) ACSROUTE_CHECK_OP(a, ==, b)
#define ACSROUTE_CHECK_NE(a, b) ACSROUTE_CHECK_OP(a, !=, b)
#define ACSROUTE_CHECK_LT(a, b) ACSROUTE_CHECK_OP(a, <, b)
#define ACSROUTE_CHECK_LE(a, b) ACSROUTE_CHECK_OP(a, <=, b)
#define ACSROUTE_CHECK_GT(a, b) ACSROUTE_CHECK_OP(a, >, b)
#define ACSROUTE_CHECK_GE(a, b) ACSROUTE_CHECK_OP(a, >=, b)
