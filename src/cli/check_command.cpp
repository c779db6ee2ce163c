#include <fmt/format.h>

#include "acsroute/analysis/feasibility.hpp"
#include "acsroute/io/czml.hpp"
#include "acsroute/io/feasibility_io.hpp"
#include "acsroute/io/geojson_output.hpp"
#include "acsroute/io/scenario.hpp"
#include "acsroute/report/console_summary.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "option_checks.hpp"

namespace acsroute::cli {

void SetupCheck(CLI::App& app, CheckOptions& opt) {
  AddScenarioAndJson(app, opt.scenario, opt.json, "the result");
  app.add_option("--sample-interval", opt.sample_interval_s,
                 "seconds between evaluations along the reference (peaks are refined between)")
      ->check(NumberIn(FeasibilityOptions::kSampleIntervalRange, "s"))
      ->capture_default_str();
  app.add_option("--geojson", opt.geojson,
                 "write the route, the reference's observation point and each check's worst "
                 "point as GeoJSON (RFC 7946) to this file");
  app.add_option("--czml", opt.czml,
                 "write CZML for Cesium to this file: the satellite's position [m] and reference "
                 "body attitude (quaternion [x, y, z, w] of R_EB) in the Earth-fixed frame "
                 "(FIXED), the route, the reference observation point and each check's worst "
                 "point (docs/czml.md)");
}

int RunCheck(const CheckOptions& opt) {
  CheckOutputDirectory(opt.geojson, "--geojson");
  CheckOutputDirectory(opt.czml, "--czml");
  const Scenario sc = LoadScenario(opt.scenario);
  const ReferenceGenerator gen = sc.reference_generator();
  FeasibilityOptions fo;
  fo.sample_interval = opt.sample_interval_s;
  fo.step = std::min(fo.step, opt.sample_interval_s);
  const FeasibilityResult r = CheckFeasibility(gen, sc.reference_options(), sc.mission.spacecraft,
                                               sc.mission.disturbances, fo);
  if (!opt.geojson.empty() || !opt.czml.empty()) {
    // The screen keeps no trace; the reference at the scenario's own sampling gives it.
    const ReferenceTrajectory traj = SynthesizeReference(gen, sc.reference_options());
    if (!opt.geojson.empty()) {
      GeoJsonContent content;
      content.reference = ReferenceGroundTrace(traj);
      content.checks = &r.checks;
      WriteGeoJsonTraces(opt.geojson, sc, content);
    }
    if (!opt.czml.empty()) {
      CzmlContent content = ReferenceCzmlContent(sc, traj);
      content.checks = &r.checks;
      WriteCzml(opt.czml, sc, content);
    }
  }
  PrintJsonOrSummary(
      opt.json, [&] { return FeasibilityJson(sc, r); }, [&] { return BuildCheckSummary(sc, r); });
  return r.feasible ? kOk : kInfeasible;
}

}  // namespace acsroute::cli
