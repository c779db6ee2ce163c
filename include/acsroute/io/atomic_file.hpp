#pragma once
/// @file atomic_file.hpp
/// The one way acsroute writes an output file: into a temporary beside the target, renamed onto
/// the target when complete, so a reader (or a killed run) sees the old file, the new file or
/// none, never a half-written one. Used by every writer (CSV time series, summaries, gain
/// tables, reports, plots). Layer: io.
///
/// The temporary is created exclusively (O_CREAT | O_EXCL: an existing file or symlink at its
/// name is never opened or followed) under the name TARGET.partial, or TARGET.partial.PID.N when
/// that one exists (a stale leftover, another writer, a planted link). It gets the permissions of
/// a new file (0666 less the umask), so the renamed target does too. There is no fsync: the
/// guarantee is against crashes of the process, not of the machine.

#include <filesystem>
#include <string>
#include <string_view>

namespace acsroute {

/// A file written in pieces and moved into place by Commit(). Not copyable; movable.
/// Every error throws std::runtime_error "PATH: WHAT: STRERROR" naming the target path.
class AtomicFile {
 public:
  /// Creates the temporary in path's directory (which must exist). Throws
  /// "PATH: cannot open file for writing: REASON".
  explicit AtomicFile(const std::filesystem::path& path);
  /// Removes the temporary if Commit() has not succeeded (an exception or early return left the
  /// file unfinished): the target is left as it was.
  ~AtomicFile();
  AtomicFile(AtomicFile&& other) noexcept;
  AtomicFile& operator=(AtomicFile&& other) noexcept;
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// Appends `data` (buffered; written through in blocks of 64 KiB). Throws
  /// "PATH: write failed: REASON" (the file stays uncommitted).
  void Write(std::string_view data);
  /// Writes what is buffered, closes the temporary and renames it onto the target. Throws
  /// "PATH: write failed: REASON" or "PATH: cannot move the finished file into place: REASON";
  /// the temporary is removed then. Calling it twice is a logic error (std::logic_error).
  void Commit();

  /// The target path.
  const std::filesystem::path& path() const { return path_; }
  /// The temporary's path (empty once committed or moved from).
  const std::filesystem::path& temporary_path() const { return tmp_; }

 private:
  void Flush();    // writes buffer_ through; throws on failure
  void Discard();  // closes and removes the temporary, ignoring errors
  [[noreturn]] void Fail(const char* what, int error);

  std::filesystem::path path_, tmp_;
  int fd_ = -1;
  std::string buffer_;
};

/// Writes `content` to `path` atomically (AtomicFile: temporary, then rename). The parent
/// directory must exist. Throws std::runtime_error as AtomicFile.
void WriteFileAtomic(const std::filesystem::path& path, std::string_view content);

}  // namespace acsroute
