// Tests of batch runs (include/acsroute/batch.hpp) and of `acsroute batch`: the three route-set
// forms, merge-patch candidates, error rows naming line and JSON path, shards, resume after a
// killed run, thread-count independence, summary order.
#include "acsroute/batch/batch.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>

#include "acsroute/batch/batch_report.hpp"
#include "acsroute/io/input_error.hpp"
#include "acsroute/io/progress.hpp"
#include "cli_runner.hpp"
#include "test_util.hpp"

namespace acsroute {
namespace {

using nlohmann::json;

const std::string kSrc = ACSROUTE_SOURCE_DIR;

json Base() { return ReadJsonFile(kSrc + "/scenarios/paper-l1000.json"); }

using test_util::Lines;
using test_util::ReadText;
using test_util::TempDir;

// Short spans (60 s of the paper span) keep the pipeline fast in tests.
const char* kShortSet =
    "{\"id\": \"l1000\", \"imaging\": {\"duration_s\": 60}}\n"
    "{\"id\": \"l500\", \"route\": {\"l\": 500}, \"imaging\": {\"duration_s\": 60}}\n"
    "\n"
    "{\"id\": \"momentum\", \"satellite\": {\"wheels\": {\"max_momentum_Nms\": 0.001}}, "
    "\"imaging\": {\"duration_s\": 60}}\n"
    "{\"id\": \"oblique\", \"limits\": {\"max_off_nadir_deg\": 20}}\n"
    "{\"id\": \"bad\", \"satellite\": {\"camera\": {\"focal_length_m\": \"six\"}}}\n";

TEST(BatchParse, JsonLinesGiveIdsIndicesAndMergePatchedScenarios) {
  const RouteSet set = ParseRouteSet(kShortSet, "r.jsonl", Base());
  EXPECT_EQ(set.format, "jsonl");
  ASSERT_EQ(set.candidates.size(), 5u);  // the blank line is no entry
  EXPECT_EQ(set.candidates[1].id, "l500");
  EXPECT_EQ(set.candidates[1].index, 1u);
  EXPECT_EQ(set.candidates[2].location, "r.jsonl:line 4 (id momentum)");
  // RFC 7386: l replaced, the base's other route keys kept; the name is the id.
  const json& s = set.candidates[1].scenario;
  EXPECT_EQ(s["route"]["l"], 500);
  EXPECT_EQ(s["route"]["alpha_rad"], 0.05);
  EXPECT_EQ(s["route"]["type"], "paper");
  EXPECT_EQ(s["name"], "l500");
  EXPECT_EQ(s["satellite"]["wheels"]["max_torque_Nm"], 0.001);
  EXPECT_EQ(set.candidates[2].scenario["satellite"]["wheels"]["max_momentum_Nms"], 0.001);
  EXPECT_EQ(set.candidates[2].scenario["satellite"]["wheels"]["max_torque_Nm"], 0.001);
}

TEST(BatchParse, NullRemovesABaseKeyAndARouteOfAnotherTypeReplacesTheBaseRoute) {
  const RouteSet set = ParseRouteSet(
      R"({"id": "g", "route": {"type": "geodesic", "from_deg": [59.8, 0.3], "to_deg": [52.5, 1.0]},)"
      R"( "imaging": {"duration_s": null}})",
      "r.jsonl", Base());
  const json& s = set.candidates[0].scenario;
  EXPECT_EQ(s["route"], json::parse(R"({"type": "geodesic", "from_deg": [59.8, 0.3],)"
                                    R"( "to_deg": [52.5, 1.0]})"));
  EXPECT_FALSE(s["imaging"].contains("duration_s"));
  EXPECT_NO_THROW(ParseScenario(s, "x", kSrc));
}

TEST(BatchParse, ArrayEntriesWithoutBaseAreFullScenariosAndMissingIdsAreNumbered) {
  json full = Base();
  const std::string text = "[" + full.dump() + ", " + full.dump() + "]";
  const RouteSet set = ParseRouteSet(text, "set.json", json());
  EXPECT_EQ(set.format, "array");
  ASSERT_EQ(set.candidates.size(), 2u);
  EXPECT_EQ(set.candidates[1].id, "#1");
  EXPECT_EQ(set.candidates[1].location, "set.json[1] (id #1)");
  // The entry names itself, so the id does not replace its name.
  EXPECT_EQ(set.candidates[1].scenario["name"], "paper-l1000");
  EXPECT_EQ(set.candidates[1].scenario, full);
}

TEST(BatchParse, GeoJsonFeatureCollectionGivesOneWaypointCandidatePerLineString) {
  const std::string text = R"({"type": "FeatureCollection", "features": [
    {"type": "Feature", "geometry": {"type": "Point", "coordinates": [0, 60]}, "properties": null},
    {"type": "Feature", "id": "strip-a", "geometry": {"type": "LineString",
     "coordinates": [[0.3, 59.8], [1.2, 58.0], [0.4, 56.0]]}, "properties": {}},
    {"type": "Feature", "geometry": {"type": "LineString",
     "coordinates": [[0.3, 59.8], [0.5, 57.0], [1.0, 52.5]]}, "properties": {"name": "strip-b"}}]})";
  const RouteSet set = ParseRouteSet(text, "routes.geojson", Base());
  EXPECT_EQ(set.format, "geojson");
  ASSERT_EQ(set.candidates.size(), 2u);
  EXPECT_EQ(set.candidates[0].id, "strip-a");
  EXPECT_EQ(set.candidates[1].id, "strip-b");
  EXPECT_EQ(set.candidates[1].location, "routes.geojson:features[2] (id strip-b)");
  const json& r = set.candidates[0].scenario["route"];
  EXPECT_EQ(r["type"], "waypoints");
  ASSERT_EQ(r["points_deg"].size(), 3u);
  // GeoJSON is [lon, lat]; points_deg is [lat, lon]. Degrees -> radians -> degrees: 1 ulp.
  EXPECT_NEAR(r["points_deg"][0][0].get<double>(), 59.8, 1e-12);
  EXPECT_NEAR(r["points_deg"][0][1].get<double>(), 0.3, 1e-12);
  EXPECT_FALSE(r.contains("alpha_rad"));
  EXPECT_NO_THROW(ParseScenario(set.candidates[0].scenario, "x", kSrc));
  try {
    ParseRouteSet(text, "routes.geojson", json());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "routes.geojson: a GeoJSON route set needs --base SCENARIO (its features give "
                 "only the routes)");
  }
}

