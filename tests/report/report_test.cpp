// Tests of the report document renderers: HTML well-formedness (own strict checker, xmllint,
// headless Chromium), Markdown links, unwritable plot directories.
#include "acsroute/report/report.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "acsroute/io/atomic_file.hpp"
#include "html_check.hpp"
#include "plot_fixtures.hpp"

namespace acsroute {
namespace {

namespace fs = std::filesystem;
using test_util::CheckHtml;
using test_util::HasToken;
using test_util::ReadText;
using test_util::TempDir;

using report_test::TimePlot;

ReportDocument SampleDocument() {
  ReportDocument d;
  d.title = "Report <test> & \"quotes\"";
  d.subtitle = "scenario 'x'";
  d.verdict = "feasible: every check passes";
  d.verdict_status = ReportStatus::kOk;
  ReportSection a{"summary", "Summary", {}};
  a.blocks.push_back(ReportParagraph{"Margins a < b & c > d.", ReportStatus::kNone});
  a.blocks.push_back(ReportParagraph{"A warning.", ReportStatus::kWarn});
  a.blocks.push_back(ReportKeyValues{{{"k_a", "0.01 N m"}, {"pipe|key", "v|w"}}});
  ReportSection b{"checks", "Checks", {}};
  b.blocks.push_back(ReportTable{"Checks along the reference",
                                 {"check", "value", "passed"},
                                 {{"torque_x", "1.2e-4", "yes"}, {"momentum|y", "-0.3", "NO"}},
                                 {ReportStatus::kOk, ReportStatus::kFail},
                                 {}});
  ReportSection c{"plots", "Plots", {}};
  c.blocks.push_back(TimePlot(3000));
  Plot empty;
  empty.id = "empty";
  empty.title = "Nothing";
  empty.x_label = "t [s]";
  empty.y_label = "y [m]";
  c.blocks.push_back(empty);
  d.sections = {a, b, c};
  d.footer = "acsroute test";
  return d;
}

TEST(ReportHtml, IsWellFormedSelfContainedAndHasEverySection) {
  const std::string html = RenderHtml(SampleDocument());
  const test_util::HtmlCheck c = CheckHtml(html);
  ASSERT_EQ(c.error, "");
  for (const char* id : {"summary", "checks", "plots", "fig-torque", "fig-empty", "verdict"})
    EXPECT_TRUE(c.ids.count(id)) << id;
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_EQ(html.find("http"), std::string::npos) << "no URL, not even the SVG namespace";
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("src="), std::string::npos);
  EXPECT_NE(html.find("@media print"), std::string::npos);
  EXPECT_NE(html.find("Report &lt;test&gt; &amp; &quot;quotes&quot;"), std::string::npos);
  EXPECT_NE(html.find("<tr class=\"fail\">"), std::string::npos);
  EXPECT_NE(html.find("<p class=\"verdict ok\""), std::string::npos);
  const std::string text = test_util::VisibleTextLower(html);
  EXPECT_FALSE(HasToken(text, "nan"));
  EXPECT_FALSE(HasToken(text, "inf"));
}

TEST(ReportHtml, CheckerRejectsMalformedMarkup) {
  // The checker must be able to fail, or the test above proves nothing.
  EXPECT_NE(CheckHtml("<p><b>x</p></b>").error, "");
  EXPECT_NE(CheckHtml("<p>a & b</p>").error, "");
  EXPECT_NE(CheckHtml("<p class=x>a</p>").error, "");
  EXPECT_NE(CheckHtml("<div><p>a</p>").error, "");
  EXPECT_NE(CheckHtml("<meta charset=\"utf-8\">").error, "");
  EXPECT_NE(CheckHtml("<p id=\"a\"></p><p id=\"a\"></p>").error, "");
  EXPECT_EQ(CheckHtml("<p id=\"a\">x &amp; y<br/></p>").error, "");
}

TEST(ReportHtml, ParsesAsXmlWithLibxml2) {
  // An independent parser: libxml2's xmllint (Debian libxml2-utils) in strict XML mode. The
  // page is polyglot markup, so an XML parse error is a real defect.
  if (!test_util::HaveCommand("xmllint"))
    ACSROUTE_SKIP_OR_FAIL_WITHOUT_TOOL(
        "xmllint not installed: run scripts/install-deps.sh (libxml2-utils)");
  TempDir dir("report_xmllint");
  const fs::path file = dir.path / "report.html";
  WriteHtmlReport(SampleDocument(), file);
  const test_util::CommandResult r =
      test_util::RunCommand("xmllint --noout --nonet " + file.string());
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out, "");
}

