// mimicd end to end, as the board runs it but with this machine's stand-ins: libfreenect's fakenect
// replays a simulated visitor (`mimic simulate`), the libgpiod stand-in presses scripted buttons,
// the offscreen surface draws (frames written to a folder), and a test notify socket plays
// systemd. Checked: READY, STATUS and WATCHDOG on the socket; frames in which the character
// follows the visitor and switches character at the button press (on the pictures: the two
// characters' colours) and preset (the pose back at rest); the LED's writes; the end of the
// recording (a lost device) turning to attract mode; SIGHUP with a bad config keeping the running
// one; SIGTERM clean within a second; a bad config at start (exit 78); no GPIO chip or a busy
// line (runs without buttons); a missing cache (baked into the state folder); a stalled thread
// (no more watchdog pings). Faults, each on a recording edited from the simulated visitor: the
// Kinect unplugged and back, a stalled replay, a burst of frames, garbage frames; the display
// absent at start or its backend failing.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "firmware/capture/fakenect_dump.hpp"
#include "firmware/core/atomic_file.hpp"
#include "firmware/render/image.hpp"
#include "firmware/render/image_compare.hpp"
#include "firmware/render/png.hpp"
#include "tests/daemon/mimicd_support.hpp"

namespace mimic::test {
namespace {
using namespace std::chrono_literals;
using ::testing::HasSubstr;
using ::testing::Not;

// The first two characters of the test's appliance: the armadillo (brown) and the diplodocus
// (green), told apart on a frame by the colour of its saturated pixels.
enum class Seen { armadillo, diplodocus, neither };
Seen character_in(const render::Image& img) {
  int brown = 0, green = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const int r = img.at(x, y, 0), g = img.at(x, y, 1), b = img.at(x, y, 2);
      if (r > g + 25 && g > b) ++brown;
      if (g > r + 12 && g > b + 12) ++green;
    }
  const int total = img.width * img.height;
  if (brown > total / 100 && brown > 4 * green) return Seen::armadillo;
  if (green > total / 100 && green > 4 * brown) return Seen::diplodocus;
  return Seen::neither;
}

struct FrameRow {
  std::string file;
  long presented = 0, sequence = 0;
  int character = 0, preset = 0;
  std::string mode;
  bool from_depth = false;
  double time_ms = 0;  // after the first frame
};

std::vector<FrameRow> frames_csv(const fs::path& dir) {
  std::vector<FrameRow> rows;
  std::ifstream in(dir / "frames.csv");
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::istringstream s(line);
    FrameRow r;
    std::string field;
    std::getline(s, r.file, ',');
    std::getline(s, field, ',');
    r.presented = std::stol(field);
    std::getline(s, field, ',');
    r.sequence = std::stol(field);
    std::getline(s, field, ',');
    r.character = std::stoi(field);
    std::getline(s, field, ',');
    r.preset = std::stoi(field);
    std::getline(s, r.mode, ',');
    std::getline(s, field, ',');
    r.from_depth = field == "1";
    std::getline(s, field, ',');
    r.time_ms = std::stod(field);
    rows.push_back(r);
  }
  return rows;
}

// A recording made from another, entry by entry: each kept file hard-linked (no copy of 180 MB),
// a replaced one written anew, every wall-clock time as the edit set it. Faults are edits: a gap
// entry (the Kinect unplugged, fakenect_dump.hpp), a shift of the later wall-clock times (a stall,
// or a return after an unplug), times 1 ms apart (a burst), frames of garbage.
struct DumpEntry {
  char type = 'd';
  double wallclock = 0;
  std::uint32_t timestamp = 0;
  fs::path source;    // the file to link; empty: `bytes`
  std::string bytes;  // the file's contents when `source` is empty
};

std::vector<DumpEntry> dump_entries(const fs::path& dir) {
  std::vector<DumpEntry> out;
  for (const capture::DumpEntry& e : capture::read_dump_index(dir).entries)
    out.push_back({e.type, e.wallclock, e.timestamp, dir / e.file, {}});
  return out;
}

// The position of depth frame k among `entries`.
std::size_t depth_entry(const std::vector<DumpEntry>& entries, int k) {
  for (std::size_t i = 0; i < entries.size(); ++i)
    if (entries[i].type == 'd' && k-- == 0) return i;
  ADD_FAILURE() << "no depth frame " << k;
  return entries.size();
}

// Every entry from `from` on `seconds` later.
void shift_from(std::vector<DumpEntry>& entries, std::size_t from, double seconds) {
  for (std::size_t i = from; i < entries.size(); ++i) entries[i].wallclock += seconds;
}

void write_dump(const fs::path& dir, const std::vector<DumpEntry>& entries) {
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string index;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const DumpEntry& e = entries[i];
    // The position in the name keeps names apart when an edit gives two entries one time.
    const std::string name =
        capture::dump_file_name(e.type, e.wallclock, static_cast<std::uint32_t>(i));
    if (!e.source.empty())
      fs::create_hard_link(e.source, dir / name);
    else
      write_file_atomic(dir / name, e.bytes);
    index += name + "\n";
  }
  write_file_atomic(dir / "INDEX.txt", index);
  capture::validate_dump(dir);  // what the adapter checks before fakenect plays it
}

// Around a fault that starts with depth frame `k` (its sequence number): the time frames.csv first
// shows the last depth frame before it, and the first from it on (-1 when none). A row's sequence
// is the depth frame its pose comes from, held between depth frames: the render draws only the
// newest packet, so the one that brought a depth frame may be skipped for the next clocked one.
// Presentation times: on this machine's loaded llvmpipe a frame is drawn 150-700 ms after the one
// before.
std::pair<double, double> around_frame(const std::vector<FrameRow>& rows, long k) {
  long last = 0;
  for (const FrameRow& r : rows)
    if (r.sequence < k) last = std::max(last, r.sequence);
  double before = -1, from = -1;
  for (const FrameRow& r : rows) {
    if (last > 0 && r.sequence == last && before < 0) before = r.time_ms;
    if (r.sequence >= k && from < 0) from = r.time_ms;
  }
  return {before, from};
}

