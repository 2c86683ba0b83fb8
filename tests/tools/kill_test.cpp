// SIGKILL while a cache or a recording is written, at many points: `mimic bake` over an existing
// cache, `mimic-bake` (mimicd's bake into its state folder), `mimic simulate --force` over an
// existing recording and `mimic record` under fakenect. Each command runs whole once (the
// reference output and its timing), then 20 more times, each killed at another point spread over
// the write (the bakes: from the moment the temporary file appears to the exit; the recordings:
// over the whole run). After each kill what was there before is intact, or the new output is whole;
// nothing half-written is under a final name.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "firmware/capture/fakenect_dump.hpp"
#include "firmware/core/atomic_file.hpp"
#include "firmware/core/error.hpp"
#include "firmware/core/file_policy.hpp"

namespace mimic::test {
namespace {
namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

const fs::path kBuild(MIMIC_BINARY_DIR);
const fs::path kSamples(MIMIC_SAMPLES_DIR);
const fs::path kMimic = kBuild / "firmware/tools/mimic";
const fs::path kBakeProgram = kBuild / "firmware/app/mimic-bake";
constexpr int kKills = 20;

struct Child {
  pid_t pid = -1;
  Clock::time_point started;
};

// Starts `argv` with `env` added to this process's environment, its output into `log`. The
// strings are made before fork(): the child only calls async-signal-safe functions until exec.
Child spawn(const std::vector<std::string>& argv, const std::map<std::string, std::string>& env,
            const fs::path& log) {
  std::map<std::string, std::string> all;
  for (char** e = environ; *e; ++e) {
    const std::string entry(*e);
    const std::size_t eq = entry.find('=');
    if (eq != std::string::npos) all[entry.substr(0, eq)] = entry.substr(eq + 1);
  }
  for (const auto& [k, v] : env) all[k] = v;
  std::vector<std::string> entries;
  for (const auto& [k, v] : all) entries.push_back(k + "=" + v);
  std::vector<char*> envp, args;
  for (auto& e : entries) envp.push_back(e.data());
  envp.push_back(nullptr);
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const std::string log_path = log.string();
  Child c;
  c.started = Clock::now();
  c.pid = ::fork();
  if (c.pid == 0) {
    const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    ::execve(args[0], args.data(), envp.data());
    ::_exit(127);
  }
  return c;
}

// The exit status (128 + signal when killed); the child is killed after `timeout`.
int wait_exit(pid_t pid, std::chrono::seconds timeout = 120s) {
  const auto end = Clock::now() + timeout;
  int raw = 0;
  while (::waitpid(pid, &raw, WNOHANG) != pid) {
    if (Clock::now() > end) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &raw, 0);
      return -1;
    }
    std::this_thread::sleep_for(1ms);
  }
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
}

bool exited(pid_t pid, int& status) {
  int raw = 0;
  if (::waitpid(pid, &raw, WNOHANG) != pid) return false;
  status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
  return true;
}

// atomic_file's temporaries beside `out` (".NAME.tmp-XXXXXX").
std::vector<fs::path> temporaries(const fs::path& out) {
  std::vector<fs::path> found;
  const std::string prefix = "." + out.filename().string() + ".tmp-";
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(out.parent_path(), ec))
    if (e.path().filename().string().starts_with(prefix)) found.push_back(e.path());
  return found;
}

std::string bytes_of(const fs::path& p) {
  return read_regular_file(p, input_limit::cache);
}

