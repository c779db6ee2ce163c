#include "acsroute/io/output_lock.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <utility>

namespace acsroute {
namespace {

// The holder's pid as it wrote it: digits up to a newline, else "unknown" (the file was edited,
// or a new holder is still between its flock and its write after the waits below).
std::string HolderPid(int fd) {
  for (int attempt = 0; attempt < 40; ++attempt) {  // up to 0.2 s
    char buf[32] = {};
    ssize_t n;
    do {
      n = ::pread(fd, buf, sizeof buf - 1, 0);
    } while (n < 0 && errno == EINTR);
    std::string pid;
    ssize_t i = 0;
    for (; i < n && buf[i] >= '0' && buf[i] <= '9'; ++i) pid += buf[i];
    if (!pid.empty() && i < n && buf[i] == '\n') return pid;
    if (n > 0) break;  // not a pid: edited, no use waiting
    // Empty: the holder has just created the file; its write follows within microseconds.
    ::usleep(5000);
  }
  return "unknown";
}

}  // namespace

OutputDirectoryLock::OutputDirectoryLock(const std::filesystem::path& dir) : dir_(dir) {
  const std::filesystem::path file = dir / ".lock";
  const auto fail = [&](int error) {
    throw std::runtime_error(fmt::format("{}: cannot lock the output directory: {}", file.string(),
                                         std::strerror(error)));
  };
  // O_NOFOLLOW: a link planted at .lock is not followed to create or truncate another file.
  int fd;
  do {
    fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0666);
  } while (fd < 0 && errno == EINTR);
  if (fd < 0) fail(errno);
  int rc;
  do {
    rc = ::flock(fd, LOCK_EX | LOCK_NB);
  } while (rc != 0 && errno == EINTR);
  if (rc != 0) {
    const int error = errno;
    const std::string pid = error == EWOULDBLOCK ? HolderPid(fd) : "";
    ::close(fd);
    if (error != EWOULDBLOCK) fail(error);
    throw std::runtime_error(
        fmt::format("{} is in use by another acsroute process (pid {})", dir.string(), pid));
  }
  // Ours now: record the pid for a refused second writer's message. A failure here costs only
  // that message ("pid unknown"), so it is not an error.
  // Written over the old pid, then cut to length: the file is empty only between a new file's
  // creation and this write, and a refused writer waits that out (HolderPid).
  const std::string pid = fmt::format("{}\n", ::getpid());
  if (::pwrite(fd, pid.data(), pid.size(), 0) == static_cast<ssize_t>(pid.size())) {
    [[maybe_unused]] const int cut = ::ftruncate(fd, static_cast<off_t>(pid.size()));
  }
  fd_ = fd;
}

OutputDirectoryLock::~OutputDirectoryLock() {
  // Closing the last descriptor of the open file releases the flock.
  if (fd_ >= 0) ::close(fd_);
}

OutputDirectoryLock::OutputDirectoryLock(OutputDirectoryLock&& other) noexcept
    : dir_(std::move(other.dir_)), fd_(std::exchange(other.fd_, -1)) {}

OutputDirectoryLock& OutputDirectoryLock::operator=(OutputDirectoryLock&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    dir_ = std::move(other.dir_);
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

}  // namespace acsroute
