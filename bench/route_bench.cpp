// Benchmarks of route construction and evaluation.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "acsroute/math/angles.hpp"
#include "acsroute/models/route.hpp"

namespace {

// Building the quintic spline through N waypoints (sparse LU of the 2N x 2N knot system).
void BM_SplineRouteBuild(benchmark::State& state) {
  std::vector<acsroute::LatLon> w;
  for (int i = 0; i < state.range(0); ++i) {
    const double s = i * 1e-3;
    w.push_back({(40.0 + 20.0 * std::sin(7 * s) + 0.05 * std::sin(97.0 * i)) * acsroute::kRadPerDeg,
                 (-170.0 + 300.0 * s + 0.05 * std::cos(61.0 * i)) * acsroute::kRadPerDeg});
  }
  const acsroute::Ellipsoid ell = acsroute::Ellipsoid::Wgs84();
  for (auto _ : state) {
    const acsroute::SplineRoute r(ell, w);
    benchmark::DoNotOptimize(r.p_end());
  }
}
BENCHMARK(BM_SplineRouteBuild)->Arg(10)->Arg(1000)->Unit(benchmark::kMicrosecond);

// Position and three derivatives of the paper's route (13) at one parameter.
void BM_PaperRouteEvaluate(benchmark::State& state) {
  const acsroute::PaperRoute r(acsroute::Ellipsoid::Krasovsky1940(), 0.05, 100, 1000, 0.005, 0.03);
  double p = 0.006;
  for (auto _ : state) benchmark::DoNotOptimize(r.Evaluate(p));
}
BENCHMARK(BM_PaperRouteEvaluate);

// The geodesic boundary-value problem between two points ~1500 km apart.
void BM_GeodesicRouteBuild(benchmark::State& state) {
  const acsroute::Ellipsoid ell = acsroute::Ellipsoid::Wgs84();
  for (auto _ : state) {
    const acsroute::GeodesicRoute r(ell, {50 * acsroute::kRadPerDeg, 10 * acsroute::kRadPerDeg},
                                    {40 * acsroute::kRadPerDeg, 25 * acsroute::kRadPerDeg});
    benchmark::DoNotOptimize(r.p_end());
  }
}
BENCHMARK(BM_GeodesicRouteBuild)->Unit(benchmark::kMicrosecond);

}  // namespace
