// libFuzzer harness: the sweep loader of `acsroute gains` (batch/gain_table.hpp LoadSweep), then
// the scenarios of its first and last cells as the sweep engine builds them (the base
// merge-patched with each axis's patch, batch/sweep.hpp MergeScenarioPatch) and parses them,
// without evaluating them. The base is any file of scenarios/ ("base": "paper-l1000.json").
// Bad input must end in an InputError.
#include <fmt/format.h>

#include <cstddef>
#include <cstdint>
#include <set>
#include <vector>

#include "acsroute/batch/gain_table.hpp"
#include "acsroute/batch/sweep.hpp"
#include "acsroute/io/input_error.hpp"
#include "acsroute/io/scenario.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path file = acsroute::fuzz::WriteInput(data, size, "sweep.json");
  acsroute::Sweep sweep;
  try {
    sweep = acsroute::LoadSweep(file);
  } catch (const acsroute::InputError&) {
    return 0;
  }
  const std::size_t cells = sweep.cells();
  if (cells == 0) return 0;
  // Cell c's label on axis k, the last axis varying fastest; the patches applied in axis order
  // (gain_table.cpp's CellChoice and CellCase).
  for (std::size_t c : std::set<std::size_t>{0, cells - 1}) {
    std::vector<std::size_t> label(sweep.axes.size());
    std::size_t rest = c;
    for (std::size_t k = sweep.axes.size(); k-- > 0;) {
      label[k] = rest % sweep.axes[k].patches.size();
      rest /= sweep.axes[k].patches.size();
    }
    nlohmann::json doc = sweep.base;
    for (std::size_t k = 0; k < sweep.axes.size(); ++k)
      acsroute::MergeScenarioPatch(doc, sweep.axes[k].patches[label[k]]);
    try {
      (void)acsroute::ParseScenario(doc, fmt::format("{} cell {}", sweep.file, c), sweep.base_dir);
    } catch (const acsroute::InputError&) {
    }
  }
  return 0;
}
