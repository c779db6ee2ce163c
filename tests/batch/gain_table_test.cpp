// Gain tables (gain_table.hpp): sweep parsing and its errors, cell order and patches, rows equal
// to the pipeline run on the same variant, independence from the thread count, output keys.
#include "acsroute/batch/gain_table.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "acsroute/io/input_error.hpp"
#include "acsroute/io/scenario.hpp"
#include "acsroute/pipeline/pipeline.hpp"
#include "acsroute/report/format.hpp"

namespace acsroute {
namespace {

const std::string kSrc = ACSROUTE_SOURCE_DIR;

std::filesystem::path WriteSweep(const std::string& name, const nlohmann::json& j) {
  const std::filesystem::path p = std::filesystem::temp_directory_path() /
                                  ("acsroute_sweep_" + std::to_string(::getpid()) + name);
  std::ofstream(p) << j.dump();
  return p;
}

nlohmann::json SmallSweep() {
  return {{"base", kSrc + "/scenarios/paper-l1000.json"},
          {"confirm", false},
          {"axes",
           {{"max_displacement_m", {10, 30}},
            {"variant",
             {{"paper", nlohmann::json::object()},
              {"fast_control", {{"control", {{"rate_Hz", 20}}}}}}}}}};
}

TEST(GainTable, CellsAreTheProductInOrderWithTheirPatches) {
  const auto p = WriteSweep("a.json", SmallSweep());
  const Sweep sw = LoadSweep(p);
  ASSERT_EQ(sw.axes.size(), 2u);
  EXPECT_EQ(sw.cells(), 4u);
  const std::vector<GainRow> rows = RunGainTable(sw, 1);
  ASSERT_EQ(rows.size(), 4u);
  // Axes sorted by name (max_displacement_m, variant); the last varies fastest.
  EXPECT_EQ(rows[0].labels, (std::vector<std::string>{"10", "fast_control"}));
  EXPECT_EQ(rows[1].labels, (std::vector<std::string>{"10", "paper"}));
  EXPECT_EQ(rows[3].labels, (std::vector<std::string>{"30", "paper"}));
  // Row 3 must be exactly the pipeline on the patched scenario.
  nlohmann::json doc = ReadJsonFile(kSrc + "/scenarios/paper-l1000.json");
  doc["targets"]["max_displacement_m"] = 30;
  const Scenario sc = ParseScenario(doc, "x", kSrc + "/scenarios");
  PipelineOptions po;
  po.force_tune = true;
  po.confirm = false;
  const PipelineResult r = RunPipeline(sc, po);
  ASSERT_TRUE(rows[3].ok) << rows[3].error;
  EXPECT_EQ(rows[3].k_a, r.tuning->k_a);
  EXPECT_EQ(rows[3].k_omega, r.tuning->k_omega);
  // A looser pointing target gives softer gains.
  EXPECT_LT(rows[3].k_a, rows[1].k_a);
  EXPECT_TRUE(std::isnan(rows[3].sim_displacement));  // confirm: false
  std::filesystem::remove(p);
}

TEST(GainTable, ResultsDoNotDependOnTheThreadCountOrOnWorkerProcesses) {
  const auto p = WriteSweep("b.json", SmallSweep());
  const Sweep sw = LoadSweep(p);
  const auto one = RunGainTable(sw, 1), two = RunGainTable(sw, 2);
  const auto processes = RunGainTable(sw, 2, {}, true);
  EXPECT_EQ(GainTableCsv(sw, one), GainTableCsv(sw, two));
  // The CSV writes every double in shortest round-trip form: equal text is equal bits.
  EXPECT_EQ(GainTableCsv(sw, one), GainTableCsv(sw, processes));
  EXPECT_EQ(GainTableJson(sw, one), GainTableJson(sw, processes));
  std::filesystem::remove(p);
}

TEST(GainTable, FailingCellGivesAnErrorRowAndTheOthersGoOn) {
  nlohmann::json j = SmallSweep();
  j["axes"]["variant"]["broken"] = {{"satellite", {{"wheels", {{"max_torque_Nm", -1}}}}}};
  const auto p = WriteSweep("c.json", j);
  const std::vector<GainRow> rows = RunGainTable(LoadSweep(p), 1);
  ASSERT_EQ(rows.size(), 6u);
  int errors = 0;
  for (const GainRow& r : rows) {
    if (r.labels[1] == "broken") {
      EXPECT_FALSE(r.ok);
      EXPECT_NE(r.error.find("satellite.wheels.max_torque_Nm"), std::string::npos) << r.error;
      ++errors;
    } else {
      EXPECT_TRUE(r.ok) << r.error;
    }
  }
  EXPECT_EQ(errors, 2);
  const std::string csv = GainTableCsv(LoadSweep(p), rows);
  EXPECT_NE(csv.find(",error,"), std::string::npos);
  std::filesystem::remove(p);
}

TEST(GainTable, BadSweepFilesNameThePathAndWhatWasExpected) {
  auto expect_error = [](const nlohmann::json& j, const std::string& needle) {
    const auto p = WriteSweep("d.json", j);
    try {
      LoadSweep(p);
      ADD_FAILURE() << "accepted: " << j.dump();
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
    std::filesystem::remove(p);
  };
  nlohmann::json j = SmallSweep();
  j["axes"]["max_displacement_m"] = {10, "x"};
  expect_error(j, "axes.max_displacement_m[1]");
  j = SmallSweep();
  j["axes"]["mass_kg"] = {1, 2};
  expect_error(j, "shorthand axis name");
  j = SmallSweep();
  j.erase("base");
  expect_error(j, "base");
  j = SmallSweep();
  j["axes"] = nlohmann::json::object();
  expect_error(j, "non-empty object");
}

TEST(GainTable, CsvHeaderHasStableKeysWithUnits) {
  const auto p = WriteSweep("e.json", SmallSweep());
  const Sweep sw = LoadSweep(p);
  const std::string csv = GainTableCsv(sw, {});
  for (const char* k :
       {"cell,max_displacement_m,variant,verdict,k_a_Nm,k_omega_Nms", "natural_frequency_min_rad_s",
        "damping_ratio_min", "predicted_max_displacement_m", "margin_displacement", "solvers_agree",
        "simulated_max_displacement_m", "simulated_within_bounds,error"})
    EXPECT_NE(csv.find(k), std::string::npos) << k;
  std::filesystem::remove(p);
}

}  // namespace
}  // namespace acsroute

namespace acsroute {
namespace {

TEST(GainTable, ShippedExampleSweepLoads) {
  const Sweep sw = LoadSweep(kSrc + "/scenarios/gains-example.json");
  EXPECT_EQ(sw.cells(), 108u);
  EXPECT_TRUE(sw.confirm);
}

TEST(GainTable, MarkdownIsTheReportDocumentsTableWithEveryCellEscaped) {
  Sweep sw;
  sw.file = "sweep|1.json";
  sw.confirm = false;
  sw.axes = {SweepAxis{"safety_factor", {"a|b"}, {nlohmann::json::object()}}};
  GainRow ok;
  ok.labels = {"a|b"};
  ok.ok = true;
  ok.verdict = "feasible";
  ok.k_a = 0.10540185609837376;
  ok.k_omega = 0.9512528721360128;
  ok.solvers_agree = false;
  GainRow bad;
  bad.index = 1;
  bad.labels = {"c"};
  bad.error = "cell 1: x_y: expected a number";
  const std::string md = GainTableMarkdown(sw, {ok, bad});
  // Title and cells through EscapeMarkdown: '|' and '_' escaped, numbers to 4 digits, '-' where
  // not applicable (a range of two such: one '-'), disagreeing solvers as NO.
  EXPECT_NE(md.find("# Gain table: sweep\\|1.json\n"), std::string::npos) << md;
  // Columns: cell, disturbance level, verdict, gains, w_n, zeta, predicted displacement and its
  // margin, predicted dV and its margin, binding, agreement, simulated, note.
  EXPECT_NE(md.find("| 0 | a\\|b | feasible | 0.1054 | 0.9513 | - | - | - | - | - / - | - | - | NO "
                    "| - | - / - |  |\n"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| disturbance safety factor |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 1 | c | error | - |"), std::string::npos) << md;
  EXPECT_NE(md.find("cell 1: x\\_y: expected a number |"), std::string::npos) << md;
  // Header row, separator, one line per row.
  std::size_t table_lines = 0;
  for (std::size_t p = md.find("\n|"); p != std::string::npos; p = md.find("\n|", p + 1))
    ++table_lines;
  EXPECT_EQ(table_lines, 4u);
}

TEST(GainTable, MarkdownGroupsByTargetsThenDisturbanceLevelAndReadsRoundingNoiseAsAtTarget) {
  Sweep sw;
  sw.file = "sweep.json";
  sw.confirm = false;
  const nlohmann::json none = nlohmann::json::object();
  // Axes in the file's (sorted) order: the disturbance level varies fastest in cell order.
  sw.axes = {SweepAxis{"max_displacement_m", {"5", "15"}, {none, none}},
             SweepAxis{"safety_factor", {"1", "2"}, {none, none}}};
  std::vector<GainRow> rows;
  // Cells in reverse disturbance order within each target, so the grouping must reorder them.
  const std::vector<std::vector<std::string>> labels = {
      {"5", "2"}, {"5", "1"}, {"15", "2"}, {"15", "1"}};
  // Margins: rounding noise around a binding target (+-1e-13), a comfortable one, a miss.
  const std::vector<double> margins = {-1e-13, 1e-13, 0.5, -0.2};
  for (std::size_t i = 0; i < labels.size(); ++i) {
    GainRow r;
    r.index = i;
    r.labels = labels[i];
    r.ok = true;
    r.verdict = "feasible";
    r.margin_displacement = margins[i];
    rows.push_back(r);
  }
  const ReportDocument d = GainTableDocument(sw, rows);
  ASSERT_EQ(d.sections.size(), 3u);  // two target groups and the reading notes
  EXPECT_EQ(d.sections[0].heading, "Targets: pointing target [m] 5");
  EXPECT_EQ(d.sections[1].heading, "Targets: pointing target [m] 15");
  for (std::size_t g = 0; g < 2; ++g) {
    const auto* t = std::get_if<ReportTable>(&d.sections[g].blocks.at(0));
    ASSERT_NE(t, nullptr);
    ASSERT_EQ(t->rows.size(), 2u);
    // The target is the section's, not a column; the disturbance level comes first, ascending.
    EXPECT_EQ(t->header.at(1), "disturbance safety factor");
    EXPECT_EQ(t->rows[0][1], "1");
    EXPECT_EQ(t->rows[1][1], "2");
    const std::size_t margin_col = static_cast<std::size_t>(
        std::find(t->header.begin(), t->header.end(), "displacement margin") - t->header.begin());
    ASSERT_LT(margin_col, t->header.size());
    if (g == 0) {  // cells 1 and 0: +-1e-13 are both "at target", not a failure
      EXPECT_EQ(t->rows[0][margin_col], "at target");
      EXPECT_EQ(t->rows[1][margin_col], "at target");
    } else {  // cells 3 and 2
      EXPECT_EQ(t->rows[0][margin_col], FormatMargin(-0.2));
      EXPECT_EQ(t->rows[1][margin_col], FormatMargin(0.5));
    }
  }
}

TEST(GainTable, TooManyCellsAreRefusedWithTheCount) {
  // 16 axes of 16 labels: 16^16 = 1.8e19 cells overflowed std::size_t to "0 cells".
  nlohmann::json j = SmallSweep();
  j["axes"] = nlohmann::json::object();
  for (int a = 0; a < 16; ++a)
    for (int l = 0; l < 16; ++l)
      j["axes"][fmt::format("axis{:02}", a)][fmt::format("l{}", l)] = nlohmann::json::object();
  const auto p = WriteSweep("cells.json", j);
  try {
    LoadSweep(p);
    ADD_FAILURE() << "accepted 16^16 cells";
  } catch (const InputError& e) {
    EXPECT_EQ(e.json_path(), "axes");
    EXPECT_NE(std::string(e.what()).find(
                  "the sweep would take 1.8e+19 cells (16 axes: 16 x 16 x 16 x 16 x 16 x 16 x 16 "
                  "x 16 x ...); the limit is 1e+04 (limits.max_cells)"),
              std::string::npos)
        << e.what();
  }
  // The cap is exact and set in the sweep file: 4 cells pass a cap of 4, not of 3.
  j = SmallSweep();
  j["limits"] = {{"max_cells", 4}};
  std::ofstream(p) << j.dump();
  EXPECT_EQ(LoadSweep(p).cells(), 4u);
  j["limits"] = {{"max_cells", 3}};
  std::ofstream(p) << j.dump();
  EXPECT_THROW(LoadSweep(p), InputError);
  std::filesystem::remove(p);
}

}  // namespace
}  // namespace acsroute
