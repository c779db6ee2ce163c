#include "acsroute/io/atomic_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <utility>

namespace acsroute {
namespace {

// Written through in blocks of this size: few system calls for streamed CSV rows, bounded memory.
constexpr std::size_t kBlock = 64 * 1024;
// Alternative temporary names tried after TARGET.partial before giving up; each is unique to
// this process, so only a directory crowded with planted names exhausts them.
constexpr int kAttempts = 100;

// Per-process counter of the alternative names, shared by all threads.
std::atomic<unsigned long> alternative_names{0};

// Exclusive creation: O_EXCL makes open fail with EEXIST on any existing entry, a symlink
// included (it is not followed), so the file opened is always a new one of ours.
int CreateExclusive(const std::string& name) {
  int fd;
  do {
    fd = ::open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC | O_NOFOLLOW, 0666);
  } while (fd < 0 && errno == EINTR);
  return fd;
}

}  // namespace

AtomicFile::AtomicFile(const std::filesystem::path& path) : path_(path) {
  std::string name = path.string() + ".partial";
  int fd = CreateExclusive(name);
  for (int attempt = 0; fd < 0 && errno == EEXIST && attempt < kAttempts; ++attempt) {
    name = fmt::format("{}.partial.{}.{}", path.string(), ::getpid(), alternative_names++);
    fd = CreateExclusive(name);
  }
  if (fd < 0) Fail("cannot open file for writing", errno);
  fd_ = fd;
  tmp_ = name;
}

AtomicFile::~AtomicFile() { Discard(); }

AtomicFile::AtomicFile(AtomicFile&& other) noexcept
    : path_(std::move(other.path_)),
      tmp_(std::exchange(other.tmp_, {})),
      fd_(std::exchange(other.fd_, -1)),
      buffer_(std::move(other.buffer_)) {}

AtomicFile& AtomicFile::operator=(AtomicFile&& other) noexcept {
  if (this != &other) {
    Discard();
    path_ = std::move(other.path_);
    tmp_ = std::exchange(other.tmp_, {});
    fd_ = std::exchange(other.fd_, -1);
    buffer_ = std::move(other.buffer_);
  }
  return *this;
}

void AtomicFile::Write(std::string_view data) {
  if (fd_ < 0) throw std::logic_error(fmt::format("{}: write after commit", path_.string()));
  buffer_.append(data);
  if (buffer_.size() >= kBlock) Flush();
}

void AtomicFile::Flush() {
  std::size_t done = 0;
  while (done < buffer_.size()) {
    const ssize_t n = ::write(fd_, buffer_.data() + done, buffer_.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) Fail("write failed", n < 0 ? errno : EIO);
    done += static_cast<std::size_t>(n);
  }
  buffer_.clear();
}

void AtomicFile::Commit() {
  if (fd_ < 0) throw std::logic_error(fmt::format("{}: committed twice", path_.string()));
  Flush();
  // close() reports deferred write errors (NFS, quotas): a failed close is a failed write.
  const int fd = std::exchange(fd_, -1);
  if (::close(fd) != 0) Fail("write failed", errno);
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0)
    Fail("cannot move the finished file into place", errno);
  tmp_.clear();
}

void AtomicFile::Discard() {
  if (fd_ >= 0) ::close(std::exchange(fd_, -1));
  if (!tmp_.empty()) ::unlink(std::exchange(tmp_, {}).c_str());
}

void AtomicFile::Fail(const char* what, int error) {
  // The message first: Discard() may change errno.
  const std::string message = fmt::format("{}: {}: {}", path_.string(), what, std::strerror(error));
  Discard();
  throw std::runtime_error(message);
}

void WriteFileAtomic(const std::filesystem::path& path, std::string_view content) {
  AtomicFile file(path);
  file.Write(content);
  file.Commit();
}

}  // namespace acsroute