// The mode of frames.csv's last whole line (the file grows while mimicd runs), or "".
std::string last_mode(const fs::path& dir) {
  std::string text = read(dir / "frames.csv");
  const std::size_t end = text.rfind('\n');
  if (end == std::string::npos) return "";
  text.resize(end);
  const std::size_t begin = text.rfind('\n');
  if (begin == std::string::npos) return "";  // only the header
  std::istringstream s(text.substr(begin + 1));
  std::string field;
  for (int k = 0; k < 6; ++k) std::getline(s, field, ',');
  return field;
}

// The median time between presentations: a mode change made while a frame is being drawn shows
// in the next one (on this loaded machine's llvmpipe 150-450 ms; on the board's GPU 33 ms).
double median_interval(const std::vector<FrameRow>& rows) {
  std::vector<double> v;
  for (std::size_t i = 1; i < rows.size(); ++i) v.push_back(rows[i].time_ms - rows[i - 1].time_ms);
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// The first row at or after `from` ms in `mode`; its time, or -1.
double first_in_mode(const std::vector<FrameRow>& rows, double from, const std::string& mode) {
  for (const FrameRow& r : rows)
    if (r.time_ms >= from && r.mode == mode) return r.time_ms;
  return -1;
}

std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = 0; (at = text.find(what, at)) != std::string::npos; at += what.size()) ++n;
  return n;
}

class MimicdTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kSamples / "caches" / "diplodocus.cache"))
      GTEST_SKIP() << "no sample caches in " << kSamples
                   << " (build sample_caches; under TSan the release preset's)";
    dir_ = kBuild / "tests" / "daemon" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }

  // The test's appliance: the armadillo and the diplodocus (each with two presets), offscreen
  // 320x240 frames to a folder, the buttons of configs/mimic.toml with an LED.
  fs::path write_config(const std::string& extra = "", const std::string& display = "") {
    write_file_atomic(dir_ / "mimic.toml", kiosk_config(display, extra));
    return dir_ / "mimic.toml";
  }

  // The real libfreenect (no Kinect on this machine: "no Kinect attached") and the libgpiod
  // stand-in. (Under fakenect a folder it cannot play is refused by the Kinect adapter before
  // fakenect sees it: ReplayWithoutIndexAttracts.)
  std::map<std::string, std::string> environment(const fs::path& socket) {
    return {{"MIMIC_SAMPLES", kSamples.string()},
            {"MIMIC_CACHE", (kSamples / "caches").string()},
            {"NOTIFY_SOCKET", socket.string()},
            {"WATCHDOG_USEC", std::to_string(kWatchdogPeriod.count() * 1'000'000)},
            {"LD_LIBRARY_PATH", MIMIC_GPIOD_STANDIN_DIR},
            {"MIMIC_GPIO_RECORD", (dir_ / "led.txt").string()}};
  }
  // ... and with fakenect first on the library path replaying `recording` instead.
  static void replay(std::map<std::string, std::string>& env, const fs::path& recording) {
    env["FAKENECT_PATH"] = recording.string();
    env["LD_LIBRARY_PATH"] = std::string(MIMIC_FAKENECT_DIR) + ":" + env["LD_LIBRARY_PATH"];
  }

  // Replays `dump` in mimicd until its end (the Kinect said lost `losses` times in the journal:
  // a gap or a stall before the end makes 2) and attract mode's first frame is written, and a
  // second more, then stops it; its frames.csv rows. `notify` gets the socket's messages. The
  // journal, not STATUS, counts the losses: STATUS goes when it changed, at most once a second,
  // and on a loaded machine a visitor's return between two losses can be shorter.
  std::vector<FrameRow> run_replay(const fs::path& dump, Messages& notify, int losses = 1) {
    const fs::path config = write_config();
    auto env = environment(notify.path());
    replay(env, dump);
    const Daemon d = start({"--config", config.string(), "--state-dir", (dir_ / "state").string(),
                            "--stats", (dir_ / "stats.json").string()},
                           env, dir_ / "mimicd.log");
    const double ready = notify.wait_for("READY=1", 90s);
    EXPECT_GE(ready, 0) << read(d.log);
    auto lost = [&] {
      const std::string log = read(d.log);
      int n = 0;
      for (std::size_t at = log.find("kinect: lost"); at != std::string::npos;
           at = log.find("kinect: lost", at + 1))
        ++n;
      return n;
    };
    for (int i = 0; i < 480 && ready >= 0 && lost() < losses; ++i)
      std::this_thread::sleep_for(250ms);
    EXPECT_GE(lost(), losses) << read(d.log);
    for (int i = 0; i < 60 && last_mode(dir_ / "frames") != "attract"; ++i)
      std::this_thread::sleep_for(250ms);
    std::this_thread::sleep_for(1s);
    ::kill(d.pid, SIGTERM);
    EXPECT_EQ(wait_exit(d.pid, 5s), 0) << "mimicd did not stop cleanly:\n" << read(d.log);
    return frames_csv(dir_ / "frames");
  }

  fs::path dir_;
};

