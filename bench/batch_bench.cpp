// Benchmark of batch throughput (issue: acsroute batch): scenarios/batch-example.jsonl over
// scenarios/paper-l1000.json, every candidate through the full pipeline (screen, gain design with
// NLopt and Ipopt, closed-loop confirmation), results.jsonl and summary.csv written. Argument:
// the worker count and whether the workers are processes. items_per_second = candidates per
// second.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "acsroute/batch/batch.hpp"

namespace {

void BM_BatchExample(benchmark::State& state) {
  const acsroute::RouteSet set = acsroute::ReadRouteSet(
      ACSROUTE_SOURCE_DIR "/scenarios/batch-example.jsonl",
      std::filesystem::path(ACSROUTE_SOURCE_DIR "/scenarios/paper-l1000.json"));
  acsroute::PipelineOptions po;
  po.force_tune = true;
  const acsroute::CandidateEvaluator evaluate = acsroute::PipelineEvaluator(po);
  acsroute::BatchOptions bo;
  bo.threads = static_cast<int>(state.range(0));
  bo.processes = state.range(1) != 0;
  bo.out_dir = std::filesystem::temp_directory_path() /
               ("acsroute_batch_bench_" + std::to_string(::getpid()));
  for (auto _ : state) {
    std::filesystem::remove_all(bo.out_dir);
    const acsroute::BatchOutcome r =
        acsroute::RunBatch(set, ACSROUTE_SOURCE_DIR "/scenarios", evaluate, bo);
    benchmark::DoNotOptimize(r.rows.size());
  }
  std::filesystem::remove_all(bo.out_dir);
  state.SetItemsProcessed(state.iterations() * static_cast<long>(set.candidates.size()));
  state.counters["candidates"] = static_cast<double>(set.candidates.size());
}
// Arguments: workers, and whether they are processes (1) or threads (0).
BENCHMARK(BM_BatchExample)
    ->Args({1, 0})
    ->Args({2, 0})
    ->Args({2, 1})
    ->ArgNames({"workers", "processes"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
