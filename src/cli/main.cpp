// acsroute command-line entry point.
#include <fmt/format.h>

#include <exception>

#include "acsroute/io/input_error.hpp"
#include "commands.hpp"

int main(int argc, char** argv) {
  using namespace acsroute::cli;
  CLI::App app{
      "acsroute: route-imaging feasibility and ACS design sizing for push-broom Earth-observation "
      "satellites (Mashtakov & Tkachev, Keldysh preprint 18, 2016)"};
  app.set_version_flag("--version", "acsroute 0.1.0");
  app.require_subcommand(1);

  ReferenceOptions ref;
  SetupReference(
      *app.add_subcommand("reference", "synthesise the reference attitude motion (paper sec. 2)"),
      ref);
  CheckOptions chk;
  SetupCheck(*app.add_subcommand("check",
                                 "feasibility screen: curvature bound, wheel torque and "
                                 "momentum, geometry, with margins"),
             chk);
  SimulateOptions sim;
  SetupSimulate(*app.add_subcommand("simulate",
                                    "closed-loop nonlinear simulation under law (7) "
                                    "with disturbances and actuator limits"),
                sim);
  TuneOptions tune;
  SetupTune(
      *app.add_subcommand("tune",
                          "choose the PD gains of law (7) from the analytic bounds (NLopt and "
                          "Ipopt) and confirm them by simulation"),
      tune);
  RunOptions run;
  SetupRun(*app.add_subcommand("run",
                               "the whole pipeline: check, tune (unless the scenario gives gains), "
                               "simulate, and an HTML/Markdown report"),
           run);
  GainsOptions gains;
  SetupGains(*app.add_subcommand("gains",
                                 "gain table over a sweep of targets, disturbances and designs "
                                 "(one tuned and confirmed design per cell)"),
             gains);
  BatchOptions batch;
  SetupBatch(*app.add_subcommand("batch", "check, tune and confirm a set of candidate routes"),
             batch);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kOk : kBadInput;
  }
  try {
    if (app.got_subcommand("reference")) return RunReference(ref);
    if (app.got_subcommand("check")) return RunCheck(chk);
    if (app.got_subcommand("simulate")) return RunSimulate(sim);
    if (app.got_subcommand("tune")) return RunTune(tune);
    if (app.got_subcommand("gains")) return RunGains(gains);
    if (app.got_subcommand("run")) return RunRun(run);
    if (app.got_subcommand("batch")) return RunBatch(batch);
  } catch (const acsroute::InputError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kBadInput;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kBadInput;
  }
  return kBadInput;
}
