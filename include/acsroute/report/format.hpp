#pragma once
/// @file format.hpp
/// Text and number formatting shared by the report renderers: HTML and Markdown escaping,
/// numbers for humans (significant digits, no exponent padding) and axis ticks (1-2-5 steps).
/// Layer: report.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "acsroute/io/escape.hpp"  // EscapeHtml, for the renderers

namespace acsroute {

/// Escapes text for a Markdown paragraph or table cell: backslash, `*_[]<>` and backticks are
/// backslash-escaped, '|' becomes "\|" and newlines become spaces (a cell is one line).
std::string EscapeMarkdown(std::string_view text);

/// A number for humans with `significant` digits (1..17): fixed notation for 1e-3 <= |v| < 1e6
/// ("0.01234", "1234", "6.378e+06" is never produced), otherwise "1.234e-5" (no exponent
/// padding); trailing zeros trimmed; "0" for zero, "n/a" for NaN, "∞"/"-∞" for infinities.
std::string FormatNumber(double value, int significant = 4);
/// FormatNumber(value) followed by a space and the unit (no space when unit is empty).
std::string FormatQuantity(double value, std::string_view unit, int significant = 4);

/// A margin (limit / value - 1, a fraction) as a signed percentage with one decimal ("+12.3%",
/// "-4.0%"); from 9 (the value a tenth of the limit or less) as the factor 1 + margin with three
/// significant digits ("181×", "9.69e10×"); below -100 % with three significant digits
/// ("-1.19e5%"); "-" when there is none; FormatNumber's words for NaN and infinities.
std::string FormatMargin(const std::optional<double>& margin);

/// The parts joined with `separator` ("" for none).
std::string JoinText(const std::vector<std::string>& parts, std::string_view separator);

/// Tick values for an axis over [lo, hi] (lo <= hi, both finite): multiples k * step of a
/// 1-2-5 step (1, 2, 5 times a power of ten) giving about `target` ticks (>= 2) inside the
/// range, ticks exactly 0 where the range contains 0. lo == hi gives the single tick lo.
std::vector<double> NiceTicks(double lo, double hi, int target = 6);

/// Tick labels for ticks with spacing `step`: fixed notation with as many decimals as the step
/// needs where 1e-3 <= step and max |tick| < 1e6, otherwise scientific with the mantissa digits
/// the step needs, trailing zeros trimmed ("2.5e-4", "3e-4"); "0" for a zero tick.
std::vector<std::string> FormatTicks(const std::vector<double>& ticks, double step);

}  // namespace acsroute
