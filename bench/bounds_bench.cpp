// Cost of the one-axis bounds: the optimiser of the gains calls ComputeAxisBounds thousands of
// times, so it must stay well under 10 us.
#include <benchmark/benchmark.h>

#include "acsroute/analysis/bounds.hpp"

namespace {

// Cycles through the three regimes (zeta = 0.3, 1, 2.5 with w_n = 1 rad/s) so that branch
// prediction does not favour one.
void BM_ComputeAxisBounds(benchmark::State& state) {
  const double kw[3] = {1.2, 4.0, 10.0};  // J = 2 kg m^2, k_a = 1 N m: zeta = k_w / 4
  int i = 0;
  for (auto _ : state) {
    acsroute::AxisBounds b = acsroute::ComputeAxisBounds(2.0, 1.0, kw[i], 1e-3);
    benchmark::DoNotOptimize(b);
    i = (i + 1) % 3;
  }
}
BENCHMARK(BM_ComputeAxisBounds);

// The quadrature used by tests and reports (zeta = 0.3, rate output), for comparison.
void BM_BoundsL1Numerical(benchmark::State& state) {
  for (auto _ : state)
    benchmark::DoNotOptimize(
        acsroute::ImpulseResponseL1Numerical(2.0, 1.0, 1.2, acsroute::BoundOutput::kRate));
}
BENCHMARK(BM_BoundsL1Numerical);

}  // namespace
