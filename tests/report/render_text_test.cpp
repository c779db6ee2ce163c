// Tests of the plain-text renderer of report documents (RenderText, report.hpp): column
// alignment, wrapping, status marks, UTF-8 widths, plots named instead of drawn.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "acsroute/report/report.hpp"
#include "test_util.hpp"

namespace acsroute {
namespace {

using test_util::Lines;

ReportDocument OneSection(ReportBlock block) {
  ReportDocument d;
  d.sections.push_back(ReportSection{"s", "Section", {std::move(block)}});
  return d;
}

TEST(RenderText, NumberColumnsAlignRightAndTextColumnsLeft) {
  const std::string text = RenderText(OneSection(ReportTable{
      "", {"name", "value", "unit"}, {{"a", "1.5", "m"}, {"longer", "-2e-3", "-"}}, {}, {}}));
  const std::vector<std::string> lines = Lines(text);
  ASSERT_EQ(lines.size(), 5u) << text;  // heading, rule, header, two rows
  EXPECT_EQ(lines[0], "Section");
  EXPECT_EQ(lines[1], "-------");
  EXPECT_EQ(lines[2], "  name    value  unit");
  EXPECT_EQ(lines[3], "  a         1.5  m");
  EXPECT_EQ(lines[4], "  longer  -2e-3  -");
}

TEST(RenderText, FailedRowsAreMarkedAndColouredParagraphsPrefixed) {
  ReportDocument d = OneSection(ReportTable{"Checks",
                                            {"check", "result"},
                                            {{"torque_x", "FAIL"}, {"torque_y", "pass"}},
                                            {ReportStatus::kFail, ReportStatus::kOk},
                                            {}});
  d.sections[0].blocks.push_back(ReportParagraph{"too much torque", ReportStatus::kFail});
  d.sections[0].blocks.push_back(ReportParagraph{"only an estimate", ReportStatus::kWarn});
  d.sections[0].blocks.push_back(ReportParagraph{"plain", ReportStatus::kOk});
  const std::vector<std::string> lines = Lines(RenderText(d));
  ASSERT_EQ(lines.size(), 9u);
  EXPECT_EQ(lines[2], "Checks:");
  EXPECT_EQ(lines[4], "  torque_x  FAIL  <-");
  EXPECT_EQ(lines[5], "  torque_y  pass");
  EXPECT_EQ(lines[6], "FAIL: too much torque");
  EXPECT_EQ(lines[7], "WARNING: only an estimate");
  EXPECT_EQ(lines[8], "plain");
}

TEST(RenderText, ParagraphsWrapAtTheWidthWithoutBreakingOrLosingWords) {
  std::string text;
  for (int i = 0; i < 40; ++i) text += "word" + std::to_string(i) + " ";
  const std::string path(70, 'p');  // longer than the line: kept whole on a line of its own
  text += path + " end";
  const std::vector<std::string> lines =
      Lines(RenderText(OneSection(ReportParagraph{text, {}}), 50));
  std::string rejoined;
  for (std::size_t i = 2; i < lines.size(); ++i) {
    if (lines[i] != std::string(2, ' ') + path && lines[i] != path) {
      EXPECT_LE(lines[i].size(), 50u) << lines[i];
    }
    EXPECT_NE(lines[i].back(), ' ') << "trailing blank: '" << lines[i] << "'";
    if (i > 2) {
      EXPECT_EQ(lines[i].rfind("  ", 0), 0u) << "continuation lines are indented";
    }
    std::istringstream words(lines[i]);
    for (std::string w; words >> w;) rejoined += w + " ";
  }
  std::string expected;
  std::istringstream words(text);
  for (std::string w; words >> w;) expected += w + " ";
  EXPECT_EQ(rejoined, expected);
}

TEST(RenderText, MarginsAndFactorsAlignAsNumbers) {
  const std::vector<std::string> lines = Lines(
      RenderText(OneSection(ReportTable{"", {"margin"}, {{"181×"}, {"+12.3%"}, {"-"}}, {}, {}})));
  ASSERT_EQ(lines.size(), 6u);
  EXPECT_EQ(lines[3], "    181×");
  EXPECT_EQ(lines[4], "  +12.3%");
  EXPECT_EQ(lines[5], "       -");
}

TEST(RenderText, WidthsCountCodePointsNotBytes) {
  // "±" is two bytes in UTF-8 but one column.
  const std::vector<std::string> lines = Lines(RenderText(
      OneSection(ReportTable{"", {"limit", "x"}, {{"±1 m", "a"}, {"12345", "b"}}, {}, {}})));
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[3], "  ±1 m   a");
  EXPECT_EQ(lines[4], "  12345  b");
}

TEST(RenderText, KeyValuesAlignOnTheLongestKey) {
  const std::vector<std::string> lines = Lines(
      RenderText(OneSection(ReportKeyValues{{{"k_a", "0.05 N m"}, {"k_omega", "0.37 N m s"}}})));
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[2], "  k_a:     0.05 N m");
  EXPECT_EQ(lines[3], "  k_omega: 0.37 N m s");
}

TEST(RenderText, TitleVerdictAndPlotsAreOneLineEachAndTheFooterIsLeftOut) {
  ReportDocument d;
  d.title = "Feasibility check: x";
  d.subtitle = "route: y";
  d.verdict = "infeasible: wheel x";
  d.verdict_status = ReportStatus::kFail;
  d.footer = "see docs/reports.md";
  Plot p;
  p.id = "wheel-torque";
  p.title = "Wheel torque";
  d.sections.push_back(ReportSection{"plots", "Plots", {p}});
  const std::string text = RenderText(d);
  EXPECT_EQ(text,
            "Feasibility check: x\nroute: y\nverdict: infeasible: wheel x\n\nPlots\n-----\n"
            "(plot \"Wheel torque\": in the HTML or Markdown report)\n");
}

}  // namespace
}  // namespace acsroute