class KillWhileWriting : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kSamples / "meshes" / "cow.off") ||
        !fs::exists(kSamples / "caches" / "diplodocus.cache"))
      GTEST_SKIP() << "no sample meshes and caches in " << kSamples << " (build sample_caches)";
    dir_ = kBuild / "tests" / "tools" / "kill" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }

  // A bake (argv writing `out`) run whole, then killed at 20 points from the appearance of its
  // temporary file to its exit. `before`: what `out` holds before each run (empty: no file).
  void kill_bakes(const std::vector<std::string>& argv, const fs::path& out,
                  const std::string& before) {
    auto restore = [&] {
      std::error_code ec;
      fs::remove(out, ec);
      for (const fs::path& t : temporaries(out)) fs::remove(t, ec);
      if (!before.empty()) write_file_atomic(out, before);
    };
    // The whole run: the reference bytes, and how long the write takes.
    restore();
    Child c = spawn(argv, {}, dir_ / "whole.log");
    Clock::time_point write_start{};
    int status = -1;
    while (!exited(c.pid, status)) {
      if (write_start == Clock::time_point{} && !temporaries(out).empty())
        write_start = Clock::now();
      std::this_thread::sleep_for(100us);
    }
    ASSERT_EQ(status, 0) << read_file(dir_ / "whole.log");
    ASSERT_NE(write_start, Clock::time_point{}) << "never saw the temporary file";
    const auto write_time = Clock::now() - write_start;
    const std::string complete = bytes_of(out);
    ASSERT_NE(complete, before);
    int old = 0, whole = 0, killed = 0, leftovers = 0;
    for (int k = 0; k < kKills; ++k) {
      restore();
      c = spawn(argv, {}, dir_ / "killed.log");
      // Wait for the write to begin, then k / 20 of its time more. A child reaped here (it ended
      // first) is not killed: its pid may be another process's by now.
      bool ended = false;
      while (temporaries(out).empty() && !(ended = exited(c.pid, status)))
        std::this_thread::sleep_for(100us);
      if (!ended) {
        std::this_thread::sleep_for(write_time * k / kKills);
        ::kill(c.pid, SIGKILL);  // a zombie at worst: not reaped yet
        killed += wait_exit(c.pid) == 128 + SIGKILL;
      }
      std::error_code ec;
      if (!fs::exists(out, ec)) {
        EXPECT_TRUE(before.empty()) << "kill " << k << ": the old cache is gone";
        ++old;
      } else {
        const std::string now = bytes_of(out);
        EXPECT_TRUE(now == before || now == complete)
            << "kill " << k << ": " << out << " is neither the old cache nor the new one ("
            << now.size() << " bytes)";
        old += now == before;
        whole += now == complete;
      }
      leftovers += static_cast<int>(temporaries(out).size());
    }
    // Killed at the very start and after the rename: both outcomes seen, the kills spread over
    // the write.
    // Most land in the write (seen: 13 to 20 of 20 at load 2 to 8); the rest after the rename.
    EXPECT_GE(killed, kKills / 4) << "most kills came after the exit: the spread is wrong";
    EXPECT_GT(old, 0) << "no kill came before the rename";
    std::printf(
        "%d kills during the write of %s (%.0f ms): %d left the old file, %d the new one, "
        "%d left a temporary beside it\n",
        killed, out.filename().c_str(),
        std::chrono::duration<double, std::milli>(write_time).count(), old, whole, leftovers);
  }

  // A recording (argv writing the dump `out`) run whole, then killed at 20 points spread over
  // its run time. After each kill `out` is a valid dump (every file INDEX.txt lists is whole) or
  // has no INDEX.txt yet; `check` adds the command's own checks.
  void kill_recordings(const std::vector<std::string>& argv,
                       const std::map<std::string, std::string>& env, const fs::path& out,
                       const std::function<void()>& prepare,
                       const std::function<void(int)>& check) {
    prepare();
    Child c = spawn(argv, env, dir_ / "whole.log");
    ASSERT_EQ(wait_exit(c.pid), 0) << read_file(dir_ / "whole.log");
    const auto run_time = Clock::now() - c.started;
    const int frames = capture::validate_dump(out).depth_count();
    ASSERT_GT(frames, 0);
    int killed = 0;
    for (int k = 0; k < kKills; ++k) {
      prepare();
      c = spawn(argv, env, dir_ / "killed.log");
      std::this_thread::sleep_for(run_time * (k + 1) / (kKills + 1));
      ::kill(c.pid, SIGKILL);
      killed += wait_exit(c.pid) == 128 + SIGKILL;
      if (fs::exists(out / "INDEX.txt")) {
        try {
          const capture::DumpIndex index = capture::validate_dump(out);
          EXPECT_LE(index.depth_count(), frames);
        } catch (const Error& e) {
          ADD_FAILURE() << "kill " << k << ": " << e.what();
        }
      }
      check(k);
    }
    EXPECT_GE(killed, kKills / 4) << "most kills came after the exit: the load changed?";
    std::printf("%d kills over %.0f ms of %s\n", killed,
                std::chrono::duration<double, std::milli>(run_time).count(), argv[1].c_str());
  }

  fs::path dir_;
};

