// Uses the installed acsroute through its public headers only: loads a scenario, synthesises the
// reference, screens its feasibility and prints the verdict. Exit 0 only if all of that worked
// (the verdict itself may be either way; a wrong number of arguments or an error is exit 1).
#include <cstdio>
#include <exception>

#include "acsroute/analysis/feasibility.hpp"
#include "acsroute/guidance/guidance.hpp"
#include "acsroute/io/scenario.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s SCENARIO.json\n", argv[0]);
    return 1;
  }
  try {
    const acsroute::Scenario sc = acsroute::LoadScenario(argv[1]);
    const acsroute::ReferenceGenerator gen = sc.reference_generator();
    const acsroute::ReferenceOptions ro = sc.reference_options();
    const acsroute::ReferenceTrajectory ref = acsroute::SynthesizeReference(gen, ro);
    if (ref.samples.empty()) {
      std::fprintf(stderr, "%s: empty reference\n", argv[1]);
      return 1;
    }
    const acsroute::FeasibilityResult r =
        acsroute::CheckFeasibility(gen, ref, ro, sc.mission.spacecraft, sc.mission.disturbances,
                                   acsroute::FeasibilityOptions{});
    if (r.checks.empty()) {
      std::fprintf(stderr, "%s: the screen ran no checks\n", argv[1]);
      return 1;
    }
    std::printf("%s: %zu reference samples, %zu checks, %s\n", sc.name.c_str(), ref.samples.size(),
                r.checks.size(), r.feasible ? "feasible" : "infeasible");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", argv[1], e.what());
    return 1;
  }
}
