// `acsroute propagate SCENARIO [--duration S] [--json] [--csv FILE]`: open-loop propagation
// (docs/propagation.md). The scenario needs no route and no gains.
#include <cmath>
#include <optional>

#include "acsroute/io/propagation_io.hpp"
#include "acsroute/io/scenario.hpp"
#include "acsroute/report/propagation_summary.hpp"
#include "acsroute/simulation/propagate.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "option_checks.hpp"

namespace acsroute::cli {

void SetupPropagate(CLI::App& app, PropagateOptions& opt) {
  AddScenarioAndJson(app, opt.scenario, opt.json, "the summary");
  app.add_option("--duration", opt.duration_s,
                 "span in seconds, replacing propagation.duration_s (default: one orbit)")
      ->check(NumberIn(acsroute::PropagationOptions::kDurationRange, "s"));
  app.add_option("--csv", opt.csv, "stream the time series to this CSV file");
}

int RunPropagate(const PropagateOptions& opt) {
  Scenario sc = LoadScenario(opt.scenario, ScenarioUse::kPropagation);
  if (!std::isnan(opt.duration_s)) sc.propagation.duration = opt.duration_s;
  const PropagationModel model{sc.mission.earth, sc.mission.orbit, sc.mission.spacecraft,
                               sc.mission.disturbances};
  std::optional<PropagationCsvWriter> csv;
  if (!opt.csv.empty()) csv.emplace(opt.csv);
  const PropagationSummary s = Propagate(model, sc.propagation, [&](const PropagationRow& r) {
    if (csv) csv->Write(r);
  });
  if (csv) csv->Finish();
  PrintJsonOrSummary(
      opt.json, [&] { return PropagationSummaryJson(sc, sc.propagation, s); },
      [&] { return BuildPropagationSummary(sc, sc.propagation, s); });
  return kOk;
}

}  // namespace acsroute::cli
