#include "firmware/app/kiosk.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <Eigen/Geometry>

#include "firmware/deform/blend.hpp"

namespace mimic::app {

const char* mode_name(KioskMode mode) {
  switch (mode) {
    case KioskMode::attract:
      return "attract";
    case KioskMode::tracking:
      return "tracking";
    case KioskMode::switching:
      return "switching";
  }
  return "?";
}

Selection select(Selection current, config::ButtonAction action, std::span<const int> presets) {
  const int characters = static_cast<int>(presets.size());
  if (characters == 0) return current;
  auto wrap = [](int i, int n) { return n > 0 ? ((i % n) + n) % n : 0; };
  Selection s = current;
  switch (action) {
    case config::ButtonAction::next_character:
    case config::ButtonAction::previous_character:
      s.character =
          wrap(s.character + (action == config::ButtonAction::next_character ? 1 : -1), characters);
      s.preset = 0;
      break;
    case config::ButtonAction::next_preset:
    case config::ButtonAction::previous_preset:
      s.preset = wrap(s.preset + (action == config::ButtonAction::next_preset ? 1 : -1),
                      presets[static_cast<std::size_t>(s.character)]);
      break;
    default:
      break;
  }
  return s;
}

LedPattern led_pattern(KioskMode mode, bool kinect_present) {
  if (mode == KioskMode::switching) return LedPattern::switching;
  if (!kinect_present) return LedPattern::no_kinect;
  return mode == KioskMode::tracking ? LedPattern::tracking : LedPattern::attract;
}

bool led_lit(LedPattern pattern, std::int64_t time_ns) {
  const std::int64_t ms = time_ns / 1'000'000;
  switch (pattern) {
    case LedPattern::tracking:
      return true;
    case LedPattern::attract:
      return ms % 2000 < 1000;  // 0.5 Hz
    case LedPattern::switching:
      return ms % 250 < 125;  // 4 Hz
    case LedPattern::no_kinect: {
      const std::int64_t phase = ms % 2000;  // two 100 ms flashes every 2 s
      return phase < 100 || (phase >= 300 && phase < 400);
    }
  }
  return false;
}

std::string status_line(const StatusInputs& s) {
  std::string what;
  if (!s.display_present)
    what = "no display";
  else if (s.mode == KioskMode::switching)
    what = "switching";
  else if (!s.kinect_present)
    what = "no Kinect";
  else
    what = s.mode == KioskMode::tracking ? "a visitor" : "nobody in front";
  if (s.fps < 0) return fmt::format("{} / {}: {}, starting", s.character, s.preset, what);
  return fmt::format("{} / {}: {}, {:.1f} fps", s.character, s.preset, what, s.fps);
}

void idle_sway(std::span<float> transforms, double time, double weight,
               const Eigen::Vector3f& pivot, const Eigen::Vector3f& up, float height) {
  if (weight <= 0) return;
  // A 7 s sway of +-5 degrees and a 3.5 s breath of 0.6 % of the height: slow enough to read as
  // idling, never as following someone.
  constexpr double kPi = 3.14159265358979323846;
  const double yaw = weight * (5.0 * kPi / 180.0) * std::sin(2 * kPi * time / 7.0);
  const double rise = weight * 0.006 * height * (0.5 - 0.5 * std::cos(2 * kPi * time / 3.5));
  const Eigen::Matrix3f R = Eigen::AngleAxisf(static_cast<float>(yaw), up).toRotationMatrix();
  const Eigen::Vector3f shift = pivot - R * pivot + static_cast<float>(rise) * up;
  const std::size_t count = transforms.size() / deform::kTransformFloats;
  for (std::size_t t = 0; t < count; ++t) {
    // Row-major 3x4 [A | t].
    Eigen::Map<Eigen::Matrix<float, 3, 4, Eigen::RowMajor>> M(transforms.data() +
                                                              t * deform::kTransformFloats);
    const Eigen::Matrix<float, 3, 4, Eigen::RowMajor> old = M;
    M.leftCols<3>() = R * old.leftCols<3>();
    M.col(3) = R * old.col(3) + shift;
  }
}

double ease_towards(double weight, double target, double dt, double seconds) {
  const double step = seconds > 0 ? dt / seconds : 1.0;
  return weight < target ? std::min(target, weight + step) : std::max(target, weight - step);
}

}  // namespace mimic::app
