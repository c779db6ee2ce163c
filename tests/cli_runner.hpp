#pragma once
// Runs the acsroute executable (ACSROUTE_CLI_PATH) for the end-to-end tests: exit code, stdout
// and stderr. Shared by cli_test, tune_command_test, run_command_test and batch_test.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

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
  RunResult r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf{};
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
  const int status = ::pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream e(err_file);
  r.err.assign(std::istreambuf_iterator<char>(e), {});
  std::filesystem::remove(err_file);
  return r;
}

}  // namespace acsroute::testing
