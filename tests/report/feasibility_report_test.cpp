// Tests of the feasibility report assembly: outline and ids, every plot with its limits, the
// ground track, wheel torques two ways, missing-data sentences, geometry failure, infeasible
// verdicts; the rendered report parsed, rendered by headless Chromium, and as Markdown.
//
// The pipeline result is built by hand from the real pieces (reference, screen, simulation) of
// the paper scenario, with a hand-filled tuning result, so the test does not depend on the
// tuner.
#include "acsroute/report/feasibility_report.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "acsroute/analysis/bounds.hpp"
#include "acsroute/io/json_reader.hpp"
#include "acsroute/io/provenance.hpp"
#include "acsroute/math/angles.hpp"
#include "acsroute/models/earth.hpp"
#include "html_check.hpp"
#include "pipeline_fixtures.hpp"

namespace acsroute {
namespace {

namespace fs = std::filesystem;
using report_test::Build;
using report_test::Built;
constexpr double kArcsec = 180.0 * 3600.0 / kPi;

const std::string kSrc = ACSROUTE_SOURCE_DIR;

const ReportSection& Section(const ReportDocument& d, const std::string& id) {
  for (const ReportSection& s : d.sections)
    if (s.id == id) return s;
  throw std::runtime_error("no section " + id);
}

std::vector<const Plot*> Plots(const ReportDocument& d) {
  std::vector<const Plot*> out;
  for (const ReportBlock& b : Section(d, "plots").blocks)
    if (const Plot* p = std::get_if<Plot>(&b)) out.push_back(p);
  return out;
}

const Plot* FindPlot(const ReportDocument& d, const std::string& id) {
  for (const Plot* p : Plots(d))
    if (p->id == id) return p;
  return nullptr;
}

std::string AllParagraphs(const ReportSection& s) {
  std::string out;
  for (const ReportBlock& b : s.blocks)
    if (const auto* p = std::get_if<ReportParagraph>(&b)) out += p->text + "\n";
  return out;
}

// The full case is built once: the 300 s simulation costs ~0.1 s.
const Built& Full() {
  static const Built b = Build("paper-l1000.json", true, true);
  return b;
}

TEST(FeasibilityReport, SectionsFollowTheIssueOutlineWithStableIds) {
  const ReportDocument d = BuildFeasibilityReport(Full().sc, Full().r);
  ASSERT_EQ(d.sections.size(), FeasibilityReportSectionIds().size());
  for (std::size_t i = 0; i < d.sections.size(); ++i)
    EXPECT_EQ(d.sections[i].id, FeasibilityReportSectionIds()[i]);
  EXPECT_NE(d.title.find("paper-l1000"), std::string::npos);
  // Feasible, but the exceeded confirmation row makes it a warning.
  EXPECT_EQ(d.verdict_status, ReportStatus::kWarn) << d.verdict;
  EXPECT_EQ(d.verdict.rfind("Feasible", 0), 0u) << d.verdict;
}

TEST(FeasibilityReport, EveryPlotOfTheIssueIsDrawnWithUnitsAndItsLimits) {
  const Built& b = Full();
  const ReportDocument d = BuildFeasibilityReport(b.sc, b.r);
  std::vector<std::string> ids;
  for (const Plot* p : Plots(d)) {
    ids.push_back(p->id);
    EXPECT_NE(p->x_label.find('['), std::string::npos) << p->id << ": unit in the x label";
    EXPECT_NE(p->y_label.find('['), std::string::npos) << p->id << ": unit in the y label";
    EXPECT_FALSE(p->caption.empty()) << p->id;
  }
  EXPECT_EQ(ids, FeasibilityReportPlotIds());

  auto limit_values = [&](const std::string& id) {
    std::vector<double> v;
    for (const PlotLimit& l : FindPlot(d, id)->limits) v.push_back(l.value);
    return v;
  };
  EXPECT_EQ(limit_values("displacement"),
            std::vector<double>{b.sc.mission.targets.max_displacement});
  EXPECT_EQ(limit_values("image-velocity-error"),
            std::vector<double>{b.sc.mission.targets.max_image_velocity_error});
  EXPECT_EQ(limit_values("wheel-torque"),
            std::vector<double>{b.sc.mission.spacecraft.wheels.max_torque[0]});
  EXPECT_EQ(limit_values("wheel-momentum"),
            std::vector<double>{b.sc.mission.spacecraft.wheels.max_momentum[0]});
  EXPECT_EQ(limit_values("curvature"), std::vector<double>{b.r.check.curvature_bound});
  const std::vector<double> att = limit_values("attitude-error");
  ASSERT_EQ(att.size(), 3u);
  for (int i = 0; i < 3; ++i)
    EXPECT_DOUBLE_EQ(att[i], b.r.tuning->predicted.axes[i].attitude_tight * kArcsec);
  for (const PlotLimit& l : FindPlot(d, "attitude-error")->limits) EXPECT_TRUE(l.symmetric);

  // The attitude series are the rows' Euler angles in arcsec.
  const Plot* a = FindPlot(d, "attitude-error");
  ASSERT_EQ(a->series.size(), 3u);
  ASSERT_EQ(a->series[1].y.size(), b.r.rows.size());
  EXPECT_DOUBLE_EQ(a->series[1].y[100], b.r.rows[100].euler_231[1] * kArcsec);
}

TEST(FeasibilityReport, SimulatedGroundTrackStaysOnTheRouteWithinTheDisplacement) {
  const Built& b = Full();
  const ReportDocument d = BuildFeasibilityReport(b.sc, b.r);
  const Plot* map = FindPlot(d, "ground-map");
  ASSERT_NE(map, nullptr);
  EXPECT_TRUE(map->map);
  ASSERT_GE(map->series.size(), 2u);
  const PlotSeries& route = map->series[0];
  const PlotSeries& track = map->series[1];
  ASSERT_EQ(route.x.size(), b.r.reference.samples.size());
  ASSERT_EQ(track.x.size(), b.r.rows.size());
  // The route is the reference target in geodetic coordinates.
  const Geodetic g0 =
      CartesianToGeodetic(b.sc.mission.earth.ellipsoid, b.r.reference.samples[0].p_EoT_E);
  EXPECT_DOUBLE_EQ(route.y[0], g0.lat * 180 / kPi);
  EXPECT_DOUBLE_EQ(route.x[0], g0.lon * 180 / kPi);
  // Rows and reference samples share the 0.1 s grid here (output_interval = sample_interval),
  // so row k sits next to sample k: the two points are max_displacement (a few metres) apart,
  // i.e. below 1e-3 deg (111 m) in latitude, and in longitude scaled by cos(lat).
  ASSERT_EQ(b.r.rows[10].t, b.r.reference.samples[10].t);
  double worst_m = 0;
  for (std::size_t k = 0; k < track.x.size(); ++k) {
    ASSERT_TRUE(std::isfinite(track.y[k])) << "p_EoT_actual_E not filled at row " << k;
    const double dlat_m = (track.y[k] - route.y[k]) * kPi / 180 * 6.37e6;
    const double dlon_m =
        (track.x[k] - route.x[k]) * kPi / 180 * 6.37e6 * std::cos(route.y[k] * kPi / 180);
    worst_m = std::max(worst_m, std::hypot(dlat_m, dlon_m));
  }
  // Spherical metres per degree are within 0.5% of the ellipsoid's at 60 deg: 2% slack.
  EXPECT_LT(worst_m, 1.02 * b.r.simulation->max_displacement + 1e-3);
  EXPECT_GT(worst_m, 0.0) << "the track is the actual point, not a copy of the route";
}

TEST(FeasibilityReport, SimulatedWheelTorqueFollowsTheScreensRequiredTorque) {
  // Two ways to the motor torque: dh/dt of the closed-loop simulation, and the torque the
  // screen computes for the exact reference. They differ by the feedback and the unmodelled
  // torques (2% inertia error: ~2% of the inertial part), which are small against the peak.
  const Built& b = Full();
  const ReportDocument d = BuildFeasibilityReport(b.sc, b.r);
  const Plot* p = FindPlot(d, "wheel-torque");
  ASSERT_NE(p, nullptr);
  ASSERT_EQ(p->series.size(), 6u);  // 3 simulated + 3 required
  for (int j = 0; j < 3; ++j) {
    const PlotSeries& sim = p->series[j];
    const PlotSeries& req = p->series[3 + j];
    EXPECT_TRUE(req.dashed);
    double peak = 0, worst = 0;
    for (double v : req.y) peak = std::max(peak, std::abs(v));
    for (std::size_t k = 0; k < sim.x.size(); ++k) {
      // Required torque at the same time by linear interpolation on the screen's 1 s grid.
      const auto it = std::lower_bound(req.x.begin(), req.x.end(), sim.x[k]);
      if (it == req.x.begin() || it == req.x.end()) continue;
      const std::size_t i = static_cast<std::size_t>(it - req.x.begin());
      const double w = (sim.x[k] - req.x[i - 1]) / (req.x[i] - req.x[i - 1]);
      worst = std::max(worst, std::abs(sim.y[k] - (req.y[i - 1] + w * (req.y[i] - req.y[i - 1]))));
    }
    // Measured: <= 3.1% of the peak, all of it in the first ~30 s (the loop settling from the
    // aligned start), <= 2% afterwards (the 2% inertia error the controller does not know).
    // 5% of the peak covers both; a sign error gives 200%, swapped axes >= 80%.
    EXPECT_LT(worst, 0.05 * peak) << "wheel " << j + 1 << " peak " << peak;
  }
}

TEST(FeasibilityReport, ExceededConfirmationRowsAreFlagged) {
  const ReportDocument d = BuildFeasibilityReport(Full().sc, Full().r);
  const ReportSection& s = Section(d, "confirmation");
  const auto* t = std::get_if<ReportTable>(&s.blocks.at(0));
  ASSERT_NE(t, nullptr);
  ASSERT_EQ(t->rows.size(), 2u);
  EXPECT_EQ(t->row_status[0], ReportStatus::kOk);
  EXPECT_EQ(t->row_status[1], ReportStatus::kFail);
  EXPECT_EQ(t->rows[1][4], "EXCEEDED");
  EXPECT_EQ(t->rows[1][5], "torque saturation");
  EXPECT_NE(AllParagraphs(Section(d, "summary")).find("exceeds the predicted"), std::string::npos);
}

TEST(FeasibilityReport, GainsSectionShowsSolversBindingConstraintAndAgreement) {
  const ReportDocument d = BuildFeasibilityReport(Full().sc, Full().r);
  const ReportSection& s = Section(d, "gains");
  const std::string text = AllParagraphs(s);
  EXPECT_NE(text.find("Binding constraints at the optimum: displacement."), std::string::npos);
  EXPECT_NE(text.find("NLopt and Ipopt agree"), std::string::npos);
  int tables = 0;
  for (const ReportBlock& blk : s.blocks)
    if (const auto* t = std::get_if<ReportTable>(&blk)) {
      ++tables;
      if (t->caption == "Solvers") {
        ASSERT_EQ(t->rows.size(), 2u);
        EXPECT_EQ(t->rows[1][0], "ipopt");
        EXPECT_EQ(t->rows[1][2], "Optimal Solution Found");
      }
    }
  EXPECT_EQ(tables, 2);  // per-axis loop table and solvers table
}

TEST(FeasibilityReport, WithoutSimulationThePlotsSaySoInASentence) {
  const Built b = Build("paper-l1000.json", false, false);
  const ReportDocument d = BuildFeasibilityReport(b.sc, b.r);
  for (const char* missing : {"attitude-error", "displacement", "image-velocity-error"})
    EXPECT_EQ(FindPlot(d, missing), nullptr) << missing;
  // The screen's series still give the route, required torque/momentum and curvature.
  for (const char* present : {"ground-map", "wheel-torque", "wheel-momentum", "curvature"})
    EXPECT_NE(FindPlot(d, present), nullptr) << present;
  const std::string text = AllParagraphs(Section(d, "plots"));
  EXPECT_NE(text.find("no closed-loop simulation was run"), std::string::npos) << text;
  EXPECT_NE(AllParagraphs(Section(d, "confirmation")).find("No closed-loop simulation"),
            std::string::npos);
  EXPECT_NE(AllParagraphs(Section(d, "gains")).find("Gains from the scenario"), std::string::npos);
  EXPECT_EQ(d.verdict_status, ReportStatus::kOk) << d.verdict;
}

TEST(FeasibilityReport, InfeasibleScenarioFailsWithTheReasonsAndRedRows) {
  const Built b = Build("paper-l3000.json", false, false);
  ASSERT_FALSE(b.r.check.feasible);
  const ReportDocument d = BuildFeasibilityReport(b.sc, b.r);
  EXPECT_EQ(d.verdict_status, ReportStatus::kFail);
  EXPECT_EQ(d.verdict.rfind("Infeasible: ", 0), 0u) << d.verdict;
  ASSERT_FALSE(b.r.reasons.empty());
  if (b.r.reasons.size() == 1) {
    EXPECT_NE(d.verdict.find(b.r.reasons.at(0)), std::string::npos);
  } else {  // several reasons: counted in the verdict, listed (every one) in the summary
    EXPECT_NE(d.verdict.find(fmt::format("{} reasons", b.r.reasons.size())), std::string::npos)
        << d.verdict;
    const auto* list = std::get_if<ReportList>(&Section(d, "summary").blocks.at(0));
    ASSERT_NE(list, nullptr);
    EXPECT_EQ(list->items, b.r.reasons);
    EXPECT_EQ(list->status, ReportStatus::kFail);
  }
  const auto* t = std::get_if<ReportTable>(&Section(d, "checks").blocks.at(0));
  ASSERT_NE(t, nullptr);
  int failed = 0;
  for (std::size_t i = 0; i < t->rows.size(); ++i)
    if (t->rows[i][5] == "FAIL") {
      ++failed;
      EXPECT_EQ(t->row_status[i], ReportStatus::kFail);
    }
  EXPECT_GE(failed, 1);
}

TEST(FeasibilityReport, GeometryFailureGivesAReadableReportWithoutPlotsOfNothing) {
  // The paper route with a 5 deg off-nadir limit: the reference stops at the first sample
  // (the camera starts ~30 deg off nadir).
  nlohmann::json j = ReadJsonFile(kSrc + "/scenarios/paper-l1000.json");
  j["limits"]["max_off_nadir_deg"] = 5;
  Built b{ParseScenario(j, "narrow.json", kSrc + "/scenarios"), {}};
  const ReferenceGenerator gen = b.sc.reference_generator();
  b.r.reference = SynthesizeReference(gen, b.sc.reference_options());
  ASSERT_TRUE(b.r.reference.failure.has_value());
  b.r.reference_summary = Summarize(b.r.reference);
  b.r.check = CheckFeasibility(gen, b.sc.reference_options(), b.sc.mission.spacecraft,
                               b.sc.mission.disturbances, FeasibilityOptions{});
  b.r.verdict = Verdict::kGeometry;
  const ReportDocument d = BuildFeasibilityReport(b.sc, b.r);
  EXPECT_EQ(d.verdict_status, ReportStatus::kFail);
  EXPECT_EQ(d.verdict.rfind("Not imageable", 0), 0u) << d.verdict;
  EXPECT_NE(d.verdict.find("off-nadir"), std::string::npos) << d.verdict;
  for (const Plot* p : Plots(d)) {
    bool data = false;
    for (const PlotSeries& s : p->series) data = data || !s.x.empty();
    EXPECT_TRUE(data) << p->id << " drawn without data";
  }
  const test_util::HtmlCheck c = test_util::CheckHtml(RenderHtml(d));
  EXPECT_EQ(c.error, "");
  // Nothing was evaluated along a reference without samples: the wheel checks and the curvature
  // screen say so instead of failing at 0 against their limits, and no "agrees" sentence.
  ASSERT_TRUE(b.r.check.series.t.empty());
  const ReportSection& checks = Section(d, "checks");
  const ReportTable* t = nullptr;
  for (const ReportBlock& blk : checks.blocks)
    if (const auto* tt = std::get_if<ReportTable>(&blk)) t = tt;
  ASSERT_NE(t, nullptr);
  int not_evaluated = 0;
  for (std::size_t i = 0; i < t->rows.size(); ++i) {
    const std::string& name = t->rows[i][0];
    if (name == "curvature" || name.rfind("torque_", 0) == 0 || name.rfind("momentum_", 0) == 0) {
      EXPECT_EQ(t->rows[i][5], "not evaluated") << name;
      EXPECT_EQ(t->row_status[i], ReportStatus::kNone) << name;
      ++not_evaluated;
    }
  }
  EXPECT_EQ(not_evaluated, 7);  // the curvature screen and 3 + 3 wheel checks
  const std::string text = AllParagraphs(checks);
  EXPECT_EQ(text.find("agrees"), std::string::npos) << text;
  EXPECT_NE(text.find("not evaluated"), std::string::npos) << text;
}

TEST(FeasibilityReport, HtmlParsesHasEverySectionAndPlotAndNoUrlsOrNonFiniteText) {
  const ReportDocument d = BuildFeasibilityReport(Full().sc, Full().r);
  const std::string html = RenderHtml(d);
  const test_util::HtmlCheck c = test_util::CheckHtml(html);
  ASSERT_EQ(c.error, "");
  for (const std::string& id : FeasibilityReportSectionIds()) EXPECT_TRUE(c.ids.count(id)) << id;
  for (const std::string& id : FeasibilityReportPlotIds())
    EXPECT_TRUE(c.ids.count("fig-" + id)) << id;
  EXPECT_EQ(html.find("http:"), std::string::npos);
  EXPECT_EQ(html.find("https:"), std::string::npos);
  const std::string text = test_util::VisibleTextLower(html);
  EXPECT_FALSE(test_util::HasToken(text, "nan"));
  EXPECT_FALSE(test_util::HasToken(text, "inf"));
  // Numbers are for humans: no run of 9 or more digits anywhere in the visible text.
  const std::string digits = test_util::LongestDigitRun(text);
  EXPECT_LT(digits.size(), 9u) << digits;
  // Each plot of ~3000 samples per series stays below ~2000 points per series.
  EXPECT_LT(html.size(), 2'000'000u);
}

TEST(FeasibilityReport, HtmlParsesAsXmlWithLibxml2) {
  if (!test_util::HaveCommand("xmllint"))
    ACSROUTE_SKIP_OR_FAIL_WITHOUT_TOOL(
        "xmllint not installed: run scripts/install-deps.sh (libxml2-utils)");
  const fs::path dir = fs::temp_directory_path() / ("acsroute_fr_xml_" + std::to_string(getpid()));
  fs::create_directories(dir);
  WriteHtmlReport(BuildFeasibilityReport(Full().sc, Full().r), dir / "report.html");
  const test_util::CommandResult r =
      test_util::RunCommand("xmllint --noout --nonet " + (dir / "report.html").string());
  fs::remove_all(dir);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out, "");
}

TEST(FeasibilityReport, RendersInHeadlessChromiumToAPngWithoutPageErrors) {
  const std::string chromium = test_util::FindChromium();
  if (chromium.empty())
    ACSROUTE_SKIP_OR_FAIL_WITHOUT_TOOL("chromium not installed: run scripts/install-deps.sh");
  const fs::path dir = fs::temp_directory_path() / ("acsroute_fr_png_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path html = dir / "report.html", png = dir / "report.png";
  WriteHtmlReport(BuildFeasibilityReport(Full().sc, Full().r), html);
  const test_util::ChromiumRender r = test_util::RenderWithChromium(chromium, html, png, dir);
  const test_util::PngInfo info = test_util::ReadPngInfo(png);
  fs::remove_all(dir);
  ASSERT_EQ(r.code, 0) << r.log;
  EXPECT_TRUE(r.errors.empty()) << r.errors.front();
  EXPECT_TRUE(info.signature_ok);
  EXPECT_EQ(info.width, 1200u);
  EXPECT_EQ(info.height, 3000u);
  // The first 3000 px hold the summary, inputs and checks tables: text-dense, > 100 kB as PNG
  // (a blank page is ~10 kB).
  EXPECT_GT(info.bytes, 100000u);
}

TEST(FeasibilityReport, MarkdownLinksOnlyFilesThatExist) {
  const fs::path dir = fs::temp_directory_path() / ("acsroute_fr_md_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path md = dir / "paper-l1000-report.md";
  WriteMarkdownReport(BuildFeasibilityReport(Full().sc, Full().r), md);
  const std::string text = test_util::ReadText(md);
  std::size_t links = 0;
  for (const std::string& target : test_util::MarkdownLinkTargets(text)) {
    if (target.rfind('#', 0) == 0) continue;  // in-page anchors, checked below
    ++links;
    EXPECT_TRUE(fs::exists(dir / target)) << target;
  }
  EXPECT_EQ(links, FeasibilityReportPlotIds().size());
  for (const std::string& id : FeasibilityReportSectionIds())
    EXPECT_NE(text.find("<a id=\"" + id + "\"></a>"), std::string::npos) << id;
  fs::remove_all(dir);
}

TEST(FeasibilityReport, RealPipelineReportDrawsThePredictionOnEveryErrorPlot) {
  const Scenario sc = LoadScenario(kSrc + "/scenarios/paper-l1000.json");
  PipelineOptions o;
  o.keep_series = true;
  o.force_tune = true;  // design gains even though the scenario gives them: the tuned path
  const PipelineResult r = RunPipeline(sc, o);
  ASSERT_TRUE(r.tuning.has_value());
  ASSERT_TRUE(r.predicted.has_value());
  ASSERT_FALSE(r.rows.empty());
  const ReportDocument d = BuildFeasibilityReport(sc, r);
  std::vector<std::string> ids;
  for (const Plot* p : Plots(d)) ids.push_back(p->id);
  EXPECT_EQ(ids, FeasibilityReportPlotIds());
  const Plot* att = FindPlot(d, "attitude-error");
  ASSERT_EQ(att->limits.size(), 3u);
  for (int i = 0; i < 3; ++i)
    EXPECT_DOUBLE_EQ(att->limits[i].value, r.predicted->axes[i].attitude_tight * kArcsec);
  bool band = false;
  for (const PlotSeries& s : FindPlot(d, "displacement")->series)
    band = band || s.name == "predicted bound";
  EXPECT_TRUE(band);
  const auto* t = std::get_if<ReportTable>(&Section(d, "confirmation").blocks.at(0));
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->rows.size(), r.confirmation.size());
  const test_util::HtmlCheck c = test_util::CheckHtml(RenderHtml(d));
  EXPECT_EQ(c.error, "");
  EXPECT_NE(AllParagraphs(Section(d, "gains")).find("Gains designed by the tuner"),
            std::string::npos);
}

}  // namespace
}  // namespace acsroute

namespace acsroute {
namespace {

TEST(FeasibilityReport, CarriesToolVersionDateScenarioFileAndTheHashOfItsBytes) {
  const Built b = Build("paper-l1000.json", false, false);
  const ReportDocument d = BuildFeasibilityReport(b.sc, b.r);
  const std::string bytes = ReadTextFile(report_test::kSourceDir + "/scenarios/paper-l1000.json");
  EXPECT_EQ(b.sc.source_sha256, Sha256Hex(bytes));
  EXPECT_EQ(d.provenance.rfind(std::string("Made by acsroute ") + ToolVersion() + " on ", 0), 0u)
      << d.provenance;
  EXPECT_NE(d.provenance.find("scenario " + b.sc.source + " (sha256 " + Sha256Hex(bytes) + ")"),
            std::string::npos)
      << d.provenance;
  // Shown in both renderings, not in the terminal text (whose outputs stay comparable).
  EXPECT_NE(RenderHtml(d).find("<p class=\"provenance\">Made by acsroute"), std::string::npos);
  EXPECT_EQ(RenderText(d).find("Made by acsroute"), std::string::npos);
}

}  // namespace
}  // namespace acsroute