TEST(BatchParse, RepeatedIdIsAnInputErrorNamingBothLines) {
  try {
    ParseRouteSet("{\"id\": \"a\"}\n{\"id\": \"b\"}\n{\"id\": \"a\"}\n", "r.jsonl", Base());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "r.jsonl:line 3: id: expected a unique id, found \"a\" (also line 1)");
  }
  EXPECT_THROW(ParseRouteSet("  \n", "r.jsonl", Base()), InputError);
}

TEST(BatchParse, MalformedEntriesBecomeErrorRowsWithLineAndJsonPath) {
  const RouteSet set = ParseRouteSet(
      std::string(kShortSet) + "{\"id\": \"broken\", \n[1, 2]\n{\"id\": 1.5}\n", "r.jsonl", Base());
  ASSERT_EQ(set.candidates.size(), 8u);
  const CandidateEvaluator check = CheckOnlyEvaluator();
  const BatchRow bad = EvaluateCandidate(set.candidates[4], kSrc, check);
  EXPECT_FALSE(bad.ok);
  EXPECT_EQ(bad.verdict, "error");
  EXPECT_EQ(bad.id, "bad");
  EXPECT_EQ(bad.error,
            "r.jsonl:line 6 (id bad): satellite.camera.focal_length_m: expected a number, found "
            "a string \"six\"");
  const BatchRow syntax = EvaluateCandidate(set.candidates[5], kSrc, check);
  EXPECT_EQ(syntax.id, "#5");
  EXPECT_EQ(syntax.error.rfind("r.jsonl:line 7 (id #5): invalid JSON at column 18: ", 0), 0u)
      << syntax.error;
  EXPECT_EQ(EvaluateCandidate(set.candidates[6], kSrc, check).error,
            "r.jsonl:line 8 (id #6): expected an object (a scenario, or an \"id\" and scenario "
            "keys over the base), found an array [1,2]");
  EXPECT_EQ(EvaluateCandidate(set.candidates[7], kSrc, check).error,
            "r.jsonl:line 9 (id #7): id: expected a non-empty string or an integer, found a "
            "number 1.5");
}

