// Number and text formatting for the report renderers: escaping for HTML and Markdown, numbers
// for humans, axis ticks. Layer: report.
#include "acsroute/report/format.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace acsroute {
namespace {

std::string TrimZeros(std::string s) {
  if (s.find('.') == std::string::npos) return s;
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

// "1.2340e-05" -> "1.234e-5" (mantissa trimmed, exponent unpadded, no '+').
std::string CleanScientific(const std::string& s, bool trim_mantissa) {
  const std::size_t e = s.find('e');
  if (e == std::string::npos) return s;
  std::string mant = s.substr(0, e);
  if (trim_mantissa) mant = TrimZeros(mant);
  const int exp = std::stoi(s.substr(e + 1));
  return fmt::format("{}e{}", mant, exp);
}

}  // namespace

std::string EscapeMarkdown(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '\\':
      case '`':
      case '*':
      case '_':
      case '[':
      case ']':
      case '<':
      case '>':
      case '|':
        out += '\\';
        out += c;
        break;
      case '\n':
      case '\r':
        out += ' ';
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string FormatNumber(double value, int significant) {
  significant = std::clamp(significant, 1, 17);
  if (std::isnan(value)) return "n/a";
  if (std::isinf(value)) return value > 0 ? "∞" : "-∞";
  if (value == 0.0) return "0";
  const double a = std::abs(value);
  if (a >= 1e-3 && a < 1e6) {
    const int decimals = std::max(0, significant - 1 - static_cast<int>(std::floor(std::log10(a))));
    return TrimZeros(fmt::format("{:.{}f}", value, decimals));
  }
  return CleanScientific(fmt::format("{:.{}e}", value, significant - 1), true);
}

std::string FormatQuantity(double value, std::string_view unit, int significant) {
  std::string s = FormatNumber(value, significant);
  if (!unit.empty()) {
    s += ' ';
    s += unit;
  }
  return s;
}

std::string FormatMargin(const std::optional<double>& margin) {
  if (!margin) return "-";
  if (!std::isfinite(*margin)) return FormatNumber(*margin);
  // Lower limits far below the value (sin zeta against 1e-9) give margins of 1e10 %: those
  // are written with 3 significant digits instead of a string of digits.
  const double pct = 100.0 * *margin;
  // Ten times the limit and more reads as a factor ("181×"): a percentage of 18 000 does not.
  if (*margin >= 9.0) return FormatNumber(1.0 + *margin, 3) + "×";
  // Below 0.05 % one decimal would read "-0.0%", a violated limit that looks met: two
  // significant digits instead ("-0.0052%").
  if (pct != 0 && std::abs(pct) < 0.05) return fmt::format("{:+.2g}%", pct);
  if (std::abs(pct) < 1e4) return fmt::format("{:+.1f}%", pct);
  const std::string sci = fmt::format("{:.2e}", pct);  // "1.19e+05" -> "1.19e5"
  const std::size_t e = sci.find('e');
  // One fmt::format, not a chain of string +: GCC 12 reports a false -Wrestrict on the chain.
  return fmt::format("{}{}e{}%", pct > 0 ? "+" : "", sci.substr(0, e),
                     std::stoi(sci.substr(e + 1)));
}

std::string JoinText(const std::vector<std::string>& parts, std::string_view separator) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (i) out += separator;
    out += parts[i];
  }
  return out;
}

std::vector<double> NiceTicks(double lo, double hi, int target) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo)) return {lo};
  target = std::max(target, 2);
  const double raw = (hi - lo) / (target - 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  const double step = (f < 1.5 ? 1.0 : f < 3.0 ? 2.0 : f < 7.0 ? 5.0 : 10.0) * mag;
  // A relative 1e-9 of slack keeps end ticks that rounding puts a hair outside the range.
  const double k0 = std::ceil(lo / step - 1e-9);
  const double k1 = std::floor(hi / step + 1e-9);
  std::vector<double> ticks;
  for (double k = k0; k <= k1; k += 1.0) ticks.push_back(k * step);
  return ticks;
}

std::vector<std::string> FormatTicks(const std::vector<double>& ticks, double step) {
  double maxabs = 0.0;
  for (double t : ticks) maxabs = std::max(maxabs, std::abs(t));
  step = std::abs(step);
  std::vector<std::string> out;
  out.reserve(ticks.size());
  // Steps are 1, 2 or 5 times 10^e; the 1e-9 guards log10(1e-3) = -2.9999999999999996.
  const int e_step = step > 0 ? static_cast<int>(std::floor(std::log10(step) + 1e-9)) : 0;
  const bool fixed = step >= 1e-3 * (1 - 1e-9) && maxabs < 1e6;
  const int e_max = maxabs > 0 ? static_cast<int>(std::floor(std::log10(maxabs) + 1e-9)) : 0;
  for (double t : ticks) {
    if (t == 0.0 || std::abs(t) < 1e-9 * step) {
      out.push_back("0");
    } else if (fixed) {
      out.push_back(fmt::format("{:.{}f}", t, std::max(0, -e_step)));
    } else {
      out.push_back(CleanScientific(fmt::format("{:.{}e}", t, std::max(0, e_max - e_step)), true));
    }
  }
  return out;
}

}  // namespace acsroute