TEST_F(MimicdTest, FollowsSwitchesReloadsAndStops) {
  const fs::path rec = recording();
  ASSERT_FALSE(rec.empty()) << "mimic simulate failed: see " << kBuild / "tests/daemon";
  const fs::path config = write_config();
  // A short press of the character button at 2 s, of the preset button at 4 s (after the buttons
  // opened: the kiosk's first frame), with contact bounce. A short press fires on its release.
  write_file_atomic(dir_ / "buttons.txt",
                    "chip gpiochip0 lines 32\nbounce 3 1\npress 2000 17 120\npress 4000 27 120\n");
  constexpr double kCharacterPress = 2120, kPresetPress = 4120;  // ms: the releases
  Messages notify(dir_ / "notify");
  auto env = environment(notify.path());
  replay(env, rec);
  env["MIMIC_GPIO_SCRIPT"] = (dir_ / "buttons.txt").string();
  const Daemon d = start({"--config", config.string(), "--state-dir", (dir_ / "state").string(),
                          "--stats", (dir_ / "stats.json").string()},
                         env, dir_ / "mimicd.log");
  const double ready = notify.wait_for("READY=1", 90s);
  ASSERT_GE(ready, 0) << read(d.log);
  // READY is the first message (systemd arms the watchdog there: no ping before it), with the
  // status line.
  EXPECT_THAT(notify.all().front().second, HasSubstr("READY=1\nSTATUS=armadillo / mirror"));
  // The visitor is followed; the recording plays 10 s, then fakenect says no more (a lost
  // device): attract mode.
  const double visitor = notify.wait_for("a visitor", 60s, ready);
  ASSERT_GE(visitor, 0) << read(d.log);
  const double attract = notify.wait_for("no Kinect", 60s, visitor);
  EXPECT_GE(attract, 0) << read(d.log);
  std::this_thread::sleep_for(1500ms);

  // SIGHUP with a configuration that reads but fails the checks: refused, the kiosk goes on.
  const std::string good = read(config);
  std::string bad = good;
  const std::size_t fps = bad.find("fps = 30\n");
  ASSERT_NE(fps, std::string::npos) << good;
  bad.replace(fps, 9, "fps = 1000\n");
  write_file_atomic(config, bad);
  const double before_hup = notify.since_start();
  ::kill(d.pid, SIGHUP);
  const double reloaded = notify.wait_for("READY=1", 30s, before_hup);
  EXPECT_GE(reloaded, 0) << read(d.log);
  EXPECT_GE(notify.count("RELOADING=1", before_hup), 1);
  EXPECT_GE(notify.wait_for("WATCHDOG=1", 3 * kWatchdogPeriod, reloaded), 0)
      << "no pings after a reload";
  EXPECT_EQ(::kill(d.pid, 0), 0) << "mimicd died after a bad reload:\n" << read(d.log);
  const double before_term = notify.since_start();

  // SIGTERM: clean, within a second.
  const auto term = Clock::now();
  ::kill(d.pid, SIGTERM);
  EXPECT_EQ(wait_exit(d.pid, 5s), 0) << read(d.log);
  EXPECT_LT(Clock::now() - term, 1s);
  const std::string log = read(d.log);
  EXPECT_THAT(log, HasSubstr("reload refused, the running configuration stays"));
  EXPECT_THAT(log, HasSubstr("'fps' is 1000"));
  EXPECT_THAT(log, HasSubstr("button line 17 short: next_character"));
  EXPECT_THAT(log, HasSubstr("now diplodocus / pegasus"));
  EXPECT_THAT(log, HasSubstr("button line 27 short: next_preset"));
  EXPECT_THAT(log, HasSubstr("now diplodocus / neck"));
  EXPECT_THAT(log, HasSubstr("SIGTERM: stopping"));
  EXPECT_THAT(log, Not(HasSubstr("has not moved"))) << "a thread was taken for stalled";
  EXPECT_GE(notify.count("STOPPING=1"), 1);

  // The watchdog was pinged all along (a ping each half period), and the status kept.
  const double interval = std::chrono::duration<double>(kWatchdogPeriod).count() / 2;
  EXPECT_GE(notify.count("WATCHDOG=1", ready, before_term),
            static_cast<int>((before_term - ready) / interval) - 1);
  EXPECT_GE(notify.count("STATUS="), 3);

  // The frames, read against frames.csv: the right character on every picture; each switch in
  // the first frame drawn after its press (time_ms counts from the first frame, when the buttons
  // opened), so at most the frames already under way show the old choice, whatever the frame
  // rate; the visitor followed (tracking frames, and poses that change).
  const std::vector<FrameRow> rows = frames_csv(dir_ / "frames");
  ASSERT_FALSE(rows.empty()) << read(d.log);
  EXPECT_EQ(rows.front().time_ms, 0);
  // The press's release seen (debounce, the control thread's poll), the action applied by the
  // frame thread: any frame shown later than this is drawn from a packet made after the switch,
  // but for one being drawn and one already made.
  constexpr double kTaken = 250;
  int first_diplodocus = -1, first_neck = -1, wrong = 0, late_armadillo = 0, late_pegasus = 0;
  double first_tracked = -1, last_tracked = -1;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const FrameRow& r = rows[i];
    if (r.mode == "tracking") {
      if (first_tracked < 0) first_tracked = r.time_ms;
      last_tracked = r.time_ms;
    }
    if (r.character == 1 && first_diplodocus < 0) first_diplodocus = static_cast<int>(i);
    if (r.character == 1 && r.preset == 1 && first_neck < 0) first_neck = static_cast<int>(i);
    late_armadillo += r.character == 0 && r.time_ms > kCharacterPress + kTaken;
    late_pegasus += r.character == 1 && r.preset == 0 && r.time_ms > kPresetPress + kTaken;
    const render::Image img = render::read_png(dir_ / "frames" / r.file);
    if (character_in(img) != (r.character == 0 ? Seen::armadillo : Seen::diplodocus)) ++wrong;
  }
  EXPECT_EQ(wrong, 0) << "frames whose picture is not the character frames.csv says";
  ASSERT_GT(first_diplodocus, 0) << "no armadillo before the switch";
  EXPECT_GE(rows[static_cast<std::size_t>(first_diplodocus)].time_ms, kCharacterPress);
  EXPECT_LE(late_armadillo, 2) << "the character switch took more than a frame";
  ASSERT_GT(first_neck, first_diplodocus);
  EXPECT_GE(rows[static_cast<std::size_t>(first_neck)].time_ms, kPresetPress);
  EXPECT_LE(late_pegasus, 2) << "the preset switch took more than a frame";
  // Followed from before the first press until after the second.
  EXPECT_LT(first_tracked, kCharacterPress) << "the visitor was not followed before the switch";
  EXPECT_GT(last_tracked, kPresetPress + 1000) << "the visitor was not followed after the switch";
  // The character moves with the visitor: tracked frames a second apart (a pair each half
  // second) differ.
  int moved = 0, pairs = 0;
  double last_pair = -1e9;
  for (std::size_t i = 0, j = 0; i < rows.size(); ++i) {
    if (rows[i].time_ms < last_pair + 500) continue;
    while (j < rows.size() && rows[j].time_ms < rows[i].time_ms + 1000) ++j;
    if (j == rows.size()) break;
    const FrameRow& r0 = rows[i];
    const FrameRow& r1 = rows[j];
    if (r0.mode != "tracking" || r1.mode != "tracking" || r0.character != r1.character ||
        r0.preset != r1.preset)
      continue;
    ++pairs;
    last_pair = r0.time_ms;
    const auto a = render::read_png(dir_ / "frames" / r0.file);
    const auto b = render::read_png(dir_ / "frames" / r1.file);
    moved += render::compare_images(a, b).ssim < 0.995;
  }
  EXPECT_GT(pairs, 2);
  EXPECT_GE(moved, pairs - 1);
  // The end of the recording: attract mode in the last frames.
  EXPECT_EQ(rows.back().mode, "attract");

  // The LED: set at the start, then blinking and lit as the states changed.
  const std::string led = read(dir_ / "led.txt");
  EXPECT_GT(std::count(led.begin(), led.end(), '\n'), 4) << led;
  const std::string stats = read(dir_ / "stats.json");
  EXPECT_THAT(stats, HasSubstr("\"latency_ms\": {\"count\": "));
}

