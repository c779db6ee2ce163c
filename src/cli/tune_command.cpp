#include <fmt/format.h>

#include "acsroute/io/pipeline_io.hpp"
#include "acsroute/io/scenario.hpp"
#include "acsroute/pipeline/pipeline.hpp"
#include "acsroute/report/console_summary.hpp"
#include "commands.hpp"
#include "common.hpp"

namespace acsroute::cli {

void SetupTune(CLI::App& app, TuneOptions& opt) {
  AddScenarioAndJson(app, opt.scenario, opt.json, "the result");
  app.add_flag("--no-confirm", opt.no_confirm,
               "skip the closed-loop simulation that confirms the predicted bounds");
  app.add_option("--solver", opt.solver, "optimiser(s) to run")
      ->check(CLI::IsMember({"nlopt", "ipopt", "both"}))
      ->capture_default_str();
}

int RunTune(const TuneOptions& opt) {
  const Scenario sc = LoadScenario(opt.scenario);
  PipelineOptions po;
  po.force_tune = true;  // tune designs gains even when the scenario has some
  po.confirm = !opt.no_confirm;
  po.solver = opt.solver;
  const PipelineResult r = RunPipeline(sc, po);
  PrintJsonOrSummary(
      opt.json, [&] { return PipelineResultJson(sc, r, true); },
      [&] { return BuildPipelineSummary(sc, r, false); });
  return r.verdict == Verdict::kFeasible ? kOk : kInfeasible;
}

}  // namespace acsroute::cli
