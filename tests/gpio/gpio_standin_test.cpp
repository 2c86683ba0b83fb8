// The libgpiod adapter (platform/gpio) against the stand-in libgpiod.so.2: chips that are not
// there, lines already taken, scripted presses with contact bounce delivered as edges, the button
// decoder on top of them (the daemon's path), and what the LED line was set to. Each test runs in
// its own process with the stand-in first on LD_LIBRARY_PATH (ctest sets it).
#include "platform/gpio/gpio_lines.hpp"

#include <gpiod.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "firmware/app/buttons.hpp"
#include "firmware/core/atomic_file.hpp"

namespace mimic::gpio {
namespace {
namespace fs = std::filesystem;
using namespace std::chrono_literals;
using ::testing::HasSubstr;

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return std::int64_t{ts.tv_sec} * 1'000'000'000 + ts.tv_nsec;
}

class Standin : public ::testing::Test {
 protected:
  void SetUp() override {
    // Fails (not skips) when the real libgpiod was loaded: ctest sets the library path.
    ASSERT_THAT(gpiod_version_string(), HasSubstr("stand-in"))
        << "run through ctest, or with LD_LIBRARY_PATH=" << MIMIC_GPIOD_STANDIN_DIR;
    dir_ = fs::path(MIMIC_BINARY_DIR) / "tests" / "gpio" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    ::unsetenv("MIMIC_GPIO_SCRIPT");
    ::unsetenv("MIMIC_GPIO_RECORD");
  }
  void script(const std::string& text) {
    write_file_atomic(dir_ / "script.txt", text);
    ::setenv("MIMIC_GPIO_SCRIPT", (dir_ / "script.txt").c_str(), 1);
  }
  // Every edge until `limit` has passed since the first call.
  static std::vector<LineEdge> collect(GpioLines& lines, std::chrono::milliseconds limit) {
    std::vector<LineEdge> edges;
    LineEdge buffer[8];
    const auto end = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < end) {
      const std::size_t n = lines.wait(20ms, buffer);
      edges.insert(edges.end(), buffer, buffer + n);
    }
    return edges;
  }
  fs::path dir_;
};

GpioOptions buttons(std::vector<int> lines) {
  GpioOptions o;
  o.chip = "gpiochip0";
  o.lines = std::move(lines);
  return o;
}

TEST_F(Standin, NoChipIsENOENT) {
  try {
    GpioLines lines(buttons({17}));
    FAIL() << "opened a chip that is not there";
  } catch (const GpioUnavailable& e) {
    EXPECT_EQ(e.error_number(), ENOENT);
    EXPECT_THAT(e.what(), HasSubstr("GPIO chip gpiochip0: no such chip"));
  }
}

TEST_F(Standin, AnotherChipNameIsENOENT) {
  script("chip gpiochip0\n");
  GpioOptions o = buttons({17});
  o.chip = "gpiochip4";
  try {
    GpioLines lines(o);
    FAIL() << "opened gpiochip4";
  } catch (const GpioUnavailable& e) {
    EXPECT_EQ(e.error_number(), ENOENT);
  }
}

TEST_F(Standin, ALineTakenIsEBUSYNamingItsHolder) {
  script("chip gpiochip0 lines 32\nbusy 22 power-key\n");
  try {
    GpioLines lines(buttons({17, 22}));
    FAIL() << "requested a busy line";
  } catch (const GpioUnavailable& e) {
    EXPECT_EQ(e.error_number(), EBUSY);
    EXPECT_THAT(e.what(), HasSubstr("line 22 (a button) is already taken by 'power-key'"));
  }
}

TEST_F(Standin, ALineBeyondTheChip) {
  script("chip gpiochip0 lines 8\n");
  try {
    GpioLines lines(buttons({17}));
    FAIL() << "requested line 17 of an 8-line chip";
  } catch (const GpioUnavailable& e) {
    EXPECT_EQ(e.error_number(), EINVAL);
    EXPECT_THAT(e.what(), HasSubstr("line 17 does not exist (the chip has lines 0 .. 7)"));
  }
}

TEST_F(Standin, ChipsByPathLabelAndNumber) {
  script("chip gpiochip3 label pinctrl-bcm2711 lines 58\n");
  for (const char* name : {"/dev/gpiochip3", "pinctrl-bcm2711", "3", "gpiochip3"}) {
    GpioOptions o = buttons({17});
    o.chip = name;
    GpioLines lines(o);
    EXPECT_EQ(lines.describe(), "gpiochip3 [pinctrl-bcm2711] lines 17") << name;
  }
}

TEST_F(Standin, AMalformedScriptSaysWhereAndOpensNothing) {
  script("chip gpiochip0\npress 100 17\npres 200 17\n");
  ::testing::internal::CaptureStderr();
  try {
    GpioLines lines(buttons({17}));
    FAIL() << "opened a chip from a malformed script";
  } catch (const GpioUnavailable& e) {
    EXPECT_EQ(e.error_number(), EINVAL);
  }
  EXPECT_THAT(::testing::internal::GetCapturedStderr(),
              HasSubstr("script.txt:3: unknown statement 'pres'"));
}