TEST(ReportHtml, RendersInHeadlessChromiumWithoutPageErrors) {
  const std::string chromium = test_util::FindChromium();
  if (chromium.empty())
    ACSROUTE_SKIP_OR_FAIL_WITHOUT_TOOL("chromium not installed: run scripts/install-deps.sh");
  TempDir dir("report_chromium");
  const fs::path html = dir.path / "report.html", png = dir.path / "report.png";
  WriteHtmlReport(SampleDocument(), html);
  const test_util::ChromiumRender r = test_util::RenderWithChromium(chromium, html, png, dir.path);
  ASSERT_EQ(r.code, 0) << r.log;
  EXPECT_TRUE(r.errors.empty()) << r.errors.front();
  const test_util::PngInfo info = test_util::ReadPngInfo(png);
  EXPECT_TRUE(info.signature_ok);
  EXPECT_EQ(info.width, 1200u);
  EXPECT_EQ(info.height, 3000u);
  // A blank 1200 x 3000 page compresses to ~10 kB; text, tables and two plots add far more.
  EXPECT_GT(info.bytes, 30000u);
}

TEST(ReportHtml, ChromiumPageErrorFilterCatchesAScriptError) {
  // The filter must see a real page error in this Chromium's log format, or the test above
  // could pass on a broken page.
  const std::string chromium = test_util::FindChromium();
  if (chromium.empty())
    ACSROUTE_SKIP_OR_FAIL_WITHOUT_TOOL("chromium not installed: run scripts/install-deps.sh");
  TempDir dir("report_chromium_bad");
  const fs::path html = dir.path / "bad.html", png = dir.path / "bad.png";
  WriteFileAtomic(html,
                  "<!DOCTYPE html><html><body><p>x</p><script>no_such_fn();</script>"
                  "</body></html>");
  const test_util::ChromiumRender r =
      test_util::RenderWithChromium(chromium, html, png, dir.path, 400);
  ASSERT_EQ(r.code, 0) << r.log;
  ASSERT_FALSE(r.errors.empty()) << r.log;
  EXPECT_NE(r.errors.front().find("no_such_fn"), std::string::npos) << r.errors.front();
}

TEST(ReportMarkdown, LinksOnlyFilesThatExistAndEscapesTables) {
  TempDir dir("report_markdown");
  const fs::path md = dir.path / "report.md";
  const fs::path svg_dir = WriteMarkdownReport(SampleDocument(), md);
  EXPECT_EQ(svg_dir, dir.path / "report-plots");
  const std::string text = ReadText(md);
  int links = 0, anchors = 0;
  for (const std::string& target : test_util::MarkdownLinkTargets(text)) {
    if (target.rfind('#', 0) == 0) {
      // An in-page link points at an anchor the file defines.
      ++anchors;
      EXPECT_NE(text.find("<a id=\"" + target.substr(1) + "\"></a>"), std::string::npos) << target;
      continue;
    }
    ++links;
    const fs::path file = dir.path / target;
    EXPECT_TRUE(fs::exists(file)) << file;
    const std::string svg = ReadText(file);
    EXPECT_EQ(svg.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0u);
  }
  EXPECT_EQ(links, 2);
  EXPECT_EQ(anchors, 3);  // the contents line
  EXPECT_NE(text.find("| momentum\\|y | -0.3 | NO |"), std::string::npos) << text;
  EXPECT_NE(text.find("- **pipe\\|key:** v\\|w"), std::string::npos) << text;
  EXPECT_NE(text.find("<a id=\"checks\"></a>"), std::string::npos);
  EXPECT_NE(text.find("> **Verdict (OK):**"), std::string::npos);
  for (const auto& e : fs::directory_iterator(svg_dir))
    EXPECT_NE(e.path().extension(), ".partial") << e.path();
}

TEST(ReportMarkdown, DuplicatePlotIdsAreRejected) {
  ReportDocument d = SampleDocument();
  d.sections.back().blocks.push_back(TimePlot(5));  // a second "torque"
  TempDir dir("report_dup");
  EXPECT_THROW(RenderMarkdown(d, dir.path, ""), std::invalid_argument);
  EXPECT_THROW(RenderHtml(d), std::invalid_argument);
}

// The atomic writer the reports use is tested in tests/io/atomic_file_test.cpp.
TEST(ReportWrite, UnwritablePlotDirectoryNamesThePath) {
  TempDir dir("report_write");
  const fs::path f = dir.path / "out.html";
  WriteHtmlReport(SampleDocument(), f);
  EXPECT_TRUE(fs::exists(f));
  // The SVG directory cannot be created under a regular file.
  try {
    RenderMarkdown(SampleDocument(), f / "plots", "plots/");
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find((f / "plots").string()), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace acsroute
