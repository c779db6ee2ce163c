// Tests of merging sharded batch outputs (include/acsroute/batch/merge.hpp): three shards merged
// give the unsharded run's results.jsonl (sorted by index), summary.csv and batch report; lines
// of another set, duplicates and missing candidates are refused naming the file, line and shard
// directory; a partial merge resumed by the batch completes the run.
#include "acsroute/batch/merge.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "acsroute/batch/batch_report.hpp"
#include "acsroute/io/input_error.hpp"
#include "acsroute/io/json_reader.hpp"
#include "acsroute/io/output_lock.hpp"
#include "batch/merge_fixtures.hpp"
#include "test_util.hpp"

namespace acsroute {
namespace {

namespace fs = std::filesystem;
using test_util::ByIndex;
using test_util::ErrorOf;
using test_util::Lines;
using test_util::ReadText;
using test_util::TempDir;
using test_util::WithoutRunLines;

const std::string kSrc = ACSROUTE_SOURCE_DIR;

// Seven cheap candidates (60 s spans, the screen only: milliseconds each) with every kind of
// row: feasible, infeasible, geometry and an error row.
const char* kSet =
    "{\"id\": \"l1000\", \"imaging\": {\"duration_s\": 60}}\n"
    "{\"id\": \"l500\", \"route\": {\"l\": 500}, \"imaging\": {\"duration_s\": 60}}\n"
    "{\"id\": \"momentum\", \"satellite\": {\"wheels\": {\"max_momentum_Nms\": 0.001}}, "
    "\"imaging\": {\"duration_s\": 60}}\n"
    "{\"id\": \"bad\", \"satellite\": {\"camera\": {\"focal_length_m\": \"six\"}}}\n"
    "{\"id\": \"l2000\", \"route\": {\"l\": 2000}, \"imaging\": {\"duration_s\": 60}}\n"
    "{\"id\": \"oblique\", \"limits\": {\"max_off_nadir_deg\": 20}, "
    "\"imaging\": {\"duration_s\": 60}}\n"
    "{\"id\": \"l1500\", \"route\": {\"l\": 1500}, \"imaging\": {\"duration_s\": 60}}\n";
constexpr std::size_t kCandidates = 7;
const char* kRoutes = "r.jsonl";

RouteSet Set() {
  return ParseRouteSet(kSet, kRoutes, ReadJsonFile(kSrc + "/scenarios/paper-l1000.json"));
}

void WriteText(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << text;
}

// The unsharded run and three shards of the set, in d/all and d/shard-0..2.
struct ShardedRun {
  TempDir d{"merge"};
  RouteSet set = Set();
  BatchOutcome whole;
  std::vector<fs::path> shards;
  ShardedRun() {
    BatchOptions o;
    o.threads = 1;  // the lines in input order: the tests below edit them by position
    o.out_dir = d.path / "all";
    whole = RunBatch(set, kSrc, CheckOnlyEvaluator(), o);
    WriteBatchReport(whole, BatchReportInfo{kRoutes, "base.json", Shard{}, "", "", false},
                     o.out_dir);
    for (std::size_t i = 0; i < 3; ++i) {
      o.out_dir = d.path / ("shard-" + std::to_string(i));
      o.shard = Shard{i, 3};
      RunBatch(set, kSrc, CheckOnlyEvaluator(), o);
      shards.push_back(o.out_dir);
    }
  }
  MergeOptions Options(const std::string& out = "merged") const {
    MergeOptions m;
    m.out_dir = d.path / out;
    m.shard_dirs = shards;
    return m;
  }
  fs::path Results(std::size_t shard) const { return shards[shard] / "results.jsonl"; }
};

TEST(MergeShards, ThreeShardsGiveTheUnshardedResultsSummaryAndReport) {
  const ShardedRun run;
  const MergeOutcome m = MergeBatchShards(run.set, kRoutes, run.Options());
  EXPECT_TRUE(m.missing.empty());
  EXPECT_EQ(m.batch.rows.size(), kCandidates);
  EXPECT_EQ(m.batch.feasible, run.whole.feasible);
  EXPECT_EQ(m.batch.infeasible, run.whole.infeasible);
  EXPECT_EQ(m.batch.geometry, run.whole.geometry);
  EXPECT_EQ(m.batch.errors, 1u);
  EXPECT_GT(m.batch.infeasible, 0u);
  EXPECT_GT(m.batch.geometry, 0u);
  const fs::path merged = run.d.path / "merged";
  const fs::path all = run.d.path / "all";
  // results.jsonl in index order: the unsharded lines, sorted, byte for byte.
  const std::string results = ReadText(merged / "results.jsonl");
  EXPECT_EQ(Lines(results), ByIndex(ReadText(all / "results.jsonl")));
  EXPECT_EQ(Lines(results), ByIndex(results));
  EXPECT_EQ(ReadText(merged / "summary.csv"), ReadText(all / "summary.csv"));
  EXPECT_EQ(m.batch.merged_from,
            (std::vector<std::string>{run.shards[0].string(), run.shards[1].string(),
                                      run.shards[2].string()}));
  // The report: the same but for the lines that say how the rows came about.
  WriteBatchReport(m.batch, BatchReportInfo{kRoutes, "base.json", Shard{}, "", "", false}, merged);
  for (const char* name : {"batch-report.md", "batch-report.html"}) {
    const std::string report = ReadText(merged / name);
    // (Markdown escapes the '_' of the temporary directory's name.)
    EXPECT_NE(report.find("3 shard directories: "), std::string::npos) << name;
    EXPECT_EQ(report.find("computed in this run"), std::string::npos);
    EXPECT_EQ(WithoutRunLines(report), WithoutRunLines(ReadText(all / name))) << name;
  }
  // The shards' files are read, not repaired or rewritten.
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_EQ(Lines(ReadText(run.Results(i))).size(), (kCandidates - i + 2) / 3);
}

TEST(MergeShards, ADuplicateAcrossOrWithinShardsIsRefusedNamingBothLines) {
  const ShardedRun run;
  const std::vector<std::string> shard0 = Lines(ReadText(run.Results(0)));
  const std::string shard1 = ReadText(run.Results(1));
  // shard 0's first line appended to shard 1 (line 3 there).
  WriteText(run.Results(1), shard1 + shard0[0] + "\n");
  const std::string id = nlohmann::json::parse(shard0[0]).at("id");
  const std::size_t index = nlohmann::json::parse(shard0[0]).at("index");
  EXPECT_EQ(ErrorOf<std::exception>([&] { MergeBatchShards(run.set, kRoutes, run.Options()); }),
            fmt::format("{}:line 3: index: candidate {} (id \"{}\") is also at {}:line 1",
                        run.Results(1).string(), index, id, run.Results(0).string()));
  EXPECT_THROW(MergeBatchShards(run.set, kRoutes, run.Options()), InputError);
  EXPECT_FALSE(fs::exists(run.d.path / "merged" / "results.jsonl"));  // nothing written
  // Twice in one shard.
  WriteText(run.Results(1), shard1);
  WriteText(run.Results(0), shard0[0] + "\n" + shard0[1] + "\n" + shard0[0] + "\n");
  EXPECT_EQ(ErrorOf<std::exception>([&] { MergeBatchShards(run.set, kRoutes, run.Options()); }),
            fmt::format("{}:line 3: index: candidate {} (id \"{}\") is also at {}:line 1",
                        run.Results(0).string(), index, id, run.Results(0).string()));
}

TEST(MergeShards, LinesOfAnotherSetAreRefusedNamingTheLine) {
  const ShardedRun run;
  const std::string shard2 = ReadText(run.Results(2));
  // Candidate 2 ("momentum") under another id, as from another route set.
  nlohmann::json row = nlohmann::json::parse(Lines(shard2)[0]);
  ASSERT_EQ(row.at("index"), 2);
  row["id"] = "other";
  WriteText(run.Results(2), row.dump() + "\n");
  EXPECT_EQ(ErrorOf<std::exception>([&] { MergeBatchShards(run.set, kRoutes, run.Options()); }),
            run.Results(2).string() +
                ":line 1: id: expected \"momentum\", the id of candidate 2 of r.jsonl, found "
                "\"other\"");
  row["id"] = "momentum";
  row["index"] = 7;
  WriteText(run.Results(2), row.dump() + "\n");
  EXPECT_EQ(ErrorOf<std::exception>([&] { MergeBatchShards(run.set, kRoutes, run.Options()); }),
            run.Results(2).string() +
                ":line 1: index: expected the index of a candidate of r.jsonl (0 to 6), found 7");
  // A bad line that is not the last: as for --resume, the file and line are named.
  WriteText(run.Results(2), "{\"id\": 3}\n" + shard2);
  EXPECT_EQ(ErrorOf<std::exception>([&] { MergeBatchShards(run.set, kRoutes, run.Options()); }),
            run.Results(2).string() + ":line 1: id: expected a string or null, found a number 3");
}

TEST(MergeShards, MissingCandidatesAreRefusedNamingTheShardThatLacksThem) {
  const ShardedRun run;
  // Shard 1 holds indices 1 and 4: its first line only (index 1) survived, plus a torn tail.
  const std::vector<std::string> shard1 = Lines(ReadText(run.Results(1)));
  ASSERT_EQ(shard1.size(), 2u);
  WriteText(run.Results(1), shard1[0] + "\n" + shard1[1].substr(0, 40));
  std::vector<std::string> notes;
  MergeOptions o = run.Options();
  o.notice = [&](const std::string& m) { notes.push_back(m); };
  const std::string message =
      ErrorOf<std::exception>([&] { MergeBatchShards(run.set, kRoutes, o); });
  EXPECT_EQ(message,
            "1 of 7 candidates of r.jsonl are missing from the shard directories\n  " +
                run.shards[1].string() +
                " (shard 1/3) lacks index 4 (id \"l2000\")\n(pass --allow-partial to merge the "
                "others; `acsroute batch --resume` on the merged --out then computes the missing "
                "ones)");
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_EQ(notes[0], run.Results(1).string() +
                          ": dropped an incomplete last line (line 2: 40 bytes without a newline, "
                          "left by an interrupted run); its candidate is missing from the merge");
  EXPECT_FALSE(fs::exists(run.d.path / "merged" / "results.jsonl"));
  EXPECT_EQ(ReadText(run.Results(1)), shard1[0] + "\n" + shard1[1].substr(0, 40));  // untouched
  // A shard whose run wrote nothing: told by the remainder the others leave.
  WriteText(run.Results(1), shard1[0] + "\n" + shard1[1] + "\n");
  WriteText(run.Results(2), "");
  EXPECT_EQ(ErrorOf<std::exception>([&] { MergeBatchShards(run.set, kRoutes, run.Options()); })
                .rfind("2 of 7 candidates of r.jsonl are missing from the shard directories\n  " +
                           run.shards[2].string() +
                           " (shard 2/3) lacks index 2 (id \"momentum\"), index 5 (id "
                           "\"oblique\")\n",
                       0),
            0u);
}

TEST(MergeShards, APartialMergeResumedByTheBatchGivesTheUnshardedRun) {
  const ShardedRun run;
  WriteText(run.Results(2), "");
  std::vector<std::string> notes;
  MergeOptions o = run.Options();
  o.allow_partial = true;
  o.notice = [&](const std::string& m) { notes.push_back(m); };
  const MergeOutcome m = MergeBatchShards(run.set, kRoutes, o);
  ASSERT_EQ(m.missing.size(), 2u);
  EXPECT_EQ(m.missing[0].index, 2u);
  EXPECT_EQ(m.missing[1].id, "oblique");
  EXPECT_EQ(m.missing[1].shard_dir, run.shards[2]);
  EXPECT_EQ(m.batch.rows.size(), kCandidates - 2);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_EQ(notes[0].rfind("2 of 7 candidates of r.jsonl are missing", 0), 0u) << notes[0];
  EXPECT_EQ(m.batch.missing, 2u);
  const std::string md = RenderMarkdown(
      BuildBatchReport(m.batch, BatchReportInfo{kRoutes, "base.json", Shard{}, "", "", false}),
      run.d.path, "");
  EXPECT_NE(md.find("2 candidates of the set are missing (a partial merge)."), std::string::npos);
  EXPECT_NE(md.find("**missing (in no shard directory):** 2"), std::string::npos);
  // The batch resumes the merged directory and computes only the missing two.
  BatchOptions b;
  b.out_dir = o.out_dir;
  b.resume = true;
  const BatchOutcome resumed = RunBatch(run.set, kSrc, CheckOnlyEvaluator(), b);
  EXPECT_EQ(resumed.computed, 2u);
  EXPECT_EQ(resumed.resumed, kCandidates - 2);
  EXPECT_EQ(ReadText(o.out_dir / "summary.csv"), ReadText(run.d.path / "all" / "summary.csv"));
  EXPECT_EQ(ByIndex(ReadText(o.out_dir / "results.jsonl")),
            ByIndex(ReadText(run.d.path / "all" / "results.jsonl")));
}

TEST(MergeShards, TheOutputAndTheShardDirectoriesAreChecked) {
  const ShardedRun run;
  MergeOptions o = run.Options("all");  // holds the unsharded run's results.jsonl
  EXPECT_EQ(ErrorOf<std::exception>([&] { MergeBatchShards(run.set, kRoutes, o); }),
            (run.d.path / "all" / "results.jsonl").string() +
                ": already exists: merge into a new --out directory (or remove it)");
  o = run.Options("shard-1");
  EXPECT_EQ(ErrorOf<std::exception>([&] { MergeBatchShards(run.set, kRoutes, o); }),
            run.shards[1].string() + ": is the --out directory: merge into a directory of its own");
  o = run.Options();
  o.shard_dirs.push_back(run.d.path / "shard-0" / ".");
  EXPECT_EQ(ErrorOf<std::exception>([&] { MergeBatchShards(run.set, kRoutes, o); }),
            (run.d.path / "shard-0" / ".").string() + ": given twice (also as " +
                run.shards[0].string() + ")");
  o = run.Options();
  o.shard_dirs.push_back(run.d.path / "no-such-shard");
  EXPECT_EQ(ErrorOf<std::exception>([&] { MergeBatchShards(run.set, kRoutes, o); }),
            (run.d.path / "no-such-shard").string() +
                ": not a directory (expected a shard's batch --out directory)");
  fs::create_directories(run.d.path / "empty");
  o.shard_dirs.back() = run.d.path / "empty";
  EXPECT_EQ(ErrorOf<std::exception>([&] { MergeBatchShards(run.set, kRoutes, o); }),
            (run.d.path / "empty" / "results.jsonl").string() +
                ": cannot open file: No such file or directory");
  // A shard whose batch still runs (holds its lock) is refused.
  o = run.Options();
  {
    const OutputDirectoryLock busy(run.shards[2]);
    EXPECT_NE(ErrorOf<std::exception>([&] {
                MergeBatchShards(run.set, kRoutes, o);
              }).find(run.shards[2].string() + " is in use by another acsroute process"),
              std::string::npos);
  }
  EXPECT_FALSE(fs::exists(o.out_dir / "results.jsonl"));
  EXPECT_NO_THROW(MergeBatchShards(run.set, kRoutes, o));
}

TEST(MergeShards, ShardsOfDirectoriesAreToldByTheRemaindersOfTheirIndices) {
  using V = std::vector<std::vector<std::size_t>>;
  const auto shards = [](const V& v) {
    std::vector<std::string> out;
    for (const std::optional<Shard>& s : ShardsOfDirectories(v))
      out.push_back(s ? fmt::format("{}/{}", s->index, s->count) : "-");
    return out;
  };
  using S = std::vector<std::string>;
  EXPECT_EQ(shards({{2, 5}, {0, 3, 6}, {1, 4}}), (S{"2/3", "0/3", "1/3"}));
  EXPECT_EQ(shards({{2, 5}, {}, {1, 4}}), (S{"2/3", "0/3", "1/3"}));  // the one left over
  EXPECT_EQ(shards({{2, 5}, {}, {}}), (S{"2/3", "-", "-"}));          // two left over
  EXPECT_EQ(shards({{2, 4}, {0}, {1}}), (S{"-", "-", "-"}));          // two remainders
  EXPECT_EQ(shards({{2}, {5}, {1}}), (S{"-", "-", "-"}));             // one remainder twice
  EXPECT_EQ(shards({{0, 1, 2}}), (S{"0/1"}));
}

}  // namespace
}  // namespace acsroute
