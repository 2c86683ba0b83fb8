// The button logic (firmware/app/buttons.hpp) on scripted edges: debounce, short and long presses,
// chords, buttons held at start, and the deadlines the adapter waits for.
#include "firmware/app/buttons.hpp"

#include <gtest/gtest.h>

namespace mimic::app {
namespace {

using config::ButtonAction;
constexpr std::int64_t kMs = 1'000'000;

config::Buttons three_buttons() {
  config::Buttons b;
  b.configured = true;
  b.debounce_ms = 30;
  b.long_press_ms = 800;
  b.buttons = {{17, ButtonAction::next_character, ButtonAction::previous_character, {}},
               {27, ButtonAction::next_preset, ButtonAction::next_preset, {}},
               {22, ButtonAction::reset, ButtonAction::none, {}}};
  b.chords = {{{17, 27}, ButtonAction::installer_view, {}}};
  return b;
}

// Drives a decoder with edges, then lets time run to `end_ms`; returns every action fired.
class Script {
 public:
  explicit Script(const config::Buttons& b) : decoder_(b) {
    for (const auto& button : b.buttons) decoder_.start(0, button.line, false);
  }
  Script& at(double ms, int line, bool pressed) {
    decoder_.edge({line, pressed, static_cast<std::int64_t>(ms * 1e6)}, fired_);
    return *this;
  }
  // A press with contact bounce: `bounces` extra pairs of edges 1 ms apart on the way down and up.
  Script& press(double ms, int line, double hold_ms, int bounces = 0) {
    for (int i = 0; i <= bounces; ++i) {
      at(ms + i, line, true);
      if (i < bounces) at(ms + i + 0.5, line, false);
    }
    for (int i = 0; i <= bounces; ++i) {
      at(ms + hold_ms + i, line, false);
      if (i < bounces) at(ms + hold_ms + i + 0.5, line, true);
    }
    return *this;
  }
  std::vector<ButtonFire> until(double ms) {
    decoder_.advance(static_cast<std::int64_t>(ms * 1e6), fired_);
    return fired_;
  }
  ButtonDecoder& decoder() { return decoder_; }

