#include "anisometric/adapt/remesh/isolated_call.hpp"

#include "anisometric/adapt/remesh/child_heap.hpp"

#include <fcntl.h>
#include <malloc.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

namespace anisometric {

namespace {

void write_all(int fd, const std::string& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    done += static_cast<std::size_t>(n);
  }
}

// The child's garbage made the same on every run (stack below this frame zeroed, malloc'ed
// blocks filled with a fixed byte, glibc M_PERTURB), and its operator new served from a fresh
// heap at a fixed address (child_heap.hpp): gmsh orders BAMG's vertices by address.
__attribute__((noinline)) void scrub_stack() {
  char buffer[1 << 20];
  ::explicit_bzero(buffer, sizeof buffer);
}

[[noreturn]] void child(int result_fd, int log_fd, const std::function<std::string()>& body) {
  ::dup2(log_fd, 1);
  ::dup2(log_fd, 2);
  ::mallopt(M_PERTURB, 0x5a);
  activate_child_heap();
  scrub_stack();
  char tag = 'O';
  std::string message;
  try {
    message = body();
  } catch (const std::exception& e) {
    tag = 'E', message = e.what();
  } catch (const std::string& s) {
    tag = 'E', message = s;
  } catch (...) {
    tag = 'E', message = "unknown error";
  }
  std::fflush(nullptr);
  write_all(result_fd, std::string(1, tag));
  write_all(result_fd, message);
  ::_exit(0);  // no atexit handlers, no destructors of the parent's state
}

std::size_t resident_bytes(pid_t pid) {
  std::ifstream statm(fmt::format("/proc/{}/statm", pid));
  std::size_t pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
}

// The last line of the child's output that names an error, shortened to one line.
std::string last_error_line(int log_fd) {
  std::string text;
  ::lseek(log_fd, 0, SEEK_SET);
  char buf[65536];
  for (ssize_t n; (n = ::read(log_fd, buf, sizeof buf)) > 0;) {
    text.append(buf, static_cast<std::size_t>(n));
    if (text.size() > (1u << 22)) text.erase(0, text.size() - (1u << 20));
  }
  std::istringstream in(text);
  std::string line, found;
  for (std::string l; std::getline(in, l);)
    if (l.find("rror") != std::string::npos || l.find("ssertion") != std::string::npos) found = l;
  found.erase(std::remove(found.begin(), found.end(), '\r'), found.end());
  return found.size() > 200 ? found.substr(0, 200) + "..." : found;
}

// Reads the result pipe until EOF while watching the child's memory.
std::string collect(pid_t pid, int result_fd, std::size_t max_rss, bool& killed_for_memory) {
  std::string result;
  char buf[65536];
  for (;;) {
    pollfd p{result_fd, POLLIN, 0};
    const int ready = ::poll(&p, 1, 50);
    if (ready > 0) {
      const ssize_t n = ::read(result_fd, buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      result.append(buf, static_cast<std::size_t>(n));
    } else if (ready < 0 && errno != EINTR) {
      break;
    }
    if (!killed_for_memory && resident_bytes(pid) > max_rss) {
      killed_for_memory = true;
      ::kill(pid, SIGKILL);
    }
  }
  return result;
}

}  // namespace

std::size_t default_isolation_memory_limit() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), size = ::sysconf(_SC_PAGESIZE);
  const std::size_t half = pages > 0 && size > 0 ? static_cast<std::size_t>(pages) * static_cast<std::size_t>(size) / 2 : 0;
  return std::clamp<std::size_t>(half, std::size_t{1} << 30, std::size_t{16} << 30);
}

std::string run_isolated(const std::string& what, const std::function<std::string()>& body, std::size_t max_rss_bytes) {
  int pipe_fds[2];
  if (::pipe(pipe_fds) != 0) throw IsolatedFailure(fmt::format("{}: cannot create a pipe: {}", what, std::strerror(errno)));
  FILE* log = std::tmpfile();
  if (!log) {
    ::close(pipe_fds[0]), ::close(pipe_fds[1]);
    throw IsolatedFailure(fmt::format("{}: cannot create a temporary file: {}", what, std::strerror(errno)));
  }
  std::fflush(nullptr);  // the child must not repeat the parent's buffered output
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(pipe_fds[0]), ::close(pipe_fds[1]), std::fclose(log);
    throw IsolatedFailure(fmt::format("{}: cannot fork: {}", what, std::strerror(errno)));
  }
  if (pid == 0) {
    ::close(pipe_fds[0]);
    child(pipe_fds[1], ::fileno(log), body);
  }
  ::close(pipe_fds[1]);
  bool killed_for_memory = false;
  const std::string result = collect(pid, pipe_fds[0], max_rss_bytes, killed_for_memory);
  ::close(pipe_fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  const std::string printed = last_error_line(::fileno(log));
  std::fclose(log);
  const std::string said = printed.empty() ? "" : fmt::format(" (it printed: \"{}\")", printed);
  if (killed_for_memory)
    throw IsolatedFailure(fmt::format("{}: stopped after using more than {} MiB of memory{}", what, max_rss_bytes >> 20, said));
  if (WIFSIGNALED(status))
    throw IsolatedFailure(fmt::format("{}: crashed ({}){}", what, ::strsignal(WTERMSIG(status)), said));
  if (result.empty() || (result[0] != 'O' && result[0] != 'E'))
    throw IsolatedFailure(fmt::format("{}: ended without a result{}", what, said));
  if (result[0] == 'E') throw IsolatedFailure(fmt::format("{}: {}", what, result.substr(1)));
  return result.substr(1);
}

}  // namespace anisometric
