#include <fmt/format.h>

#include <filesystem>

#include "acsroute/io/atomic_file.hpp"
#include "acsroute/io/input_error.hpp"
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
  app.add_option("--write-gains", opt.write_gains,
                 "write the scenario with the designed gains (control.k_a_Nm, "
                 "control.k_omega_Nms) to this JSON file, for simulate and run");
}

int RunTune(const TuneOptions& opt) {
  // The output's directory is checked before the (longer) design, so a typo costs nothing.
  const std::filesystem::path out = opt.write_gains;
  if (!out.empty() && !out.parent_path().empty() &&
      !std::filesystem::is_directory(out.parent_path()))
    throw InputError::Detail(opt.write_gains, "--write-gains", "the directory does not exist");
  // The document is read once: --write-gains writes the very document that was tuned.
  const std::filesystem::path scenario_dir = std::filesystem::path(opt.scenario).parent_path();
  const nlohmann::json doc = ReadJsonFile(opt.scenario);
  const Scenario sc = ParseScenario(doc, opt.scenario, scenario_dir);
  PipelineOptions po;
  po.force_tune = true;  // tune designs gains even when the scenario has some
  po.confirm = !opt.no_confirm;
  po.solver = opt.solver;
  const PipelineResult r = RunPipeline(sc, po);
  PrintJsonOrSummary(
      opt.json, [&] { return PipelineResultJson(sc, r, true); },
      [&] { return BuildPipelineSummary(sc, r, false); });
  if (!out.empty()) {
    // Only gains that meet the targets (and, unless --no-confirm, were confirmed) are worth
    // handing on; otherwise nothing is written, so that a stale file from an earlier run is not
    // mistaken for this one's design.
    if (r.verdict != Verdict::kFeasible || !r.tuning || !r.tuning->feasible) {
      fmt::print(stderr, "error: {}: not written: no gains meet the targets ({})\n",
                 opt.write_gains, r.tuning ? r.tuning->verdict : VerdictName(r.verdict));
      return kInfeasible;
    }
    WriteFileAtomic(out, ScenarioWithGains(doc, r.tuning->k_a, r.tuning->k_omega, scenario_dir,
                                           out.parent_path())
                                 .dump(2) +
                             "\n");
    if (!opt.json) fmt::print(stderr, "wrote {}\n", opt.write_gains);
  }
  return r.verdict == Verdict::kFeasible ? kOk : kInfeasible;
}

}  // namespace acsroute::cli
