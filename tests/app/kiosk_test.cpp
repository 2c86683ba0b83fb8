// The kiosk's behaviour apart from its devices: selections wrap, the LED's patterns, the status
// line, and the idle sway (rigid, about the feet, none at weight 0).
#include "firmware/app/kiosk.hpp"

#include <cmath>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "firmware/deform/blend.hpp"

namespace mimic::app {
namespace {
using config::ButtonAction;

TEST(Kiosk, SelectionsWrapAndANewCharacterStartsAtItsFirstPreset) {
  const int presets[] = {2, 3, 1};
  Selection s{0, 1};
  s = select(s, ButtonAction::next_character, presets);
  EXPECT_EQ(s, (Selection{1, 0}));
  s = select(s, ButtonAction::previous_preset, presets);
  EXPECT_EQ(s, (Selection{1, 2}));
  s = select(s, ButtonAction::next_preset, presets);
  EXPECT_EQ(s, (Selection{1, 0}));
  s = select(s, ButtonAction::previous_character, presets);
  s = select(s, ButtonAction::previous_character, presets);
  EXPECT_EQ(s, (Selection{2, 0}));
  s = select(s, ButtonAction::next_preset, presets);  // one preset: stays
  EXPECT_EQ(s, (Selection{2, 0}));
  s = select(s, ButtonAction::next_character, presets);
  EXPECT_EQ(s, (Selection{0, 0}));
  for (ButtonAction a : {ButtonAction::reset, ButtonAction::installer_view, ButtonAction::none})
    EXPECT_EQ(select(Selection{1, 1}, a, presets), (Selection{1, 1}));
  EXPECT_EQ(select(Selection{0, 0}, ButtonAction::next_character, {}), (Selection{0, 0}));
}

// The fraction of a period the LED is lit, sampled every millisecond.
double duty(LedPattern p, int period_ms) {
  int lit = 0;
  for (int ms = 0; ms < period_ms; ++ms) lit += led_lit(p, std::int64_t{ms} * 1'000'000);
  return static_cast<double>(lit) / period_ms;
}

TEST(Kiosk, LedPatterns) {
  EXPECT_EQ(led_pattern(KioskMode::attract, true), LedPattern::attract);
  EXPECT_EQ(led_pattern(KioskMode::tracking, true), LedPattern::tracking);
  EXPECT_EQ(led_pattern(KioskMode::switching, false), LedPattern::switching);
  EXPECT_EQ(led_pattern(KioskMode::attract, false), LedPattern::no_kinect);
  EXPECT_EQ(duty(LedPattern::tracking, 2000), 1.0);
  EXPECT_EQ(duty(LedPattern::attract, 2000), 0.5);
  EXPECT_EQ(duty(LedPattern::switching, 2000), 0.5);
  EXPECT_EQ(duty(LedPattern::no_kinect, 2000), 0.1);
  // The slow blink changes once a second, the fast one every 125 ms.
  EXPECT_NE(led_lit(LedPattern::attract, 999'000'000), led_lit(LedPattern::attract, 1'000'000'000));
  EXPECT_EQ(led_lit(LedPattern::attract, 10'000'000), led_lit(LedPattern::attract, 990'000'000));
  EXPECT_NE(led_lit(LedPattern::switching, 124'000'000),
            led_lit(LedPattern::switching, 126'000'000));
}

TEST(Kiosk, StatusLines) {
  StatusInputs s{"armadillo", "mirror", KioskMode::tracking, true, true, 29.84};
  EXPECT_EQ(status_line(s), "armadillo / mirror: a visitor, 29.8 fps");
  s.mode = KioskMode::attract;
  EXPECT_EQ(status_line(s), "armadillo / mirror: nobody in front, 29.8 fps");
  s.kinect_present = false;
  EXPECT_EQ(status_line(s), "armadillo / mirror: no Kinect, 29.8 fps");
  s.mode = KioskMode::switching;
  EXPECT_EQ(status_line(s), "armadillo / mirror: switching, 29.8 fps");
  s.display_present = false;
  s.fps = 0;
  EXPECT_EQ(status_line(s), "armadillo / mirror: no display, 0.0 fps");
  s.fps = -1;  // no second of frames yet
  EXPECT_EQ(status_line(s), "armadillo / mirror: no display, starting");
}

// Applies transform t (row-major 3x4) to p.
Eigen::Vector3f apply(std::span<const float> T, int t, const Eigen::Vector3f& p) {
  Eigen::Map<const Eigen::Matrix<float, 3, 4, Eigen::RowMajor>> M(T.data() + t * 12);
  return M.leftCols<3>() * p + M.col(3);
}

TEST(Kiosk, IdleSwayIsARigidMotionAboutTheFeet) {
  // Two transforms: the identity and a translation.
  std::vector<float> T(2 * deform::kTransformFloats, 0.0f);
  for (int t = 0; t < 2; ++t)
    for (int r = 0; r < 3; ++r) T[static_cast<std::size_t>(t * 12 + r * 4 + r)] = 1.0f;
  T[12 + 3] = 5.0f;
  const std::vector<float> rest = T;
  const Eigen::Vector3f pivot(1, 0, 2), up(0, 1, 0);
  const Eigen::Vector3f a(1, 0, 2), b(3, 4, -1);

  std::vector<float> none = rest;
  idle_sway(none, 1.75, 0.0, pivot, up, 100.0f);
  EXPECT_EQ(none, rest);

  std::vector<float> swayed = rest;
  idle_sway(swayed, 1.75, 1.0, pivot, up, 100.0f);  // a quarter of the 7 s sway: +5 degrees
  EXPECT_NE(swayed, rest);
  for (int t = 0; t < 2; ++t) {
    // Rigid: distances kept; only a turn about up (the height changes by the breath alone).
    EXPECT_NEAR((apply(swayed, t, a) - apply(swayed, t, b)).norm(),
                (apply(rest, t, a) - apply(rest, t, b)).norm(), 1e-4);
    const float rise = apply(swayed, t, b).y() - apply(rest, t, b).y();
    EXPECT_GT(rise, 0.0f);
    EXPECT_LT(rise, 0.6f);  // at most 0.6 % of the height
  }
  // The feet (the pivot) turn in place.
  const Eigen::Vector3f feet = apply(swayed, 0, pivot);
  EXPECT_NEAR(feet.x(), pivot.x(), 1e-5);
  EXPECT_NEAR(feet.z(), pivot.z(), 1e-5);
  // The turn is 5 degrees: a point 1 away from the axis moves along a 5 degree arc.
  const Eigen::Vector3f arm = pivot + Eigen::Vector3f(1, 0, 0);
  const Eigen::Vector3f moved = apply(swayed, 0, arm) - feet;
  EXPECT_NEAR(std::atan2(-moved.z(), moved.x()) * 180.0 / M_PI, 5.0, 1e-3);
}

TEST(Kiosk, EaseTowards) {
  EXPECT_DOUBLE_EQ(ease_towards(0.0, 1.0, 0.25, 1.0), 0.25);
  EXPECT_DOUBLE_EQ(ease_towards(0.9, 1.0, 0.25, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(ease_towards(0.5, 0.0, 0.1, 0.5), 0.3);
  EXPECT_DOUBLE_EQ(ease_towards(0.5, 0.0, 0.1, 0.0), 0.0);
}

}  // namespace
}  // namespace mimic::app
