// mimicd's long run (issue 13): 100,000 depth frames (about an hour of kiosk time at 30 Hz)
// replayed under fakenect faster than real time, with visitors entering and leaving, scripted
// button presses (the libgpiod stand-in) all along and, at the end of the dump, a lost device
// (fakenect's "No more lines"). After a warm-up in which every character and preset was shown
// and the installer view turned on and off, mimicd's resident memory grows by no more than 2 MB,
// and its numbers of open files and of threads do not grow; sampled from /proc/PID/status and
// /proc/PID/fd twice a second.
//
// The long dump is an honest replay of a short one: INDEX.txt lists 100,000 depth frames (and
// their accelerometer readings) whose names are hard links to a simulated visitor's files and to
// an empty room's (the same scene with the body 8 m away, out of the Kinect's range), with
// wall-clock times 2 ms apart instead of 33, so fakenect plays it in about 200 s. Label "slow":
// the Release phase of CI runs it, the sanitizer and cross phases leave it out.
#include <dirent.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "firmware/capture/fakenect_dump.hpp"
#include "firmware/core/atomic_file.hpp"
#include "tests/daemon/mimicd_support.hpp"

namespace mimic::test {
namespace {
using namespace std::chrono_literals;
using ::testing::HasSubstr;
using ::testing::Not;

constexpr int kFrames = 100000;
constexpr double kSpacing = 0.002;  // s between depth frames in the long dump (30 Hz: 0.0333)
// Entering and leaving: this many frames of the visitor, then of the empty room (at 2 ms a frame,
// 0.8 s: longer than the kiosk's lost_seconds, so each visit ends in attract mode).
constexpr int kVisitorRun = 600, kEmptyRun = 400;

struct Sample {
  double t = 0;  // s after READY
  std::uint64_t rss = 0;
  int threads = 0, fds = 0;
  std::string files;  // what the open files are, a line each (told when their count grew)
};

// VmRSS and Threads from /proc/PID/status, the entries of /proc/PID/fd; false once it is gone.
bool sample(pid_t pid, Sample& s) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  if (!in) return false;
  for (std::string line; std::getline(in, line);) {
    std::istringstream words(line.substr(line.find(':') + 1));
    if (line.starts_with("VmRSS:")) {
      std::uint64_t kb = 0;
      words >> kb;
      s.rss = kb * 1024;
    } else if (line.starts_with("Threads:")) {
      words >> s.threads;
    }
  }
  DIR* dir = ::opendir(("/proc/" + std::to_string(pid) + "/fd").c_str());
  if (!dir) return false;
  s.fds = 0;
  s.files.clear();
  const fs::path fd_dir = "/proc/" + std::to_string(pid) + "/fd";
  while (const dirent* e = ::readdir(dir)) {
    if (e->d_name[0] == '.') continue;
    ++s.fds;
    std::error_code ec;
    s.files +=
        std::string(e->d_name) + " " + fs::read_symlink(fd_dir / e->d_name, ec).string() + "\n";
  }
  ::closedir(dir);
  return s.rss > 0;
}

// The depth (and accelerometer) entries of a short dump, in order.
std::vector<std::vector<capture::DumpEntry>> frames_of(const fs::path& dir) {
  std::vector<std::vector<capture::DumpEntry>> frames;
  std::vector<capture::DumpEntry> pending;
  for (const capture::DumpEntry& e : capture::read_dump_index(dir).entries) {
    pending.push_back(e);
    if (e.type == 'd') {
      frames.push_back(pending);
      pending.clear();
    }
  }
  return frames;
}

// The long dump in `out`: kFrames depth frames, runs of the visitor and of the empty room, each
// entry a hard link to the short recording's file under a name with the new wall-clock time.
void write_long_dump(const fs::path& visitor, const fs::path& empty, const fs::path& out) {
  fs::remove_all(out);
  fs::create_directories(out);
  const auto a = frames_of(visitor), b = frames_of(empty);
  ASSERT_FALSE(a.empty());
  ASSERT_FALSE(b.empty());
  std::string index;
  index.reserve(static_cast<std::size_t>(kFrames) * 70);
  std::size_t next_a = 0, next_b = 0;
  for (int k = 0; k < kFrames; ++k) {
    const bool in_visit = k % (kVisitorRun + kEmptyRun) < kVisitorRun;
    const fs::path& from = in_visit ? visitor : empty;
    const auto& frame = in_visit ? a[next_a++ % a.size()] : b[next_b++ % b.size()];
    const double wall = 1000.0 + k * kSpacing;
    for (const capture::DumpEntry& e : frame) {
      const std::string name =
          capture::dump_file_name(e.type, wall, static_cast<std::uint32_t>(k) * 2000000u);
      fs::create_hard_link(from / e.file, out / name);
      index += name + "\n";
    }
  }
  write_file_atomic(out / "INDEX.txt", index);
}

// The largest of a field over the samples in [from, to).
template <typename Field>
auto largest(const std::vector<Sample>& samples, double from, double to, Field field) {
  decltype(field(samples.front())) most = 0;
  for (const Sample& s : samples)
    if (s.t >= from && s.t < to) most = std::max(most, field(s));
  return most;
}

// The count a field holds most of the time over the samples in [from, to) (their median): a file
// open only while it is read (a frame's PNG, the dump's next file, INDEX.txt at a retry) or a
// thread only while it runs does not count; one left open raises every sample after it.
int steady(const std::vector<Sample>& samples, double from, double to,
           int (*field)(const Sample&)) {
  std::vector<int> v;
  for (const Sample& s : samples)
    if (s.t >= from && s.t < to) v.push_back(field(s));
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// The open files of the sample with the most in [from, to).
std::string most_files(const std::vector<Sample>& samples, double from, double to) {
  const Sample* most = nullptr;
  for (const Sample& s : samples)
    if (s.t >= from && s.t < to && (!most || s.fds > most->fds)) most = &s;
  return most ? most->files : "";
}

TEST(SoakTest, HundredThousandFramesWithVisitorsButtonsAndAnUnplug) {
  if (!fs::exists(kSamples / "caches" / "diplodocus.cache"))
    GTEST_SKIP() << "no sample caches in " << kSamples << " (build sample_caches)";
  const fs::path dir = kBuild / "tests" / "daemon" / "soak";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path visitor = recording();
  ASSERT_FALSE(visitor.empty()) << "mimic simulate failed: see " << kBuild / "tests/daemon";
  const fs::path empty = simulated("empty_room_10s", "--seed 2 --distance 8");
  ASSERT_FALSE(empty.empty()) << "mimic simulate failed: see " << kBuild / "tests/daemon";
  const fs::path dump = dir / "long";
  write_long_dump(visitor, empty, dump);
  if (HasFatalFailure()) return;

  // The appliance of test_mimicd: two characters with two presets each, 320x240 offscreen, a
  // frame in 20 written (frames.csv says how far the replay got), the buttons with an LED.
  write_file_atomic(dir / "mimic.toml", kiosk_config("frames_every = 20\n"));
  // A press every 2.5 s for the whole run, in a cycle of four: next character, next preset, a
  // long press (previous character), the chord (installer view on, then off at the next cycle);
  // with contact bounce.
  std::string script = "chip gpiochip0 lines 32\nbounce 3 1\n";
  for (int i = 0; i < 160; ++i) {
    const int at = 2000 + 2500 * i;
    switch (i % 4) {
      case 0:
        script += "press " + std::to_string(at) + " 17 120\n";
        break;
      case 1:
        script += "press " + std::to_string(at) + " 27 120\n";
        break;
      case 2:
        script += "press " + std::to_string(at) + " 17 1500\n";
        break;
      default:
        script += "press " + std::to_string(at) + " 17 300\npress " + std::to_string(at + 40) +
                  " 27 260\n";
    }
  }
  write_file_atomic(dir / "buttons.txt", script);

  Messages notify(dir / "notify");
  std::map<std::string, std::string> env{
      {"MIMIC_SAMPLES", kSamples.string()},
      {"MIMIC_CACHE", (kSamples / "caches").string()},
      {"NOTIFY_SOCKET", notify.path().string()},
      {"WATCHDOG_USEC", std::to_string(kWatchdogPeriod.count() * 1'000'000)},
      {"FAKENECT_PATH", dump.string()},
      {"LD_LIBRARY_PATH", std::string(MIMIC_FAKENECT_DIR) + ":" + MIMIC_GPIOD_STANDIN_DIR},
      {"MIMIC_GPIO_SCRIPT", (dir / "buttons.txt").string()},
      {"MIMIC_GPIO_RECORD", (dir / "led.txt").string()}};
  const Daemon d = start({"--config", (dir / "mimic.toml").string(), "--state-dir",
                          (dir / "state").string(), "--stats", (dir / "stats.json").string()},
                         env, dir / "mimicd.log");
  const double ready = notify.wait_for("READY=1", 120s);
  ASSERT_GE(ready, 0) << read(d.log);

  const auto first_after = [&notify](const std::string& what, double after) {
    for (const auto& [t, m] : notify.all())
      if (t >= after && m.find(what) != std::string::npos) return t;
    return -1.0;
  };
  // Sampled until the dump ends (the lost device: attract mode) and 10 s after.
  std::vector<Sample> samples;
  double unplugged = -1;
  const auto give_up = Clock::now() + 720s;
  while (Clock::now() < give_up) {
    Sample s;
    s.t = notify.since_start() - ready;
    if (!sample(d.pid, s)) break;
    samples.push_back(s);
    // The STATUS line says "no Kinect" until the first frame too: the unplug is its first
    // "no Kinect" after a visitor was followed.
    if (unplugged < 0) {
      const double came = first_after("a visitor", ready);
      if (came >= 0 && first_after("no Kinect", came) >= 0) unplugged = s.t;
    }
    if (unplugged >= 0 && s.t > unplugged + 10) break;
    std::this_thread::sleep_for(500ms);
  }
  const auto term = Clock::now();
  ::kill(d.pid, SIGTERM);
  EXPECT_EQ(wait_exit(d.pid, 5s), 0) << read(d.log);
  EXPECT_LT(Clock::now() - term, 1s);
  const std::string log = read(d.log);
  ASSERT_GE(unplugged, 0) << "the replay did not end within 720 s; the log:\n" << log;

  // The whole dump was played and followed: fakenect read INDEX.txt to its end ("No more
  // lines"), the frames written came from all along it, the visitor came and went many times,
  // every kind of press was acted on, no thread stalled.
  EXPECT_THAT(log, HasSubstr("No more lines"));
  std::ifstream csv(dir / "frames" / "frames.csv");
  long last_sequence = 0;
  for (std::string line; std::getline(csv, line);) {
    std::istringstream fields(line);
    std::string file, presented, sequence;
    std::getline(fields, file, ',');
    std::getline(fields, presented, ',');
    std::getline(fields, sequence, ',');
    if (file != "file") last_sequence = std::max(last_sequence, std::stol(sequence));
  }
  EXPECT_GT(last_sequence, kFrames * 9 / 10) << "frames.csv's depth frames end early";
  int visits = 0;
  for (std::size_t at = 0; (at = log.find("a visitor in front", at)) != std::string::npos; ++at)
    ++visits;
  EXPECT_GT(visits, kFrames / (kVisitorRun + kEmptyRun) / 2) << log.substr(0, 4000);
  for (const char* said : {"button line 17 short: next_character", "line 27 short: next_preset",
                           "line 17 long: previous_character", "installer view on",
                           "installer view off", "now diplodocus / neck", "SIGTERM: stopping"})
    EXPECT_THAT(log, HasSubstr(said));
  EXPECT_THAT(log, Not(HasSubstr("has not moved"))) << "a thread was taken for stalled";

  // After the warm-up (every character, preset and the installer view shown: the first 30 s),
  // the resident set of the last 30 s before the unplug is within 2 MB of the 30 s after the
  // warm-up's, and the files and threads open most of the time then are no more than then; in
  // attract mode after the unplug as well.
  constexpr double kWarmup = 30, kWindow = 30;
  ASSERT_GT(unplugged, kWarmup + 2 * kWindow) << "the replay was too short to judge";
  const auto rss = [](const Sample& s) { return s.rss; };
  using Count = int (*)(const Sample&);
  const Count fds = [](const Sample& s) { return s.fds; };
  const Count threads = [](const Sample& s) { return s.threads; };
  const std::uint64_t rss_early = largest(samples, kWarmup, kWarmup + kWindow, rss);
  const std::uint64_t rss_late = largest(samples, unplugged - kWindow, unplugged, rss);
  const std::uint64_t rss_after = largest(samples, unplugged, 1e9, rss);
  const double mb = 1.0 / (1 << 20);
  RecordProperty("rss_early_MB", std::to_string(static_cast<double>(rss_early) * mb));
  RecordProperty("rss_late_MB", std::to_string(static_cast<double>(rss_late) * mb));
  std::printf(
      "soak: %zu samples, unplug at %.0f s after READY; peak RSS %.1f MB after warm-up, "
      "%.1f MB before the unplug, %.1f MB after it; fds %d / %d / %d; threads %d / %d / "
      "%d\n",
      samples.size(), unplugged, static_cast<double>(rss_early) * mb,
      static_cast<double>(rss_late) * mb, static_cast<double>(rss_after) * mb,
      largest(samples, kWarmup, kWarmup + kWindow, fds),
      largest(samples, unplugged - kWindow, unplugged, fds), largest(samples, unplugged, 1e9, fds),
      largest(samples, kWarmup, kWarmup + kWindow, threads),
      largest(samples, unplugged - kWindow, unplugged, threads),
      largest(samples, unplugged, 1e9, threads));
  EXPECT_LE(rss_late, rss_early + (2u << 20)) << "resident memory grew over the run";
  EXPECT_LE(rss_after, rss_early + (2u << 20)) << "resident memory grew after the unplug";
  // Files and threads: their steady count (see steady()), the most seen printed above.
  for (const auto& [what, field] : {std::pair{"open files", fds}, std::pair{"threads", threads}}) {
    const int early = steady(samples, kWarmup, kWarmup + kWindow, field);
    EXPECT_LE(steady(samples, unplugged - kWindow, unplugged, field), early)
        << what << "; early:\n"
        << most_files(samples, kWarmup, kWarmup + kWindow) << "late:\n"
        << most_files(samples, unplugged - kWindow, unplugged);
    EXPECT_LE(steady(samples, unplugged, 1e9, field), early)
        << what << " after the unplug; early:\n"
        << most_files(samples, kWarmup, kWarmup + kWindow) << "after:\n"
        << most_files(samples, unplugged, 1e9);
  }
}

}  // namespace
}  // namespace mimic::test
