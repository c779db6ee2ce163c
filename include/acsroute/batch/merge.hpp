#pragma once
/// @file merge.hpp
/// Joining the outputs of a sharded batch (issue 15): `acsroute batch ROUTES --shard I/N` run N
/// times, each with its own --out (a job array, several machines), gives N results.jsonl files;
/// MergeBatchShards checks that together they hold every candidate of ROUTES exactly once and
/// writes the results.jsonl (in index order) and summary.csv that one unsharded run gives. The
/// batch report is BuildBatchReport's (batch_report.hpp). docs/batch.md "Scale-out with Slurm".
/// Layer: batch.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "acsroute/batch/batch.hpp"
#include "acsroute/io/output_lock.hpp"

namespace acsroute {

struct MergeOptions {
  std::filesystem::path out_dir;  ///< created if missing; must not be one of the shard directories
  std::vector<std::filesystem::path> shard_dirs;  ///< the shards' --out directories (at least one)
  /// Merge the candidates the shards have although some are missing (they are reported to
  /// `notice` and in MergeOutcome::missing); `acsroute batch ROUTES --out OUT --resume` then
  /// computes only those. Without it a missing candidate stops the merge before any write.
  bool allow_partial = false;
  /// The caller's lock on out_dir (LockBatchOutput), when it holds one across more writes than
  /// MergeBatchShards' (the CLI: the batch report after it). Null: one is taken for the merge.
  const OutputDirectoryLock* lock = nullptr;
  /// Receives what the user should know but is not an error: a shard's torn tail left out (its
  /// candidate is then missing), the missing candidates of a partial merge.
  std::function<void(const std::string&)> notice;
};

/// A candidate of the route set that none of the shard directories holds.
struct MissingCandidate {
  std::size_t index{};
  std::string id;
  /// The directory that should have held it, where the directories' lines tell which shard each
  /// ran (ShardsOfDirectories); empty when they do not.
  std::filesystem::path shard_dir;
  std::optional<Shard> shard;  ///< that directory's shard
};

struct MergeOutcome {
  /// The merged rows sorted as summary.csv (TallyBatchOutcome) with their counts; computed and
  /// resumed are 0 (the shards computed them).
  BatchOutcome batch;
  std::vector<MissingCandidate> missing;  ///< in index order; empty unless allow_partial
};

/// The shard each directory ran, told by its lines: with N = indices.size() directories, the
/// directory whose candidate indices all leave the remainder I by N ran shard I/N. A directory
/// without lines gets the one remainder no other directory has, if exactly one is left over.
/// When the directories do not split that way (a directory with two remainders, two with the
/// same one: not N shards of one --shard I/N run), every entry is empty. `indices[d]` are the
/// candidate indices of directory d.
std::vector<std::optional<Shard>> ShardsOfDirectories(
    const std::vector<std::vector<std::size_t>>& indices);

/// The message for missing candidates: "M of T candidates of ROUTES are missing ...", then one
/// line per directory that should have held some ("  DIR (shard I/N) lacks index 2 (id a),
/// index 6 (id b)", at most 10 listed, then "and K more") and one for those no directory can be
/// told for ("  no shard directory given holds index 7 (id c)": a directory left out, or of a
/// shard that never ran, which ShardsOfDirectories cannot tell).
std::string DescribeMissingCandidates(const std::vector<MissingCandidate>& missing,
                                      std::size_t total, const std::string& routes);

/// Merges the shard directories' results.jsonl files into options.out_dir: locks out_dir (as
/// RunBatch), then reads each shard's DIR/results.jsonl as --resume reads it (ReadResultsFile,
/// under DIR's lock, so a shard whose batch still runs is refused; the file is not modified: a
/// torn tail is left out with a notice and its candidate counts as missing) and checks every
/// line against `set` (ROUTES as given names it in messages): its index is one of the set's
/// and its id that candidate's id, and no candidate is in two lines (of one shard or two).
/// Then writes OUT/results.jsonl (the shards' lines unchanged, in index order) and
/// OUT/summary.csv (BatchSummaryCsv), each atomically (WriteFileAtomic).
/// Throws InputError naming the file and line ("DIR/results.jsonl:line 3: index: candidate 4
/// (id "a") is also at DIR2/results.jsonl:line 2"), naming a shard directory that is not one
/// or is given twice or is out_dir, "OUT/results.jsonl: already exists ..." (a merge writes a
/// new directory), and std::runtime_error with DescribeMissingCandidates' message when
/// candidates are missing without allow_partial, or as OutputDirectoryLock and WriteFileAtomic.
/// Nothing is written in out_dir before every check has passed.
MergeOutcome MergeBatchShards(const RouteSet& set, const std::string& routes,
                              const MergeOptions& options);

}  // namespace acsroute
