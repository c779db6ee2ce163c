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

#include <chrono>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "acsroute/io/output_lock.hpp"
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
  std::string sha256;  ///< SHA-256 of the route set's bytes (ReadRouteSet; "" from ParseRouteSet)
  std::string base_sha256;  ///< SHA-256 of the base scenario's bytes ("" if none)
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
  std::optional<double> min_hard_margin;  ///< [-] smallest margin of the hard checks
  std::string binding_check;              ///< the hard check with that margin
  /// [-] smallest margin of the wheel checks (torque_*, momentum_*): what the ACS must deliver
  std::optional<double> min_acs_margin;
  std::string acs_binding_check;  ///< the wheel check with that margin
  /// [-] smallest margin of the geometry checks (visibility, off_nadir, sin_zeta, tangent_e2,
  /// sun_elevation): what the orbit and the route allow whatever the ACS
  std::optional<double> min_geometry_margin;
  std::string geometry_binding_check;                ///< the geometry check with that margin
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
  /// Not part of results.jsonl: an output of the candidate itself (its report) could not be
  /// written. RunBatch then stops at this candidate without recording it, as for a failed
  /// results.jsonl write, so that --resume computes it again (a disk full is not a property
  /// of the candidate).
  std::string write_failure;
};

/// The results.jsonl object: id, index, status ("ok"/"error"), verdict, error (null or text),
/// reasons, min_hard_margin, binding_check, min_acs_margin, acs_binding_check,
/// min_geometry_margin, geometry_binding_check, gains_source, k_a_Nm, k_omega_Nms,
/// predicted_max_displacement_m, predicted_max_image_velocity_error_along_m_s,
/// predicted_max_image_velocity_error_cross_m_s, max_displacement_m,
/// max_image_velocity_error_along_m_s, max_image_velocity_error_cross_m_s, saturated_fraction
/// (absent values are null), then "result": the detail.
nlohmann::json BatchRowJson(const BatchRow& row);
/// The inverse, for --resume. Throws InputError(file, "", ...) naming the missing/bad key.
BatchRow BatchRowFromJson(const nlohmann::json& j, const std::string& file);

/// The row as bytes for the sweep's worker processes (SweepTask::encode): CBOR (RFC 8949,
/// nlohmann::json::to_cbor) of BatchRowJson plus the exact numbers (non-finite ones too) and
/// write_failure, so that DecodeBatchRow gives back the row field for field, byte for byte in
/// its texts (CBOR does not require valid UTF-8 of nlohmann's reader). Not a file format.
std::string EncodeBatchRow(const BatchRow& row);
/// The inverse of EncodeBatchRow. Throws (nlohmann::json::exception, InputError) if the bytes
/// are not one.
BatchRow DecodeBatchRow(const std::string& bytes);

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
/// write failure is recorded in the row's `write_failure` (RunBatch stops there).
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

/// One line of a results.jsonl read back (ParseResultsText).
struct ResultsLine {
  std::size_t number = 0;  ///< 1-based line number in the file
  std::string text;        ///< the line as written, without its newline
  BatchRow row;            ///< the line read (BatchRowFromJson)
};

/// A results.jsonl text read back: its result lines and what is cut off as a torn tail.
struct ResultsText {
  std::vector<ResultsLine> lines;  ///< every line that reads as a result, in file order
  /// Bytes of the text that stay: up to the last complete line, less a torn last line.
  std::size_t keep = 0;
  /// What the torn tail held, one clause each ("PATH: dropped an incomplete last line (line 6:
  /// 120 bytes without a newline, left by an interrupted run)"; the caller adds what follows
  /// for the candidate). Empty when the text ends at a complete line that reads.
  std::vector<std::string> notes;
};

/// Reads a results.jsonl text as --resume does (`name` names the file in messages): blank lines
/// are skipped, an incomplete last line (no newline) and a last line that does not read as a
/// result are a torn tail (left out of `lines`, noted in `notes`); any other line that does not
/// read throws InputError naming "NAME:line N". Repeated ids are kept: the caller decides.
ResultsText ParseResultsText(const std::string& text, const std::string& name);

/// Reads the results.jsonl at `path` read-only (the file is left as it is, a torn tail
/// included) and parses it (ParseResultsText). Throws InputError "PATH: cannot open file:
/// REASON" (missing, not a regular file, no permission) or as ParseResultsText.
ResultsText ReadResultsFile(const std::filesystem::path& path);

/// DIR/results.jsonl as RunBatch writes it: append-only, one complete line per candidate,
/// ending at its last complete line after any failure (docs/outputs-safety.md). Open it only
/// under the output directory's lock (OutputDirectoryLock): it assumes a single writer.
///
/// Each line goes out in one write() loop at the file's known good length. If a write fails,
/// the file is cut back (ftruncate) to the last complete line before the error is thrown. The
/// file is synced (fdatasync) after a line when the last sync is over kSyncInterval old, and by
/// Sync(): a power cut loses at most the lines since the last sync, which --resume recomputes.
class ResultsFile {
 public:
  /// Opens `path`. Without `resume` the file is created exclusively (O_EXCL, no symlink
  /// followed): an existing one throws InputError "PATH: already exists: pass --resume to
  /// continue it, or choose another --out". With `resume` an existing file is read (rows(), the
  /// first line of an id wins) and a torn tail repaired: an incomplete last line (no newline:
  /// a killed run, a power cut) and a last line that does not parse (a torn write glued to a
  /// later one) are cut off the file, each with a message to `notice`, so their candidates are
  /// computed again; an unreadable line before the last throws InputError naming
  /// "PATH:line N". Other failures throw InputError "PATH: cannot open file ...: REASON".
  ResultsFile(std::filesystem::path path, bool resume,
              const std::function<void(const std::string&)>& notice = {});
  ~ResultsFile();
  ResultsFile(const ResultsFile&) = delete;
  ResultsFile& operator=(const ResultsFile&) = delete;

