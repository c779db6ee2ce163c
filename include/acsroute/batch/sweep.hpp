#pragma once
/// @file sweep.hpp
/// The one engine behind `acsroute batch` (candidate routes, batch.hpp) and `acsroute gains`
/// (a grid of variants, gain_table.hpp): many scenario documents, each parsed and evaluated
/// independently, in parallel with OpenMP, one row each. A case that fails (its document, its
/// scenario, its evaluation) becomes an error row with the message and the others go on.
/// Results do not depend on the thread count: cases share nothing mutable (Ipopt's solver, the
/// one shared resource, serialises itself, analysis/tuning_ipopt.cpp). The workers may be
/// forked processes instead (SweepTask::processes), which run Ipopt in parallel too. docs/batch.md,
/// docs/gains.md. Layer: batch.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "acsroute/io/scenario.hpp"

namespace acsroute {

/// Applies a merge patch (RFC 7386, nlohmann::json::merge_patch) to a scenario document, with
/// one exception: a patch's "route" whose "type" differs from the document's route type
/// replaces the route whole, since the keys of one route type do not apply to another (plain
/// RFC 7386 would keep e.g. alpha_rad next to points_deg). Batch entries and gain-table axis
/// values are both applied with it.
void MergeScenarioPatch(nlohmann::json& doc, const nlohmann::json& patch);

/// One case of a sweep, as its worker builds it.
struct SweepCase {
  /// Names the case in messages: the FILE part that ParseScenario puts before the JSON path,
  /// and the prefix of any other error ("routes.jsonl:line 7 (id a)", "sweep.json cell 3 ...").
  std::string location;
  nlohmann::json scenario;  ///< the scenario document (base merge-patched with the case's own)
  /// A problem found before the run (an unreadable entry): the case becomes an error row with
  /// exactly this message, without being parsed.
  std::string error;
};

/// What a sweep runs. Row is the caller's result type (one per case).
template <class Row>
struct SweepTask {
  std::size_t count = 0;           ///< number of cases, 0..count-1
  std::filesystem::path base_dir;  ///< resolves the cases' relative route files
  int threads = 0;                 ///< worker threads; 0: OpenMP's default (OMP_NUM_THREADS, cores)
  /// Builds case i (concurrently, in a worker: a large grid never holds all its documents).
  std::function<SweepCase(std::size_t index)> make_case;
  /// Evaluates case i's parsed scenario (concurrently: must not modify shared state). May throw:
  /// the exception becomes the case's error row.
  std::function<Row(std::size_t index, const Scenario& scenario)> evaluate;
  /// The error row of case i with `message` (prefixed with the case's location unless it starts
  /// with it already). Called concurrently.
  std::function<Row(std::size_t index, const std::string& message)> error_row;
  /// Optional: called as each case finishes, in completion order, one call at a time (for
  /// streaming results to disk and progress). May throw: the sweep stops starting new cases and
  /// RunSweep rethrows once the running ones are done.
  std::function<void(std::size_t index, const Row& row)> on_finished;
  /// Receives the rows in input order (case 0, 1, ...), one call at a time, each as soon as it
  /// and every case before it have finished. May throw, as on_finished.
  std::function<void(std::size_t index, Row&& row)> deliver;

  /// Run the workers as forked processes instead of threads (when there are 2 or more workers
  /// and cases; needs encode and decode). Each worker process owns its solver state, so the gain
  /// design runs in parallel (Debian's Ipopt 3.11 is not thread-safe: in threads its solves take
  /// turns). A worker that dies (a crash, the OOM killer) turns its case into an error row
  /// (error_row, "the worker process computing this case was killed by signal 9 ...") and a new
  /// worker takes over. make_case, evaluate and error_row then run in the workers, on_finished
  /// and deliver in the calling process. The caller must not have other threads that hold locks
  /// the workers need (fork copies only the calling thread).
  bool processes = false;
  /// The row as text, in a worker process, and back in the calling process: decode(encode(r))
  /// must equal r in every field the callbacks use (non-finite numbers included).
  std::function<std::string(const Row&)> encode;
  std::function<Row(const std::string&)> decode;
};

namespace detail {

/// Builds, parses (ParseScenario with the case's location as file name) and evaluates one case.
/// Returns nothing on success, else the error message: the case's own `error`, or the message of
/// any exception, prefixed with "LOCATION: " unless it already starts with the location.
std::optional<std::string> EvaluateSweepCase(const std::function<SweepCase()>& make_case,
                                             const std::filesystem::path& base_dir,
                                             const std::function<void(const Scenario&)>& evaluate);

/// The parallel loop (OpenMP `parallel for`, dynamic schedule: cases differ in cost). `work(i)`
/// runs concurrently; then, under one lock, `finished(i)` and `deliver(j)` for every j from the
/// next undelivered case on that has finished. The first exception of any callback stops new
/// work and is rethrown after the loop.
void RunParallel(std::size_t count, int threads, const std::function<void(std::size_t)>& work,
                 const std::function<void(std::size_t)>& finished,
                 const std::function<void(std::size_t)>& deliver);

/// The number of workers for `threads`: threads itself if > 0, else OpenMP's default
/// (OMP_NUM_THREADS, else one per core).
int WorkerCount(int threads);
/// RunParallel with forked worker processes (SweepTask::processes): work(i) runs in a worker and
/// returns the case's text, then in the calling process `finished(i, text)` (or, when the worker
/// died with case i in flight, `lost(i, message)`) and deliver, as in RunParallel, one call at a
/// time. Cases are handed out one at a time (dynamic schedule). The first exception of a
/// callback (or of work, sent back as its message) stops new work and is rethrown once every
/// worker has finished its case and exited.
void RunInProcesses(std::size_t count, int workers,
                    const std::function<std::string(std::size_t)>& work,
                    const std::function<void(std::size_t, std::string&&)>& finished,
                    const std::function<void(std::size_t, const std::string&)>& lost,
                    const std::function<void(std::size_t)>& deliver);
}  // namespace detail

/// Runs every case of `task` (see SweepTask for what is called where). Rows reach `deliver` in
/// input order whatever the thread count. Throws only what on_finished, deliver or error_row
/// throw.
template <class Row>
void RunSweep(const SweepTask<Row>& task) {
  std::vector<std::optional<Row>> rows(task.count);
  const auto compute = [&](std::size_t i) -> Row {
    std::optional<Row> row;
    const std::optional<std::string> error =
        detail::EvaluateSweepCase([&] { return task.make_case(i); }, task.base_dir,
                                  [&](const Scenario& sc) { row = task.evaluate(i, sc); });
    return error ? task.error_row(i, *error) : std::move(*row);
  };
  const auto finished = [&](std::size_t i) {
    if (task.on_finished) task.on_finished(i, *rows[i]);
  };
  const auto deliver = [&](std::size_t i) {
    task.deliver(i, std::move(*rows[i]));
    rows[i].reset();  // delivered: its memory is the caller's now
  };
  const int workers = detail::WorkerCount(task.threads);
  if (task.processes && task.encode && task.decode && workers > 1 && task.count > 1) {
    detail::RunInProcesses(
        task.count, workers, [&](std::size_t i) { return task.encode(compute(i)); },
        [&](std::size_t i, std::string&& text) {
          rows[i] = task.decode(text);
          finished(i);
        },
        [&](std::size_t i, const std::string& message) {
          rows[i] = task.error_row(i, message);
          finished(i);
        },
        deliver);
    return;
  }
  detail::RunParallel(
      task.count, workers, [&](std::size_t i) { rows[i] = compute(i); }, finished, deliver);
}

}  // namespace acsroute
