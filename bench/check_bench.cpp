// Benchmark of the feasibility screen on the paper scenario (issue: acsroute check).
#include <benchmark/benchmark.h>

#include "acsroute/analysis/feasibility.hpp"
#include "acsroute/io/scenario.hpp"

namespace {

// The whole screen as `acsroute check` runs it: reference at 1 s with RK4 step 1 s, torque and
// momentum with disturbances, peak refinement, curvature, geometry.
void BM_CheckPaperRoute(benchmark::State& state) {
  const std::string file =
      state.range(0) == 1000 ? "/scenarios/paper-l1000.json" : "/scenarios/paper-l3000.json";
  const acsroute::Scenario sc = acsroute::LoadScenario(ACSROUTE_SOURCE_DIR + file);
  const acsroute::ReferenceGenerator gen = sc.reference_generator();
  const acsroute::FeasibilityOptions fo;
  for (auto _ : state) {
    const acsroute::FeasibilityResult r = acsroute::CheckFeasibility(
        gen, sc.reference_options(), sc.mission.spacecraft, sc.mission.disturbances, fo);
    benchmark::DoNotOptimize(r.feasible);
  }
  state.SetItemsProcessed(state.iterations());  // routes per second
}
BENCHMARK(BM_CheckPaperRoute)->Arg(1000)->Arg(3000)->Unit(benchmark::kMillisecond);

}  // namespace
