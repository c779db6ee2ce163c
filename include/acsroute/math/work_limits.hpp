#pragma once
/// @file work_limits.hpp
/// Caps on the work one command may do (docs/limits.md): every loop whose length a user's
/// number sets (reference samples and p-equation steps, simulation steps, sweep cells) is
/// estimated before it starts, and refused above its cap with the estimate, what it was computed
/// from and how to get past it. The caps and their admissible range are declared here once; the
/// scenario loader reads them from the scenario's "limits" section and the algorithms check
/// them. Layer: math.

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>

#include "acsroute/math/range.hpp"

namespace acsroute {

/// The caps (documented defaults; scenario keys "limits.max_*", docs/limits.md). Counts are
/// doubles so that an estimate of any size compares without overflow.
struct WorkLimits {
  /// Samples of one reference trajectory, ~340 B and ~5 us each (1e6: ~340 MB, ~5 s).
  /// "limits.max_reference_samples".
  double max_reference_samples = 1e6;
  /// RK4 steps of the p-equation in one synthesis, a dense-output node (32 B) and ~5 us each
  /// (2e6: ~64 MB, ~10 s). "limits.max_reference_steps".
  double max_reference_steps = 2e6;
  /// Integrator steps of one closed-loop simulation, ~4 us each, constant memory (rows are
  /// streamed; 1e7: ~40 s). "limits.max_simulation_steps".
  double max_simulation_steps = 1e7;
  /// Every cap must be a count in this range: >= 1 so that any run is possible, <= 1e12 so
  /// that a cap can never be "unlimited" by mistake (1e12 steps are ~50 days).
  static constexpr Range kCapRange = Range::Closed(1, 1e12);
  /// Throws std::invalid_argument naming the key unless every cap is in kCapRange.
  void Validate() const {
    CheckInRange("limits.max_reference_samples", max_reference_samples, kCapRange);
    CheckInRange("limits.max_reference_steps", max_reference_steps, kCapRange);
    CheckInRange("limits.max_simulation_steps", max_simulation_steps, kCapRange);
  }
};

/// Thrown when an estimate of the work exceeds its cap. An invalid_argument: the input asks for
/// more than the documented cap (the CLI reports it as bad input, exit 2).
class WorkLimitError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Throws WorkLimitError "WHAT would take ESTIMATE UNIT (HOW); the limit is LIMIT (KEY): HINT"
/// unless `estimate` <= `limit`. A NaN estimate is refused too. `how` says what the estimate
/// was computed from ("duration_s 300 / step_s 1e-09"), `key` is the cap's scenario key.
inline void CheckWork(std::string_view what, double estimate, std::string_view unit,
                      std::string_view how, double limit, std::string_view key,
                      std::string_view hint) {
  if (estimate <= limit) return;
  throw WorkLimitError(fmt::format("{} would take {:.2g} {} ({}); the limit is {:.2g} ({}): {}",
                                   what, estimate, unit, how, limit, key, hint));
}

}  // namespace acsroute
