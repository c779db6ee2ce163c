#include <fmt/format.h>

#include "acsroute/io/reference_io.hpp"
#include "acsroute/io/scenario.hpp"
#include "commands.hpp"

namespace acsroute::cli {

void SetupReference(CLI::App& app, ReferenceOptions& opt) {
  app.add_option("SCENARIO", opt.scenario, "scenario JSON file")->required();
  app.add_flag("--json", opt.json, "print the summary as JSON (stable keys, units in names)");
  app.add_option("--csv", opt.csv, "write the reference time series to this CSV file");
}

int RunReference(const ReferenceOptions& opt) {
  const Scenario sc = LoadScenario(opt.scenario);
  const ReferenceGenerator gen = sc.reference_generator();
  const ReferenceTrajectory traj = SynthesizeReference(gen, sc.reference_options());
  if (!opt.csv.empty()) WriteReferenceCsv(opt.csv, sc, traj);
  if (opt.json)
    fmt::print("{}\n", ReferenceSummaryJson(sc, traj).dump(2));
  else
    fmt::print("{}", ReferenceSummaryText(sc, traj));
  return traj.failure ? kInfeasible : kOk;
}

}  // namespace acsroute::cli
