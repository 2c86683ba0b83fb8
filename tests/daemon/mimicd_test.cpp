// mimicd end to end, as the board runs it but with this machine's stand-ins: libfreenect's fakenect
// replays a simulated visitor (`mimic simulate`), the libgpiod stand-in presses scripted buttons,
// the offscreen surface draws (frames written to a folder), and a test notify socket plays
// systemd. Checked: READY, STATUS and WATCHDOG on the socket; frames in which the character
// follows the visitor and switches character at the button press (on the pictures: the two
// characters' colours) and preset (the pose back at rest); the LED's writes; the end of the
// recording (a lost device) turning to attract mode; SIGHUP with a bad config keeping the running
// one; SIGTERM clean within a second; a bad config at start (exit 78); no GPIO chip or a busy
// line (runs without buttons); a missing cache (baked into the state folder); a stalled thread
// (no more watchdog pings).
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
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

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

class MimicdTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kSamples / "caches" / "diplodocus.cache"))
      GTEST_SKIP() << "no sample caches in " << kSamples << " (build sample_caches)";
    dir_ = kBuild / "tests" / "daemon" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }

  // The test's appliance: the armadillo and the diplodocus (each with two presets), offscreen
  // 320x240 frames to a folder, the buttons of configs/mimic.toml with an LED.
  fs::path write_config(const std::string& extra = "", const std::string& display = "") {
    const std::string characters = (kSource / "configs" / "characters").string();
    const std::string text =
        "solver = \"arap\"\n"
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
    write_file_atomic(dir_ / "mimic.toml", text);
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
  EXPECT_GE(notify.wait_for("no Kinect", 60s, ready), 0) << read(d.log);
  std::this_thread::sleep_for(1500ms);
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

TEST_F(MimicdTest, AStalledThreadStopsTheWatchdogPings) {
  const fs::path config = write_config();
  Messages notify(dir_ / "notify");
  auto env = environment(notify.path());
  env["MIMIC_STALL"] = "render:4";  // 4 s after its first frame, when READY goes
  const Daemon d = start({"--config", config.string()}, env, dir_ / "mimicd.log");
  const double ready = notify.wait_for("READY=1", 90s);
  ASSERT_GE(ready, 0) << read(d.log);
  // The stall judged (the render thread still for half the period)...
  double stuck = -1;
  for (const auto end = Clock::now() + 60s; stuck < 0 && Clock::now() < end;) {
    if (read(d.log).find("the render thread has not moved") != std::string::npos)
      stuck = notify.since_start();
    else
      std::this_thread::sleep_for(20ms);
  }
  ASSERT_GE(stuck, 0) << read(d.log);
  // ... then a whole period watched.
  std::this_thread::sleep_for(kWatchdogPeriod);
  const double now = notify.since_start();
  ::kill(d.pid, SIGTERM);
  EXPECT_EQ(wait_exit(d.pid, 5s), 0);
  EXPECT_GT(stuck - ready, 4) << "judged stalled before the stall";
  // Pings while both threads moved, none once the render thread stalled.
  EXPECT_GE(notify.count("WATCHDOG=1", ready, stuck), 1);
  EXPECT_EQ(notify.count("WATCHDOG=1", stuck, now), 0) << read(d.log);
}

}  // namespace
}  // namespace mimic::test
