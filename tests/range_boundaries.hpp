#pragma once
/// @file range_boundaries.hpp
/// Test support: the boundary values of a declared option range, and the check that the scenario
/// loader and an options struct's Validate() accept and reject the same numbers there.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "acsroute/io/input_error.hpp"
#include "acsroute/io/scenario.hpp"
#include "acsroute/math/range.hpp"

namespace acsroute::test_support {

/// Each finite end of `r` and numbers just inside and just outside it (relative 1e-12, or
/// +-1e-300 at 0): coarse enough to survive a degrees -> radians -> degrees round trip.
inline std::vector<double> BoundaryValues(const Range& r) {
  std::vector<double> v;
  for (const double end : {r.lo, r.hi}) {
    if (!std::isfinite(end)) continue;
    const double d = end == 0 ? 1e-300 : 1e-12 * std::abs(end);
    v.insert(v.end(), {end - d, end, end + d});
  }
  return v;
}

/// One number option: its scenario section and key, its declared range and how the loader's
/// value (in the file's unit) lands on the options struct.
template <class Options>
struct OptionRange {
  std::string section, key;
  Range range;
  std::function<void(Options&, double)> set;
  /// Other keys the section needs (null: none). No default member initializer calling
  /// json::object(): GCC 12 then leaves that inline function undefined at link time.
  nlohmann::json others{};
};

/// For every option and boundary value: ParseScenario of `base` with only `section.key` (and
/// `others`) in the section accepts the value if and only if Options::Validate accepts default
/// options with it; values outside the range are rejected.
template <class Options>
void ExpectLoaderAndValidateAgree(const nlohmann::json& base, const std::filesystem::path& dir,
                                  const std::vector<OptionRange<Options>>& options) {
  for (const auto& o : options) {
    for (const double v : BoundaryValues(o.range)) {
      nlohmann::json doc = base;
      doc[o.section] = o.others.is_null() ? nlohmann::json::object() : o.others;
      doc[o.section][o.key] = v;
      bool loads = true;
      try {
        ParseScenario(doc, "t.json", dir);
      } catch (const InputError& e) {
        // A work cap (docs/limits.md, "... the limit is N (limits.max_...)") refusing a value
        // the range admits, such as a sample interval of 1e-300 s, is no range verdict: the
        // value passed the range check and asked for too much work afterwards.
        loads = std::string(e.what()).find("(limits.max_") != std::string::npos;
      }
      Options opt;
      o.set(opt, v);
      bool valid = true;
      try {
        opt.Validate();
      } catch (const std::invalid_argument&) {
        valid = false;
      }
      EXPECT_EQ(loads, valid) << o.section << "." << o.key << " = " << v;
      if (!o.range.Contains(v)) {
        EXPECT_FALSE(loads) << o.section << "." << o.key << " = " << v;
      }
    }
  }
}

/// The message of the std::invalid_argument that `options.Validate()` throws, or "" if it
/// accepts them.
template <class Options>
std::string ValidateError(const Options& options) {
  try {
    options.Validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace acsroute::test_support
