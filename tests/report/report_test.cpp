// Tests of the generic report renderers: number and tick formatting, decimation, SVG robustness,
// HTML well-formedness (own strict checker, xmllint, headless Chromium), Markdown links,
// unwritable plot directories.
#include "acsroute/report/report.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "acsroute/io/atomic_file.hpp"
#include "acsroute/math/angles.hpp"
#include "html_check.hpp"

namespace acsroute {
namespace {

namespace fs = std::filesystem;
using test_util::CheckHtml;
using test_util::HasToken;
using test_util::ReadText;
using test_util::TempDir;

// All "points" attributes of the polylines, parsed.
std::vector<std::vector<std::pair<double, double>>> Polylines(const std::string& svg) {
  std::vector<std::vector<std::pair<double, double>>> out;
  for (const std::string& tag : test_util::Tags(svg, "polyline")) {
    std::vector<std::pair<double, double>> pts;
    std::istringstream in(test_util::Attr(tag, "points"));
    std::string pair;
    while (in >> pair) {
      const std::size_t c = pair.find(',');
      pts.emplace_back(std::stod(pair.substr(0, c)), std::stod(pair.substr(c + 1)));
    }
    out.push_back(pts);
  }
  return out;
}

// The plot frame: the one unfilled rectangle of the SVG.
struct Frame {
  double top = NAN, height = NAN;
};
Frame FrameOf(const std::string& svg) {
  const std::vector<std::string> r = test_util::Tags(svg, "rect", "fill=\"none\"");
  if (r.size() != 1) return {};
  return {test_util::AttrNumber(r[0], "y"), test_util::AttrNumber(r[0], "height")};
}

std::size_t Count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

Plot TimePlot(std::size_t n) {
  Plot p;
  p.id = "torque";
  p.title = "Wheel torque";
  p.x_label = "time t [s]";
  p.y_label = "torque [N m]";
  PlotSeries s{"wheel 1", {}, {}, false, ""};
  for (std::size_t i = 0; i < n; ++i) {
    s.x.push_back(0.1 * i);
    s.y.push_back(5e-4 * std::sin(0.01 * i));
  }
  p.series.push_back(s);
  p.limits.push_back({1e-3, "±limit 1e-3 N m", false, true});
  return p;
}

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
                                 {ReportStatus::kOk, ReportStatus::kFail}});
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

TEST(ReportFormat, NumbersHaveFourSignificantDigitsAndNoPaddedExponents) {
  EXPECT_EQ(FormatNumber(0.0), "0");
  EXPECT_EQ(FormatNumber(1234.5678), "1235");
  EXPECT_EQ(FormatNumber(0.012345678), "0.01235");
  EXPECT_EQ(FormatNumber(1.5), "1.5");
  EXPECT_EQ(FormatNumber(-2.0), "-2");
  EXPECT_EQ(FormatNumber(1.23456e-5), "1.235e-5");
  EXPECT_EQ(FormatNumber(6378137.0), "6.378e6");
  EXPECT_EQ(FormatNumber(1e-3), "0.001");
  EXPECT_EQ(FormatNumber(3.14159, 3), "3.14");
  EXPECT_EQ(FormatNumber(NAN), "n/a");
  EXPECT_EQ(FormatNumber(INFINITY), "∞");
  EXPECT_EQ(FormatNumber(-INFINITY), "-∞");
  EXPECT_EQ(FormatQuantity(1e-3, "N m"), "0.001 N m");
  EXPECT_EQ(FormatQuantity(2.0, ""), "2");
}

TEST(ReportFormat, TicksAreOneTwoFiveMultiplesInsideTheRange) {
  const std::vector<double> t = NiceTicks(-0.37, 1.12, 6);
  ASSERT_GE(t.size(), 4u);
  const double step = t[1] - t[0];
  // The step is 1, 2 or 5 times a power of ten (to rounding of the multiplication, 1e-12).
  const double mant = step / std::pow(10.0, std::floor(std::log10(step) + 1e-12));
  EXPECT_TRUE(std::abs(mant - 1) < 1e-9 || std::abs(mant - 2) < 1e-9 || std::abs(mant - 5) < 1e-9)
      << mant;
  for (double v : t) {
    EXPECT_GE(v, -0.37);
    EXPECT_LE(v, 1.12);
  }
  EXPECT_NE(std::find(t.begin(), t.end(), 0.0), t.end()) << "0 must be an exact tick";
  EXPECT_EQ(NiceTicks(2.0, 2.0).size(), 1u);
  EXPECT_EQ(FormatTicks({0.0, 0.2, 0.4}, 0.2), (std::vector<std::string>{"0", "0.2", "0.4"}));
  EXPECT_EQ(FormatTicks({-0.001, 0.0, 0.001}, 0.001),
            (std::vector<std::string>{"-0.001", "0", "0.001"}));
  EXPECT_EQ(FormatTicks({2e-5, 4e-5}, 2e-5), (std::vector<std::string>{"2e-5", "4e-5"}));
  EXPECT_EQ(FormatTicks({1.5e-4, 2e-4}, 5e-5), (std::vector<std::string>{"1.5e-4", "2e-4"}));
  EXPECT_EQ(FormatTicks({0, 1000, 2000}, 1000), (std::vector<std::string>{"0", "1000", "2000"}));
}