// A top-level number of mimicd's --stats JSON ("key": 12.5); NaN when it is not there.
double json_number(const std::string& json, const std::string& key) {
  const std::string head = "\"" + key + "\": ";
  const std::size_t at = json.find(head);
  if (at == std::string::npos) return std::nan("");
  return std::strtod(json.c_str() + at + head.size(), nullptr);
}

// The installer view's corner (320x240 frames: 30 % of the width, 16 pixels in, top right),
// as fractions of its pixels: the depth picture's tinted person (blue), and dark grey.
struct Corner {
  double person = 0, dark = 0;
};
Corner installer_corner(const render::Image& img) {
  int person = 0, dark = 0, n = 0;
  for (int y = 20; y < 84; ++y)
    for (int x = 212; x < 300; ++x, ++n) {
      const int r = img.at(x, y, 0), g = img.at(x, y, 1), b = img.at(x, y, 2);
      person += b > r + 60 && b > g + 30;
      dark += r < 70 && g < 70 && b < 70;
    }
  return {static_cast<double>(person) / n, static_cast<double>(dark) / n};
}

TEST_F(MimicdTest, TheInstallerViewShowsTheDepthPictureUntilTheKinectGoes) {
  const fs::path rec = recording();
  ASSERT_FALSE(rec.empty()) << "mimic simulate failed: see " << kBuild / "tests/daemon";
  const fs::path config = write_config("", "installer_view = true\n");
  Messages notify(dir_ / "notify");
  auto env = environment(notify.path());
  replay(env, rec);
  const Daemon d = start({"--config", config.string()}, env, dir_ / "mimicd.log");
  const double ready = notify.wait_for("READY=1", 90s);
  ASSERT_GE(ready, 0) << read(d.log);
  // The recording's end is a lost device, said in the journal (STATUS says "no Kinect" before
  // the first frame too, which may come after READY).
  for (int i = 0; i < 240 && read(d.log).find("kinect: lost") == std::string::npos; ++i)
    std::this_thread::sleep_for(250ms);
  EXPECT_THAT(read(d.log), HasSubstr("kinect: lost"));
  // The frame thread goes to attract mode at once; the render thread shows it at its next frame,
  // which on a loaded machine (llvmpipe at a few frames a second) can be a second or more later:
  // wait for that frame in frames.csv (a line a frame, flushed), then 1 s more.
  for (int i = 0; i < 60 && last_mode(dir_ / "frames") != "attract"; ++i)
    std::this_thread::sleep_for(250ms);
  std::this_thread::sleep_for(1s);
  ::kill(d.pid, SIGTERM);
  EXPECT_EQ(wait_exit(d.pid, 5s), 0) << read(d.log);
  const std::vector<FrameRow> rows = frames_csv(dir_ / "frames");
  ASSERT_FALSE(rows.empty()) << read(d.log);
  // While the visitor is followed the corner shows them in the depth picture...
  int tracked = 0, person_seen = 0;
  for (const FrameRow& r : rows)
    if (r.mode == "tracking" && r.from_depth) {
      ++tracked;
      person_seen += installer_corner(render::read_png(dir_ / "frames" / r.file)).person > 0.02;
    }
  ASSERT_GT(tracked, 0);
  EXPECT_GE(person_seen, tracked * 3 / 4) << "the depth picture is not in the corner";
  // ... and once the recording has ended, a dark picture that says so, not the last one.
  ASSERT_EQ(rows.back().mode, "attract");
  const Corner last = installer_corner(render::read_png(dir_ / "frames" / rows.back().file));
  EXPECT_LT(last.person, 0.001) << "the last depth picture is shown as if it were live";
  EXPECT_GT(last.dark, 0.5);
}

// fakenect itself calls exit(1) for a FAKENECT_PATH without INDEX.txt (and crashes on a truncated
// file): the Kinect adapter checks the folder first, says why in the journal, and the kiosk runs
// without depth frames. The first status line says "starting", not a rate of 0.0 fps.
TEST_F(MimicdTest, ReplayWithoutIndexAttracts) {
  const fs::path config = write_config();
  const fs::path empty = dir_ / "not-a-dump";
  fs::create_directories(empty);
  write_file_atomic(empty / "d-1.0-0.pgm", "P5 640 480 65535\n");
  Messages notify(dir_ / "notify");
  auto env = environment(notify.path());
  replay(env, empty);
  const Daemon d = start({"--config", config.string(), "--stats", (dir_ / "stats.json").string()},
                         env, dir_ / "mimicd.log");
  ASSERT_GE(notify.wait_for("READY=1", 90s), 0) << read(d.log);
  EXPECT_THAT(notify.all().front().second, HasSubstr(": no Kinect, starting"));
  EXPECT_THAT(notify.all().front().second, Not(HasSubstr("0.0 fps")));
  std::this_thread::sleep_for(4s);
  ::kill(d.pid, SIGTERM);
  EXPECT_EQ(wait_exit(d.pid, 5s), 0) << read(d.log);
  const std::string log = read(d.log);
  EXPECT_THAT(log, HasSubstr("FAKENECT_PATH=" + empty.string() + " cannot be replayed"));
  EXPECT_THAT(log, HasSubstr("INDEX.txt"));
  EXPECT_THAT(log, HasSubstr("running without depth frames (attract mode)"));
  EXPECT_THAT(log, Not(HasSubstr("No more lines")));  // fakenect never read it
  // Nobody in front: the frame thread makes frames at a third of the display's 30 a second (the
  // old half, 15, is over the bound).
  const std::string stats = read(dir_ / "stats.json");
  const double published = json_number(stats, "run_published_packets");
  const double seconds = json_number(stats, "run_seconds");
  ASSERT_GT(seconds, 3) << stats;
  EXPECT_LE(published / seconds, 11.5) << stats;
  EXPECT_GE(published / seconds, 6) << stats;
}

