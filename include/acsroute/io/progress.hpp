#pragma once
/// @file progress.hpp
/// A one-line progress bar on stderr for long runs (batch, gain tables): done/total, rate and
/// ETA, redrawn at most every 100 ms and only when stderr is a terminal (isatty(2)), so logs and
/// pipes stay clean. Thread-safe: workers may call Advance() concurrently. Layer: io.
///
/// No Debian-packaged C++ progress-bar library is worth a dependency for ~60 lines.

#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace acsroute {

class ProgressBar {
 public:
  /// `label`: a short word shown before the bar ("batch"); `total`: the number of items.
  /// `enabled`: draw at all (the CLI passes IsTerminal(stderr) unless --quiet).
  ProgressBar(std::string label, std::size_t total, bool enabled);
  ~ProgressBar();  ///< finishes the line (Finish()) if it was drawn
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  /// Counts `n` more items done; redraws if 100 ms passed since the last draw (or at the end).
  void Advance(std::size_t n = 1);
  /// Draws the final state and ends the line. Idempotent.
  void Finish();

  /// The text of the bar for a state, without terminal control characters:
  /// "batch [=====>    ] 12/20  4.1/s  ETA 2s" (at the end "... in 5s"). Exposed for tests.
  static std::string Format(const std::string& label, std::size_t done, std::size_t total,
                            double elapsed_s);

  /// True if stderr is a terminal.
  static bool StderrIsTerminal();

 private:
  void DrawLocked(bool force);

  std::string label_;
  std::size_t total_ = 0, done_ = 0;
  bool enabled_ = false, finished_ = false;
  std::chrono::steady_clock::time_point start_, last_draw_;
  std::mutex mutex_;
};

}  // namespace acsroute
