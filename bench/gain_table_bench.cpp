// A 100-cell gain table with confirmation (issue "gains": target under 10 s on 2 cores): pointing
// x blur x safety factor x control rate over the paper scenario = 5 x 5 x 2 x 2 cells.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "acsroute/batch/gain_table.hpp"

namespace {

void BM_GainTable100(benchmark::State& state) {
  const nlohmann::json sweep = {{"base", ACSROUTE_SOURCE_DIR "/scenarios/paper-l1000.json"},
                                {"confirm", true},
                                {"axes",
                                 {{"max_displacement_m", {5, 10, 15, 20, 30}},
                                  {"max_image_velocity_error_m_s", {1e-5, 3e-5, 1e-4, 3e-4, 1e-3}},
                                  {"safety_factor", {1, 2}},
                                  {"control_rate_Hz", {10, 20}}}}};
  const std::filesystem::path p =
      std::filesystem::temp_directory_path() / "acsroute_bench_sweep.json";
  std::ofstream(p) << sweep.dump();
  const acsroute::Sweep sw = acsroute::LoadSweep(p);
  for (auto _ : state)
    benchmark::DoNotOptimize(
        acsroute::RunGainTable(sw, static_cast<int>(state.range(0)), {}, state.range(1) != 0));
  state.counters["cells"] = static_cast<double>(sw.cells());
  std::filesystem::remove(p);
}
// Arguments: workers, and whether they are processes (1) or threads (0).
BENCHMARK(BM_GainTable100)
    ->Args({1, 0})
    ->Args({2, 0})
    ->Args({2, 1})
    ->ArgNames({"workers", "processes"})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace
