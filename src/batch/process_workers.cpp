// The sweep's worker processes (sweep.hpp, detail::RunInProcesses): POSIX fork, pipes and
// poll. Processes rather than threads because Debian's Ipopt 3.11 with sequential MUMPS is not
// thread-safe (its solves are serialised by a lock in-process, analysis/tuning_ipopt.cpp), so
// threads do not run the gain design in parallel; forked workers each own their solver state.
#include <fmt/format.h>
#include <poll.h>
#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "acsroute/batch/sweep.hpp"

namespace acsroute::detail {
namespace {

// A frame from a worker: the case index, a kind (0: the case's text, 1: the message of an
// exception the worker could not turn into a row) and the text.
constexpr std::uint8_t kRow = 0, kFailure = 1;

// Writes all of `size` bytes; false on an error (EPIPE: the parent is gone).
bool WriteAll(int fd, const void* data, std::size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

// Reads exactly `size` bytes: true, or false at end of file / on an error before them.
bool ReadAll(int fd, void* data, std::size_t size) {
  char* p = static_cast<char*>(data);
  while (size > 0) {
    const ssize_t n = ::read(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

// The worker's loop: read a case index, run it, send its frame; until the task pipe closes.
[[noreturn]] void WorkerMain(int task_fd, int result_fd,
                             const std::function<std::string(std::size_t)>& work) {
  std::uint64_t index = 0;
  while (ReadAll(task_fd, &index, sizeof index)) {
    std::uint8_t kind = kRow;
    std::string text;
    try {
      text = work(static_cast<std::size_t>(index));
    } catch (const std::exception& e) {
      kind = kFailure;
      text = *e.what() ? e.what() : "unknown failure";
    } catch (...) {
      kind = kFailure;
      text = "unknown failure";
    }
    const std::uint64_t size = text.size();
    if (!WriteAll(result_fd, &index, sizeof index) || !WriteAll(result_fd, &kind, sizeof kind) ||
        !WriteAll(result_fd, &size, sizeof size) || !WriteAll(result_fd, text.data(), text.size()))
      break;
  }
  // _exit: no atexit handlers, no flushing of stdio buffers inherited from the parent, no
  // destructors of the parent's objects (its open results file, its lock).
  ::_exit(0);
}

struct Worker {
  pid_t pid = -1;
  int task_fd = -1, result_fd = -1;  // the parent's ends
  std::optional<std::size_t> in_flight;
};

void CloseFd(int* fd) {
  if (*fd >= 0) ::close(*fd);
  *fd = -1;
}

Worker Spawn(const std::function<std::string(std::size_t)>& work,
             const std::vector<Worker>& others) {
  int task[2], result[2];
  if (::pipe(task) != 0) throw std::runtime_error(fmt::format("pipe: {}", std::strerror(errno)));
  if (::pipe(result) != 0) {
    const int e = errno;
    ::close(task[0]);
    ::close(task[1]);
    throw std::runtime_error(fmt::format("pipe: {}", std::strerror(e)));
  }
  // Nothing buffered may be written twice (by the parent and again by the child).
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int e = errno;
    for (int fd : {task[0], task[1], result[0], result[1]}) ::close(fd);
    throw std::runtime_error(fmt::format("fork: {}", std::strerror(e)));
  }
  if (pid == 0) {
    // The child keeps its two ends only: the other workers' pipes must close when the parent
    // closes them, or a worker would never see the end of its task pipe.
    ::close(task[1]);
    ::close(result[0]);
    for (const Worker& w : others) {
      if (w.task_fd >= 0) ::close(w.task_fd);
      if (w.result_fd >= 0) ::close(w.result_fd);
    }
    WorkerMain(task[0], result[1], work);
  }
  ::close(task[0]);
  ::close(result[1]);
  return Worker{pid, task[1], result[0], std::nullopt};
}

// How a worker ended, for the message of the case it had in flight.
std::string ExitDescription(pid_t pid) {
  int status = 0;
  pid_t r;
  do r = ::waitpid(pid, &status, 0);
  while (r < 0 && errno == EINTR);
  if (r < 0) return "ended";
  if (WIFSIGNALED(status))
    return fmt::format("was killed by signal {} ({})", WTERMSIG(status),
                       strsignal(WTERMSIG(status)));
  return fmt::format("exited with status {}", WEXITSTATUS(status));
}

}  // namespace

void RunInProcesses(std::size_t count, int workers,
                    const std::function<std::string(std::size_t)>& work,
                    const std::function<void(std::size_t, std::string&&)>& finished,
                    const std::function<void(std::size_t, const std::string&)>& lost,
                    const std::function<void(std::size_t)>& deliver) {
  if (count == 0) return;
  // A worker that has died makes writes to its task pipe fail with EPIPE, not kill the parent.
  struct sigaction ignore {
  }, previous{};
  ignore.sa_handler = SIG_IGN;
  ::sigaction(SIGPIPE, &ignore, &previous);

  std::vector<Worker> pool;
  std::vector<char> done(count, 0);
  std::size_t next_task = 0, next_delivery = 0;
  std::exception_ptr failure;
  const auto stop = [&] { return static_cast<bool>(failure); };
  // Gives worker w its next case, or closes its task pipe when there is none (it then exits).
  const auto assign = [&](Worker& w) {
    if (!stop() && next_task < count) {
      const std::uint64_t index = next_task;
      if (WriteAll(w.task_fd, &index, sizeof index)) {
        w.in_flight = next_task++;
        return;
      }
    }
    CloseFd(&w.task_fd);
  };
  // A case's result: the callbacks under the same rules as RunParallel's.
  const auto complete = [&](std::size_t i, const std::function<void()>& record) {
    if (stop()) return;
    try {
      record();
      done[i] = 1;
      for (; next_delivery < count && done[next_delivery]; ++next_delivery) deliver(next_delivery);
    } catch (...) {
      failure = std::current_exception();
    }
  };

  try {
    const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(workers), count);
    for (std::size_t k = 0; k < n; ++k) {
      pool.push_back(Spawn(work, pool));
      assign(pool.back());
    }
    while (true) {
      std::vector<pollfd> fds;
      std::vector<std::size_t> owner;
      for (std::size_t k = 0; k < pool.size(); ++k)
        if (pool[k].result_fd >= 0) {
          fds.push_back(pollfd{pool[k].result_fd, POLLIN, 0});
          owner.push_back(k);
        }
      if (fds.empty()) break;
      if (::poll(fds.data(), fds.size(), -1) < 0) {
        if (errno == EINTR) continue;
        throw std::runtime_error(fmt::format("poll: {}", std::strerror(errno)));
      }
      for (std::size_t f = 0; f < fds.size(); ++f) {
        if (fds[f].revents == 0) continue;
        Worker& w = pool[owner[f]];
        std::uint64_t index = 0, size = 0;
        std::uint8_t kind = 0;
        std::string text;
        const bool got = ReadAll(w.result_fd, &index, sizeof index) &&
                         ReadAll(w.result_fd, &kind, sizeof kind) &&
                         ReadAll(w.result_fd, &size, sizeof size) &&
                         (text.resize(static_cast<std::size_t>(size)), true) &&
                         ReadAll(w.result_fd, text.data(), text.size());
        if (!got || !w.in_flight || index != *w.in_flight) {
          // The worker is gone (a crash, the OOM killer, a kill): its case becomes an error
          // row, and a new worker takes over the remaining cases.
          CloseFd(&w.result_fd);
          CloseFd(&w.task_fd);
          const std::string how = ExitDescription(w.pid);
          w.pid = -1;
          if (w.in_flight) {
            const std::size_t i = *w.in_flight;
            w.in_flight.reset();
            complete(i, [&] {
              lost(i, fmt::format("the worker process computing this case {} before it "
                                  "finished",
                                  how));
            });
          }
          if (!stop() && next_task < count) {
            pool.push_back(Spawn(work, pool));
            assign(pool.back());
          }
          break;  // `pool` may have grown: poll again with fresh references
        }
        const std::size_t i = *w.in_flight;
        w.in_flight.reset();
        if (kind == kFailure) {
          if (!stop()) failure = std::make_exception_ptr(std::runtime_error(text));
        } else {
          complete(i, [&] { finished(i, std::move(text)); });
        }
        assign(w);
      }
    }
  } catch (...) {
    if (!failure) failure = std::current_exception();
  }
  // Every worker is told to finish (its task pipe closed) and waited for.
  for (Worker& w : pool) {
    CloseFd(&w.task_fd);
    CloseFd(&w.result_fd);
    if (w.pid > 0) ExitDescription(w.pid);
  }
  ::sigaction(SIGPIPE, &previous, nullptr);
  if (failure) std::rethrow_exception(failure);
}

}  // namespace acsroute::detail
