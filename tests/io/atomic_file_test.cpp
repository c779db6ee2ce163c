// The one atomic file writer (io/atomic_file.hpp): the target appears complete or not at all,
// the temporary is created exclusively (a planted file or symlink is never written through),
// and every failure names the file and the system's reason.
#include "acsroute/io/atomic_file.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "test_util.hpp"

namespace acsroute {
namespace {

namespace fs = std::filesystem;

using test_util::ErrorOf;
using test_util::ReadText;
using test_util::TempDir;

// Every entry of `dir` (names), to see that no temporary is left behind.
std::vector<std::string> Entries(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(AtomicFile, WholeContentReplacesTheFileAndLeavesNoTemporary) {
  TempDir d("atomic_replace");
  const fs::path f = d.path / "out.csv";
  WriteFileAtomic(f, "first");
  WriteFileAtomic(f, "second");
  EXPECT_EQ(ReadText(f), "second");
  EXPECT_EQ(Entries(d.path), std::vector<std::string>{"out.csv"});
}

TEST(AtomicFile, StreamedFileAppearsOnlyOnCommit) {
  TempDir d("atomic_stream");
  const fs::path f = d.path / "series.csv";
  AtomicFile file(f);
  EXPECT_EQ(file.temporary_path(), fs::path(f.string() + ".partial"));
  // More than one 64 KiB block, so part of it is on disk before the commit.
  const std::string row(1000, 'x');
  for (int i = 0; i < 100; ++i) file.Write(row + "\n");
  EXPECT_FALSE(fs::exists(f));
  file.Commit();
  EXPECT_EQ(ReadText(f).size(), 100u * 1001u);
  EXPECT_TRUE(file.temporary_path().empty());
  EXPECT_EQ(Entries(d.path), std::vector<std::string>{"series.csv"});
  EXPECT_THROW(file.Commit(), std::logic_error);
}

TEST(AtomicFile, TempFileIsRemovedWhenNotCommitted) {
  TempDir d("atomic_uncommitted");
  const fs::path f = d.path / "out.csv";
  WriteFileAtomic(f, "old");
  {
    AtomicFile file(f);
    file.Write(std::string(100000, 'y'));  // partly written through
    EXPECT_TRUE(fs::exists(file.temporary_path()));
  }
  // The old file is untouched and nothing else is left.
  EXPECT_EQ(ReadText(f), "old");
  EXPECT_EQ(Entries(d.path), std::vector<std::string>{"out.csv"});
}

TEST(AtomicFile, PreexistingSymlinkAtTemporaryNameIsNotFollowed) {
  TempDir d("atomic_symlink");
  const fs::path f = d.path / "out.csv";
  const fs::path victim = d.path / "victim";
  const fs::path planted = f.string() + ".partial";
  // A dangling link: following it would create the victim; a link to an existing file: following
  // it would overwrite the victim.
  fs::create_symlink(victim, planted);
  WriteFileAtomic(f, "new");
  EXPECT_EQ(ReadText(f), "new");
  EXPECT_FALSE(fs::exists(victim));
  std::ofstream(victim) << "precious";
  WriteFileAtomic(f, "newer");
  EXPECT_EQ(ReadText(f), "newer");
  EXPECT_EQ(ReadText(victim), "precious");
  EXPECT_TRUE(fs::is_symlink(planted));
  EXPECT_EQ(Entries(d.path), (std::vector<std::string>{"out.csv", "out.csv.partial", "victim"}));
}

TEST(AtomicFile, TwoWritersOfOneTargetUseTheirOwnTemporaries) {
  TempDir d("atomic_two");
  const fs::path f = d.path / "out.csv";
  AtomicFile a(f), b(f);
  EXPECT_NE(a.temporary_path(), b.temporary_path());
  a.Write("from a");
  b.Write("from b");
  a.Commit();
  EXPECT_EQ(ReadText(f), "from a");
  b.Commit();  // the last commit wins, whole
  EXPECT_EQ(ReadText(f), "from b");
  EXPECT_EQ(Entries(d.path), std::vector<std::string>{"out.csv"});
}

TEST(AtomicFile, NewFileGetsTheUmaskPermissionsNotOwnerOnly) {
  TempDir d("atomic_mode");
  const fs::path f = d.path / "report.html";
  const mode_t old = ::umask(022);
  WriteFileAtomic(f, "x");
  ::umask(old);
  EXPECT_EQ(fs::status(f).permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read |
                fs::perms::others_read);
}

TEST(AtomicFile, FailuresNameTheFileAndTheReason) {
  TempDir d("atomic_fail");
  const fs::path missing_dir = d.path / "no-such-dir" / "out.csv";
  EXPECT_EQ(ErrorOf([&] { WriteFileAtomic(missing_dir, "x"); }),
            missing_dir.string() + ": cannot open file for writing: No such file or directory");
  // The target is a directory: the rename fails and the temporary is removed.
  const fs::path dir_target = d.path / "a-directory";
  fs::create_directories(dir_target / "inside");
  EXPECT_EQ(ErrorOf([&] { WriteFileAtomic(dir_target, "x"); }),
            dir_target.string() + ": cannot move the finished file into place: Is a directory");
  EXPECT_EQ(Entries(d.path), std::vector<std::string>{"a-directory"});
}

TEST(AtomicFile, WriteFailureNamesTheFileAndTheReasonAndLeavesNothing) {
  // A file-size limit makes write() fail with EFBIG after a short write (SIGXFSZ ignored, so
  // the failure is an error code, as a full disk's ENOSPC would be).
  TempDir d("atomic_efbig");
  const fs::path f = d.path / "big.csv";
  rlimit old{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  rlimit small = old;
  small.rlim_cur = 1000;
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  const std::string e = ErrorOf([&] { WriteFileAtomic(f, std::string(100000, 'x')); });
  ::setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_EQ(e, f.string() + ": write failed: File too large");
  EXPECT_TRUE(Entries(d.path).empty());
}

}  // namespace
}  // namespace acsroute