TEST(BatchShard, ShardsPartitionTheCandidates) {
  for (std::size_t n = 1; n <= 4; ++n) {
    std::multiset<std::size_t> seen;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t c = 0; c < 23; ++c)
        if (ParseShard(std::to_string(i) + "/" + std::to_string(n)).Contains(c)) seen.insert(c);
    EXPECT_EQ(seen.size(), 23u);  // disjoint (no index twice) ...
    for (std::size_t c = 0; c < 23; ++c) EXPECT_EQ(seen.count(c), 1u);  // ... and complete
  }
  for (const char* bad : {"2/2", "1", "/3", "a/3", "1/0", "-1/3", "1/3/4"})
    EXPECT_THROW(ParseShard(bad), InputError) << bad;
  try {
    ParseShard("3/3");
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--shard: expected I/N with integers 0 <= I < N, found \"3/3\"");
  }
}

TEST(BatchRun, ShardResultsConcatenateToTheWholeRun) {
  const RouteSet set = ParseRouteSet(kShortSet, "r.jsonl", Base());
  TempDir d("batch_shard");
  BatchOptions o;
  std::set<std::string> ids;
  for (std::size_t i = 0; i < 2; ++i) {
    o.out_dir = d.path / std::to_string(i);
    o.shard = Shard{i, 2};
    const BatchOutcome r = RunBatch(set, kSrc, CheckOnlyEvaluator(), o);
    for (const BatchRow& row : r.rows) EXPECT_TRUE(ids.insert(row.id).second) << row.id;
  }
  EXPECT_EQ(ids.size(), set.candidates.size());
}

TEST(BatchRun, ResumeAfterAKilledRunRecomputesOnlyTheTruncatedAndMissingCandidates) {
  const RouteSet set = ParseRouteSet(kShortSet, "r.jsonl", Base());
  TempDir d("batch_resume");
  BatchOptions o;
  o.out_dir = d.path;
  const BatchOutcome first = RunBatch(set, kSrc, CheckOnlyEvaluator(), o);
  const std::string summary = ReadText(d.path / "summary.csv");
  const std::vector<std::string> lines = Lines(ReadText(d.path / "results.jsonl"));
  ASSERT_EQ(lines.size(), 5u);
  // A killed run: three lines complete, the fourth cut in the middle, the fifth never written.
  {
    std::ofstream out(d.path / "results.jsonl", std::ios::binary | std::ios::trunc);
    out << lines[0] << "\n"
        << lines[1] << "\n"
        << lines[2] << "\n"
        << lines[3].substr(0, lines[3].size() / 2);
  }
  EXPECT_THROW(RunBatch(set, kSrc, CheckOnlyEvaluator(), o), InputError);  // needs --resume
  std::atomic<int> evaluated{0};
  const CandidateEvaluator check = CheckOnlyEvaluator();
  const CandidateEvaluator counting = [&](const Scenario& sc, const BatchCandidate& c) {
    ++evaluated;
    return check(sc, c);
  };
  o.resume = true;
  const BatchOutcome second = RunBatch(set, kSrc, counting, o);
  EXPECT_EQ(second.resumed, 3u);
  EXPECT_EQ(second.computed, 2u);
  // The malformed entry fails before the evaluator; which of the last two lines it was
  // depends on the thread schedule of the first run.
  EXPECT_GE(evaluated.load(), 1);
  EXPECT_EQ(ReadText(d.path / "summary.csv"), summary);
  std::set<std::string> before(lines.begin(), lines.end());
  const std::vector<std::string> after_lines = Lines(ReadText(d.path / "results.jsonl"));
  EXPECT_EQ(std::set<std::string>(after_lines.begin(), after_lines.end()), before);
  EXPECT_EQ(after_lines.size(), 5u);
  EXPECT_EQ(first.errors, 1u);
}

