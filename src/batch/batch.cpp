// The batch runner (docs/batch.md): the evaluators, one candidate's row, and RunBatch over the
// sweep engine (sweep.hpp) with results.jsonl streamed and the summary written at the end.
#include "acsroute/batch/batch.hpp"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <optional>
#include <stdexcept>

#include "acsroute/analysis/feasibility.hpp"
#include "acsroute/batch/sweep.hpp"
#include "acsroute/io/atomic_file.hpp"
#include "acsroute/io/feasibility_io.hpp"
#include "acsroute/io/input_error.hpp"
#include "acsroute/io/pipeline_io.hpp"
#include "acsroute/io/progress.hpp"
#include "acsroute/io/scenario.hpp"
#include "acsroute/report/feasibility_report.hpp"

namespace acsroute {

using nlohmann::json;

namespace {

// Smallest margin of the hard checks and its check's name. "span" (the reference covers the
// requested span) is pass/fail, its margin 0 whenever it passes, so it would always bind.
// The smallest margin of the hard checks, overall and split into the wheel checks (what the ACS
// must deliver) and the geometry checks (what the orbit and route allow).
void FillMargins(BatchRow& row, const std::vector<Check>& checks) {
  const auto keep = [](std::optional<double>* margin, std::string* binding, const Check& c) {
    if (!*margin || *c.margin < **margin) {
      *margin = *c.margin;
      *binding = c.name;
    }
  };
  for (const Check& c : checks) {
    if (!c.hard || !c.margin || !std::isfinite(*c.margin) || c.name == "span") continue;
    keep(&row.min_hard_margin, &row.binding_check, c);
    const bool wheel = c.name.rfind("torque_", 0) == 0 || c.name.rfind("momentum_", 0) == 0;
    if (wheel)
      keep(&row.min_acs_margin, &row.acs_binding_check, c);
    else
      keep(&row.min_geometry_margin, &row.geometry_binding_check, c);
  }
}

}  // namespace

CandidateEvaluator CheckOnlyEvaluator() {
  return [](const Scenario& sc, const BatchCandidate&) {
    const ReferenceGenerator gen = sc.reference_generator();
    const FeasibilityResult r = CheckFeasibility(gen, sc.reference_options(), sc.mission.spacecraft,
                                                 sc.mission.disturbances, FeasibilityOptions{});
    BatchRow row;
    row.verdict = r.geometry_failure ? "geometry" : (r.feasible ? "feasible" : "infeasible");
    row.reasons = r.reasons;
    FillMargins(row, r.checks);
    row.detail = FeasibilityJson(sc, r);
    return row;
  };
}

std::string ReportFileStem(const std::string& id, std::size_t index) {
  std::string stem = id;
  bool changed = stem.empty() || stem.front() == '.';
  for (char& c : stem) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '.' || c == '_' || c == '-';
    if (!keep) {
      c = '_';
      changed = true;
    }
  }
  if (!stem.empty() && stem.front() == '.') stem.front() = '_';
  return changed ? fmt::format("{}-{}", stem, index) : stem;
}

CandidateEvaluator PipelineEvaluator(const PipelineOptions& pipeline_options,
                                     const std::optional<std::filesystem::path>& report_dir) {
  PipelineOptions options = pipeline_options;
  if (report_dir) options.keep_series = true;  // the report plots the simulated series
  return [options, report_dir](const Scenario& sc, const BatchCandidate& candidate) {
    const PipelineResult r = RunPipeline(sc, options);
    BatchRow row;
    if (report_dir) {
      const ReportDocument doc = BuildFeasibilityReport(sc, r);
      const std::filesystem::path stem =
          *report_dir / ReportFileStem(candidate.id, candidate.index);
      // A failed write is the run's failure, not the candidate's: kept apart from `error` so
      // that the candidate is not recorded as an error row that --resume would skip.
      try {
        WriteHtmlReport(doc, stem.string() + ".html");
        WriteMarkdownReport(doc, stem.string() + ".md");
      } catch (const std::exception& e) {
        row.write_failure = e.what();
      }
    }
    row.verdict = VerdictName(r.verdict);
    row.reasons = r.reasons;
    FillMargins(row, r.check.checks);
    // Gains only where they were used: a geometry failure stops before design and confirmation.
    if (r.gains_source != GainsSource::kNone && (r.tuning || r.simulation)) {
      row.gains_source = GainsSourceName(r.gains_source);
      row.k_a = r.control.k_a;
      row.k_omega = r.control.k_omega;
    }
    if (r.predicted) {
      row.predicted_max_displacement = r.predicted->max_displacement;
      row.predicted_max_dV_along = r.predicted->max_dV_along;
      row.predicted_max_dV_cross = r.predicted->max_dV_cross;
    }
    if (r.simulation) {
      row.max_displacement = r.simulation->max_displacement;
      row.max_dV_along = r.simulation->max_dV_along;
      row.max_dV_cross = r.simulation->max_dV_cross;
      row.saturated_fraction = r.simulation->saturated_fraction;
    }
    row.detail = PipelineResultJson(sc, r, /*timing=*/false);
    return row;
  };
}