// The Kinect unplugged while a visitor is followed, and plugged back 3 s later (a gap entry, then
// the rest of the recording 3 s later: fakenect_dump.hpp): attract mode within a second of the
// loss, the visitor followed again within two seconds of the return, and one journal line for
// each change (lost, nobody, found, a visitor), as for the dump's end.
TEST_F(MimicdTest, AnUnplugAndReturnAttractsThenFollowsAgain) {
  const fs::path rec = recording();
  ASSERT_FALSE(rec.empty()) << "mimic simulate failed: see " << kBuild / "tests/daemon";
  std::vector<DumpEntry> entries = dump_entries(rec);
  const std::size_t unplug = depth_entry(entries, 150);  // 5 s in, the visitor followed
  shift_from(entries, unplug, 3.0);
  entries.insert(entries.begin() + static_cast<std::ptrdiff_t>(unplug),
                 DumpEntry{'a', entries[unplug - 1].wallclock + 0.001, 0, {}, {}});
  write_dump(dir_ / "dump", entries);
  Messages notify(dir_ / "notify");
  const std::vector<FrameRow> rows = run_replay(dir_ / "dump", notify, 2);
  ASSERT_FALSE(rows.empty());
  const auto [lost, back] = around_frame(rows, 150);
  ASSERT_GE(lost, 0);
  ASSERT_GE(back, 0) << "no frame after the return";
  const double attract = first_in_mode(rows, lost, "attract");
  ASSERT_GE(attract, 0);
  EXPECT_LT(attract, back) << "no attract mode while the Kinect was gone";
  EXPECT_LE(attract - lost, 1000 + median_interval(rows))
      << "attract mode more than a second after the unplug";
  for (const FrameRow& r : rows)
    if (r.time_ms >= attract && r.time_ms < back) {
      EXPECT_EQ(r.mode, "attract") << r.file;
    }
  const double followed = first_in_mode(rows, back, "tracking");
  ASSERT_GE(followed, 0) << "the visitor was not followed after the return";
  EXPECT_LE(followed - back, 2000) << "followed more than two seconds after the return";
  // STATUS said so; the journal once per change: lost twice (the unplug, the dump's end), found
  // once, the visitor in front and gone twice each.
  EXPECT_GE(notify.count("no Kinect"), 2);
  const std::string log = read(dir_ / "mimicd.log");
  EXPECT_EQ(occurrences(log, "kinect: lost ("), 2u) << log;
  EXPECT_EQ(occurrences(log, "kinect: found again: the first Kinect delivers frames"), 1u) << log;
  EXPECT_EQ(occurrences(log, "a visitor in front"), 2u) << log;
  EXPECT_EQ(occurrences(log, "nobody in front"), 2u) << log;
}

// The replay stalls (no frame for 6 s, three times the adapter's stall timeout; fakenect waits
// inside process_events as a hung USB stream would): attract mode within a second, the Kinect said
// gone after the stall timeout, the visitor followed again within two seconds of the frames'
// return, no crash. (A minute's stall is the same path with a longer wait: the adapter's judgement
// is FakenectTest.AStallIsLostWithinTheStallTimeoutThenFound, and nothing counts the stall's
// length; a 60 s wait would only add a minute to CI.)
TEST_F(MimicdTest, AStalledReplayAttractsThenFollowsAgain) {
  const fs::path rec = recording();
  ASSERT_FALSE(rec.empty()) << "mimic simulate failed: see " << kBuild / "tests/daemon";
  std::vector<DumpEntry> entries = dump_entries(rec);
  shift_from(entries, depth_entry(entries, 150), 6.0);
  write_dump(dir_ / "dump", entries);
  Messages notify(dir_ / "notify");
  const std::vector<FrameRow> rows = run_replay(dir_ / "dump", notify, 2);
  ASSERT_FALSE(rows.empty());
  const auto [stalled, back] = around_frame(rows, 150);
  ASSERT_GE(stalled, 0);
  ASSERT_GE(back, 0) << "no frame after the stall";
  EXPECT_GT(back - stalled, 4000) << "the stall is not in frames.csv";
  const double attract = first_in_mode(rows, stalled, "attract");
  ASSERT_GE(attract, 0);
  EXPECT_LE(attract - stalled, 1000 + median_interval(rows))
      << "attract mode more than a second into the stall";
  for (const FrameRow& r : rows)
    if (r.time_ms >= attract && r.time_ms < back) {
      EXPECT_EQ(r.mode, "attract") << r.file;
    }
  const double followed = first_in_mode(rows, back, "tracking");
  ASSERT_GE(followed, 0) << "the visitor was not followed after the stall";
  EXPECT_LE(followed - back, 2000);
  // Said as the Kinect gone once the adapter's stall timeout (2 s) passed, though fakenect holds
  // its event thread, and found again with the frames; once each.
  EXPECT_GE(notify.count("no Kinect"), 2) << "STATUS did not say the stall";
  const std::string log = read(dir_ / "mimicd.log");
  EXPECT_EQ(occurrences(log, "kinect: lost (no frame for 2000 ms)"), 1u) << log;
  EXPECT_EQ(occurrences(log, "kinect: found again"), 1u) << log;
  EXPECT_EQ(occurrences(log, "kinect: lost ("), 2u) << log;  // and the dump's end
}