TEST(BatchRun, ResultsAreIdenticalForOneAndTwoThreadsAndTwoProcesses) {
  // The full pipeline: screen, gain design (NLopt + Ipopt), closed-loop confirmation.
  const RouteSet set = ParseRouteSet(kShortSet, "r.jsonl", Base());
  PipelineOptions po;
  po.force_tune = true;
  const CandidateEvaluator evaluate = PipelineEvaluator(po);
  TempDir d("batch_threads");
  std::array<std::string, 3> summary;
  std::array<std::set<std::string>, 3> results;
  for (int k = 0; k < 3; ++k) {
    BatchOptions o;
    o.out_dir = d.path / std::to_string(k);
    o.threads = k == 0 ? 1 : 2;
    o.processes = k == 2;  // the rows come back from worker processes as CBOR
    const BatchOutcome r = RunBatch(set, kSrc, evaluate, o);
    EXPECT_EQ(r.feasible, 2u);
    EXPECT_EQ(r.errors, 1u);
    summary[k] = ReadText(o.out_dir / "summary.csv");
    const std::vector<std::string> lines = Lines(ReadText(o.out_dir / "results.jsonl"));
    results[k] = std::set<std::string>(lines.begin(), lines.end());
  }
  EXPECT_EQ(summary[0], summary[1]);
  EXPECT_EQ(summary[0], summary[2]);
  EXPECT_EQ(results[0], results[1]);  // line order may differ, content per id may not
  EXPECT_EQ(results[0], results[2]);
  EXPECT_EQ(results[0].size(), 5u);
  EXPECT_EQ(summary[0].find("time_s"), std::string::npos);
  for (const std::string& line : results[0]) {
    EXPECT_EQ(line.find("time_s"), std::string::npos);
    EXPECT_EQ(line.find("timing"), std::string::npos);
  }
}

TEST(BatchSummary, SortedByVerdictThenMarginDescendingThenId) {
  std::vector<BatchRow> rows(6);
  const auto set = [&](std::size_t i, const char* id, const char* verdict,
                       std::optional<double> margin) {
    rows[i].id = id;
    rows[i].index = i;
    rows[i].verdict = verdict;
    rows[i].ok = std::string(verdict) != "error";
    rows[i].min_hard_margin = margin;
  };
  set(0, "e", "error", std::nullopt);
  set(1, "g", "geometry", -0.3);
  set(2, "i", "infeasible", -0.5);
  set(3, "f-tight", "feasible", 0.01);
  set(4, "f-comfortable", "feasible", 0.5);
  set(5, "b-tight", "feasible", 0.01);
  SortBatchRows(rows);
  std::vector<std::string> order;
  for (const BatchRow& r : rows) order.push_back(r.id);
  EXPECT_EQ(order,
            (std::vector<std::string>{"f-comfortable", "b-tight", "f-tight", "i", "g", "e"}));
  rows[0].error = "a, \"quoted\" message";
  const std::vector<std::string> csv = Lines(BatchSummaryCsv(rows));
  ASSERT_EQ(csv.size(), 7u);
  EXPECT_EQ(csv[0].rfind("id,index,verdict,min_hard_margin,binding_check,", 0), 0u);
  // The four ACS/geometry columns come last (empty here), after the error.
  EXPECT_EQ(csv[1], "f-comfortable,4,feasible,0.5,,,,,,,,,,,\"a, \"\"quoted\"\" message\",,,,");
  EXPECT_NE(csv[0].find(",error,min_acs_margin,acs_binding_check,min_geometry_margin,"
                        "geometry_binding_check"),
            std::string::npos)
      << csv[0];
}

TEST(BatchRow, JsonRoundTripsAndTimingsAreStripped) {
  BatchRow r;
  r.id = "x";
  r.index = 3;
  r.ok = true;
  r.verdict = "feasible";
  r.min_hard_margin = 0.25;
  r.binding_check = "torque_x";
  r.k_a = 0.05;
  r.detail = json::parse(R"({"a": {"time_s": 1, "b": [{"timing_s": 2, "c": 3}]}})");
  StripTimings(r.detail);
  EXPECT_EQ(r.detail, json::parse(R"({"a": {"b": [{"c": 3}]}})"));
  const BatchRow back = BatchRowFromJson(BatchRowJson(r), "f");
  EXPECT_EQ(BatchRowJson(back), BatchRowJson(r));
  EXPECT_THROW(BatchRowFromJson(json::parse(R"({"id": "x"})"), "f"), InputError);
}

