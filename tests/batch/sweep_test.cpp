// The sweep engine behind `batch` and `gains` (batch/sweep.hpp): rows in input order whatever
// the thread count and completion order, per-case error rows, streaming in completion order,
// a failing callback stopping the sweep, and the scenario merge patch.
#include "acsroute/batch/sweep.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace acsroute {
namespace {

using nlohmann::json;

const std::string kSrc = ACSROUTE_SOURCE_DIR;

struct Row {
  std::size_t index = 0;
  std::string name;   // the parsed scenario's name
  std::string error;  // set on error rows
};

// `count` cases over the paper scenario, case i named "case-i"; the cases in `bad` get a
// malformed focal length.
// With `processes`, the workers are forked processes and a row travels as "index|name|error".
SweepTask<Row> PaperTask(std::size_t count, int threads, const std::set<std::size_t>& bad = {},
                         bool processes = false) {
  static const json base = ReadJsonFile(kSrc + "/scenarios/paper-l1000.json");
  SweepTask<Row> t;
  t.count = count;
  t.threads = threads;
  t.processes = processes;
  t.encode = [](const Row& r) { return std::to_string(r.index) + "|" + r.name + "|" + r.error; };
  t.decode = [](const std::string& text) {
    const std::size_t a = text.find('|'), b = text.find('|', a + 1);
    return Row{std::stoul(text.substr(0, a)), text.substr(a + 1, b - a - 1), text.substr(b + 1)};
  };
  t.base_dir = kSrc + "/scenarios";
  t.make_case = [bad](std::size_t i) {
    SweepCase c;
    c.location = "cases[" + std::to_string(i) + "]";
    c.scenario = base;
    MergeScenarioPatch(c.scenario, {{"name", "case-" + std::to_string(i)}});
    if (bad.count(i))
      MergeScenarioPatch(c.scenario, {{"satellite", {{"camera", {{"focal_length_m", "six"}}}}}});
    return c;
  };
  t.evaluate = [count](std::size_t i, const Scenario& sc) {
    // Early cases finish last, so the completion order is not the input order.
    std::this_thread::sleep_for(std::chrono::milliseconds(2 * (count - i)));
    return Row{i, sc.name, ""};
  };
  t.error_row = [](std::size_t i, const std::string& message) { return Row{i, "", message}; };
  return t;
}

TEST(Sweep, RowsAreDeliveredInInputOrderWhateverTheThreadCount) {
  for (const bool processes : {false, true})
    for (const int threads : {1, 2, 3}) {
      SweepTask<Row> t = PaperTask(7, threads, {}, processes);
      std::vector<std::size_t> finished, delivered;
      t.on_finished = [&](std::size_t i, const Row& r) {
        EXPECT_EQ(r.index, i);
        finished.push_back(i);
      };
      t.deliver = [&](std::size_t i, Row&& r) {
        EXPECT_EQ(r.name, "case-" + std::to_string(i));
        delivered.push_back(i);
      };
      RunSweep(t);
      EXPECT_EQ(delivered, (std::vector<std::size_t>{0, 1, 2, 3, 4, 5, 6}))
          << threads << (processes ? " processes" : " threads");
      EXPECT_EQ(std::set<std::size_t>(finished.begin(), finished.end()).size(), 7u);
    }
}

TEST(Sweep, BadCaseBecomesAnErrorRowNamingItAndTheOthersGoOn) {
  for (const bool processes : {false, true}) {
    SweepTask<Row> t = PaperTask(4, 2, {2}, processes);
    std::vector<Row> rows;
    t.deliver = [&](std::size_t, Row&& r) { rows.push_back(std::move(r)); };
    t.make_case = [inner = t.make_case](std::size_t i) {
      SweepCase c = inner(i);
      if (i == 3) c.error = "cases[3]: known bad before the run";
      return c;
    };
    t.evaluate = [inner = t.evaluate](std::size_t i, const Scenario& sc) {
      if (i == 1) throw std::runtime_error("solver exploded");
      return inner(i, sc);
    };
    RunSweep(t);
    ASSERT_EQ(rows.size(), 4u);
    EXPECT_EQ(rows[0].name, "case-0");
    EXPECT_EQ(rows[0].error, "");
    // An exception of the evaluator: prefixed with the location.
    EXPECT_EQ(rows[1].error, "cases[1]: solver exploded");
    // A scenario error: ParseScenario's message already starts with the location.
    EXPECT_EQ(
        rows[2].error,
        "cases[2]: satellite.camera.focal_length_m: expected a number, found a string \"six\"");
    // A case's own error: exactly as given, not evaluated.
    EXPECT_EQ(rows[3].error, "cases[3]: known bad before the run");
  }
}

TEST(Sweep, AWorkerProcessThatDiesLeavesAnErrorRowAndTheOthersAreComputed) {
  // Case 2's worker is killed mid-case (as a crash or the OOM killer would): its case becomes
  // an error row naming the signal, a new worker computes the remaining cases.
  SweepTask<Row> t = PaperTask(6, 2, {}, true);
  t.evaluate = [inner = t.evaluate](std::size_t i, const Scenario& sc) {
    if (i == 2) ::raise(SIGKILL);
    return inner(i, sc);
  };
  std::vector<Row> rows;
  t.deliver = [&](std::size_t, Row&& r) { rows.push_back(std::move(r)); };
  RunSweep(t);
  ASSERT_EQ(rows.size(), 6u);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (i == 2) {
      EXPECT_NE(rows[i].error.find("the worker process computing this case was killed by signal "
                                   "9"),
                std::string::npos)
          << rows[i].error;
    } else {
      EXPECT_EQ(rows[i].name, "case-" + std::to_string(i)) << rows[i].error;
    }
  }
}

