#pragma once
// Random plausible poses and motion made of them, for what the three motion-capture clips lack:
// arms crossed, hands in front of the torso, reaching, arms raised, hands on the hips, crouching,
// plain standing with its small variations. Each pose is a set of targets of the pose model
// (pose_model.hpp: two-bone IK with the rig's bone lengths and the elbow's and knee's ranges),
// drawn within human ranges: the torso bent -5 .. 40 degrees forward, twisted and leant a little,
// the head turned up to 35 degrees; crossed forearms and clasped hands in front of the body's
// measured chest and belly, not through them; a reaching hand on a sphere of 85-98 % of the arm's
// length around its shoulder, from straight ahead to 110 degrees outwards and 30 degrees down to
// 75 up; feet under the hips, up to 14 % of the height apart.
//
// SampledMotion strings poses into motion: each held for a while (with a little sway), then eased
// into the next (smoothstep over the IK targets, so every frame between is a valid pose too).
// Deterministic for a seed, the same on every platform (random.hpp).
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "firmware/simulate/pose_model.hpp"
#include "firmware/simulate/random.hpp"

namespace mimic::simulate {

enum class PoseKind : std::uint8_t {
  stand,
  arms_crossed,
  hands_front,
  reach,
  arms_up,
  hands_on_hips,
  crouch,
};
inline constexpr int kPoseKindCount = 7;
inline constexpr std::array<std::string_view, kPoseKindCount> kPoseKindNames = {
    "stand", "arms-crossed", "hands-front", "reach", "arms-up", "hands-on-hips", "crouch"};

// A set of kinds as bits (1 << kind).
using PoseKinds = std::uint32_t;
inline constexpr PoseKinds kAllPoseKinds = (1u << kPoseKindCount) - 1;
constexpr PoseKinds pose_kinds(std::initializer_list<PoseKind> kinds) {
  PoseKinds k = 0;
  for (const PoseKind p : kinds) k |= 1u << static_cast<unsigned>(p);
  return k;
}
// "arms-crossed+hands-front" or "all" -> the set; throws mimic::Error naming `field` otherwise.
PoseKinds parse_pose_kinds(std::string_view text, const std::string& field);

// One random pose of a kind for a body.
PoseTargets sample_pose(const BodyMeasures& body, PoseKind kind, Random& random);

struct SamplerOptions {
  std::uint64_t seed = 1;
  PoseKinds kinds = kAllPoseKinds;            // drawn with equal chance
  double hold_min_s = 0.6, hold_max_s = 2.0;  // how long a pose is held
  double move_min_s = 0.5, move_max_s = 1.2;  // how long the way to the next takes
};

class SampledMotion {
 public:
  // Keyframes for `duration_s` seconds (later times hold the last pose).
  SampledMotion(const BodyMeasures& body, const SamplerOptions& options, double duration_s);
  // The targets and joints at `seconds` (local frame, pose_model.hpp).
  PoseTargets targets_at(double seconds) const;
  KinectJoints at(double seconds) const;
  // The kind of the pose held or being approached at `seconds`.
  PoseKind kind_at(double seconds) const;

 private:
  struct Key {
    double start = 0, hold = 0, move = 0;
    PoseKind kind = PoseKind::stand;
    PoseTargets targets;
  };
  std::size_t key_at(double seconds) const;
  BodyMeasures body_;
  std::vector<Key> keys_;
  double sway_phase_ = 0;
};

}  // namespace mimic::simulate