TEST(BatchRow, WorkerEncodingKeepsEveryFieldExactlyEvenNonFiniteNumbersAndRawBytes) {
  BatchRow r;
  r.id = "x";
  r.index = 7;
  r.ok = false;
  r.verdict = "error";
  r.error = std::string("bad byte \xff in a message");  // not UTF-8: kept as it is
  r.reasons = {"a", "b"};
  r.min_hard_margin = std::numeric_limits<double>::infinity();
  r.k_a = 0.1 + 0.2;  // 0.30000000000000004: every bit must survive
  r.max_displacement = std::nan("");
  r.saturated_fraction = -std::numeric_limits<double>::infinity();
  r.detail = json::parse(R"({"a": [1, 2.5, null]})");
  r.write_failure = "out/reports/x.html: No space left on device";
  const BatchRow back = DecodeBatchRow(EncodeBatchRow(r));
  EXPECT_EQ(back.id, r.id);
  EXPECT_EQ(back.index, r.index);
  EXPECT_EQ(back.ok, r.ok);
  EXPECT_EQ(back.error, r.error);
  EXPECT_EQ(back.reasons, r.reasons);
  EXPECT_EQ(back.min_hard_margin, r.min_hard_margin);
  EXPECT_EQ(back.k_a, r.k_a);
  ASSERT_TRUE(back.max_displacement.has_value());
  EXPECT_TRUE(std::isnan(*back.max_displacement));
  EXPECT_EQ(back.saturated_fraction, r.saturated_fraction);
  EXPECT_FALSE(back.k_omega.has_value());
  EXPECT_EQ(back.detail, r.detail);
  EXPECT_EQ(back.write_failure, r.write_failure);
  EXPECT_THROW(DecodeBatchRow("not cbor"), std::exception);
}

TEST(Progress, FormatShowsDoneTotalRateAndEta) {
  EXPECT_EQ(ProgressBar::Format("batch", 5, 20, 2.0),
            "batch [======>                 ] 5/20  2.5/s  ETA 6s");
  EXPECT_EQ(ProgressBar::Format("batch", 20, 20, 130.0),
            "batch [========================] 20/20  0.2/s  in 2m10s");
}

TEST(BatchReport, OneRowPerCandidateTightestAcsMarginFirstColouredByVerdictAndMargin) {
  const RouteSet set = ParseRouteSet(kShortSet, "r.jsonl", Base());
  TempDir d("batch_report");
  BatchOptions o;
  o.out_dir = d.path;
  const BatchOutcome r = RunBatch(set, kSrc, CheckOnlyEvaluator(), o);
  const ReportDocument doc =
      BuildBatchReport(r, {"r.jsonl", "paper-l1000.json", Shard{}, "", "", false});
  ASSERT_EQ(doc.sections.size(), 2u);
  const auto& table = std::get<ReportTable>(doc.sections[1].blocks.at(0));
  ASSERT_EQ(table.rows.size(), r.rows.size());
  // Every candidate once; rows with an ACS margin first, ascending (tightest first); the error
  // row last and red.
  std::vector<std::string> ids, expected;
  std::vector<std::pair<double, std::string>> with_margin;
  for (const BatchRow& row : r.rows) {
    if (row.min_acs_margin) with_margin.push_back({*row.min_acs_margin, row.id});
  }
  std::sort(with_margin.begin(), with_margin.end());
  for (const auto& [m, id] : with_margin) expected.push_back(id);
  for (const BatchRow& row : r.rows)
    if (!row.min_acs_margin) expected.push_back(row.id);
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    ids.push_back(table.rows[i][0]);
    EXPECT_EQ(table.rows[i].size(), table.header.size());
  }
  EXPECT_EQ(ids, expected);
  EXPECT_EQ(table.row_status.back(), ReportStatus::kFail);
  EXPECT_EQ(table.rows.back()[1], "error");
  EXPECT_EQ(doc.verdict_status, ReportStatus::kFail);
  WriteBatchReport(r, {"r.jsonl", "paper-l1000.json", Shard{}, "", "", false}, d.path);
  const std::string html = ReadText(d.path / "batch-report.html");
  const std::string md = ReadText(d.path / "batch-report.md");
  for (const BatchRow& row : r.rows) {
    EXPECT_NE(html.find(row.id), std::string::npos) << row.id;
    EXPECT_NE(md.find(row.id), std::string::npos) << row.id;
  }
  EXPECT_NE(md.find("focal\\_length\\_m"), std::string::npos);  // the error, Markdown-escaped
}