// 150 frames (5 s of the recording) 1 ms apart: the newest frame wins (the adapter's one-frame
// queue, LatestSlot), no frame is shown twice, the render keeps its rate through the burst and
// the visitor is followed after it.
TEST_F(MimicdTest, ABurstOfFramesLeavesNoBacklog) {
  const fs::path rec = recording();
  ASSERT_FALSE(rec.empty()) << "mimic simulate failed: see " << kBuild / "tests/daemon";
  std::vector<DumpEntry> entries = dump_entries(rec);
  const std::size_t from = depth_entry(entries, 90), to = depth_entry(entries, 240);
  const double start = entries[from].wallclock, end = entries[to].wallclock;
  for (std::size_t i = from; i < to; ++i)
    entries[i].wallclock = start + 0.001 * static_cast<double>(i - from) / 2;  // a, d pairs
  shift_from(entries, to, start + 0.001 * static_cast<double>(to - from) / 2 - end + 0.033);
  write_dump(dir_ / "dump", entries);
  Messages notify(dir_ / "notify");
  const std::vector<FrameRow> rows = run_replay(dir_ / "dump", notify);
  ASSERT_FALSE(rows.empty());
  std::set<long> shown;
  int twice = 0;
  for (const FrameRow& r : rows)
    if (r.from_depth) twice += !shown.insert(r.sequence).second;
  EXPECT_EQ(twice, 0) << "a depth frame was shown twice";
  // The sequence jumps over the burst (frames dropped, not queued): its frames arrived in well
  // under a second, so at most a few of its 150 were shown.
  std::size_t in_burst = 0;
  for (const long q : shown) in_burst += q >= 90 && q < 240;
  EXPECT_LT(in_burst, 60u) << "the burst was drawn frame by frame: a backlog";
  // The render's rate (on this machine's llvmpipe, loaded by other builds, it drifts from 2 to
  // 30 a second): the presentations about the burst (two intervals either side of its first
  // frame shown) as far apart as the others, on average and at most.
  long burst_row = -1;
  for (std::size_t i = 0; i < rows.size(); ++i)
    if (rows[i].sequence >= 90 && burst_row < 0) burst_row = static_cast<long>(i);
  ASSERT_GE(burst_row, 2);
  std::vector<double> near, elsewhere;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const double interval = rows[i].time_ms - rows[i - 1].time_ms;
    const long from_burst = static_cast<long>(i) - burst_row;
    (from_burst >= -1 && from_burst <= 2 ? near : elsewhere).push_back(interval);
  }
  ASSERT_GE(elsewhere.size(), 4u);
  std::sort(elsewhere.begin(), elsewhere.end());
  const double median = elsewhere[elsewhere.size() / 2];
  double mean_near = 0;
  for (const double v : near) mean_near += v / static_cast<double>(near.size());
  // The burst's 150 files, read by fakenect as fast as it can, take the CPU the render shares on
  // two cores: seen 1.1 to 2.6 times the usual interval at load 8-10. A backlog or a stalled render
  // would be seconds: no presentation more than 2 s (or four usual intervals) after the last.
  EXPECT_LE(mean_near, 4 * median) << "the render slowed down in the burst";
  EXPECT_LE(*std::max_element(near.begin(), near.end()), std::max(2000.0, 4 * median))
      << "the render stalled in the burst";
  EXPECT_GE(first_in_mode(rows, rows[static_cast<std::size_t>(burst_row)].time_ms, "tracking"), 0);
  const std::string stats = read(dir_ / "stats.json");
  EXPECT_GT(json_number(stats, "dropped_depth_frames"), 0) << stats;
}

// Frames of the right size holding garbage, a second each (all 0, all 2047 "no reading",
// uniform random disparities), then an unreadable frame (an empty file: fakenect fails there),
// then good frames again: no crash, attract mode within a second (nobody is in garbage), nobody
// followed in the garbage, the visitor followed again within two seconds of the good frames.
TEST_F(MimicdTest, CorruptFramesAttractThenTheVisitorIsFollowedAgain) {
  const fs::path rec = recording();
  ASSERT_FALSE(rec.empty()) << "mimic simulate failed: see " << kBuild / "tests/daemon";
  std::vector<DumpEntry> entries = dump_entries(rec);
  std::mt19937 random(13);
  std::uniform_int_distribution<int> disparity(0, 2047);
  for (int k = 120; k < 210; ++k) {
    std::vector<std::uint16_t> raw(capture::kDepthPixels, k < 150 ? 0 : 2047);
    if (k >= 180)
      for (auto& v : raw) v = static_cast<std::uint16_t>(disparity(random));
    DumpEntry& e = entries[depth_entry(entries, k)];
    e.source.clear();
    e.bytes = capture::depth_file_bytes(raw);
  }
  const std::size_t unreadable = depth_entry(entries, 210) - 1;  // before its a-*.dump
  entries.insert(entries.begin() + static_cast<std::ptrdiff_t>(unreadable),
                 DumpEntry{'a', entries[unreadable - 1].wallclock, 0, {}, {}});
  write_dump(dir_ / "dump", entries);
  Messages notify(dir_ / "notify");
  const std::vector<FrameRow> rows = run_replay(dir_ / "dump", notify, 2);
  ASSERT_FALSE(rows.empty());
  // The garbage starts with depth frame 120 and ends at 210.
  const double garbage = around_frame(rows, 120).first, good = around_frame(rows, 210).second;
  ASSERT_GE(garbage, 0);
  ASSERT_GE(good, 0);
  // All 0 (300 mm: nearer than the sensor's range) holds nobody: attract mode within a second,
  // though a visitor was followed (the tracker's 1.5 s hold through an occlusion is not waited
  // out for a frame with next to nothing in range; random garbage right after a visitor would be
  // held, it comes here when nobody is followed).
  const double attract = first_in_mode(rows, garbage, "attract");
  ASSERT_GE(attract, 0);
  EXPECT_LE(attract - garbage, 1000 + median_interval(rows))
      << "attract mode more than a second into the garbage";
  int followed_in_garbage = 0;
  for (const FrameRow& r : rows)
    followed_in_garbage += r.time_ms >= attract && r.time_ms < good && r.mode == "tracking";
  EXPECT_EQ(followed_in_garbage, 0) << "someone followed in garbage";
  const double followed = first_in_mode(rows, good, "tracking");
  ASSERT_GE(followed, 0) << "the visitor was not followed after the garbage";
  EXPECT_LE(followed - good, 2000);
}

