#pragma once
// Helpers shared by the tests: a fresh temporary directory per test, reading a file whole,
// splitting text into lines, and running a shell command for its output.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

namespace acsroute::test_util {

/// A fresh directory under the system's temporary directory, "acsroute_TAG_PID" (ctest runs each
/// test in a process of its own, so the pid keeps parallel tests apart), removed at the end.
struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& tag)
      : path(std::filesystem::temp_directory_path() /
             ("acsroute_" + tag + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

/// The whole content of file `p` ("" if it cannot be read).
inline std::string ReadText(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The lines of `text`, without their '\n' (a last line without one counts too).
inline std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

/// The message of the E that `f` throws, "" if it returns; any other exception propagates (and
/// fails the test).
template <class E = std::runtime_error>
std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "";
}

/// What a shell command did: its exit code (-1 if it did not exit normally) and its stdout.
struct CommandResult {
  int code = -1;
  std::string out;
};

/// Runs `cmd` through the shell (popen), capturing its stdout; stderr goes wherever `cmd`
/// redirects it.
inline CommandResult RunShell(const std::string& cmd) {
  CommandResult r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf{};
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
  const int status = ::pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace acsroute::test_util
