// libFuzzer harness: the scenario loader (io/scenario.hpp) as LoadScenario runs it, from the
// file's text on (ParseJsonText then ParseScenario; the file is not written: file I/O would cost
// more than the parse, and ReadTextFile has its own tests), with relative route files resolved
// in the harness's work directory. Bad input must end in an InputError; anything else (another
// exception, a crash, a sanitizer report, a hang, a runaway allocation) is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "acsroute/io/input_error.hpp"
#include "acsroute/io/scenario.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const nlohmann::json doc = acsroute::ParseJsonText(text, "scenario.json");
    (void)acsroute::ParseScenario(doc, "scenario.json", acsroute::fuzz::WorkDir());
  } catch (const acsroute::InputError&) {
  }
  return 0;
}
