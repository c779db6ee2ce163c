#include "acsroute/batch/sweep.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <atomic>
#include <exception>
#include <mutex>

namespace acsroute {

void MergeScenarioPatch(nlohmann::json& doc, const nlohmann::json& patch) {
  if (patch.is_object() && patch.contains("route") && patch["route"].is_object() &&
      patch["route"].contains("type") && doc.is_object() && doc.contains("route") &&
      doc["route"].is_object() &&
      doc["route"].value("type", nlohmann::json()) != patch["route"]["type"]) {
    doc["route"] = nlohmann::json::object();
  }
  doc.merge_patch(patch);
}

namespace detail {

std::optional<std::string> EvaluateSweepCase(const std::function<SweepCase()>& make_case,
                                             const std::filesystem::path& base_dir,
                                             const std::function<void(const Scenario&)>& evaluate) {
  std::string location;
  // Every message names the case; ParseScenario's already start with its location.
  const auto located = [&](const std::string& message) {
    if (location.empty() || message.rfind(location, 0) == 0) return message;
    return fmt::format("{}: {}", location, message);
  };
  try {
    const SweepCase c = make_case();
    location = c.location;
    if (!c.error.empty()) return c.error;
    evaluate(ParseScenario(c.scenario, c.location, base_dir));
    return std::nullopt;
  } catch (const std::exception& e) {
    return located(*e.what() ? e.what() : "unknown failure");
  } catch (...) {
    return located("unknown failure");
  }
}

int WorkerCount(int threads) { return threads > 0 ? threads : omp_get_max_threads(); }

void RunParallel(std::size_t count, int threads, const std::function<void(std::size_t)>& work,
                 const std::function<void(std::size_t)>& finished,
                 const std::function<void(std::size_t)>& deliver) {
  std::mutex mutex;  // guards done, next, failure and the serialised callbacks
  std::vector<char> done(count, 0);
  std::size_t next = 0;  // first case not yet delivered
  std::exception_ptr failure;
  std::atomic<bool> stop{false};
  const int nt = WorkerCount(threads);
  const auto n = static_cast<std::ptrdiff_t>(count);
  // Exceptions must not leave an OpenMP region: each iteration catches its own and records the
  // first; the others then skip their work.
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt)
  for (std::ptrdiff_t k = 0; k < n; ++k) {
    if (stop.load()) continue;
    const auto i = static_cast<std::size_t>(k);
    // Records the exception being handled; the caller holds the lock.
    auto fail = [&] {
      if (!failure) failure = std::current_exception();
      stop = true;
    };
    try {
      work(i);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(mutex);
      fail();
      continue;
    }
    const std::lock_guard<std::mutex> lock(mutex);
    if (stop.load()) continue;
    try {
      finished(i);
      done[i] = 1;
      for (; next < count && done[next]; ++next) deliver(next);
    } catch (...) {
      // Still under the lock: no other worker's callback can run between a failing callback
      // and the stop (catching outside the lock let one slip in).
      fail();
    }
  }
  if (failure) std::rethrow_exception(failure);
}

}  // namespace detail
}  // namespace acsroute
