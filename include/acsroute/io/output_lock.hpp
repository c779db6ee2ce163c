#pragma once
/// @file output_lock.hpp
/// One writer per output directory: an exclusive lock on DIR/.lock held while a command writes
/// into DIR (`acsroute batch --out DIR`), so two runs on one directory (two `batch --resume`, a
/// resume while the first run still works) cannot both append to DIR/results.jsonl. A second
/// writer is refused at once, not queued. docs/outputs-safety.md. Layer: io.
///
/// The lock is flock(2) (LOCK_EX | LOCK_NB) on DIR/.lock: advisory (only acsroute honours it),
/// released by the kernel when the holder exits however it exits (SIGKILL, crash), so a stale
/// lock file never blocks a later run. The file holds the holder's pid, for the message only;
/// it is left in place (removing it would let a third process lock a new file while a second
/// still holds the old one).

#include <filesystem>
#include <string>

namespace acsroute {

/// Holds the lock on an output directory until destroyed. Not copyable; movable.
class OutputDirectoryLock {
 public:
  /// Locks `dir` (which must exist). Throws std::runtime_error
  /// "DIR is in use by another acsroute process (pid N)" if another process holds it (the pid
  /// as it wrote it, "unknown" when not yet written), or "DIR/.lock: cannot lock the output
  /// directory: REASON" when the file cannot be opened or the file system refuses locks.
  explicit OutputDirectoryLock(const std::filesystem::path& dir);
  ~OutputDirectoryLock();
  OutputDirectoryLock(OutputDirectoryLock&& other) noexcept;
  OutputDirectoryLock& operator=(OutputDirectoryLock&& other) noexcept;
  OutputDirectoryLock(const OutputDirectoryLock&) = delete;
  OutputDirectoryLock& operator=(const OutputDirectoryLock&) = delete;

  /// The locked directory.
  const std::filesystem::path& directory() const { return dir_; }

 private:
  std::filesystem::path dir_;
  int fd_ = -1;
};

}  // namespace acsroute
