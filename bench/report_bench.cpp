// Benchmarks of the report renderers (issue 6): one plot, and a whole HTML report of the size
// the feasibility report has (eight plots of 3000-sample series, tables, key-value lists).
#include <benchmark/benchmark.h>

#include <cmath>

#include "acsroute/report/feasibility_report.hpp"
#include "acsroute/report/report.hpp"

namespace {

using acsroute::Plot;
using acsroute::PlotSeries;

// A time plot of `series` series of n samples each over 300 s, with a ± limit.
Plot TimePlot(const std::string& id, int series, int n) {
  Plot p;
  p.id = id;
  p.title = "Wheel torque against the limit";
  p.x_label = "time t [s]";
  p.y_label = "torque [N m]";
  for (int k = 0; k < series; ++k) {
    PlotSeries s{"wheel " + std::to_string(k + 1), {}, {}, k % 2 == 1, ""};
    for (int i = 0; i < n; ++i) {
      s.x.push_back(0.1 * i);
      s.y.push_back(4e-4 * std::sin(0.01 * i + k) + 1e-5 * std::sin(3.1 * i));
    }
    p.series.push_back(std::move(s));
  }
  p.limits.push_back({1e-3, "±1e-3 N m limit", false, true});
  return p;
}

void BM_RenderSvgPlot(benchmark::State& state) {
  const Plot p = TimePlot("torque", 3, static_cast<int>(state.range(0)));
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string svg = acsroute::RenderSvg(p);
    bytes = svg.size();
    benchmark::DoNotOptimize(svg.data());
  }
  state.SetItemsProcessed(state.iterations() * 3 * state.range(0));  // samples per second
  state.counters["svg_bytes"] = static_cast<double>(bytes);
}
// 3000: the paper span at 10 Hz; 300000: decimation to 2000 points per series.
BENCHMARK(BM_RenderSvgPlot)->Arg(3000)->Arg(300000)->Unit(benchmark::kMicrosecond);

void BM_RenderHtmlReport(benchmark::State& state) {
  acsroute::ReportDocument d;
  d.title = "Feasibility report";
  d.verdict = "feasible";
  d.verdict_status = acsroute::ReportStatus::kOk;
  acsroute::ReportSection checks{"checks", "Checks", {}};
  acsroute::ReportTable t{
      "checks", {"check", "value", "limit", "unit", "margin", "passed"}, {}, {}, {}};
  for (int i = 0; i < 12; ++i) {
    t.rows.push_back({"torque_x", "1.234e-4", "0.001", "N m", "+710%", "yes"});
    t.row_status.push_back(acsroute::ReportStatus::kOk);
  }
  checks.blocks.push_back(t);
  acsroute::ReportSection plots{"plots", "Plots", {}};
  for (int k = 0; k < 8; ++k)
    plots.blocks.emplace_back(std::in_place_type<Plot>, TimePlot("p" + std::to_string(k), 3, 3000));
  d.sections = {checks, plots};
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string html = acsroute::RenderHtml(d);
    bytes = html.size();
    benchmark::DoNotOptimize(html.data());
  }
  state.counters["html_bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_RenderHtmlReport)->Unit(benchmark::kMillisecond);

// The real thing: the paper scenario's report (3001 reference samples, 3001 simulation rows,
// 301 screen samples) assembled and rendered; the pipeline result is built once outside the loop.
void BM_FeasibilityReportHtml(benchmark::State& state) {
  const acsroute::Scenario sc =
      acsroute::LoadScenario(ACSROUTE_SOURCE_DIR "/scenarios/paper-l1000.json");
  const acsroute::ReferenceGenerator gen = sc.reference_generator();
  acsroute::PipelineResult r;
  r.reference = acsroute::SynthesizeReference(gen, sc.reference_options());
  r.reference_summary = acsroute::Summarize(r.reference);
  r.check = acsroute::CheckFeasibility(gen, sc.reference_options(), sc.mission.spacecraft,
                                       sc.mission.disturbances, acsroute::FeasibilityOptions{});
  r.control = sc.mission.control;
  r.gains_source = acsroute::GainsSource::kScenario;
  const acsroute::SimulationModel m{gen, r.reference, sc.mission.spacecraft,
                                    sc.mission.disturbances};
  r.simulation =
      acsroute::Simulate(m, sc.mission.control, sc.simulation,
                         [&](const acsroute::SimulationRow& row) { r.rows.push_back(row); });
  r.verdict = r.check.feasible ? acsroute::Verdict::kFeasible : acsroute::Verdict::kInfeasible;
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string html = acsroute::RenderHtml(acsroute::BuildFeasibilityReport(sc, r));
    bytes = html.size();
    benchmark::DoNotOptimize(html.data());
  }
  state.counters["html_bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_FeasibilityReportHtml)->Unit(benchmark::kMillisecond);

}  // namespace
