// libFuzzer harness: the scenario loader (io/scenario.hpp LoadScenario), from the file on, as
// `acsroute check FILE` reads it. Bad input must end in an InputError; anything else (another
// exception, a crash, a sanitizer report, a hang, a runaway allocation) is a finding.
#include <cstddef>
#include <cstdint>

#include "acsroute/io/input_error.hpp"
#include "acsroute/io/scenario.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path file = acsroute::fuzz::WriteInput(data, size, "scenario.json");
  try {
    (void)acsroute::LoadScenario(file);
  } catch (const acsroute::InputError&) {
  }
  return 0;
}
