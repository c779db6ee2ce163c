#include <fmt/format.h>

#include "acsroute/io/aem.hpp"
#include "acsroute/io/czml.hpp"
#include "acsroute/io/geojson_output.hpp"
#include "acsroute/io/reference_io.hpp"
#include "acsroute/io/scenario.hpp"
#include "acsroute/report/console_summary.hpp"
#include "commands.hpp"
#include "common.hpp"

namespace acsroute::cli {

void SetupReference(CLI::App& app, ReferenceOptions& opt) {
  AddScenarioAndJson(app, opt.scenario, opt.json, "the summary");
  app.add_option("--csv", opt.csv, "write the reference time series to this CSV file");
  app.add_option("--aem", opt.aem,
                 "write the reference body attitude as a CCSDS AEM (ADM v2, KVN) to this file");
  app.add_option("--czml", opt.czml,
                 "write CZML for Cesium to this file: the satellite's position [m] and body "
                 "attitude (quaternion [x, y, z, w] of R_EB) in the Earth-fixed frame (FIXED), "
                 "the route and the reference observation point; times from epoch_utc, or from "
                 "the nominal 2000-01-01T12:00:00Z if undated (docs/czml.md)");
}

int RunReference(const ReferenceOptions& opt) {
  CheckOutputDirectory(opt.aem, "--aem");
  CheckOutputDirectory(opt.czml, "--czml");
  const Scenario sc = LoadScenario(opt.scenario);
  const ReferenceGenerator gen = sc.reference_generator();
  const ReferenceTrajectory traj = SynthesizeReference(gen, sc.reference_options());
  if (!opt.csv.empty()) WriteReferenceCsv(opt.csv, sc, traj);
  // A reference stopped by a geometry failure still has the samples up to the failure.
  if (!opt.aem.empty() && !traj.samples.empty())
    WriteAem(opt.aem, sc, ReferenceBodyAttitude(traj, sc.mission.spacecraft.camera),
             AemSource::kReference);
  if (!opt.czml.empty()) {
    WriteCzml(opt.czml, sc, ReferenceCzmlContent(sc, traj));
  }
  PrintJsonOrSummary(
      opt.json, [&] { return ReferenceSummaryJson(sc, traj); },
      [&] { return BuildReferenceSummary(sc, traj); });
  return traj.failure ? kInfeasible : kOk;
}

}  // namespace acsroute::cli