namespace {

SweepCase CandidateCase(const BatchCandidate& c) { return {c.location, c.scenario, c.error}; }

// The row as results.jsonl and the summary get it: the candidate's id and index, an evaluator's
// row that carries an error made an error row, wall-clock timings removed.
BatchRow FinishRow(const BatchCandidate& c, BatchRow row) {
  if (!row.error.empty()) {
    std::string error = std::move(row.error);
    row = BatchRow{};
    row.error = std::move(error);
    row.verdict = "error";
  }
  row.id = c.id;
  row.index = c.index;
  row.ok = row.error.empty();
  StripTimings(row.detail);
  return row;
}

BatchRow ErrorRow(const BatchCandidate& c, const std::string& message) {
  BatchRow row;
  row.error = message;
  return FinishRow(c, std::move(row));
}

}  // namespace

BatchRow EvaluateCandidate(const BatchCandidate& candidate, const std::filesystem::path& base_dir,
                           const CandidateEvaluator& evaluate) {
  BatchRow row;
  const std::optional<std::string> error =
      detail::EvaluateSweepCase([&] { return CandidateCase(candidate); }, base_dir,
                                [&](const Scenario& sc) { row = evaluate(sc, candidate); });
  return error ? ErrorRow(candidate, *error) : FinishRow(candidate, std::move(row));
}

void TallyBatchOutcome(BatchOutcome& outcome) {
  SortBatchRows(outcome.rows);
  outcome.feasible = outcome.infeasible = outcome.geometry = outcome.errors = 0;
  for (const BatchRow& r : outcome.rows) {
    if (!r.ok)
      ++outcome.errors;
    else if (r.verdict == "feasible")
      ++outcome.feasible;
    else if (r.verdict == "geometry")
      ++outcome.geometry;
    else
      ++outcome.infeasible;
  }
}

OutputDirectoryLock LockBatchOutput(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw InputError::Detail(dir.string(), "", "cannot create the output directory");
  return OutputDirectoryLock(dir);
}

std::optional<OutputDirectoryLock> LockUnlessHeld(const OutputDirectoryLock* held,
                                                  const std::filesystem::path& dir,
                                                  const char* who) {
  if (!held) return LockBatchOutput(dir);
  if (held->directory() != dir)
    throw std::logic_error(fmt::format("{}: the lock given is on {}, not on {}", who,
                                       held->directory().string(), dir.string()));
  return std::nullopt;
}

BatchOutcome RunBatch(const RouteSet& set, const std::filesystem::path& base_dir,
                      const CandidateEvaluator& evaluate, const BatchOptions& options) {
  const std::filesystem::path& dir = options.out_dir;
  // The lock first: the resume read, the repair and every write below assume one writer.
  const std::optional<OutputDirectoryLock> own_lock = LockUnlessHeld(options.lock, dir, "RunBatch");
  const std::filesystem::path results_path = dir / "results.jsonl";
  ResultsFile results(results_path, options.resume, options.notice);
  std::map<std::string, BatchRow>& done = results.rows();

  BatchOutcome outcome;
  std::vector<const BatchCandidate*> todo;
  for (const BatchCandidate& c : set.candidates) {
    if (!options.shard.Contains(c.index)) continue;
    if (const auto it = done.find(c.id); it != done.end()) {
      outcome.rows.push_back(it->second);
      ++outcome.resumed;
    } else {
      todo.push_back(&c);
    }
  }

  {
    ProgressBar bar("batch", todo.size(), options.progress);
    SweepTask<BatchRow> task;
    task.count = todo.size();
    task.base_dir = base_dir;
    task.threads = options.threads;
    task.processes = options.processes;
    task.encode = EncodeBatchRow;
    task.decode = DecodeBatchRow;
    task.make_case = [&](std::size_t k) { return CandidateCase(*todo[k]); };
    task.evaluate = [&](std::size_t k, const Scenario& sc) {
      return FinishRow(*todo[k], evaluate(sc, *todo[k]));
    };
    task.error_row = [&](std::size_t k, const std::string& m) { return ErrorRow(*todo[k], m); };
    // Each line is written and synced the moment its candidate finishes, in completion order,
    // so a killed batch loses only the candidates in flight. A failed write throws: the sweep
    // starts no candidate after it and records none of those in flight.
    // `stopped` makes the stop sticky: the sweep sets its own stop flag only after the failing
    // callback has released its lock, so another worker's callback may still come in between.
    bool stopped = false;  // the callbacks run one at a time
    task.on_finished = [&](std::size_t, const BatchRow& row) {
      if (stopped) throw std::runtime_error("the batch stopped after a failed write");
      stopped = true;
      if (!row.write_failure.empty())
        throw std::runtime_error(fmt::format(
            "{}; the batch stopped before recording this candidate: run again with --resume to "
            "continue",
            row.write_failure));
      results.Append(BatchRowJson(row).dump(-1, ' ', false, json::error_handler_t::replace) + "\n");
      stopped = false;
      bar.Advance();
    };
    task.deliver = [&](std::size_t, BatchRow&& row) {
      outcome.rows.push_back(std::move(row));
      ++outcome.computed;
    };
    RunSweep(task);
  }
  // Every line on the disk before the summary says the run is complete.
  results.Sync();

  TallyBatchOutcome(outcome);
  WriteFileAtomic(dir / "summary.csv", BatchSummaryCsv(outcome.rows));
  return outcome;
}

}  // namespace acsroute