TEST(BatchReport, PerCandidateReportsAreWrittenUnderFileSafeNames) {
  EXPECT_EQ(ReportFileStem("paper-l1000", 3), "paper-l1000");
  EXPECT_EQ(ReportFileStem("a/b c", 3), "a_b_c-3");
  EXPECT_EQ(ReportFileStem("..", 4), "_.-4");
  EXPECT_EQ(ReportFileStem("#2", 2), "_2-2");
  const RouteSet set =
      ParseRouteSet(Lines(kShortSet)[0] + "\n" + Lines(kShortSet)[4] + "\n", "r.jsonl", Base());
  TempDir d("batch_reports");
  BatchOptions o;
  o.out_dir = d.path;
  std::filesystem::create_directories(d.path / "reports");
  PipelineOptions po;
  po.force_tune = true;
  const BatchOutcome r = RunBatch(set, kSrc, PipelineEvaluator(po, d.path / "reports"), o);
  EXPECT_EQ(r.feasible, 1u);
  EXPECT_EQ(r.geometry, 1u);
  for (const char* stem : {"l1000", "oblique"}) {
    EXPECT_TRUE(std::filesystem::exists(d.path / "reports" / (std::string(stem) + ".html")));
    EXPECT_TRUE(std::filesystem::exists(d.path / "reports" / (std::string(stem) + ".md")));
  }
  // The results do not depend on whether reports were written.
  BatchOptions o2;
  o2.out_dir = d.path / "plain";
  RunBatch(set, kSrc, PipelineEvaluator(po), o2);
  EXPECT_EQ(ReadText(d.path / "plain" / "summary.csv"), ReadText(d.path / "summary.csv"));
}

// --- the executable ---

using acsroute::testing::RunCli;
using acsroute::testing::RunResult;

TEST(BatchCli, ErrorRowGivesExitCode2AndTheOthersGoOn) {
  TempDir d("batch_cli");
  const std::filesystem::path routes = d.path / "routes.jsonl";
  std::ofstream(routes) << kShortSet;
  const std::string base = " --base " + kSrc + "/scenarios/paper-l1000.json";
  const RunResult r = RunCli("batch " + routes.string() + base + " --out " +
                             (d.path / "out").string() + " --threads 2");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;  // not a terminal: no progress bar
  EXPECT_NE(r.out.find("5 candidates"), std::string::npos) << r.out;
  const std::vector<std::string> csv = Lines(ReadText(d.path / "out" / "summary.csv"));
  ASSERT_EQ(csv.size(), 6u);
  EXPECT_EQ(csv[1].rfind("l1000,0,feasible,", 0) == 0 || csv[1].rfind("l500,1,feasible,", 0) == 0,
            true)
      << csv[1];
  EXPECT_EQ(csv[5].rfind("bad,4,error,", 0), 0u) << csv[5];
  EXPECT_NE(csv[5].find("satellite.camera.focal_length_m: expected a number"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(d.path / "out" / "summary.csv.partial"));

  // Without the malformed and infeasible entries: 0; with an infeasible one: 1.
  std::ofstream(routes) << Lines(kShortSet)[0] << "\n" << Lines(kShortSet)[3] << "\n";
  EXPECT_EQ(RunCli("batch " + routes.string() + base + " --check-only --out " +
                   (d.path / "out1").string())
                .code,
            1);
  std::ofstream(routes) << Lines(kShortSet)[0] << "\n";
  EXPECT_EQ(RunCli("batch " + routes.string() + base + " --out " + (d.path / "out0").string()).code,
            0);
  // Bad arguments and an existing results.jsonl without --resume: 2, nothing computed.
  EXPECT_EQ(RunCli("batch " + routes.string() + base + " --shard 2/2").code, 2);
  const RunResult again =
      RunCli("batch " + routes.string() + base + " --out " + (d.path / "out0").string());
  EXPECT_EQ(again.code, 2);
  EXPECT_NE(again.err.find("results.jsonl: already exists: pass --resume"), std::string::npos)
      << again.err;
  EXPECT_EQ(
      RunCli("batch " + routes.string() + base + " --resume --out " + (d.path / "out0").string())
          .code,
      0);
}

}  // namespace
}  // namespace acsroute
