#include <fmt/format.h>

#include <optional>

#include "acsroute/batch/batch.hpp"
#include "acsroute/batch/batch_report.hpp"
#include "acsroute/io/input_error.hpp"
#include "acsroute/io/progress.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "option_checks.hpp"

namespace acsroute::cli {

void SetupBatch(CLI::App& app, BatchOptions& opt) {
  app.add_option("ROUTES", opt.routes,
                 "route set: JSON array, JSON Lines or GeoJSON FeatureCollection (docs/batch.md)")
      ->required();
  app.add_option("--base", opt.base, "base scenario the entries override (RFC 7386 merge patch)");
  app.add_option("--out", opt.out, "output directory (results.jsonl, summary.csv, reports)")
      ->capture_default_str();
  app.add_option("--threads", opt.threads, "worker threads (0: one per core; at most 256)")
      ->check(IntegerIn(kThreadsRange))
      ->capture_default_str();
  AddWorkersOption(app, opt.workers);
  app.add_option("--shard", opt.shard, "take candidates with index % N == I (0 <= I < N)")
      ->capture_default_str();
  app.add_flag("--resume", opt.resume, "continue DIR/results.jsonl, skipping the ids there");
  app.add_flag("--reports", opt.reports,
               "also write a report per candidate to DIR/reports/ID.{html,md}");
  app.add_flag("--check-only", opt.check_only,
               "feasibility screen only (no gain design, no simulation)");
  app.add_flag("--scenario-gains", opt.scenario_gains,
               "use the scenario's control gains where given instead of designing them");
  app.add_flag("--no-confirm", opt.no_confirm, "skip the closed-loop confirmation");
}

int RunBatch(const BatchOptions& opt) {
  acsroute::BatchOptions bo;
  bo.out_dir = opt.out;
  bo.threads = opt.threads;
  bo.processes = opt.workers == "process";
  bo.shard = ParseShard(opt.shard);
  bo.resume = opt.resume;
  bo.progress = ProgressBar::StderrIsTerminal();
  bo.notice = [](const std::string& message) { fmt::print(stderr, "note: {}\n", message); };
  const std::optional<std::filesystem::path> base =
      opt.base.empty() ? std::nullopt : std::optional<std::filesystem::path>(opt.base);
  const RouteSet set = ReadRouteSet(opt.routes, base);
  const std::filesystem::path base_dir = std::filesystem::path(opt.routes).parent_path();
  PipelineOptions po;
  po.force_tune = !opt.scenario_gains;
  po.confirm = !opt.no_confirm;
  if (opt.reports && opt.check_only)
    throw InputError::Detail("--reports", "",
                             "per-candidate reports need the pipeline: drop --check-only");
  // One writer per --out for the whole command (the reports directory, the run, the batch
  // report), taken before anything is created in it.
  const OutputDirectoryLock lock = LockBatchOutput(bo.out_dir);
  bo.lock = &lock;
  std::optional<std::filesystem::path> report_dir;
  if (opt.reports) {
    report_dir = bo.out_dir / "reports";
    std::error_code ec;
    std::filesystem::create_directories(*report_dir, ec);
    if (ec) throw InputError::Detail(report_dir->string(), "", "cannot create the directory");
  }
  const CandidateEvaluator evaluate =
      opt.check_only ? CheckOnlyEvaluator() : PipelineEvaluator(po, report_dir);
  const BatchOutcome r = acsroute::RunBatch(set, base_dir, evaluate, bo);
  fmt::print(
      "batch: {} candidates ({} computed, {} resumed): {} feasible, {} infeasible, {} "
      "geometry, {} errors\n",
      r.rows.size(), r.computed, r.resumed, r.feasible, r.infeasible, r.geometry, r.errors);
  return FinishBatchOutputs(
      r, BatchReportInfo{opt.routes, opt.base, bo.shard, set.sha256, set.base_sha256, opt.reports},
      bo.out_dir);
}

}  // namespace acsroute::cli
