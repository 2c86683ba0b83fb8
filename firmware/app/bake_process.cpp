#include "firmware/app/bake_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <string_view>
#include <system_error>

#include <fmt/format.h>

#include "firmware/core/error.hpp"

extern char** environ;

namespace mimic::app {
namespace fs = std::filesystem;

namespace {

constexpr std::size_t kMaxLine = 256;     // a phase line longer than this is cut
constexpr std::size_t kMaxReason = 4096;  // what is kept of the child's stderr

// Both ends close on exec, so no other child of the daemon inherits them.
struct Pipe {
  int read = -1, write = -1;
  Pipe() {
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0)
      throw Error(fmt::format("cannot make a pipe for the bake: {}", std::strerror(errno)));
    read = fds[0];
    write = fds[1];
  }
  ~Pipe() {
    close_read();
    close_write();
  }
  Pipe(const Pipe&) = delete;
  Pipe& operator=(const Pipe&) = delete;
  void close_read() {
    if (read >= 0) ::close(read);
    read = -1;
  }
  void close_write() {
    if (write >= 0) ::close(write);
    write = -1;
  }
};

// The child starts with no signal blocked and the default actions (the daemon blocks its signals
// for its signalfd, and a blocked SIGTERM would outlive the exec).
struct SpawnAttributes {
  posix_spawnattr_t attr;
  SpawnAttributes() {
    posix_spawnattr_init(&attr);
    sigset_t none, defaults;
    sigemptyset(&none);
    sigemptyset(&defaults);
    for (const int s : {SIGTERM, SIGINT, SIGHUP, SIGPIPE, SIGCHLD}) sigaddset(&defaults, s);
    posix_spawnattr_setsigmask(&attr, &none);
    posix_spawnattr_setsigdefault(&attr, &defaults);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  }
  ~SpawnAttributes() { posix_spawnattr_destroy(&attr); }
  SpawnAttributes(const SpawnAttributes&) = delete;
  SpawnAttributes& operator=(const SpawnAttributes&) = delete;
};

struct SpawnActions {
  posix_spawn_file_actions_t actions;
  SpawnActions() { posix_spawn_file_actions_init(&actions); }
  ~SpawnActions() { posix_spawn_file_actions_destroy(&actions); }
  SpawnActions(const SpawnActions&) = delete;
  SpawnActions& operator=(const SpawnActions&) = delete;
};

// What a bake killed while writing leaves: atomic_file's temporary beside `out`
// (".NAME.tmp-XXXXXX"). Removed when the child did not end well.
void remove_partial(const fs::path& out) {
  std::error_code ec;
  const std::string prefix = "." + out.filename().string() + ".tmp-";
  for (const auto& entry : fs::directory_iterator(out.parent_path(), ec))
    if (entry.path().filename().string().starts_with(prefix)) fs::remove(entry.path(), ec);
}

// Stops and reaps the child unless it was waited for, and removes what it left half-written.
struct Child {
  pid_t pid = -1;
  fs::path out;
  ~Child() {
    if (pid <= 0) return;
    ::kill(pid, SIGTERM);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    remove_partial(out);
  }
  int wait() {
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0) {
      if (errno != EINTR)
        throw Error(fmt::format("waiting for the bake: {}", std::strerror(errno)));
    }
    pid = -1;
    return status;
  }
};

void run(const fs::path& program, const fs::path& mesh, const fs::path& out,
         const BakePhase& phase) {
  // A bake killed with the daemon (a power cut, systemd's SIGKILL of the unit's processes) could
  // not remove its temporary: this is the one writer of `out`, so what is there is stale.
  remove_partial(out);
  Pipe out_pipe, err_pipe;
  SpawnActions sa;
  SpawnAttributes attributes;
  posix_spawn_file_actions_adddup2(&sa.actions, out_pipe.write, STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&sa.actions, err_pipe.write, STDERR_FILENO);
  const std::string p = program.string(), m = mesh.string(), o = out.string();
  char* argv[] = {const_cast<char*>(p.c_str()), const_cast<char*>(m.c_str()),
                  const_cast<char*>(o.c_str()), nullptr};
  Child child;
  child.out = out;
  if (const int rc =
          ::posix_spawn(&child.pid, p.c_str(), &sa.actions, &attributes.attr, argv, environ);
      rc != 0) {
    child.pid = -1;
    throw error_at(p, fmt::format("cannot start the bake program: {}", std::strerror(rc)));
  }
  out_pipe.close_write();
  err_pipe.close_write();

  std::string line, reason;
  char buffer[512];
  bool out_open = true, err_open = true;
  while (out_open || err_open) {
    pollfd fds[2] = {{out_open ? out_pipe.read : -1, POLLIN, 0},
                     {err_open ? err_pipe.read : -1, POLLIN, 0}};
    if (::poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      throw Error(fmt::format("reading the bake's output: {}", std::strerror(errno)));
    }
    if (out_open && (fds[0].revents & (POLLIN | POLLHUP | POLLERR))) {
      const ssize_t n = ::read(out_pipe.read, buffer, sizeof buffer);
      if (n <= 0) {
        out_open = n < 0 && errno == EINTR;
      } else {
        for (const char c : std::string_view(buffer, static_cast<std::size_t>(n))) {
          if (c != '\n') {
            if (line.size() < kMaxLine) line += c;
            continue;
          }
          constexpr std::string_view kPrefix = "phase ";
          if (line.starts_with(kPrefix) && phase) phase(line.substr(kPrefix.size()));
          line.clear();
        }
      }
    }
    if (err_open && (fds[1].revents & (POLLIN | POLLHUP | POLLERR))) {
      const ssize_t n = ::read(err_pipe.read, buffer, sizeof buffer);
      if (n <= 0)
        err_open = n < 0 && errno == EINTR;
      else if (reason.size() < kMaxReason)
        reason.append(buffer, std::min(static_cast<std::size_t>(n), kMaxReason - reason.size()));
    }
  }
  const int status = child.wait();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) remove_partial(out);
  while (!reason.empty() && (reason.back() == '\n' || reason.back() == ' ')) reason.pop_back();
  if (WIFSIGNALED(status))
    throw error_at(p,
                   fmt::format("the bake was killed by signal {} ({}){}", WTERMSIG(status),
                               strsignal(WTERMSIG(status)), reason.empty() ? "" : ": " + reason));
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw error_at(p, fmt::format("the bake failed (exit status {}): {}", WEXITSTATUS(status),
                                  reason.empty() ? "no reason given" : reason));
}

}  // namespace

Baker bake_program(const fs::path& program) {
  return [program](const fs::path& mesh, const fs::path& out, const BakePhase& phase) {
    run(program, mesh, out, phase);
  };
}

fs::path default_bake_program() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return "/usr/libexec/mimic/mimic-bake";
  const fs::path beside = self.parent_path() / "mimic-bake";
  if (fs::exists(beside, ec)) return beside;
  return self.parent_path().parent_path() / "libexec" / "mimic" / "mimic-bake";
}

}  // namespace mimic::app
