#pragma once
/// @file batch.hpp
/// Batch runs over a set of candidate routes (issue "acsroute batch"): parse the route set
/// (JSON array, JSON Lines or a GeoJSON FeatureCollection), build each candidate's scenario as
/// the base scenario merge-patched with the entry (MergeScenarioPatch, RFC 7386), evaluate the
/// candidates in parallel with the sweep engine (sweep.hpp, OpenMP; each candidate independent,
/// so the results do not depend on the thread count), stream one JSON line per candidate to
/// results.jsonl (flushed as it finishes, resumable) and sort a summary table. docs/batch.md
/// describes the formats. Sources: route_set.cpp (readers), batch.cpp (evaluators, runner),
/// batch_output.cpp (results.jsonl, summary.csv). Layer: batch.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "acsroute/io/scenario.hpp"
#include "acsroute/pipeline/pipeline.hpp"

namespace acsroute {

/// One entry of a route set, before evaluation.
struct BatchCandidate {
  std::string id;       ///< the entry's "id", the GeoJSON feature's id, or "#<index>"
  std::size_t index{};  ///< 0-based position in the route set (shards and sorting use it)
  /// Where the entry is, used as the FILE part of its messages: "ROUTES:line 7 (id a)" (JSON
  /// Lines), "ROUTES[3] (id a)" (array), "ROUTES:features[2] (id a)" (GeoJSON).
  std::string location;
  /// The candidate's scenario document: MergeScenarioPatch(base, entry without "id"); its "name"
  /// is the id unless the entry names itself. Null when `error` is set.
  nlohmann::json scenario;
  std::string error;  ///< a problem with the entry itself (invalid JSON line, not an object, ...)
};

/// A parsed route set.
struct RouteSet {
  std::string format;  ///< "jsonl", "array" or "geojson"
  std::vector<BatchCandidate> candidates;
};

/// Parses a route set. `file` names the set in messages; `base` is the base scenario document
/// (an object), or null when there is none (then every entry must be a full scenario).
/// Forms, told apart by the text: a JSON array of entries; a GeoJSON FeatureCollection (one
/// candidate per LineString feature, its route as "waypoints" over the base, which is then
/// required); otherwise JSON Lines (one entry per non-blank line; a single JSON object spread
/// over several lines is one entry). An entry is an object: an optional "id" (non-empty string or
/// integer) and scenario keys merged over the base.
/// Problems of one entry become that candidate's `error`; problems of the whole set throw
/// InputError: invalid JSON of an array or FeatureCollection, a malformed GeoJSON feature (the
/// GeoJSON reader's messages), a FeatureCollection without a base, no entries, and a repeated id
/// ("ROUTES:line 9: id: expected a unique id, found "a" (also line 3)"), since ids are what
/// --resume and the summary key on.
RouteSet ParseRouteSet(const std::string& text, const std::string& file,
                       const nlohmann::json& base);

/// Reads the route set file and, if given, the base scenario file (ReadJsonFile). A relative
/// GeoJSON route file of the base is made absolute against the base's directory, so that it
/// still resolves when candidates resolve their own relative paths against the route set's
/// directory.
RouteSet ReadRouteSet(const std::filesystem::path& routes,
                      const std::optional<std::filesystem::path>& base);

/// `--shard I/N`: candidate `index` belongs to shard I iff index % N == I (0 <= I < N), so N
/// shards partition any set and their results.jsonl files concatenate.
struct Shard {
  std::size_t index = 0, count = 1;
  bool Contains(std::size_t candidate_index) const { return candidate_index % count == index; }
};
/// Parses "I/N". Throws InputError("--shard", "", "I/N with integers 0 <= I < N", found).
Shard ParseShard(const std::string& text);

/// One candidate's outcome: a line of results.jsonl and a row of summary.csv.
struct BatchRow {
  std::string id;
  std::size_t index{};
  bool ok = false;                   ///< false: an error row (bad input, solver failure, exception)
  std::string verdict;               ///< "feasible", "infeasible", "geometry" or "error"
  std::string error;                 ///< the message of an error row
  std::vector<std::string> reasons;  ///< why not feasible
  std::optional<double> min_hard_margin;             ///< [-] smallest margin of the hard checks
  std::string binding_check;                         ///< the hard check with that margin
  std::string gains_source;                          ///< "scenario", "tuned" or "" (none)
  std::optional<double> k_a, k_omega;                ///< [N m], [N m s] gains of the confirmation
  std::optional<double> predicted_max_displacement;  ///< [m] analytic bound at the gains
  std::optional<double> predicted_max_dV_along;      ///< [m/s]
  std::optional<double> predicted_max_dV_cross;      ///< [m/s]
  std::optional<double> max_displacement;            ///< [m] simulated
  std::optional<double> max_dV_along, max_dV_cross;  ///< [m/s] simulated image-velocity errors
  std::optional<double> saturated_fraction;          ///< [-] simulated
  /// The evaluator's full JSON (the pipeline result) without wall-clock timings.
  nlohmann::json detail;
};

/// The results.jsonl object: id, index, status ("ok"/"error"), verdict, error (null or text),
/// reasons, min_hard_margin, binding_check, gains_source, k_a_Nm, k_omega_Nms,
/// predicted_max_displacement_m, predicted_max_image_velocity_error_along_m_s,
/// predicted_max_image_velocity_error_cross_m_s, max_displacement_m,
/// max_image_velocity_error_along_m_s, max_image_velocity_error_cross_m_s, saturated_fraction
/// (absent values are null), then "result": the detail.
nlohmann::json BatchRowJson(const BatchRow& row);
/// The inverse, for --resume. Throws InputError(file, "", ...) naming the missing/bad key.
BatchRow BatchRowFromJson(const nlohmann::json& j, const std::string& file);

/// Removes wall-clock timings (keys "time_s", "wall_time_s" and keys starting "timing_") at any
/// depth, so results.jsonl is identical between runs.
void StripTimings(nlohmann::json& j);

/// Evaluates one parsed scenario (of `candidate`), filling verdict and the result fields of a row
/// (id, index and ok are set by the runner). Called concurrently from several threads, so it
/// must not modify shared state. May throw: the runner turns any exception into an error row.
using CandidateEvaluator =
    std::function<BatchRow(const Scenario& scenario, const BatchCandidate& candidate)>;

/// Screen only (CheckFeasibility with its default options): verdict from the hard checks and
/// the geometry, detail = FeasibilityJson. No gains, no simulation.
CandidateEvaluator CheckOnlyEvaluator();

/// The whole pipeline (RunPipeline: check -> gain design -> closed-loop confirmation) with
/// `options`; verdict and reasons are the pipeline's, detail = PipelineResultJson without
/// timings. A failure the pipeline reports (unreachable targets, a failed simulation) is a
/// verdict with reasons, not an error row.
/// With `report_dir`, also writes each candidate's report (BuildFeasibilityReport, with the
/// simulated series kept) to report_dir / (ReportFileStem(id, index) + ".html" and ".md"); a
/// write failure makes the candidate an error row.
CandidateEvaluator PipelineEvaluator(const PipelineOptions& options,
                                     const std::optional<std::filesystem::path>& report_dir = {});

/// File stem of a candidate's report: the id where it is made of [A-Za-z0-9._-] and does not
/// start with '.', else the id with every other character replaced by '_' followed by
/// "-INDEX" (so two ids never share a file).
std::string ReportFileStem(const std::string& id, std::size_t index);

/// Parses and evaluates one candidate, as RunBatch's workers do (detail::EvaluateSweepCase);
/// never throws: an entry error, an InputError of the scenario ("ROUTES:line 7 (id a):
/// satellite.wheels.max_torque_Nm: expected ...") or any exception of the evaluator gives an
/// error row with the message (prefixed with the candidate's location).
BatchRow EvaluateCandidate(const BatchCandidate& candidate, const std::filesystem::path& base_dir,
                           const CandidateEvaluator& evaluate);

/// Summary order: verdict (feasible, infeasible, geometry, error), then min_hard_margin
/// descending (absent last), then id, then index. Deterministic.
void SortBatchRows(std::vector<BatchRow>& rows);

/// summary.csv text (header + one line per row, in the given order). Columns: id, index,
/// verdict, min_hard_margin, binding_check, gains_source, k_a_Nm, k_omega_Nms,
/// predicted_max_displacement_m, max_displacement_m, max_image_velocity_error_along_m_s,
/// max_image_velocity_error_cross_m_s, saturated_fraction, reasons (joined by "; "), error.
/// Empty field = not available. The dialect of csv.hpp: fields with commas, quotes, CR or LF are
/// quoted (RFC 4180), numbers in shortest round-trip form.
std::string BatchSummaryCsv(const std::vector<BatchRow>& rows);

struct BatchOptions {
  std::filesystem::path out_dir = "batch-out";  ///< created if missing
  int threads = 0;                              ///< 0: OpenMP's default (OMP_NUM_THREADS / cores)
  Shard shard;
  bool resume = false;    ///< continue DIR/results.jsonl, skipping the ids already there
  bool progress = false;  ///< draw a progress bar on stderr
};

struct BatchOutcome {
  std::vector<BatchRow> rows;  ///< every selected candidate (resumed + computed), sorted
  std::size_t computed = 0;    ///< evaluated in this run
  std::size_t resumed = 0;     ///< taken from an existing results.jsonl
  std::size_t feasible = 0, infeasible = 0, geometry = 0, errors = 0;
};

/// Runs the batch: selects the shard, reads DIR/results.jsonl when resuming (a truncated last
/// line of a killed run is cut off and recomputed; any other bad line is an InputError), refuses
/// an existing results.jsonl without `resume`, evaluates the rest with the sweep engine
/// (RunSweep) appending one line per candidate as it finishes (one at a time, flushed), then
/// writes DIR/summary.csv atomically (WriteFileAtomic). `base_dir` resolves the candidates'
/// relative route files. Throws InputError for output-directory and results.jsonl problems (a
/// write failure stops the run once the candidates in flight are done), std::runtime_error if
/// the summary cannot be written.
BatchOutcome RunBatch(const RouteSet& set, const std::filesystem::path& base_dir,
                      const CandidateEvaluator& evaluate, const BatchOptions& options);

}  // namespace acsroute
