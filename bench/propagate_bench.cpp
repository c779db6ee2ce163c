// Benchmark of the open-loop propagation (issue 15, `acsroute propagate`): 6000 s of
// gravity-gradient motion on the paper scenario's orbit, inertia and disturbances (gravity
// gradient, aerodynamics with the exponential atmosphere, the plant's J + dJ), RK4 at the
// scenario's simulation step (0.02 s: 300 000 steps), no output rows. The reference
// point: NASA 42 at -O2 takes 0.79-0.98 s for the same 6000 s; the goal is >= 30x, <= 26 ms.
#include <benchmark/benchmark.h>

#include "acsroute/io/scenario.hpp"
#include "acsroute/simulation/propagate.hpp"

namespace {

void BM_Propagate6000s(benchmark::State& state) {
  const acsroute::Scenario sc =
      acsroute::LoadScenario(ACSROUTE_SOURCE_DIR "/scenarios/paper-l1000.json");
  const acsroute::PropagationModel model{sc.mission.earth, sc.mission.orbit, sc.mission.spacecraft,
                                         sc.mission.disturbances};
  acsroute::PropagationOptions o;
  o.frame = acsroute::AttitudeFrame::kLvlh;
  o.q_FB = Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()));  // pitch 0.1 rad
  o.duration = 6000;
  o.step = sc.simulation.step;  // 0.02 s
  o.output_interval = 6000;     // no rows in between: the start and end states only
  long steps = 0;
  for (auto _ : state) {
    const acsroute::PropagationSummary s = acsroute::Propagate(model, o);
    steps = s.steps;
    benchmark::DoNotOptimize(s.final.w_IB_B.data());
  }
  const double per_run = state.iterations() > 0 ? 1.0 : 0.0;
  state.SetItemsProcessed(state.iterations() * steps);  // RK4 steps per second
  state.counters["steps"] = static_cast<double>(steps) * per_run;
  // Per step and per simulated second, from the mean time per iteration.
  state.counters["ns_per_step"] = benchmark::Counter(
      static_cast<double>(steps) * 1e-9,
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["s_per_simulated_s"] = benchmark::Counter(
      6000.0, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Propagate6000s)->Unit(benchmark::kMillisecond);

}  // namespace
