#pragma once
// CLI11 validators built on math/range.hpp's Range, so that an option's range is declared once
// (next to the library option it sets) and its message names the flag, the range and what was
// given: "--sample-interval: expected a number > 0 s, found 0". CLI11's own numeric checks
// print their bounds with %f (309 digits for DBL_MAX) and let "nan" through.

#include <CLI/CLI.hpp>
#include <string>

#include "acsroute/math/range.hpp"

namespace acsroute::cli {

/// Worker threads of `batch` and `gains`: 0 lets OpenMP choose (OMP_NUM_THREADS or one per
/// core). 256 is far beyond any useful count for work that is CPU-bound (a candidate is a few
/// milliseconds to seconds of computation) on today's machines, and low enough that the
/// threads' stacks (8 MiB each by default: 2 GiB of address space) and the OS's thread limit
/// are not exhausted, which is what crashed `--threads 1000000` inside libgomp.
inline constexpr Range kThreadsRange = Range::Closed(0, 256);

/// Adds --workers process|thread (default process) for the parallel sweeps (batch, gains):
/// forked worker processes run the gain design in parallel, threads take turns in Ipopt.
void AddWorkersOption(CLI::App& app, std::string& workers);

/// A validator admitting a finite number in `range` (never nan or inf, no trailing text);
/// `unit` (e.g. "s") follows the range in the message. The whole text must be the number.
CLI::Validator NumberIn(const Range& range, const std::string& unit = "");
/// A validator admitting a decimal integer in `range`, without leading zeros: "expected an
/// integer in [0, 256], found 1000000".
CLI::Validator IntegerIn(const Range& range);

}  // namespace acsroute::cli