TEST_F(Standin, APressWithBounceArrivesAsTimedEdges) {
  script("chip gpiochip0\nbounce 2 1\npress 100 17 200\n");
  const std::int64_t before = monotonic_ns();
  GpioLines lines(buttons({17}));
  EXPECT_FALSE(lines.active(17));  // idle high, active low: not pressed
  const auto edges = collect(lines, 500ms);
  // Down: pressed, then two bounces back and forth; up the same way: 10 alternating edges,
  // the last one a release.
  ASSERT_EQ(edges.size(), 10u);
  for (std::size_t i = 0; i < edges.size(); ++i) {
    EXPECT_EQ(edges[i].line, 17);
    EXPECT_EQ(edges[i].active, i % 2 == 0) << i;
    if (i > 0) {
      EXPECT_GT(edges[i].time_ns, edges[i - 1].time_ns);
    }
  }
  // Dated as scripted: the first 100 ms after the chip was opened, the last release 300 + 2 ms.
  EXPECT_NEAR(static_cast<double>(edges[9].time_ns - edges[0].time_ns) / 1e6, 202.0, 0.01);
  EXPECT_GE(edges[0].time_ns, before + 100'000'000);
  EXPECT_LT(edges[0].time_ns, before + 200'000'000);
}

TEST_F(Standin, ActiveHighLinesReportTheOtherWayRound) {
  script("chip gpiochip0\nidle 5 0\npress 20 5 50\n");
  GpioOptions o = buttons({5});
  o.active_low = false;
  o.bias = Bias::pull_down;
  GpioLines lines(o);
  const auto edges = collect(lines, 200ms);
  ASSERT_EQ(edges.size(), 2u);
  EXPECT_TRUE(edges[0].active);
  EXPECT_FALSE(edges[1].active);
}

TEST_F(Standin, EdgesBeforeTheRequestOnlySetTheLevel) {
  // The button is already down when the lines are requested (it went down at 0 ms).
  script("chip gpiochip0\nedge 0 17 0\nedge 150 17 1\n");
  GpioLines lines(buttons({17}));
  EXPECT_TRUE(lines.active(17));
  const auto edges = collect(lines, 300ms);
  ASSERT_EQ(edges.size(), 1u);
  EXPECT_FALSE(edges[0].active);
  EXPECT_FALSE(lines.active(17));
}

TEST_F(Standin, WaitingWithoutEventsTimesOut) {
  script("chip gpiochip0\n");
  GpioLines lines(buttons({17, 27}));
  LineEdge buffer[4];
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(lines.wait(50ms, buffer), 0u);
  EXPECT_GE(std::chrono::steady_clock::now() - start, 50ms);
}

// The daemon's path: edges from the adapter into the decoder, actions out.
TEST_F(Standin, TheDecoderTurnsScriptedPressesIntoActions) {
  script(
      "chip gpiochip0 lines 32\n"
      "bounce 3 1.5\n"
      "press 50 17 120      # short: next character\n"
      "press 300 27 900     # long: previous preset\n"
      "press 1400 17 300\n"
      "press 1450 27 300    # both down: the chord\n");
  config::Buttons config;
  config.buttons = {
      {17, config::ButtonAction::next_character, config::ButtonAction::previous_character, {}},
      {27, config::ButtonAction::next_preset, config::ButtonAction::previous_preset, {}}};
  config.chords = {{{17, 27}, config::ButtonAction::installer_view, {}}};
  GpioLines lines(buttons({17, 27}));
  app::ButtonDecoder decoder(config);
  const std::int64_t start = monotonic_ns();
  for (int line : {17, 27}) decoder.start(start, line, lines.active(line));
  std::vector<app::ButtonFire> fired;
  LineEdge buffer[16];
  while (monotonic_ns() - start < 2'200'000'000) {
    const std::size_t n = lines.wait(10ms, buffer);
    for (std::size_t i = 0; i < n; ++i)
      decoder.edge({buffer[i].line, buffer[i].active, buffer[i].time_ns}, fired);
    decoder.advance(monotonic_ns(), fired);
  }
  std::vector<std::string> got;
  for (const auto& f : fired) got.push_back(f.describe());
  EXPECT_THAT(
      got, ::testing::ElementsAre("line 17 short: next_character", "line 27 long: previous_preset",
                                  "chord: installer_view"));
}

TEST_F(Standin, TheLedLineIsRecorded) {
  script("chip gpiochip0\n");
  ::setenv("MIMIC_GPIO_RECORD", (dir_ / "record.txt").c_str(), 1);
  GpioOptions o = buttons({17});
  o.led_line = 18;
  o.led_active_low = true;
  {
    GpioLines lines(o);
    EXPECT_EQ(lines.describe(), "gpiochip0 lines 17, LED 18");
    lines.set_led(true);
    lines.set_led(false);
    lines.set_led(true);
  }
  std::ifstream in(dir_ / "record.txt");
  std::vector<std::string> values;
  for (std::string line; std::getline(in, line);) {
    std::istringstream words(line);
    double ms = -1;
    int offset = -1, value = -1, level = -1;
    ASSERT_TRUE(words >> ms >> offset >> value >> level) << line;
    EXPECT_GE(ms, 0);
    EXPECT_EQ(offset, 18);
    values.push_back(std::to_string(value) + "/" + std::to_string(level));
  }
  // The request's initial value (off), then the three writes; active low: on is a low wire.
  EXPECT_THAT(values, ::testing::ElementsAre("0/1", "1/0", "0/1", "1/0"));
}

TEST_F(Standin, LinesAreFreedWithTheAdapter) {
  script("chip gpiochip0\n");
  { GpioLines first(buttons({17, 27})); }
  GpioLines second(buttons({17, 27}));  // would be EBUSY if the first had kept them
  EXPECT_EQ(second.describe(), "gpiochip0 lines 17, 27");
}

}  // namespace
}  // namespace mimic::gpio
