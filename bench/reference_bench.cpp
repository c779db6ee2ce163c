// Benchmarks of the reference motion synthesis on the paper scenario (issue: foundation).
#include <benchmark/benchmark.h>

#include "acsroute/guidance/guidance.hpp"
#include "acsroute/io/scenario.hpp"

namespace {

const acsroute::Scenario& PaperScenario() {
  static const acsroute::Scenario sc =
      acsroute::LoadScenario(ACSROUTE_SOURCE_DIR "/scenarios/paper-l1000.json");
  return sc;
}

// One exact reference sample (attitude, rate, rate derivative, geometry, residual).
void BM_ReferenceEvaluate(benchmark::State& state) {
  const acsroute::Scenario& sc = PaperScenario();
  const acsroute::ReferenceGenerator gen = sc.reference_generator();
  double p = sc.mission.route->p_begin();
  for (auto _ : state) {
    benchmark::DoNotOptimize(gen.Evaluate(10.0, p));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ReferenceEvaluate);

// The p-equation right-hand side alone (what each RK4 stage costs).
void BM_PDot(benchmark::State& state) {
  const acsroute::Scenario& sc = PaperScenario();
  const acsroute::ReferenceGenerator gen = sc.reference_generator();
  const double p = sc.mission.route->p_begin();
  for (auto _ : state) benchmark::DoNotOptimize(gen.PDot(10.0, p));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PDot);

// The whole paper span: 300 s at 10 Hz (3001 samples, RK4 step 0.1 s), as the CLI runs it.
void BM_SynthesizePaperSpan(benchmark::State& state) {
  const acsroute::Scenario& sc = PaperScenario();
  const acsroute::ReferenceGenerator gen = sc.reference_generator();
  const acsroute::ReferenceOptions o = sc.reference_options();
  std::size_t samples = 0;
  for (auto _ : state) {
    const acsroute::ReferenceTrajectory traj = acsroute::SynthesizeReference(gen, o);
    samples = traj.samples.size();
    benchmark::DoNotOptimize(traj.samples.data());
  }
  state.SetItemsProcessed(state.iterations() * samples);
  state.counters["samples"] = static_cast<double>(samples);
}
BENCHMARK(BM_SynthesizePaperSpan)->Unit(benchmark::kMillisecond);

}  // namespace