TEST(ReportDecimate, KeepsSpikesEndsAndTheBudget) {
  const std::size_t n = 1000000;
  std::vector<double> x(n), y(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) x[i] = static_cast<double>(i);
  y[123457] = 7.0;   // a one-sample spike
  y[654321] = -3.0;  // and a negative one
  y[500000] = NAN;   // a gap splits the series into two runs
  const std::vector<std::size_t> keep = DecimateMinMax(x, y, 2000);
  // Two runs, each first/last plus two per bucket: at most the budget plus 2 per run.
  EXPECT_LE(keep.size(), 2000u + 4u);
  EXPECT_NE(std::find(keep.begin(), keep.end(), 123457u), keep.end());
  EXPECT_NE(std::find(keep.begin(), keep.end(), 654321u), keep.end());
  EXPECT_EQ(keep.front(), 0u);
  EXPECT_EQ(keep.back(), n - 1);
  EXPECT_EQ(std::find(keep.begin(), keep.end(), 500000u), keep.end());
  EXPECT_TRUE(std::is_sorted(keep.begin(), keep.end()));
  // Short series are kept whole, minus non-finite points.
  EXPECT_EQ(DecimateMinMax({0, 1, 2, 3}, {1, NAN, INFINITY, 4}).size(), 2u);
}

TEST(ReportSvg, LimitsAreRedDashedAndInsideTheFrameEvenBeyondTheData) {
  Plot p = TimePlot(100);  // data within ±5e-4, limit at ±1e-3
  const std::string svg = RenderSvg(p);
  EXPECT_EQ(svg.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0u);
  EXPECT_EQ(Count(svg, "stroke=\"#d62728\""), 2u) << "two lines for a symmetric limit";
  EXPECT_EQ(Count(svg, "stroke-dasharray=\"6 4\""), 2u);
  EXPECT_NE(svg.find("±limit 1e-3 N m"), std::string::npos);
  EXPECT_NE(svg.find("time t [s]"), std::string::npos);
  EXPECT_NE(svg.find("torque [N m]"), std::string::npos);
  EXPECT_NE(svg.find(">wheel 1<"), std::string::npos) << "legend entry";
  // Both limit lines lie within the frame rectangle's vertical extent.
  const Frame f = FrameOf(svg);
  const std::vector<std::string> lines = test_util::Tags(svg, "line", "stroke=\"#d62728\"");
  for (const std::string& l : lines) {
    const double y = test_util::AttrNumber(l, "y1");
    EXPECT_GE(y, f.top) << l;
    EXPECT_LE(y, f.top + f.height) << l;
  }
  EXPECT_EQ(lines.size(), 2u);
}

TEST(ReportSvg, LimitZoomNotesFarLimitsInsteadOfFlatteningTheData) {
  Plot p = TimePlot(100);  // 5e-4 sin(0.01 i), i < 100: peak 5e-4 sin(0.99) = 4.18e-4
  p.limits = {{1e-2, "±limit 0.01 N m", false, true}, {8e-4, "near", false, false}};
  p.limit_zoom = 10;  // 0.01 is 24x the peak: off scale; 8e-4 is 1.9x: drawn
  const std::string svg = RenderSvg(p);
  EXPECT_NE(svg.find("▲ ±limit 0.01 N m - off scale, 24x the largest value"), std::string::npos)
      << svg;
  EXPECT_EQ(Count(svg, "stroke=\"#d62728\""), 1u) << "only the near limit is a line";
  // The data fills the frame: the y ticks stop at the nice number above the near limit.
  EXPECT_EQ(svg.find(">0.01<"), std::string::npos);
  EXPECT_NE(svg.find(">8e-4<"), std::string::npos);
}

