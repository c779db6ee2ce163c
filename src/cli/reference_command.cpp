#include <fmt/format.h>

#include "acsroute/io/reference_io.hpp"
#include "acsroute/io/scenario.hpp"
#include "acsroute/report/console_summary.hpp"
#include "commands.hpp"
#include "common.hpp"

namespace acsroute::cli {

void SetupReference(CLI::App& app, ReferenceOptions& opt) {
  AddScenarioAndJson(app, opt.scenario, opt.json, "the summary");
  app.add_option("--csv", opt.csv, "write the reference time series to this CSV file");
}

int RunReference(const ReferenceOptions& opt) {
  const Scenario sc = LoadScenario(opt.scenario);
  const ReferenceGenerator gen = sc.reference_generator();
  const ReferenceTrajectory traj = SynthesizeReference(gen, sc.reference_options());
  if (!opt.csv.empty()) WriteReferenceCsv(opt.csv, sc, traj);
  PrintJsonOrSummary(
      opt.json, [&] { return ReferenceSummaryJson(sc, traj); },
      [&] { return BuildReferenceSummary(sc, traj); });
  return traj.failure ? kInfeasible : kOk;
}

}  // namespace acsroute::cli
