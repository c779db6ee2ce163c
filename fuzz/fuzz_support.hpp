#pragma once
/// @file fuzz_support.hpp
/// What the libFuzzer harnesses of fuzz/ share (fuzz/README.md): a private working directory
/// with the shipped scenarios and route files in it, so that relative "base" and route "file"
/// references of the seeds resolve, and in which a harness without a text entry point writes its
/// input as a file.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <system_error>

namespace acsroute::fuzz {

/// The harness's working directory, created once per process under $TMPDIR (or /tmp) and
/// removed at exit: links to every file of scenarios/ and to tests/data/scenario/routes/ (as
/// routes/), the directory the seeds' relative references expect.
inline const std::filesystem::path& WorkDir() {
  namespace fs = std::filesystem;
  struct Dir {
    fs::path path;
    Dir() {
      const char* tmp = std::getenv("TMPDIR");
      std::string tmpl = std::string(tmp && *tmp ? tmp : "/tmp") + "/acsroute-fuzz-XXXXXX";
      if (mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp failed: " + tmpl);
      path = tmpl;
      const fs::path src = ACSROUTE_SOURCE_DIR;
      for (const auto& e : fs::directory_iterator(src / "scenarios"))
        fs::create_symlink(e.path(), path / e.path().filename());
      fs::create_directory_symlink(src / "tests/data/scenario/routes", path / "routes");
    }
    ~Dir() {
      std::error_code ec;
      fs::remove_all(path, ec);
    }
  };
  static const Dir dir;
  return dir.path;
}

/// Writes the fuzzer's input to `name` in WorkDir() (replacing it) and returns its path.
inline std::filesystem::path WriteInput(const std::uint8_t* data, std::size_t size,
                                        const std::string& name) {
  const std::filesystem::path p = WorkDir() / name;
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out) throw std::runtime_error("cannot write " + p.string());
  return p;
}

}  // namespace acsroute::fuzz