 private:
  ButtonDecoder decoder_;
  std::vector<ButtonFire> fired_;
};

TEST(Buttons, ShortPressWithBounceFiresOnceOnRelease) {
  Script s(three_buttons());
  const auto fired = s.press(100, 17, 200, 4).until(2000);
  ASSERT_EQ(fired.size(), 1u);
  EXPECT_EQ(fired[0].action, ButtonAction::next_character);
  EXPECT_EQ(fired[0].line, 17);
  EXPECT_FALSE(fired[0].long_press);
  // Dated at the release's last bounce (100 + 200 + 4 ms), not at the first edge.
  EXPECT_EQ(fired[0].time_ns, 304 * kMs);
  EXPECT_EQ(fired[0].describe(), "line 17 short: next_character");
}

TEST(Buttons, NothingBeforeTheLevelHasSettled) {
  Script s(three_buttons());
  s.press(100, 17, 100);
  // Released at 200 ms: the release counts at 230 ms.
  EXPECT_TRUE(s.until(229).empty());
  EXPECT_EQ(s.until(230).size(), 1u);
}

TEST(Buttons, SpikesShorterThanTheDebounceAreIgnored) {
  Script s(three_buttons());
  s.press(100, 17, 20).press(500, 27, 5, 2).press(900, 22, 29);
  EXPECT_TRUE(s.until(5000).empty());
}

TEST(Buttons, LongPressFiresWhileHeldAndTheReleaseAddsNothing) {
  Script s(three_buttons());
  s.at(100, 17, true);
  EXPECT_TRUE(s.until(899).empty());
  const auto fired = s.until(900);
  ASSERT_EQ(fired.size(), 1u);
  EXPECT_EQ(fired[0].action, ButtonAction::previous_character);
  EXPECT_TRUE(fired[0].long_press);
  EXPECT_EQ(fired[0].time_ns, 900 * kMs);
  s.at(3000, 17, false);
  EXPECT_EQ(s.until(4000).size(), 1u);
}

TEST(Buttons, LongActionNoneMeansALongPressDoesNothing) {
  Script s(three_buttons());
  s.press(100, 22, 1500);
  EXPECT_TRUE(s.until(5000).empty());
  s.press(6000, 22, 100);
  const auto fired = s.until(7000);
  ASSERT_EQ(fired.size(), 1u);
  EXPECT_EQ(fired[0].action, ButtonAction::reset);
}

TEST(Buttons, ChordFiresOnceWhenTheLastButtonGoesDown) {
  Script s(three_buttons());
  s.at(100, 17, true).at(160, 27, true);
  const auto fired = s.until(200);
  ASSERT_EQ(fired.size(), 1u);
  EXPECT_TRUE(fired[0].chord);
  EXPECT_EQ(fired[0].action, ButtonAction::installer_view);
  EXPECT_EQ(fired[0].time_ns, 160 * kMs);
  EXPECT_EQ(fired[0].describe(), "chord: installer_view");
  // Held on past the long-press time and released one after the other: nothing more.
  s.at(2000, 17, false).at(2100, 27, false);
  EXPECT_EQ(s.until(3000).size(), 1u);
  // Afterwards each button works on its own again.
  s.press(4000, 27, 100);
  const auto after = s.until(5000);
  ASSERT_EQ(after.size(), 2u);
  EXPECT_EQ(after[1].action, ButtonAction::next_preset);
}

TEST(Buttons, NoChordAfterALongPressOfOneOfItsButtons) {
  Script s(three_buttons());
  s.at(100, 17, true).at(1200, 27, true).at(1400, 27, false).at(1500, 17, false);
  const auto fired = s.until(3000);
  ASSERT_EQ(fired.size(), 2u);
  EXPECT_EQ(fired[0].action, ButtonAction::previous_character);  // 17 long, at 900 ms
  EXPECT_EQ(fired[1].action, ButtonAction::next_preset);         // 27 short, at 1400 ms
}

TEST(Buttons, ReleasesOnTwoLinesAreDecidedInTheOrderTheyHappened) {
  Script s(three_buttons());
  // Both released within one debounce time, then time jumps: 22 (released first) comes first.
  s.at(100, 22, true).at(110, 17, true);
  // 17+22 is no chord; released at 300 (22) and 310 (17).
  s.at(300, 22, false).at(310, 17, false);
  const auto fired = s.until(1000);
  ASSERT_EQ(fired.size(), 2u);
  EXPECT_EQ(fired[0].action, ButtonAction::reset);
  EXPECT_EQ(fired[1].action, ButtonAction::next_character);
  EXPECT_LT(fired[0].time_ns, fired[1].time_ns);
}

TEST(Buttons, AButtonDownAtStartFiresNothingUntilReleased) {
  ButtonDecoder d(three_buttons());
  d.start(0, 17, true);
  d.start(0, 27, false);
  std::vector<ButtonFire> fired;
  d.advance(5000 * kMs, fired);  // no long press for a button stuck since start
  d.edge({27, true, 5100 * kMs}, fired);
  d.advance(5200 * kMs, fired);  // and no chord with it
  d.edge({27, false, 5300 * kMs}, fired);
  d.edge({17, false, 5400 * kMs}, fired);
  d.advance(6000 * kMs, fired);
  ASSERT_EQ(fired.size(), 1u);
  EXPECT_EQ(fired[0].action, ButtonAction::next_preset);
  d.edge({17, true, 7000 * kMs}, fired);
  d.edge({17, false, 7100 * kMs}, fired);
  d.advance(8000 * kMs, fired);
  ASSERT_EQ(fired.size(), 2u);
  EXPECT_EQ(fired[1].action, ButtonAction::next_character);
}

TEST(Buttons, DeadlinesSayWhenToLookAgain) {
  ButtonDecoder d(three_buttons());
  for (int line : {17, 27, 22}) d.start(0, line, false);
  EXPECT_FALSE(d.next_deadline());
  std::vector<ButtonFire> fired;
  d.edge({17, true, 100 * kMs}, fired);
  EXPECT_EQ(d.next_deadline(), 130 * kMs);  // the level settles
  d.advance(130 * kMs, fired);
  EXPECT_TRUE(d.pressed(17));
  EXPECT_EQ(d.next_deadline(), 900 * kMs);  // the long press
  d.edge({17, false, 400 * kMs}, fired);
  EXPECT_EQ(d.next_deadline(), 430 * kMs);
  d.advance(430 * kMs, fired);
  EXPECT_FALSE(d.next_deadline());
  EXPECT_FALSE(d.pressed(17));
  EXPECT_EQ(fired.size(), 1u);
}

TEST(Buttons, NoDebounceCountsEachEdgeAtOnce) {
  config::Buttons b = three_buttons();
  b.debounce_ms = 0;
  Script s(b);
  s.press(100, 27, 5).press(200, 27, 5);
  EXPECT_EQ(s.until(300).size(), 2u);
}

TEST(Buttons, UnknownLinesAndActionNoneFireNothing) {
  config::Buttons b = three_buttons();
  b.buttons.push_back({5, ButtonAction::none, ButtonAction::none, {}});
  Script s(b);
  s.press(100, 5, 100).press(500, 9, 100).press(900, 5, 2000);
  EXPECT_TRUE(s.until(5000).empty());
}

TEST(Buttons, DecidingDoesNotAllocateOnceTheOutputHasRoom) {
  ButtonDecoder d(three_buttons());
  std::vector<ButtonFire> fired;
  fired.reserve(4);
  const ButtonFire* data = fired.data();
  for (int i = 0; i < 1000; ++i) {
    fired.clear();
    const std::int64_t t = i * 1000 * kMs;
    d.edge({27, true, t}, fired);
    d.edge({27, false, t + 100 * kMs}, fired);
    d.advance(t + 200 * kMs, fired);
    ASSERT_EQ(fired.size(), 1u);
  }
  EXPECT_EQ(fired.data(), data);
}

}  // namespace
}  // namespace mimic::app
