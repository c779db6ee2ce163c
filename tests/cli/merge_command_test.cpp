// End-to-end tests of `acsroute merge`: the shipped batch example (scenarios/batch-example.jsonl
// over scenarios/paper-l1000.json, the screen only) run in three shards and merged gives the
// unsharded run's outputs; duplicates, lines of another set and missing candidates exit 2
// naming the file, line or shard directory.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "batch/merge_fixtures.hpp"
#include "cli_runner.hpp"
#include "test_util.hpp"

namespace {

namespace fs = std::filesystem;
using acsroute::test_util::ByIndex;
using acsroute::test_util::Lines;
using acsroute::test_util::ReadText;
using acsroute::test_util::TempDir;
using acsroute::test_util::WithoutRunLines;
using acsroute::testing::RunCli;
using acsroute::testing::RunResult;

const std::string kSrc = ACSROUTE_SOURCE_DIR;
const std::string kSet =
    kSrc + "/scenarios/batch-example.jsonl --base " + kSrc + "/scenarios/paper-l1000.json";

// The example screened unsharded (d/all) and in three shards (d/shard-0..2). The set has a
// malformed candidate, so each run that holds it exits 2 like the whole one.
struct ExampleShards {
  TempDir d{"merge_cli"};
  std::string shards;  // the three directories, for the command line
  ExampleShards() {
    const RunResult all = RunCli("batch " + kSet + " --check-only --out " + Dir("all"));
    EXPECT_EQ(all.code, 2) << all.err;
    for (int i = 0; i < 3; ++i) {
      const std::string dir = Dir("shard-" + std::to_string(i));
      const RunResult r = RunCli("batch " + kSet + " --check-only --shard " + std::to_string(i) +
                                 "/3 --out " + dir);
      EXPECT_TRUE(r.code == 1 || r.code == 2) << r.err;
      shards += " " + dir;
    }
  }
  std::string Dir(const std::string& name) const { return (d.path / name).string(); }
};

TEST(MergeCommand, ThreeShardsOfTheExampleMergeToTheUnshardedRun) {
  const ExampleShards ex;
  const RunResult m = RunCli("merge " + kSet + " --out " + ex.Dir("merged") + ex.shards);
  EXPECT_EQ(m.code, 2) << m.err;  // as the unsharded batch: the malformed candidate
  EXPECT_TRUE(m.err.empty()) << m.err;
  EXPECT_NE(m.out.find("merge: 22 of 22 candidates from 3 shard directories: 13 feasible, 3 "
                       "infeasible, 5 geometry, 1 errors"),
            std::string::npos)
      << m.out;
  EXPECT_NE(m.out.find("wrote " + ex.Dir("merged") + "/results.jsonl"), std::string::npos);
  const fs::path merged = ex.d.path / "merged", all = ex.d.path / "all";
  const std::string results = ReadText(merged / "results.jsonl");
  EXPECT_EQ(Lines(results).size(), 22u);
  EXPECT_EQ(Lines(results), ByIndex(ReadText(all / "results.jsonl")));  // byte for byte
  EXPECT_EQ(Lines(results), ByIndex(results));                          // in index order
  EXPECT_EQ(ReadText(merged / "summary.csv"), ReadText(all / "summary.csv"));
  for (const char* name : {"batch-report.html", "batch-report.md"}) {
    const std::string report = ReadText(merged / name);
    EXPECT_NE(report.find("3 shard directories"), std::string::npos) << name;
    EXPECT_EQ(WithoutRunLines(report), WithoutRunLines(ReadText(all / name))) << name;
  }
  // A second merge into the same --out is refused; into a new one it gives the same files.
  const RunResult again = RunCli("merge " + kSet + " --out " + ex.Dir("merged") + ex.shards);
  EXPECT_EQ(again.code, 2);
  EXPECT_NE(again.err.find("error: " + ex.Dir("merged") +
                           "/results.jsonl: already exists: merge into a new --out directory"),
            std::string::npos)
      << again.err;
  ASSERT_EQ(RunCli("merge " + kSet + " --out " + ex.Dir("merged2") + ex.shards).code, 2);
  EXPECT_EQ(ReadText(ex.d.path / "merged2" / "results.jsonl"), results);
}

TEST(MergeCommand, DuplicatesAndLinesOfAnotherSetExitTwoNamingFileAndLine) {
  const ExampleShards ex;
  fs::copy(ex.d.path / "shard-1", ex.d.path / "copy-1", fs::copy_options::recursive);
  const RunResult dup =
      RunCli("merge " + kSet + " --out " + ex.Dir("merged") + ex.shards + " " + ex.Dir("copy-1"));
  EXPECT_EQ(dup.code, 2);
  EXPECT_TRUE(std::regex_search(
      dup.err, std::regex("error: " + ex.Dir("copy-1") +
                          "/results.jsonl:line 1: index: candidate [0-9]+ \\(id \"[^\"]+\"\\) is "
                          "also at " +
                          ex.Dir("shard-1") + "/results.jsonl:line 1\n")))
      << dup.err;
  EXPECT_FALSE(fs::exists(ex.d.path / "merged" / "results.jsonl"));
  // Shards of another route set: the same candidates in another order.
  const fs::path other = ex.d.path / "other.jsonl";
  std::vector<std::string> entries = Lines(ReadText(kSrc + "/scenarios/batch-example.jsonl"));
  entries.erase(std::remove_if(entries.begin(), entries.end(),
                               [](const std::string& l) { return l.empty(); }),
                entries.end());
  std::reverse(entries.begin(), entries.end());
  std::ofstream out(other);
  for (const std::string& e : entries) out << e << "\n";
  out.close();
  const RunResult wrong =
      RunCli("merge " + other.string() + " --base " + kSrc + "/scenarios/paper-l1000.json --out " +
             ex.Dir("merged") + ex.shards);
  EXPECT_EQ(wrong.code, 2);
  EXPECT_TRUE(std::regex_search(
      wrong.err, std::regex("error: " + ex.Dir("shard-0") +
                            "/results.jsonl:line [0-9]+: id: expected \"[^\"]+\", the id of "
                            "candidate [0-9]+ of " +
                            other.string() + ", found \"[^\"]+\"\n")))
      << wrong.err;
}

TEST(MergeCommand, MissingCandidatesExitTwoNamingTheShardDirectoryUnlessPartialIsAllowed) {
  const ExampleShards ex;
  // Shard 2 of 3 (indices 2, 5, ..., 20) killed before its first line.
  std::ofstream(ex.d.path / "shard-2" / "results.jsonl", std::ios::trunc).close();
  const RunResult m = RunCli("merge " + kSet + " --out " + ex.Dir("merged") + ex.shards);
  EXPECT_EQ(m.code, 2);
  EXPECT_EQ(m.err.rfind("error: 7 of 22 candidates of " + kSrc +
                            "/scenarios/batch-example.jsonl are missing from the shard "
                            "directories\n  " +
                            ex.Dir("shard-2") + " (shard 2/3) lacks index 2 (id \"",
                        0),
            0u)
      << m.err;
  EXPECT_NE(m.err.find("pass --allow-partial"), std::string::npos);
  EXPECT_FALSE(fs::exists(ex.d.path / "merged" / "results.jsonl"));
  // A directory left out: the candidates are listed, the shard cannot be told.
  const RunResult two = RunCli("merge " + kSet + " --out " + ex.Dir("merged") + " " +
                               ex.Dir("shard-0") + " " + ex.Dir("shard-1"));
  EXPECT_EQ(two.code, 2);
  EXPECT_NE(two.err.find(" are missing from the shard directories\n  no shard directory given "
                         "holds index 2 (id \""),
            std::string::npos)
      << two.err;
  // --allow-partial: the 15 others merged, the 7 listed as a note, the report says so.
  const RunResult partial =
      RunCli("merge " + kSet + " --allow-partial --out " + ex.Dir("merged") + ex.shards);
  EXPECT_TRUE(partial.code == 1 || partial.code == 2) << partial.err;
  EXPECT_EQ(partial.err.rfind("note: 7 of 22 candidates", 0), 0u) << partial.err;
  EXPECT_NE(partial.out.find("merge: 15 of 22 candidates"), std::string::npos) << partial.out;
  EXPECT_EQ(Lines(ReadText(ex.d.path / "merged" / "results.jsonl")).size(), 15u);
  EXPECT_NE(ReadText(ex.d.path / "merged" / "batch-report.md")
                .find("7 candidates of the set are missing (a partial merge)."),
            std::string::npos);
  // ... and the batch resumed on the merged directory completes it.
  RunCli("batch " + kSet + " --check-only --resume --out " + ex.Dir("merged"));
  EXPECT_EQ(ReadText(ex.d.path / "merged" / "summary.csv"),
            ReadText(ex.d.path / "all" / "summary.csv"));
}

TEST(MergeCommand, BadArgumentsExitTwo) {
  TempDir d("merge_cli_args");
  // No shard directory, no --out.
  EXPECT_EQ(RunCli("merge " + kSet + " --out " + (d.path / "o").string()).code, 2);
  EXPECT_EQ(RunCli("merge " + kSet + " " + d.path.string()).code, 2);
  const RunResult r = RunCli("merge " + kSet + " --out " + (d.path / "o").string() + " " +
                             (d.path / "nothing").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "error: " + (d.path / "nothing").string() +
                       ": not a directory (expected a shard's batch --out directory)\n");
}

}  // namespace