TEST(ReportSvg, SurvivesEmptySinglePointConstantAndNonFiniteData) {
  Plot p;
  p.title = "edge cases";
  p.x_label = "x [1]";
  p.y_label = "y [1]";
  const std::string empty = RenderSvg(p);
  EXPECT_NE(empty.find("no data"), std::string::npos);

  p.series = {{"single", {1.0}, {2.0}, false, ""}};
  const std::string single = RenderSvg(p);
  EXPECT_EQ(Count(single, "<circle"), 1u);
  EXPECT_EQ(single.find("no data"), std::string::npos);

  p.series = {{"constant", {0, 1, 2, 3}, {5e-7, 5e-7, 5e-7, 5e-7}, false, ""}};
  const std::string constant = RenderSvg(p);
  const auto constant_lines = Polylines(constant);
  ASSERT_EQ(constant_lines.size(), 1u);
  // The constant line is drawn in the middle of a widened range, not on a zero-height axis.
  const Frame f = FrameOf(constant);
  for (const auto& [x, y] : constant_lines[0]) {
    EXPECT_GT(y, f.top + 0.1 * f.height);
    EXPECT_LT(y, f.top + 0.9 * f.height);
  }

  p.series = {{"holes", {0, 1, 2, 3, 4, 5}, {1, NAN, 2, INFINITY, 3, 4}, false, ""},
              {"all bad", {NAN, 1}, {1, -INFINITY}, true, ""}};
  p.limits = {{NAN, "bad limit", false, false}};
  const std::string holes = RenderSvg(p);
  for (const std::string& s : {empty, single, constant, holes}) {
    EXPECT_FALSE(HasToken(s, "nan")) << s;
    EXPECT_FALSE(HasToken(s, "inf")) << s;
  }
  // 1, gap, 2, gap, {3, 4}: two dots and one two-point polyline.
  EXPECT_EQ(Count(holes, "<circle"), 2u);
  ASSERT_EQ(Polylines(holes).size(), 1u);
  EXPECT_EQ(Polylines(holes)[0].size(), 2u);
}

TEST(ReportSvg, HugeSeriesAreDecimatedAndTheSpikeStillReachesTheTop) {
  Plot p = TimePlot(200000);
  p.limits.clear();
  p.series[0].y[77777] = 1.0;  // a spike 2000 times the signal
  const std::string svg = RenderSvg(p);
  const auto lines = Polylines(svg);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_LE(lines[0].size(), 2002u);
  double min_y = 1e9;
  for (const auto& [x, y] : lines[0]) min_y = std::min(min_y, y);
  const Frame f = FrameOf(svg);
  // SVG y grows downwards: the spike is the topmost point, below the frame's top by the 3%
  // headroom and the rounding up to the next tick (range [-0.2, 1.2] with 0.2 steps: 14%); a
  // decimation that dropped the spike would put the top point near the middle (the signal).
  EXPECT_LT(min_y, f.top + 0.25 * f.height);
  EXPECT_LT(svg.size(), 200000u) << "2000 points of ~12 bytes plus the frame";
}

TEST(ReportSvg, MapModeScalesLongitudeByCosLatitude) {
  Plot p;
  p.map = true;
  p.title = "ground track";
  p.x_label = "longitude [deg]";
  p.y_label = "latitude [deg]";
  // An L: 4 deg east then 2 deg north at 60 deg latitude.
  p.series = {{"route", {10, 14, 14}, {60, 60, 62}, false, ""}};
  const auto lines = Polylines(RenderSvg(p));
  ASSERT_EQ(lines.size(), 1u);
  const double dx = lines[0][1].first - lines[0][0].first;
  const double dy = lines[0][1].second - lines[0][2].second;
  // Screen ratio of 4 deg of longitude to 2 deg of latitude = 2 cos(61 deg) (mean latitude of
  // the padded range); coordinates are written to 0.1 px over ~100-600 px, so 1% covers it.
  EXPECT_NEAR(dx / dy, 2 * std::cos(61.0 * kPi / 180), 0.01 * 2 * std::cos(61.0 * kPi / 180));
}

TEST(ReportSvg, LogAxisSkipsNonPositiveValuesAndTicksDecades) {
  Plot p;
  p.log_y = true;
  p.title = "log";
  p.x_label = "t [s]";
  p.y_label = "curvature [1/m]";
  p.series = {{"k", {0, 1, 2, 3}, {1e-7, 0.0, -1.0, 1e-4}, false, ""}};
  p.limits = {{1e-5, "bound", false, false}};
  const std::string svg = RenderSvg(p);
  for (const char* tick : {">1e-7<", ">1e-6<", ">1e-5<", ">1e-4<"})
    EXPECT_NE(svg.find(tick), std::string::npos) << tick;
  EXPECT_EQ(Count(svg, "<circle"), 2u) << "0 and -1 are gaps on a log axis";
}

TEST(ReportSvg, EscapesTextEverywhere) {
  Plot p = TimePlot(10);
  p.title = "<script>alert(1)</script>";
  p.series[0].name = "a&b";
  p.x_label = "\"x\"";
  const std::string svg = RenderSvg(p);
  EXPECT_EQ(svg.find("<script>"), std::string::npos);
  EXPECT_NE(svg.find("&lt;script&gt;"), std::string::npos);
  EXPECT_NE(svg.find("a&amp;b"), std::string::npos);
  EXPECT_NE(svg.find("&quot;x&quot;"), std::string::npos);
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