// A Kinect slower than the display (frames dropped, a busy USB bus, or a replay slowed down as on
// the emulated board): between two depth frames the character holds the visitor's last pose. It
// used to step with nobody at every tick of the display's clock between two: each depth frame
// was then a new user whose movement counts from there, and every frame drawn showed the rest
// pose.
TEST_F(MimicdTest, ASlowKinectHoldsTheVisitorsPoseBetweenItsFrames) {
  const fs::path rec = recording();
  ASSERT_FALSE(rec.empty()) << "mimic simulate failed: see " << kBuild / "tests/daemon";
  std::vector<DumpEntry> entries = dump_entries(rec);
  entries.resize(depth_entry(entries, 45));  // a second and a half of the visitor, 3.3 frames a
  const double start = entries.front().wallclock;  // second (under lost_seconds' 0.5 s apart)
  for (DumpEntry& e : entries) e.wallclock = start + (e.wallclock - start) * 9;
  write_dump(dir_ / "dump", entries);
  Messages notify(dir_ / "notify");
  const std::vector<FrameRow> rows = run_replay(dir_ / "dump", notify);
  std::map<std::size_t, int> pictures;  // a hash of each tracking frame's pixels: how many
  int tracking = 0;
  for (const FrameRow& r : rows)
    if (r.mode == "tracking") {
      const render::Image img = render::read_png(dir_ / "frames" / r.file);
      const std::string_view bytes(reinterpret_cast<const char*>(img.rgb.data()), img.rgb.size());
      ++pictures[std::hash<std::string_view>{}(bytes)];
      ++tracking;
    }
  ASSERT_GE(tracking, 20) << read(dir_ / "mimicd.log");
  int most = 0;
  for (const auto& [hash, n] : pictures) most = std::max(most, n);
  // Held poses differ from one depth frame to the next; easing to rest makes one picture of most.
  EXPECT_LT(most, tracking / 3) << pictures.size() << " different pictures in " << tracking
                                << " tracking frames";
}

TEST_F(MimicdTest, ABadConfigAtStartExits78NamingTheLine) {
  const fs::path config = write_config("[kinect]\ntilt = 90\n");
  Messages notify(dir_ / "notify");
  const Daemon d =
      start({"--config", config.string()}, environment(notify.path()), dir_ / "mimicd.log");
  EXPECT_EQ(wait_exit(d.pid, 30s), 78);
  const std::string log = read(d.log);
  EXPECT_THAT(log, HasSubstr(config.string() + ":"));
  EXPECT_THAT(log, HasSubstr("'tilt' is 90 (expected a number in [-27, 27])"));
  EXPECT_EQ(notify.count("READY=1"), 0);
}

// No chip, or a button line another program holds: the kiosk runs without buttons and says so
// once.
class WithoutButtons : public MimicdTest, public ::testing::WithParamInterface<const char*> {};

TEST_P(WithoutButtons, RunsAndSaysSoOnce) {
  const fs::path config = write_config();
  Messages notify(dir_ / "notify");
  auto env = environment(notify.path());
  if (std::string(GetParam()) != "none") {
    write_file_atomic(dir_ / "buttons.txt", GetParam());
    env["MIMIC_GPIO_SCRIPT"] = (dir_ / "buttons.txt").string();
  }
  const Daemon d = start({"--config", config.string()}, env, dir_ / "mimicd.log");
  EXPECT_GE(notify.wait_for("READY=1", 90s), 0) << read(d.log);
  std::this_thread::sleep_for(6s);  // past the first retry
  ::kill(d.pid, SIGTERM);
  EXPECT_EQ(wait_exit(d.pid, 5s), 0);
  const std::string log = read(d.log);
  std::size_t said = 0;
  for (std::size_t at = 0; (at = log.find("running without buttons", at)) != std::string::npos;
       ++at)
    ++said;
  EXPECT_EQ(said, 1u) << log;
}

INSTANTIATE_TEST_SUITE_P(Gpio, WithoutButtons,
                         ::testing::Values("none", "chip gpiochip0\nbusy 27 power-key\n"),
                         [](const auto& param_info) {
                           return std::string(param_info.param) == "none" ? "NoChip" : "BusyLine";
                         });

TEST_F(MimicdTest, AMissingCacheIsBakedIntoTheStateFolder) {
  const fs::path config = write_config();
  Messages notify(dir_ / "notify");
  auto env = environment(notify.path());
  env["MIMIC_CACHE"] = (dir_ / "no-caches").string();
  const Daemon d = start({"--config", config.string(), "--state-dir", (dir_ / "state").string()},
                         env, dir_ / "mimicd.log");
  EXPECT_GE(notify.wait_for("READY=1", 120s), 0) << read(d.log);
  EXPECT_GE(notify.count("STATUS=baking armadillo"), 1);
  EXPECT_GE(notify.count("EXTEND_TIMEOUT_USEC="), 1);
  ::kill(d.pid, SIGTERM);
  EXPECT_EQ(wait_exit(d.pid, 5s), 0);
  EXPECT_TRUE(fs::exists(dir_ / "state" / "caches" / "armadillo.cache"));
  EXPECT_TRUE(fs::exists(dir_ / "state" / "caches" / "diplodocus.cache"));
  EXPECT_THAT(read(d.log), HasSubstr("the shipped cache cannot be used"));
}

// No display (a KMS card that is not there, as on a board without its GPU driver): READY still
// goes, once the render thread has found the display missing, with a STATUS saying so, and the
// watchdog pings follow, since the thread waiting for a display moves. (While a display is still
// being opened, READY waits for its first frame: the emulated board, tests/system, shows that.)
TEST_F(MimicdTest, WithoutADisplayReadyComesOnceTheDisplayIsFoundMissing) {
  std::string text = read(write_config());
  const std::string surfaceless = "backend = \"surfaceless\"";
  text.replace(text.find(surfaceless), surfaceless.size(),
               "backend = \"kms\"\ndevice = \"" + (dir_ / "no-such-card").string() + "\"");
  const std::string frames = "frames_dir = \"frames\"\n";  // only with the offscreen surface
  text.erase(text.find(frames), frames.size());
  write_file_atomic(dir_ / "mimic.toml", text);
  Messages notify(dir_ / "notify");
  const Daemon d = start({"--config", (dir_ / "mimic.toml").string()}, environment(notify.path()),
                         dir_ / "mimicd.log");
  const double ready = notify.wait_for("READY=1", 90s);
  ASSERT_GE(ready, 0) << read(d.log);
  EXPECT_THAT(notify.all().front().second, HasSubstr("no display")) << read(d.log);
  std::this_thread::sleep_for(kWatchdogPeriod);
  const double now = notify.since_start();
  ::kill(d.pid, SIGTERM);
  EXPECT_EQ(wait_exit(d.pid, 5s), 0);
  EXPECT_GE(notify.count("WATCHDOG=1", ready, now), 1) << read(d.log);
  EXPECT_THAT(read(d.log), HasSubstr("no-such-card"));
}

