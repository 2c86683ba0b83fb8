#pragma once
// The smooth ease from 0 to 1 used wherever motion starts or stops (blends between key poses,
// walking speed, retargeting weights): 3s^2 - 2s^3 of s clamped to [0, 1], flat at both ends.
#include <algorithm>

namespace mimic {

constexpr double smoothstep(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * (3 - 2 * s);
}

}  // namespace mimic
