#include "app.hpp"

namespace acsroute::cli {

void BuildApp(CLI::App& app, CliState& state) {
  app.description(
      "acsroute: route-imaging feasibility and ACS design sizing for push-broom Earth-observation "
      "satellites (Mashtakov & Tkachev, Keldysh preprint 18, 2016)");
  app.set_version_flag("--version", "acsroute 0.1.0");
  app.require_subcommand(1);

  SetupReference(
      *app.add_subcommand("reference", "synthesise the reference attitude motion (paper sec. 2)"),
      state.reference);
  SetupCheck(*app.add_subcommand("check",
                                 "feasibility screen: curvature bound, wheel torque and "
                                 "momentum, geometry, with margins"),
             state.check);
  SetupSimulate(*app.add_subcommand("simulate",
                                    "closed-loop nonlinear simulation under law (7) "
                                    "with disturbances and actuator limits"),
                state.simulate);
  SetupTune(
      *app.add_subcommand("tune",
                          "choose the PD gains of law (7) from the analytic bounds (NLopt and "
                          "Ipopt) and confirm them by simulation"),
      state.tune);
  SetupRun(*app.add_subcommand("run",
                               "the whole pipeline: check, tune (unless the scenario gives gains), "
                               "simulate, and an HTML/Markdown report"),
           state.run);
  SetupGains(*app.add_subcommand("gains",
                                 "gain table over a sweep of targets, disturbances and designs "
                                 "(one tuned and confirmed design per cell)"),
             state.gains);
  SetupBatch(*app.add_subcommand("batch", "check, tune and confirm a set of candidate routes"),
             state.batch);
}

int Dispatch(const CLI::App& app, const CliState& state) {
  if (app.got_subcommand("reference")) return RunReference(state.reference);
  if (app.got_subcommand("check")) return RunCheck(state.check);
  if (app.got_subcommand("simulate")) return RunSimulate(state.simulate);
  if (app.got_subcommand("tune")) return RunTune(state.tune);
  if (app.got_subcommand("gains")) return RunGains(state.gains);
  if (app.got_subcommand("run")) return RunRun(state.run);
  if (app.got_subcommand("batch")) return RunBatch(state.batch);
  return kBadInput;
}

}  // namespace acsroute::cli
