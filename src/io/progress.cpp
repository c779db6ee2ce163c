#include "acsroute/io/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace acsroute {

namespace {

constexpr auto kRedrawInterval = std::chrono::milliseconds(100);
constexpr int kBarWidth = 24;

// "2s", "3m05s", "1h02m": short enough to keep the line under 80 columns.
std::string Duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = std::lround(s);
  if (t < 60) return fmt::format("{}s", t);
  if (t < 3600) return fmt::format("{}m{:02}s", t / 60, t % 60);
  return fmt::format("{}h{:02}m", t / 3600, (t % 3600) / 60);
}

}  // namespace

ProgressBar::ProgressBar(std::string label, std::size_t total, bool enabled)
    : label_(std::move(label)),
      total_(total),
      enabled_(enabled),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_ - kRedrawInterval) {}

ProgressBar::~ProgressBar() { Finish(); }

std::string ProgressBar::Format(const std::string& label, std::size_t done, std::size_t total,
                                double elapsed_s) {
  const double fraction = total == 0 ? 1.0 : static_cast<double>(done) / static_cast<double>(total);
  const int filled = static_cast<int>(fraction * kBarWidth);
  std::string bar(static_cast<std::size_t>(filled), '=');
  if (filled < kBarWidth) bar += '>';
  bar.resize(kBarWidth, ' ');
  const double rate = elapsed_s > 0 ? static_cast<double>(done) / elapsed_s : 0.0;
  const std::string eta =
      done >= total ? Duration(elapsed_s)
                    : (rate > 0 ? Duration(static_cast<double>(total - done) / rate) : "?");
  return fmt::format("{} [{}] {}/{}  {:.1f}/s  {} {}", label, bar, done, total, rate,
                     done >= total ? "in" : "ETA", eta);
}

bool ProgressBar::StderrIsTerminal() { return ::isatty(2) == 1; }

void ProgressBar::Advance(std::size_t n) {
  std::lock_guard<std::mutex> lock(mutex_);
  done_ += n;
  DrawLocked(done_ >= total_);
}

void ProgressBar::Finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  finished_ = true;
  if (!enabled_) return;
  DrawLocked(true);
  std::fputc('\n', stderr);
  std::fflush(stderr);
}

void ProgressBar::DrawLocked(bool force) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (!force && now - last_draw_ < kRedrawInterval) return;
  last_draw_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  // \r back to column 0, \x1b[K clears what a longer previous line left behind.
  fmt::print(stderr, "\r{}\x1b[K", Format(label_, done_, total_, elapsed));
  std::fflush(stderr);
}

}  // namespace acsroute