// `mimic bake -o` over another cache: the old cache or the new one, never a part.
TEST_F(KillWhileWriting, MimicBakeLeavesTheOldCacheOrTheNewOne) {
  const fs::path out = dir_ / "cow.cache";
  kill_bakes({kMimic.string(), "bake", (kSamples / "meshes/cow.off").string(), "-o", out.string()},
             out, bytes_of(kSamples / "caches/diplodocus.cache"));
}

// mimicd's bake (the program it runs into its state folder, killed as systemd kills the unit's
// processes): no cache, or the whole one. (What a killed bake leaves beside it is removed by the
// next bake: Caches.ATemporaryAKilledBakeLeftIsRemoved.)
TEST_F(KillWhileWriting, TheDaemonsBakeLeavesNoCacheOrAWholeOne) {
  const fs::path out = dir_ / "caches" / "cow.cache";
  fs::create_directories(out.parent_path());
  kill_bakes({kBakeProgram.string(), (kSamples / "meshes/cow.off").string(), out.string()}, out,
             "");
}

// `mimic simulate --force` over an older recording: a valid dump after every kill, and never the
// older recording's truth.csv beside the new frames.
TEST_F(KillWhileWriting, MimicSimulateLeavesAValidDumpAndNoStaleTruth) {
  const fs::path out = dir_ / "recording";
  const std::vector<std::string> base{
      kMimic.string(), "simulate", "--bvh", "/usr/share/assimp/models/BVH/Boxing_Toes.bvh",
      "--frames",      "40",       "--out", out.string(),
      "--force"};
  if (!fs::exists(base[3])) GTEST_SKIP() << "no " << base[3] << " (assimp-testmodels)";
  // The older recording: another seed and length, so its truth differs.
  std::vector<std::string> older = base;
  older[5] = "30";
  older.insert(older.end(), {"--seed", "7"});
  const Child c = spawn(older, {}, dir_ / "older.log");
  ASSERT_EQ(wait_exit(c.pid), 0) << read_file(dir_ / "older.log");
  const fs::path saved = dir_ / "older";
  fs::remove_all(saved);
  fs::copy(out, saved);
  const std::string older_truth = read_file(saved / "truth.csv");
  kill_recordings(
      base, {}, out,
      [&] {
        fs::remove_all(out);
        fs::copy(saved, out);
      },
      [&](int k) {
        if (fs::exists(out / "truth.csv")) {
          const bool older_dump = fs::exists(out / "INDEX.txt") &&
                                  read_file(out / "INDEX.txt") == read_file(saved / "INDEX.txt");
          EXPECT_TRUE(older_dump || read_file(out / "truth.csv") != older_truth)
              << "kill " << k << ": the older recording's truth.csv beside new frames";
        }
      });
}

// `mimic record` under fakenect (a recording replayed as the Kinect): a valid dump after each kill.
TEST_F(KillWhileWriting, MimicRecordLeavesAValidDump) {
  const fs::path source = dir_ / "source";
  {
    capture::DumpWriter w(source);
    for (int k = 0; k < 60; ++k)
      w.add_depth(
          1.0 + k / 30.0, static_cast<std::uint32_t>(k),
          std::vector<std::uint16_t>(capture::kDepthPixels, static_cast<std::uint16_t>(600 + k)));
    w.finish();
  }
  const fs::path out = dir_ / "recorded";
  kill_recordings(
      {kMimic.string(), "record", out.string()},
      {{"FAKENECT_PATH", source.string()},
       {"LD_LIBRARY_PATH", MIMIC_FAKENECT_DIR},
       {"MIMIC_FAKENECT_DIR", MIMIC_FAKENECT_DIR}},
      out, [&] { fs::remove_all(out); }, [](int) {});
}

}  // namespace
}  // namespace mimic::test