TEST(Sweep, ProcessWorkersComputeInTheWorkersAndReportInTheCaller) {
  // evaluate runs in a worker (another pid); on_finished and deliver in the caller.
  const pid_t caller = ::getpid();
  SweepTask<Row> t = PaperTask(4, 2, {}, true);
  t.evaluate = [](std::size_t i, const Scenario& sc) {
    return Row{i, sc.name + "@" + std::to_string(::getpid()), ""};
  };
  std::set<std::string> pids;
  t.on_finished = [&](std::size_t, const Row&) { EXPECT_EQ(::getpid(), caller); };
  t.deliver = [&](std::size_t, Row&& r) {
    EXPECT_EQ(::getpid(), caller);
    pids.insert(r.name.substr(r.name.find('@') + 1));
  };
  RunSweep(t);
  EXPECT_EQ(pids.count(std::to_string(caller)), 0u);
  EXPECT_GE(pids.size(), 1u);
}

TEST(Sweep, FailingCallbackStopsTheSweepAndIsRethrown) {
  for (const bool processes : {false, true}) {
    SweepTask<Row> t = PaperTask(20, 2, {}, processes);
    std::size_t finished = 0;
    t.on_finished = [&](std::size_t, const Row&) {
      if (++finished == 3) throw std::runtime_error("disk full");
    };
    t.deliver = [](std::size_t, Row&&) {};
    try {
      RunSweep(t);
      FAIL() << "expected the callback's exception";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "disk full");
    }
    EXPECT_EQ(finished, 3u);  // nothing is reported after the failure
  }
}

TEST(Sweep, MergeScenarioPatchReplacesARouteOfAnotherTypeAndMergesOneOfTheSameType) {
  json doc = {{"route", {{"type", "paper"}, {"l", 1000}, {"alpha_rad", 0.05}}},
              {"imaging", {{"duration_s", 60}}}};
  json same = doc;
  MergeScenarioPatch(same, {{"route", {{"l", 500}}}, {"imaging", {{"duration_s", nullptr}}}});
  EXPECT_EQ(same, json::parse(R"({"route": {"type": "paper", "l": 500, "alpha_rad": 0.05},
                                  "imaging": {}})"));
  MergeScenarioPatch(doc, {{"route", {{"type", "geodesic"}, {"from_deg", {1, 2}}}}});
  EXPECT_EQ(doc["route"], json::parse(R"({"type": "geodesic", "from_deg": [1, 2]})"));
}

}  // namespace
}  // namespace acsroute
