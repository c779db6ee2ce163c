#pragma once
// Runs the acsroute executable (ACSROUTE_CLI_PATH) for the end-to-end tests: exit code, stdout
// and stderr. Shared by cli_test, tune_command_test, run_command_test and batch_test.
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <string>

#include "test_util.hpp"

namespace acsroute::testing {

struct RunResult {
  int code = -1;    ///< exit code, -1 if the process did not exit normally
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};

/// Runs `acsroute ARGS` through the shell; stderr goes to a temporary file unique to this
/// process and call (ctest runs tests in parallel processes).
inline RunResult RunCli(const std::string& args) {
  static std::atomic<int> counter{0};
  const std::filesystem::path err_file =
      std::filesystem::temp_directory_path() /
      ("acsroute_cli_err_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  const std::string cmd = std::string(ACSROUTE_CLI_PATH) + " " + args + " 2>" + err_file.string();
  const test_util::CommandResult c = test_util::RunShell(cmd);
  RunResult r;
  r.code = c.code;
  r.out = c.out;
  r.err = test_util::ReadText(err_file);
  std::filesystem::remove(err_file);
  return r;
}

}  // namespace acsroute::testing
