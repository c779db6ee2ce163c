// Merging the outputs of a sharded batch (docs/batch.md "Scale-out with Slurm"): the shards'
// results.jsonl lines checked against the route set and joined in index order, and the summary.
#include "acsroute/batch/merge.hpp"

#include <fmt/format.h>

#include <map>
#include <set>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "acsroute/io/atomic_file.hpp"
#include "acsroute/io/input_error.hpp"
#include "acsroute/io/json_reader.hpp"

namespace acsroute {

namespace {

// Candidates listed per directory in the missing message; the rest are counted.
constexpr std::size_t kListedMissing = 10;

std::string Quoted(const std::string& id) { return fmt::format("\"{}\"", CutForMessage(id)); }

// Where a candidate's line was found.
struct Found {
  std::size_t dir = 0;  // position in MergeOptions::shard_dirs
  ResultsLine line;
};

}  // namespace

std::vector<std::optional<Shard>> ShardsOfDirectories(
    const std::vector<std::vector<std::size_t>>& indices) {
  const std::size_t n = indices.size();
  std::vector<std::optional<Shard>> shards(n);
  if (n == 0) return shards;
  std::map<std::size_t, std::size_t> dir_of;  // remainder -> directory
  std::vector<std::size_t> empty;
  for (std::size_t d = 0; d < n; ++d) {
    if (indices[d].empty()) {
      empty.push_back(d);
      continue;
    }
    const std::size_t r = indices[d].front() % n;
    for (std::size_t i : indices[d])
      if (i % n != r) return std::vector<std::optional<Shard>>(n);  // two remainders
    if (!dir_of.emplace(r, d).second) return std::vector<std::optional<Shard>>(n);
    shards[d] = Shard{r, n};
  }
  if (empty.size() == 1) {
    // The one remainder left over (n directories, n - 1 remainders taken: exactly one is).
    for (std::size_t r = 0; r < n; ++r)
      if (!dir_of.count(r)) shards[empty.front()] = Shard{r, n};
  }
  return shards;
}

std::string DescribeMissingCandidates(const std::vector<MissingCandidate>& missing,
                                      std::size_t total, const std::string& routes) {
  std::string out = fmt::format("{} of {} candidates of {} are missing from the shard directories",
                                missing.size(), total, routes);
  // Grouped by directory in the order of their first missing candidate; the unknown ones last.
  std::vector<std::filesystem::path> order;
  std::map<std::filesystem::path, std::vector<const MissingCandidate*>> by_dir;
  for (const MissingCandidate& m : missing) {
    auto [it, added] = by_dir.try_emplace(m.shard_dir);
    if (added && !m.shard_dir.empty()) order.push_back(m.shard_dir);
    it->second.push_back(&m);
  }
  if (by_dir.count({})) order.emplace_back();
  for (const std::filesystem::path& dir : order) {
    const std::vector<const MissingCandidate*>& list = by_dir[dir];
    out += dir.empty() ? "\n  no shard directory given holds "
                       : fmt::format("\n  {} (shard {}/{}) lacks ", dir.string(),
                                     list.front()->shard->index, list.front()->shard->count);
    for (std::size_t k = 0; k < list.size() && k < kListedMissing; ++k)
      out += fmt::format("{}index {} (id {})", k ? ", " : "", list[k]->index, Quoted(list[k]->id));
    if (list.size() > kListedMissing)
      out += fmt::format(" and {} more", list.size() - kListedMissing);
  }
  return out;
}

MergeOutcome MergeBatchShards(const RouteSet& set, const std::string& routes,
                              const MergeOptions& options) {
  namespace fs = std::filesystem;
  const fs::path& out = options.out_dir;
  if (options.shard_dirs.empty())
    throw InputError::Detail("SHARD_DIR", "", "at least one shard directory is required");
  const std::optional<OutputDirectoryLock> own_lock =
      LockUnlessHeld(options.lock, out, "MergeBatchShards");
  // The directories: each a directory, none given twice, none the output.
  for (std::size_t d = 0; d < options.shard_dirs.size(); ++d) {
    const fs::path& dir = options.shard_dirs[d];
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
      throw InputError::Detail(dir.string(), "",
                               "not a directory (expected a shard's batch --out directory)");
    if (fs::equivalent(dir, out, ec))
      throw InputError::Detail(dir.string(), "",
                               "is the --out directory: merge into a directory of its own");
    for (std::size_t e = 0; e < d; ++e)
      if (fs::equivalent(dir, options.shard_dirs[e], ec))
        throw InputError::Detail(
            dir.string(), "",
            fmt::format("given twice (also as {})", options.shard_dirs[e].string()));
  }
  const fs::path results_path = out / "results.jsonl";
  std::error_code ec;
  if (fs::exists(fs::symlink_status(results_path, ec)))
    throw InputError::Detail(results_path.string(), "",
                             "already exists: merge into a new --out directory (or remove it)");

  // Every line, checked against the set, at its candidate's index.
  const std::size_t total = set.candidates.size();
  std::vector<std::optional<Found>> at(total);
  std::vector<std::vector<std::size_t>> indices(options.shard_dirs.size());
  for (std::size_t d = 0; d < options.shard_dirs.size(); ++d) {
    const fs::path& dir = options.shard_dirs[d];
    const fs::path file = dir / "results.jsonl";
    ResultsText text;
    {
      const OutputDirectoryLock shard_lock(dir);  // a batch still writing here is refused
      text = ReadResultsFile(file);
    }
    if (options.notice)
      for (const std::string& note : text.notes)
        options.notice(note + "; its candidate is missing from the merge");
    for (ResultsLine& line : text.lines) {
      const std::string where = fmt::format("{}:line {}", file.string(), line.number);
      const BatchRow& row = line.row;
      if (row.index >= total)
        throw InputError(where, "index",
                         fmt::format("the index of a candidate of {} (0 to {})", routes, total - 1),
                         std::to_string(row.index));
      const BatchCandidate& c = set.candidates[row.index];
      if (row.id != c.id)
        throw InputError(
            where, "id",
            fmt::format("{}, the id of candidate {} of {}", Quoted(c.id), c.index, routes),
            Quoted(row.id));
      if (const std::optional<Found>& first = at[row.index])
        throw InputError::Detail(
            where, "index",
            fmt::format("candidate {} (id {}) is also at {}:line {}", row.index, Quoted(row.id),
                        (options.shard_dirs[first->dir] / "results.jsonl").string(),
                        first->line.number));
      indices[d].push_back(row.index);
      at[row.index] = Found{d, std::move(line)};
    }
  }

  MergeOutcome outcome;
  const std::vector<std::optional<Shard>> shards = ShardsOfDirectories(indices);
  for (std::size_t i = 0; i < total; ++i) {
    if (at[i]) continue;
    MissingCandidate m;
    m.index = i;
    m.id = set.candidates[i].id;
    for (std::size_t d = 0; d < shards.size(); ++d)
      if (shards[d] && shards[d]->Contains(i)) {
        m.shard_dir = options.shard_dirs[d];
        m.shard = shards[d];
      }
    outcome.missing.push_back(std::move(m));
  }
  if (!outcome.missing.empty()) {
    const std::string message = DescribeMissingCandidates(outcome.missing, total, routes);
    if (!options.allow_partial)
      throw std::runtime_error(message +
                               "\n(pass --allow-partial to merge the others; `acsroute batch "
                               "--resume` on the merged --out then computes the missing ones)");
    if (options.notice) options.notice(message + "\n(a partial merge: --allow-partial)");
  }

  // The lines unchanged, in index order: what the unsharded run's lines are, sorted.
  AtomicFile results(results_path);
  for (std::optional<Found>& f : at) {
    if (!f) continue;
    results.Write(f->line.text);
    results.Write("\n");
    outcome.batch.rows.push_back(std::move(f->line.row));
  }
  results.Commit();
  TallyBatchOutcome(outcome.batch);
  for (const fs::path& dir : options.shard_dirs) outcome.batch.merged_from.push_back(dir.string());
  outcome.batch.missing = outcome.missing.size();
  WriteFileAtomic(out / "summary.csv", BatchSummaryCsv(outcome.batch.rows));
  return outcome;
}

}  // namespace acsroute
