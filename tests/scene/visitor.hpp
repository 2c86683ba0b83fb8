#pragma once
// A synthetic visitor for the scene tests: a standing person 2.5 m from the sensor (bone lengths
// giving a height of 1750 mm) who waves both arms and sways, so every mapped joint moves.
#include <cmath>
#include <cstdint>

#include "firmware/core/skeleton.hpp"

namespace mimic::test {

// The skeleton at `t` seconds (camera mm, every joint tracked).
inline Skeleton waving_visitor(double t) {
  static constexpr double kXY[kJointCount][2] = {
      {0, 1000},  {0, 1200},    {0, 1500},    {0, 1700},    {200, 1450}, {250, 1200}, {280, 1000},
      {290, 920}, {-200, 1450}, {-250, 1200}, {-280, 1000}, {-290, 920}, {100, 1000}, {100, 550},
      {100, 100}, {100, 50},    {-100, 1000}, {-100, 550},  {-100, 100}, {-100, 50}};
  Skeleton s;
  s.tracked = true;
  s.timestamp_us = static_cast<std::uint64_t>(t * 1e6);
  const double sway = 60 * std::sin(0.9 * t);
  for (int k = 0; k < kJointCount; ++k) {
    s.position.row(k) << kXY[k][0] + sway, kXY[k][1], 2500;
    s.state[static_cast<std::size_t>(k)] = JointState::Tracked;
    s.confidence[static_cast<std::size_t>(k)] = 1.0f;
  }
  // The arms (elbows, wrists, hands) swing up and out, each side at its own pace.
  const double left = 0.5 - 0.5 * std::cos(2.1 * t), right = 0.5 - 0.5 * std::cos(1.3 * t + 1);
  for (const Joint j : {Joint::ElbowLeft, Joint::WristLeft, Joint::HandLeft})
    s.position.row(index(j)) += Eigen::RowVector3d(180 * left, 450 * left, -120 * left);
  for (const Joint j : {Joint::ElbowRight, Joint::WristRight, Joint::HandRight})
    s.position.row(index(j)) += Eigen::RowVector3d(-200 * right, 380 * right, 90 * right);
  s.position.row(index(Joint::Head)) += Eigen::RowVector3d(40 * left, -30 * right, 50 * right);
  return s;
}

}  // namespace mimic::test
