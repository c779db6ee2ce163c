// Benchmark of the closed-loop simulation on the paper scenario (issue: acsroute simulate).
#include <benchmark/benchmark.h>

#include "acsroute/io/scenario.hpp"
#include "acsroute/simulation/simulation.hpp"

namespace {

// The whole 300 s paper span (l = 1000): RK4 at 0.02 s (15000 plant steps), law (7) at 10 Hz,
// gravity gradient + aerodynamics + inertia error, outputs every 0.1 s, no time series written.
void BM_SimulatePaperSpan(benchmark::State& state) {
  const acsroute::Scenario sc =
      acsroute::LoadScenario(ACSROUTE_SOURCE_DIR "/scenarios/paper-l1000.json");
  const acsroute::ReferenceGenerator gen = sc.reference_generator();
  const acsroute::ReferenceTrajectory ref =
      acsroute::SynthesizeReference(gen, sc.reference_options());
  const acsroute::SimulationModel model{gen, ref, sc.mission.spacecraft, sc.mission.disturbances};
  long steps = 0;
  for (auto _ : state) {
    const acsroute::SimulationSummary s =
        acsroute::Simulate(model, sc.mission.control, sc.simulation);
    steps = s.steps;
    benchmark::DoNotOptimize(s.max_displacement);
  }
  state.SetItemsProcessed(state.iterations() * steps);  // plant steps per second
  state.counters["steps"] = static_cast<double>(steps);
}
BENCHMARK(BM_SimulatePaperSpan)->Unit(benchmark::kMillisecond);

}  // namespace
