// The output-directory lock (io/output_lock.hpp): one holder at a time, a refused second one
// told the holder's pid, released with its holder, and a planted link at DIR/.lock not
// followed. Two real processes: tests/batch/batch_output_test.cpp (BatchCli).
#include "acsroute/io/output_lock.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>

#include "test_util.hpp"

namespace acsroute {
namespace {

namespace fs = std::filesystem;
using test_util::ErrorOf;
using test_util::ReadText;
using test_util::TempDir;

TEST(OutputDirectoryLock, OneHolderAtATimeAndTheRefusedOneIsToldItsPid) {
  TempDir d("lock_one");
  const std::string busy = d.path.string() + " is in use by another acsroute process (pid " +
                           std::to_string(::getpid()) + ")";
  {
    OutputDirectoryLock a(d.path);
    EXPECT_EQ(ReadText(d.path / ".lock"), std::to_string(::getpid()) + "\n");
    // flock locks belong to the open file, so even a second open in this process is refused:
    // the same check another process meets.
    EXPECT_EQ(ErrorOf([&] { OutputDirectoryLock b(d.path); }), busy);
    // Moved, still held.
    OutputDirectoryLock moved(std::move(a));
    EXPECT_EQ(ErrorOf([&] { OutputDirectoryLock b(d.path); }), busy);
  }
  // Released with its holder; the file stays (removing it would race a third process).
  EXPECT_EQ(ErrorOf([&] { OutputDirectoryLock b(d.path); }), "");
  EXPECT_TRUE(fs::exists(d.path / ".lock"));
}

TEST(OutputDirectoryLock, ARefusedWriterWaitsOutAPidNotYetWrittenElseSaysUnknown) {
  TempDir d("lock_unknown");
  const OutputDirectoryLock a(d.path);
  const fs::path file = d.path / ".lock";
  // As between a new holder's flock and its write: the refused one reads again for up to 0.2 s;
  // a write 10 ms later is seen.
  std::ofstream(file, std::ios::trunc) << "";
  std::thread late([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    std::ofstream(file, std::ios::trunc) << "4242\n";
  });
  const std::string seen = ErrorOf([&] { OutputDirectoryLock b(d.path); });
  late.join();
  EXPECT_EQ(seen, d.path.string() + " is in use by another acsroute process (pid 4242)");
  // Never written, or not a pid: "unknown".
  std::ofstream(file, std::ios::trunc) << "";
  EXPECT_EQ(ErrorOf([&] { OutputDirectoryLock b(d.path); }),
            d.path.string() + " is in use by another acsroute process (pid unknown)");
  std::ofstream(file, std::ios::trunc) << "12ab\n";
  EXPECT_EQ(ErrorOf([&] { OutputDirectoryLock b(d.path); }),
            d.path.string() + " is in use by another acsroute process (pid unknown)");
}

TEST(OutputDirectoryLock, FailuresNameTheLockFileAndAPlantedLinkIsNotFollowed) {
  TempDir d("lock_fail");
  const fs::path missing = d.path / "no-such-dir";
  EXPECT_EQ(ErrorOf([&] { OutputDirectoryLock l(missing); }),
            (missing / ".lock").string() +
                ": cannot lock the output directory: No such file or directory");
  const fs::path victim = d.path / "victim";
  std::ofstream(victim) << "precious";
  fs::create_directories(d.path / "out");
  fs::create_symlink(victim, d.path / "out" / ".lock");
  EXPECT_EQ(ErrorOf([&] { OutputDirectoryLock l(d.path / "out"); }),
            (d.path / "out" / ".lock").string() +
                ": cannot lock the output directory: Too many levels of symbolic links");
  EXPECT_EQ(ReadText(victim), "precious");
}

}  // namespace
}  // namespace acsroute
