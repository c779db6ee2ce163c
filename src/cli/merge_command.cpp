#include <fmt/format.h>

#include <optional>

#include "acsroute/batch/batch.hpp"
#include "acsroute/batch/batch_report.hpp"
#include "acsroute/batch/merge.hpp"
#include "commands.hpp"
#include "common.hpp"

namespace acsroute::cli {

void SetupMerge(CLI::App& app, MergeOptions& opt) {
  app.add_option("ROUTES", opt.routes, "the route set the shards ran (as given to batch)")
      ->required();
  app.add_option("SHARD_DIR", opt.shard_dirs, "the shards' batch --out directories")->required();
  app.add_option("--base", opt.base, "the base scenario the shards ran with (as given to batch)");
  app.add_option("--out", opt.out,
                 "output directory of the merged results.jsonl, summary.csv and batch report "
                 "(must not hold a results.jsonl)")
      ->required();
  app.add_flag("--allow-partial", opt.allow_partial,
               "merge although candidates are missing (they are listed on stderr)");
}

int RunMerge(const MergeOptions& opt) {
  const std::optional<std::filesystem::path> base =
      opt.base.empty() ? std::nullopt : std::optional<std::filesystem::path>(opt.base);
  const RouteSet set = ReadRouteSet(opt.routes, base);
  acsroute::MergeOptions mo;
  mo.out_dir = opt.out;
  for (const std::string& d : opt.shard_dirs) mo.shard_dirs.emplace_back(d);
  mo.allow_partial = opt.allow_partial;
  mo.notice = [](const std::string& message) { fmt::print(stderr, "note: {}\n", message); };
  // One writer per --out for the merge and the batch report after it.
  const OutputDirectoryLock lock = LockBatchOutput(mo.out_dir);
  mo.lock = &lock;
  const MergeOutcome r = MergeBatchShards(set, opt.routes, mo);
  const BatchOutcome& b = r.batch;
  fmt::print(
      "merge: {} of {} candidates from {} shard directories: {} feasible, {} infeasible, {} "
      "geometry, {} errors\n",
      b.rows.size(), set.candidates.size(), opt.shard_dirs.size(), b.feasible, b.infeasible,
      b.geometry, b.errors);
  // As the unsharded batch would exit: the grep convention over the merged rows.
  return FinishBatchOutputs(
      b, BatchReportInfo{opt.routes, opt.base, Shard{}, set.sha256, set.base_sha256, false},
      mo.out_dir);
}

}  // namespace acsroute::cli
