// libFuzzer harness: the route-set reader of `acsroute batch` (batch/batch.hpp ParseRouteSet, as
// ReadRouteSet runs it on the file's text: JSON Lines, a JSON array or a GeoJSON
// FeatureCollection) over the paper scenario as the base,
// then each candidate's scenario as the batch parses it (ParseScenario of the merge-patched
// document), without evaluating it. Bad input must end in an InputError, for the whole set or
// as a candidate's error.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>

#include "acsroute/batch/batch.hpp"
#include "acsroute/io/input_error.hpp"
#include "acsroute/io/json_reader.hpp"
#include "acsroute/io/scenario.hpp"
#include "fuzz_support.hpp"

namespace {
// A batch parses every candidate; a few are enough to reach every code path of the parse, and
// keep one input's cost bounded by its size.
constexpr std::size_t kMaxCandidatesParsed = 16;
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path& dir = acsroute::fuzz::WorkDir();
  static const nlohmann::json base = acsroute::ReadJsonFile(dir / "paper-l1000.json");
  const std::string text(reinterpret_cast<const char*>(data), size);
  acsroute::RouteSet set;
  try {
    set = acsroute::ParseRouteSet(text, "routes.jsonl", base);
  } catch (const acsroute::InputError&) {
    return 0;
  }
  const std::size_t n = std::min(set.candidates.size(), kMaxCandidatesParsed);
  for (std::size_t i = 0; i < n; ++i) {
    const acsroute::BatchCandidate& c = set.candidates[i];
    if (!c.error.empty()) continue;
    try {
      (void)acsroute::ParseScenario(c.scenario, c.location, dir);
    } catch (const acsroute::InputError&) {
    }
  }
  return 0;
}
