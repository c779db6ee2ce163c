#pragma once
/// @file sweep.hpp
/// The one engine behind `acsroute batch` (candidate routes, batch.hpp) and `acsroute gains`
/// (a grid of variants, gain_table.hpp): many scenario documents, each parsed and evaluated
/// independently, in parallel with OpenMP, one row each. A case that fails (its document, its
/// scenario, its evaluation) becomes an error row with the message and the others go on.
/// Results do not depend on the thread count: cases share nothing mutable (Ipopt's solver, the
/// one shared resource, serialises itself, analysis/tuning_ipopt.cpp). docs/batch.md,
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

}  // namespace detail

/// Runs every case of `task` (see SweepTask for what is called where). Rows reach `deliver` in
/// input order whatever the thread count. Throws only what on_finished, deliver or error_row
/// throw.
template <class Row>
void RunSweep(const SweepTask<Row>& task) {
  std::vector<std::optional<Row>> rows(task.count);
  detail::RunParallel(
      task.count, task.threads,
      [&](std::size_t i) {
        std::optional<Row> row;
        const std::optional<std::string> error =
            detail::EvaluateSweepCase([&] { return task.make_case(i); }, task.base_dir,
                                      [&](const Scenario& sc) { row = task.evaluate(i, sc); });
        rows[i] = error ? task.error_row(i, *error) : std::move(*row);
      },
      [&](std::size_t i) {
        if (task.on_finished) task.on_finished(i, *rows[i]);
      },
      [&](std::size_t i) {
        task.deliver(i, std::move(*rows[i]));
        rows[i].reset();  // delivered: its memory is the caller's now
      });
}

}  // namespace acsroute
