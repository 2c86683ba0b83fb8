#pragma once
// The 20-joint skeleton of the Kinect SDK v1 (NUI_SKELETON_POSITION_*), in the SDK's order, shared
// by the simulator's ground truth, the skeleton fit, the motion pipeline and the mapping presets.
//
// Coordinates: camera space in millimetres, right-handed as in the SDK: z along the optical axis
// away from the sensor (towards the visitor), y up, x to the sensor's left. From a depth pixel
// (u, v) with depth z: x = (cx - u) z / fx, y = (cy - v) z / fy (capture/sensor_model.hpp).
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

#include <Eigen/Core>

namespace mimic {

enum class Joint : std::uint8_t {
  HipCenter,
  Spine,
  ShoulderCenter,
  Head,
  ShoulderLeft,
  ElbowLeft,
  WristLeft,
  HandLeft,
  ShoulderRight,
  ElbowRight,
  WristRight,
  HandRight,
  HipLeft,
  KneeLeft,
  AnkleLeft,
  FootLeft,
  HipRight,
  KneeRight,
  AnkleRight,
  FootRight,
};
inline constexpr int kJointCount = 20;

// Names as the SDK spells them (and as configs and truth.csv write them).
inline constexpr std::array<std::string_view, kJointCount> kJointNames = {
    "HipCenter",  "Spine",     "ShoulderCenter", "Head",          "ShoulderLeft",
    "ElbowLeft",  "WristLeft", "HandLeft",       "ShoulderRight", "ElbowRight",
    "WristRight", "HandRight", "HipLeft",        "KneeLeft",      "AnkleLeft",
    "FootLeft",   "HipRight",  "KneeRight",      "AnkleRight",    "FootRight"};

// The bone tree: kJointParent[j] is j's parent (HipCenter, the root, is its own parent).
inline constexpr std::array<std::uint8_t, kJointCount> kJointParent = {
    0, 0, 1, 2, 2, 4, 5, 6, 2, 8, 9, 10, 0, 12, 13, 14, 0, 16, 17, 18};

// The joint with the mirrored side (left <-> right); centre joints map to themselves.
inline constexpr std::array<std::uint8_t, kJointCount> kJointMirror = {
    0, 1, 2, 3, 8, 9, 10, 11, 4, 5, 6, 7, 16, 17, 18, 19, 12, 13, 14, 15};

inline constexpr int index(Joint j) {
  return static_cast<int>(j);
}

inline std::optional<Joint> joint_from_name(std::string_view name) {
  for (std::size_t j = 0; j < kJointNames.size(); ++j)
    if (kJointNames[j] == name) return static_cast<Joint>(j);
  return std::nullopt;
}

// As the SDK's NUI_SKELETON_POSITION_TRACKING_STATE.
enum class JointState : std::uint8_t { NotTracked, Inferred, Tracked };

// One skeleton at one instant.
struct Skeleton {
  std::uint64_t timestamp_us = 0;  // device time of the depth frame it was fitted to
  bool tracked = false;            // false: no user in view (positions meaningless)
  Eigen::Matrix<double, kJointCount, 3, Eigen::RowMajor> position =
      Eigen::Matrix<double, kJointCount, 3, Eigen::RowMajor>::Zero();  // mm, camera space
  std::array<JointState, kJointCount> state{};
  std::array<float, kJointCount> confidence{};  // 0..1
};

}  // namespace mimic