// A KMS card that is not there at start, then a path that appears but is no card: the kiosk
// runs without a display (READY, pings), retries with back-off and finds the path at a retry;
// each state said once in the journal, however many retries.
TEST_F(MimicdTest, ADisplayPathAppearingLaterIsTriedAndSaidOnce) {
  std::string text = read(write_config());
  const fs::path card = dir_ / "card0";
  const std::string surfaceless = "backend = \"surfaceless\"";
  text.replace(text.find(surfaceless), surfaceless.size(),
               "backend = \"kms\"\ndevice = \"" + card.string() + "\"");
  const std::string frames = "frames_dir = \"frames\"\n";
  text.erase(text.find(frames), frames.size());
  write_file_atomic(dir_ / "mimic.toml", text);
  Messages notify(dir_ / "notify");
  const Daemon d = start({"--config", (dir_ / "mimic.toml").string()}, environment(notify.path()),
                         dir_ / "mimicd.log");
  const double ready = notify.wait_for("READY=1", 90s);
  ASSERT_GE(ready, 0) << read(d.log);
  // Retries at 1, 3 and 7 s after the first attempt: the path appears between two of them.
  std::this_thread::sleep_for(2s);
  write_file_atomic(card, "not a DRM card");
  const auto end = Clock::now() + 20s;
  while (Clock::now() < end && read(d.log).find("not a KMS") == std::string::npos)
    std::this_thread::sleep_for(50ms);
  std::this_thread::sleep_for(kWatchdogPeriod);  // more retries, nothing more to say
  const double now = notify.since_start();
  ::kill(d.pid, SIGTERM);
  EXPECT_EQ(wait_exit(d.pid, 5s), 0);
  const std::string log = read(d.log);
  EXPECT_EQ(occurrences(log, "cannot open the DRM card"), 1u) << log;
  EXPECT_EQ(occurrences(log, "not a KMS (mode-setting) device"), 1u) << log;
  EXPECT_EQ(occurrences(log, "display: none ("), 2u) << log;
  EXPECT_GE(notify.count("WATCHDOG=1", ready, now), 1) << log;
  EXPECT_THAT(notify.all().front().second, HasSubstr("no display"));
}

// The offscreen backend failing (EGL finds no driver: glvnd pointed at no vendor): the kiosk
// runs without a display, says so once, keeps retrying and pinging, and stops cleanly.
TEST_F(MimicdTest, TheSurfacelessBackendFailingIsSaidOnce) {
  const fs::path config = write_config();
  Messages notify(dir_ / "notify");
  auto env = environment(notify.path());
  env["__EGL_VENDOR_LIBRARY_FILENAMES"] = (dir_ / "no-vendor.json").string();
  const Daemon d = start({"--config", config.string()}, env, dir_ / "mimicd.log");
  const double ready = notify.wait_for("READY=1", 90s);
  ASSERT_GE(ready, 0) << read(d.log);
  EXPECT_THAT(notify.all().front().second, HasSubstr("no display")) << read(d.log);
  std::this_thread::sleep_for(kWatchdogPeriod + 2s);  // retries at 1, 3, 7 s
  const double now = notify.since_start();
  ::kill(d.pid, SIGTERM);
  EXPECT_EQ(wait_exit(d.pid, 5s), 0);
  const std::string log = read(d.log);
  EXPECT_EQ(occurrences(log, "display: none ("), 1u) << log;
  EXPECT_GE(notify.count("WATCHDOG=1", ready, now), 1) << log;
}

// A thread hung on purpose (MIMIC_STALL=THREAD:SECONDS): the daemon judges it stalled and pings
// the watchdog no more, so systemd restarts it. Seconds after READY until it is judged.
double expect_a_stall_stops_the_pings(const fs::path& dir, const fs::path& config,
                                      std::map<std::string, std::string> env,
                                      const std::string& stall, const std::string& thread) {
  env["MIMIC_STALL"] = stall;
  Messages notify(dir / "notify");
  env["NOTIFY_SOCKET"] = notify.path().string();
  const Daemon d = start({"--config", config.string()}, env, dir / "mimicd.log");
  const double ready = notify.wait_for("READY=1", 90s);
  EXPECT_GE(ready, 0) << read(d.log);
  // The stall judged (the thread still for half the period)...
  double stuck = -1;
  for (const auto end = Clock::now() + 60s; ready >= 0 && stuck < 0 && Clock::now() < end;) {
    if (read(d.log).find("the " + thread + " thread has not moved") != std::string::npos)
      stuck = notify.since_start();
    else
      std::this_thread::sleep_for(20ms);
  }
  EXPECT_GE(stuck, 0) << read(d.log);
  // ... then a whole period watched.
  std::this_thread::sleep_for(kWatchdogPeriod);
  const double now = notify.since_start();
  ::kill(d.pid, SIGTERM);
  EXPECT_EQ(wait_exit(d.pid, 5s), 0);
  // Pings while both threads moved, none once the thread stalled.
  EXPECT_GE(notify.count("WATCHDOG=1", ready, stuck), 1);
  EXPECT_EQ(notify.count("WATCHDOG=1", stuck, now), 0) << read(d.log);
  return stuck - ready;
}

TEST_F(MimicdTest, AStalledThreadStopsTheWatchdogPings) {
  // 4 s after its first frame, when READY goes.
  const double judged = expect_a_stall_stops_the_pings(
      dir_, write_config(), environment(dir_ / "unused"), "render:4", "render");
  EXPECT_GT(judged, 4) << "judged stalled before the stall";
}

// The frame thread's hang too (its clock starts with the thread, before READY).
TEST_F(MimicdTest, AStalledFrameThreadStopsTheWatchdogPings) {
  expect_a_stall_stops_the_pings(dir_, write_config(), environment(dir_ / "unused"), "frame:10",
                                 "frame");
}

}  // namespace
}  // namespace mimic::test
