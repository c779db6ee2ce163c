// libFuzzer harness: the command-line parser (src/cli/app.hpp): the input, split at NUL bytes,
// is the argument list after the program name; the app is built with BuildApp and parsed, and
// no command is ever run. A parse error must be a CLI::ParseError (the CLI turns it into a
// message and exit code 2); nothing else may escape, crash or trip a sanitizer.
#include <CLI/CLI.hpp>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "app.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> args;
  std::string arg;
  for (std::size_t i = 0; i < size; ++i) {
    if (data[i] == 0) {
      args.push_back(arg);
      arg.clear();
    } else {
      arg.push_back(static_cast<char>(data[i]));
    }
  }
  if (size > 0) args.push_back(arg);
  // CLI::App::parse(std::vector<std::string>&) takes the arguments in reverse order.
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  acsroute::cli::CliState state;
  CLI::App app;
  acsroute::cli::BuildApp(app, state);
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError&) {
  }
  return 0;
}
