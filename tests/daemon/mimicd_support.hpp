#pragma once
// mimicd under test (test_mimicd, test_soak): the build's paths, a simulated visitor, starting
// mimicd with an environment, waiting for its exit, and a notify socket's messages gathered on a
// thread of their own.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "tests/daemon/notify_socket.hpp"

namespace mimic::test {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

inline const fs::path kBuild(MIMIC_BINARY_DIR);
inline const fs::path kSource(MIMIC_SOURCE_DIR);
// The samples with their caches and the `mimic` tool that simulates the recordings: this build's,
// or under ThreadSanitizer the Release build's (tests/daemon/CMakeLists.txt): neither is what the
// test is about, and a TSan-built tool would take minutes to bake and simulate.
#ifdef MIMIC_DAEMON_SAMPLES_DIR
inline const fs::path kSamples(MIMIC_DAEMON_SAMPLES_DIR);
inline const fs::path kTool(MIMIC_DAEMON_TOOL);
#else
inline const fs::path kSamples(MIMIC_SAMPLES_DIR);
inline const fs::path kTool(kBuild / "firmware/tools/mimic");
#endif
// The tests' WatchdogSec: pings each 2 s; a thread still for 2 s stops them. Under a sanitizer
// (mimicd's own code 5-10 times slower, on a machine shared by several builds) a render turn of
// over 2 s was seen: 12 s there, so a slow frame is not judged a hang.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
inline constexpr std::chrono::seconds kWatchdogPeriod(12);
#else
inline constexpr std::chrono::seconds kWatchdogPeriod(4);
#endif

// The tests' appliance config: offscreen at 320x240, frames written (`display` adds [display]
// keys), the buttons on the GPIO stand-in's gpiochip0 with an LED, armadillo then diplodocus;
// `extra` is appended.
inline std::string kiosk_config(const std::string& display = "", const std::string& extra = "") {
  const std::string characters = (kSource / "configs" / "characters").string();
  return "solver = \"arap\"\n"
         "[display]\nbackend = \"surfaceless\"\nwidth = 320\nheight = 240\nfps = 30\n"
         "frames_dir = \"frames\"\n" +
         display +
         "[buttons]\nchip = \"gpiochip0\"\nled_line = 24\n"
         "[[buttons.button]]\nline = 17\naction = \"next_character\"\n"
         "long_action = \"previous_character\"\n"
         "[[buttons.button]]\nline = 27\naction = \"next_preset\"\n"
         "[[buttons.chord]]\nlines = [17, 27]\naction = \"installer_view\"\n"
         "[[character]]\nfile = \"" +
         characters +
         "/armadillo.toml\"\npresets = [\"mirror\", \"puppet\"]\n"
         "[[character]]\nfile = \"" +
         characters + "/diplodocus.toml\"\npresets = [\"pegasus\", \"neck\"]\n" + extra;
}

inline std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline int run_command(const std::string& command) {
  const int raw = std::system(command.c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

// A simulated recording of Boxing_Toes (300 frames, 10 s) with `extra` options of `mimic
// simulate`, made once in tests/daemon/NAME and shared (a folder made whole or not at all).
inline fs::path simulated(const std::string& name, const std::string& extra) {
  const fs::path dir = kBuild / "tests" / "daemon" / name;
  if (fs::exists(dir / "INDEX.txt")) return dir;
  const fs::path tmp = dir.string() + ".tmp." + std::to_string(::getpid());
  fs::remove_all(tmp);
  const std::string command =
      "'" + kTool.string() +
      "' simulate --bvh /usr/share/assimp/models/BVH/Boxing_Toes.bvh --frames 300 --clutter " +
      extra + " --out '" + tmp.string() + "' > '" + tmp.string() + ".log' 2>&1";
  if (run_command(command) != 0) return {};
  std::error_code ec;
  fs::rename(tmp, dir, ec);
  if (ec) fs::remove_all(tmp);
  return dir;
}

// The simulated visitor (10 s).
inline fs::path recording() {
  return simulated("visitor_10s", "--seed 1");
}

struct Daemon {
  pid_t pid = -1;
  fs::path log;
  Daemon() = default;
  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;
  Daemon(Daemon&& o) noexcept : pid(std::exchange(o.pid, -1)), log(std::move(o.log)) {}
  // A test that fails before it stopped mimicd (an ASSERT returns) does not leave it running:
  // it replays into attract mode and stays there, and one orphan was still writing frames into
  // the next run's folder. Killed and reaped here unless wait_exit already reaped it.
  ~Daemon() {
    if (pid > 0 && ::waitpid(pid, nullptr, WNOHANG) == 0) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, nullptr, 0);
    }
  }
};

// Starts mimicd with the environment of this process plus `env`. Everything the child needs is
// made before fork(): the test runs threads (Messages), and a child of a threaded process may
// only make async-signal-safe calls until it execs. (Under ASan, setenv's malloc in the child
// deadlocked on the allocator's lock that the notify thread held at the fork: an empty log and
// no exit, as if mimicd hung.)
inline Daemon start(const std::vector<std::string>& args,
                    const std::map<std::string, std::string>& env, const fs::path& log) {
  std::map<std::string, std::string> all;
  for (char** e = environ; *e; ++e) {
    const std::string entry(*e);
    const std::size_t eq = entry.find('=');
    if (eq != std::string::npos) all[entry.substr(0, eq)] = entry.substr(eq + 1);
  }
  if (!env.count("FAKENECT_PATH")) all.erase("FAKENECT_PATH");
  all.erase("WATCHDOG_PID");
  for (const auto& [k, v] : env) all[k] = v;
  std::vector<std::string> entries;
  for (const auto& [k, v] : all) entries.push_back(k + "=" + v);
  // WATCHDOG_PID is the child's own pid, written into this buffer in the child.
  std::string watchdog_pid = "WATCHDOG_PID=" + std::string(20, '\0');
  std::vector<char*> envp;
  for (auto& e : entries) envp.push_back(e.data());
  if (env.count("WATCHDOG_USEC")) envp.push_back(watchdog_pid.data());
  envp.push_back(nullptr);
  const std::string exe = (kBuild / "firmware/app/mimicd").string();
  std::vector<char*> argv{const_cast<char*>(exe.c_str())};
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const std::string log_path = log.string();

  Daemon d;
  d.log = log;
  d.pid = ::fork();
  if (d.pid == 0) {
    char digits[20];
    int n = 0;
    for (long pid = ::getpid(); pid > 0 && n < 20; pid /= 10)
      digits[n++] = static_cast<char>('0' + pid % 10);
    char* out = watchdog_pid.data() + 13;
    while (n > 0) *out++ = digits[--n];
    *out = '\0';
    const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    ::execve(exe.c_str(), argv.data(), envp.data());
    ::_exit(127);
  }
  return d;
}

// The exit status within `timeout`, or -1 (then the child is killed).
inline int wait_exit(pid_t pid, std::chrono::milliseconds timeout) {
  const auto end = Clock::now() + timeout;
  while (Clock::now() < end) {
    int raw = 0;
    if (::waitpid(pid, &raw, WNOHANG) == pid)
      return WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
  return -1;
}

// The messages of a notify socket, gathered on a thread of their own.
class Messages {
 public:
  explicit Messages(const fs::path& path) : socket_(path), thread_([this] { run(); }) {}
  ~Messages() {
    stop_ = true;
    thread_.join();
  }
  const fs::path& path() const { return socket_.path(); }
  std::vector<std::pair<double, std::string>> all() const {
    std::lock_guard lock(mutex_);
    return messages_;
  }
  // Seconds since the start until a message containing `what` (after `after` s), or -1.
  double wait_for(const std::string& what, std::chrono::seconds timeout, double after = 0) const {
    const auto end = Clock::now() + timeout;
    while (Clock::now() < end) {
      for (const auto& [t, m] : all())
        if (t >= after && m.find(what) != std::string::npos) return t;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return -1;
  }
  int count(const std::string& what, double from = 0, double to = 1e9) const {
    int n = 0;
    for (const auto& [t, m] : all()) n += t >= from && t <= to && m.find(what) != std::string::npos;
    return n;
  }
  double since_start() const {
    return std::chrono::duration<double>(Clock::now() - start_).count();
  }

 private:
  void run() {
    while (!stop_)
      if (auto m = socket_.receive(std::chrono::milliseconds(50))) {
        std::lock_guard lock(mutex_);
        messages_.emplace_back(since_start(), *m);
      }
  }
  NotifySocket socket_;
  Clock::time_point start_ = Clock::now();
  std::atomic<bool> stop_{false};
  mutable std::mutex mutex_;
  std::vector<std::pair<double, std::string>> messages_;
  std::thread thread_;
};

}  // namespace mimic::test