  /// Appends `line` (one results.jsonl line, ending in '\n'). On failure cuts the file back to
  /// its previous length and throws std::runtime_error "PATH: write failed: REASON; the file
  /// ends at its last complete line (N results): run again with --resume to continue".
  void Append(const std::string& line);
  /// Syncs what was appended (fdatasync). On failure cuts the file back to the last synced line
  /// (what followed may not be on the disk) and throws as Append. After a failure of either,
  /// both throw std::logic_error.
  void Sync();
  /// The rows read on resume, by id.
  std::map<std::string, BatchRow>& rows() { return rows_; }
  /// Complete lines in the file (read on resume + appended).
  std::size_t lines() const { return lines_; }

  /// Append() syncs when the last sync is at least this old (at most one sync a second from a
  /// stream of cheap candidates; a slow candidate's line is synced at once).
  static constexpr std::chrono::seconds kSyncInterval{1};

 private:
  // Cuts the file to `length` (holding `lines` lines) and throws the write failure.
  [[noreturn]] void FailWrite(int error, long long length, std::size_t lines);

  std::filesystem::path path_;
  int fd_ = -1;
  long long good_length_ = 0;    // bytes up to and including the last complete line
  long long synced_length_ = 0;  // bytes known to be on the disk
  std::size_t lines_ = 0, synced_lines_ = 0;
  std::chrono::steady_clock::time_point last_sync_;
  bool failed_ = false;  // a write or sync failed: no more appends
  std::map<std::string, BatchRow> rows_;
};

struct BatchOptions {
  std::filesystem::path out_dir = "batch-out";  ///< created if missing
  int threads = 0;                              ///< 0: OpenMP's default (OMP_NUM_THREADS / cores)
  /// Workers as forked processes rather than threads (SweepTask::processes): the gain design
  /// then runs in parallel too. The results are the same either way.
  bool processes = false;
  Shard shard;
  bool resume = false;    ///< continue DIR/results.jsonl, skipping the ids already there
  bool progress = false;  ///< draw a progress bar on stderr
  /// The caller's lock on out_dir (LockBatchOutput), when it holds one across more writes into
  /// DIR than RunBatch's (the CLI: the batch report after it). Null: RunBatch takes its own for
  /// the run.
  const OutputDirectoryLock* lock = nullptr;
  /// Receives what the run wants the user to know but is not an error (the repair of a torn
  /// results.jsonl on resume). None: nothing is reported.
  std::function<void(const std::string&)> notice;
};

struct BatchOutcome {
  std::vector<BatchRow> rows;  ///< every selected candidate (resumed + computed), sorted
  std::size_t computed = 0;    ///< evaluated in this run
  std::size_t resumed = 0;     ///< taken from an existing results.jsonl
  /// A merge (merge.hpp: MergeBatchShards) instead of a run: the shard directories the rows
  /// were joined from (as given), which the batch report names in place of the computed and
  /// resumed counts, and the number of candidates of the set none of them held. Empty and 0
  /// for a batch run.
  std::vector<std::string> merged_from;
  std::size_t missing = 0;
  std::size_t feasible = 0, infeasible = 0, geometry = 0, errors = 0;
};

/// Sorts outcome.rows (SortBatchRows) and counts them by verdict into outcome.feasible,
/// infeasible, geometry and errors (an error row counts as an error whatever its verdict).
void TallyBatchOutcome(BatchOutcome& outcome);

/// Creates the batch output directory `dir` if missing and locks it (OutputDirectoryLock).
/// Throws InputError "DIR: cannot create the output directory", else as OutputDirectoryLock.
OutputDirectoryLock LockBatchOutput(const std::filesystem::path& dir);

/// The lock a writer into `dir` needs: none when the caller's `held` lock is on `dir` already,
/// else a new one (LockBatchOutput). `who` names the caller in the std::logic_error thrown when
/// `held` is on another directory.
std::optional<OutputDirectoryLock> LockUnlessHeld(const OutputDirectoryLock* held,
                                                  const std::filesystem::path& dir,
                                                  const char* who);

/// Runs the batch: locks DIR (LockBatchOutput, unless options.lock holds it already: a second
/// writer is refused), selects the shard, opens DIR/results.jsonl (ResultsFile: refused if
/// it exists without `resume`; read and its torn tail repaired with it), evaluates the rest with
/// the sweep engine (RunSweep) appending one line per candidate as it finishes (one at a time,
/// synced), then writes DIR/summary.csv atomically (WriteFileAtomic). `base_dir` resolves the
/// candidates' relative route files. Throws InputError for results.jsonl problems on opening,
/// std::runtime_error when DIR is locked by another process, and at the first failed write
/// (of results.jsonl, a candidate's report, the summary): no candidate starts after it, the
/// ones in flight are not recorded, and results.jsonl ends at its last complete line.
BatchOutcome RunBatch(const RouteSet& set, const std::filesystem::path& base_dir,
                      const CandidateEvaluator& evaluate, const BatchOptions& options);

}  // namespace acsroute
