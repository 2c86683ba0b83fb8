#include "firmware/simulate/pose_sampler.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "firmware/core/error.hpp"
#include "firmware/core/smoothstep.hpp"

namespace mimic::simulate {
namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

constexpr double kDegree = M_PI / 180.0;

// The torso, legs and head of a pose: a weight shift, a small turn of the pelvis, the chest bent,
// twisted and leant, the head turned and nodded, the feet placed.
void sample_torso_and_legs(const BodyMeasures& body, Random& r, PoseTargets& t, double bend_min_deg,
                           double bend_max_deg) {
  const double H = body.height;
  t.pelvis.x() += r.uniform(-0.02, 0.02) * H;
  t.pelvis_rotation = rotation(Vec3::UnitY(), r.uniform(-10, 10) * kDegree);
  t.spine_rotation = rotation(Vec3::UnitY(), r.uniform(-15, 15) * kDegree) *
                     rotation(Vec3::UnitZ(), r.uniform(-5, 5) * kDegree) *
                     rotation(Vec3::UnitX(), r.uniform(bend_min_deg, bend_max_deg) * kDegree);
  t.head_rotation = rotation(Vec3::UnitY(), r.uniform(-35, 35) * kDegree) *
                    rotation(Vec3::UnitX(), r.uniform(-15, 20) * kDegree);
  const Joint hip[2] = {Joint::HipLeft, Joint::HipRight};
  for (std::size_t s = 0; s < 2; ++s) {
    const double side = s == 0 ? 1.0 : -1.0;
    const Vec3 h = joint_at(body.rest, hip[s]);
    t.ankle[s].x() = side * std::max(0.25 * std::abs(h.x()), r.uniform(0.04, 0.07) * H);
    t.ankle[s].z() = r.uniform(-0.04, 0.06) * H;
    t.foot_yaw[s] = side * r.uniform(0.03, 0.35);
  }
}

// Where the chest of pose `t` is: ShoulderCenter and the chest's rotation.
struct Chest {
  Vec3 centre;
  Mat3 rotation;
  std::array<Vec3, 2> shoulder;
};
Chest chest_of(const BodyMeasures& body, const PoseTargets& t) {
  const KinectJoints J = pose_joints(body, t);
  return {joint_at(J, Joint::ShoulderCenter),
          t.pelvis_rotation * t.spine_rotation,
          {joint_at(J, Joint::ShoulderLeft), joint_at(J, Joint::ShoulderRight)}};
}

// A hanging arm, a little forward or out.
void hang(const BodyMeasures& body, const Chest& c, std::size_t s, Random& r, PoseTargets& t) {
  const double side = s == 0 ? 1.0 : -1.0, H = body.height;
  const Vec3 offset = standing_targets(body).wrist[s] -
                      joint_at(body.rest, s == 0 ? Joint::ShoulderLeft : Joint::ShoulderRight);
  const Vec3 local(offset.x() + side * r.uniform(0.0, 0.05) * H, offset.y() * r.uniform(0.93, 1.0),
                   offset.z() + r.uniform(-0.03, 0.09) * H);
  t.wrist[s] = c.shoulder[s] + c.rotation * local;
  t.elbow_pole[s] = c.rotation * Vec3(side * 0.3, 0, -1);
  t.wrist_bend[s] = r.uniform(-0.1, 0.3);
}

void arms_crossed(const BodyMeasures& body, const Chest& c, Random& r, PoseTargets& t) {
  const double H = body.height;
  const double level = -r.uniform(0.07, 0.11) * H;  // below ShoulderCenter
  const double over = r.chance(0.5) ? 1.0 : -1.0;   // which forearm lies on top
  for (std::size_t s = 0; s < 2; ++s) {
    const double side = s == 0 ? 1.0 : -1.0;
    // The wrist on the other side of the chest, in front of its surface, near the other elbow.
    const Vec3 local(-side * r.uniform(0.035, 0.06) * H, level + side * over * 0.022 * H,
                     body.chest_front + (0.045 + (side * over > 0 ? 0.035 : 0.0)) * H);
    t.wrist[s] = c.centre + c.rotation * local;
    t.elbow_pole[s] = c.rotation * Vec3(side * 0.8, -1, 0.4);
    t.wrist_bend[s] = r.uniform(-0.1, 0.15);
  }
}

void hands_front(const BodyMeasures& body, const Chest& c, Random& r, PoseTargets& t) {
  const double H = body.height;
  const double level = -r.uniform(0.17, 0.3) * H;
  const double front = std::max(body.chest_front, body.belly_front) + r.uniform(0.04, 0.11) * H;
  const double centre = r.uniform(-0.02, 0.02) * H;
  for (std::size_t s = 0; s < 2; ++s) {
    const double side = s == 0 ? 1.0 : -1.0;
    const Vec3 local(centre + side * r.uniform(0.01, 0.05) * H, level + r.uniform(-0.01, 0.01) * H,
                     front);
    t.wrist[s] = c.centre + c.rotation * local;
    t.elbow_pole[s] = c.rotation * Vec3(side * 1.0, -0.6, -0.4);
    t.wrist_bend[s] = r.uniform(-0.2, 0.4);
  }
}

void reach(const BodyMeasures& body, const Chest& c, std::size_t s, Random& r, PoseTargets& t) {
  const double side = s == 0 ? 1.0 : -1.0;
  const double azimuth = r.uniform(-30, 110) * kDegree;  // 0 ahead, 90 out to that side
  const double elevation = r.uniform(-30, 75) * kDegree;
  const Vec3 dir(side * std::sin(azimuth) * std::cos(elevation), std::sin(elevation),
                 std::cos(azimuth) * std::cos(elevation));
  t.wrist[s] =
      c.shoulder[s] + c.rotation * dir * (body.upper_arm + body.forearm) * r.uniform(0.85, 0.98);
  t.elbow_pole[s] = c.rotation * Vec3(side * 0.5, -1, -0.3);
  t.wrist_bend[s] = r.uniform(-0.2, 0.3);
}

void arm_up(const BodyMeasures& body, const Chest& c, std::size_t s, Random& r, PoseTargets& t) {
  const double side = s == 0 ? 1.0 : -1.0;
  const double out = r.uniform(0, 35) * kDegree, ahead = r.uniform(-10, 25) * kDegree;
  const Vec3 dir =
      Vec3(side * std::sin(out), std::cos(out) * std::cos(ahead), std::sin(ahead)).normalized();
  t.wrist[s] =
      c.shoulder[s] + c.rotation * dir * (body.upper_arm + body.forearm) * r.uniform(0.8, 0.97);
  t.elbow_pole[s] = c.rotation * Vec3(side, 0, -0.3);
  t.wrist_bend[s] = r.uniform(-0.2, 0.2);
}

void hand_on_hip(const BodyMeasures& body, const PoseTargets& pose, std::size_t s, Random& r,
                 PoseTargets& t) {
  const double side = s == 0 ? 1.0 : -1.0, H = body.height;
  const KinectJoints J = pose_joints(body, pose);
  const Vec3 hip = joint_at(J, s == 0 ? Joint::HipLeft : Joint::HipRight);
  const Mat3 pelvis = pose.pelvis_rotation;
  t.wrist[s] = hip + pelvis * Vec3(side * (0.045 + r.uniform(0.0, 0.015)) * H,
                                   r.uniform(0.05, 0.08) * H, r.uniform(-0.02, 0.02) * H);
  t.elbow_pole[s] = pelvis * Vec3(side, 0, -0.6);
  t.wrist_bend[s] = r.uniform(0.4, 0.8);
}

}  // namespace

PoseKinds parse_pose_kinds(std::string_view text, const std::string& field) {
  if (text == "all") return kAllPoseKinds;
  PoseKinds kinds = 0;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t plus = std::min(text.find('+', start), text.size());
    const std::string_view name = text.substr(start, plus - start);
    bool found = false;
    for (int k = 0; k < kPoseKindCount; ++k)
      if (kPoseKindNames[static_cast<std::size_t>(k)] == name) {
        kinds |= 1u << static_cast<unsigned>(k);
        found = true;
      }
    if (!found) {
      std::string names;
      for (const auto n : kPoseKindNames)
        names += fmt::format("{}{}", names.empty() ? "" : ", ", n);
      throw error_at(field, fmt::format("unknown pose kind '{}': expected 'all' or kinds joined "
                                        "by '+' of {}",
                                        name, names));
    }
    start = plus + 1;
  }
  return kinds;
}

PoseTargets sample_pose(const BodyMeasures& body, PoseKind kind, Random& r) {
  PoseTargets t = standing_targets(body);
  const double H = body.height;
  if (kind == PoseKind::crouch) {
    // Knees bent, the pelvis low and back, the chest forward over the feet.
    const double leg = body.thigh + body.shin;
    const double depth = r.uniform(0.12, 0.35) * leg;
    t.pelvis.y() -= depth;
    t.pelvis.z() -= 0.35 * depth;
    sample_torso_and_legs(body, r, t, 15 + 60 * depth / leg, 25 + 60 * depth / leg);
    for (std::size_t s = 0; s < 2; ++s) {
      const double side = s == 0 ? 1.0 : -1.0;
      t.ankle[s].x() = side * r.uniform(0.06, 0.1) * H;
      t.knee_pole[s] = Vec3(side * 0.35, 0, 1);
    }
  } else {
    sample_torso_and_legs(body, r, t, -5, kind == PoseKind::reach ? 20 : 10);
    t.pelvis.y() = joint_at(body.rest, Joint::HipCenter).y();
    settle_pelvis(body, t);
  }
  const Chest c = chest_of(body, t);
  switch (kind) {
    case PoseKind::stand:
      hang(body, c, 0, r, t);
      hang(body, c, 1, r, t);
      break;
    case PoseKind::arms_crossed:
      arms_crossed(body, c, r, t);
      break;
    case PoseKind::hands_front:
      hands_front(body, c, r, t);
      break;
    case PoseKind::reach: {
      const std::size_t s = r.chance(0.5) ? 0 : 1;
      reach(body, c, s, r, t);
      if (r.chance(0.3))
        reach(body, c, 1 - s, r, t);
      else
        hang(body, c, 1 - s, r, t);
      break;
    }
    case PoseKind::arms_up: {
      const bool both = r.chance(0.6);
      const std::size_t s = r.chance(0.5) ? 0 : 1;
      arm_up(body, c, s, r, t);
      if (both)
        arm_up(body, c, 1 - s, r, t);
      else
        hang(body, c, 1 - s, r, t);
      break;
    }
    case PoseKind::hands_on_hips: {
      const bool both = r.chance(0.7);
      const std::size_t s = r.chance(0.5) ? 0 : 1;
      hand_on_hip(body, t, s, r, t);
      if (both)
        hand_on_hip(body, t, 1 - s, r, t);
      else
        hang(body, c, 1 - s, r, t);
      break;
    }
    case PoseKind::crouch:
      for (std::size_t s = 0; s < 2; ++s) {
        // Hands forward, over the knees.
        const double side = s == 0 ? 1.0 : -1.0;
        t.wrist[s] = t.pelvis + Vec3(side * r.uniform(0.06, 0.12) * H, r.uniform(0.0, 0.08) * H,
                                     r.uniform(0.14, 0.24) * H);
        t.elbow_pole[s] = c.rotation * Vec3(side * 0.6, -1, -0.2);
        t.wrist_bend[s] = r.uniform(-0.1, 0.4);
      }
      break;
  }
  return t;
}

SampledMotion::SampledMotion(const BodyMeasures& body, const SamplerOptions& o, double duration_s)
    : body_(body) {
  if ((o.kinds & kAllPoseKinds) == 0) throw Error("pose sampler: no pose kind to draw from");
  std::vector<PoseKind> kinds;
  for (int k = 0; k < kPoseKindCount; ++k)
    if (o.kinds & (1u << static_cast<unsigned>(k))) kinds.push_back(static_cast<PoseKind>(k));
  Random r(substream(o.seed, 0));
  sway_phase_ = r.uniform(0, 2 * M_PI);
  double t = 0;
  for (std::uint64_t k = 0; t <= duration_s || keys_.size() < 2; ++k) {
    Random rk(substream(o.seed, k + 1));  // each key from its own stream
    Key key;
    key.start = t;
    key.hold = rk.uniform(o.hold_min_s, o.hold_max_s);
    key.move = rk.uniform(o.move_min_s, o.move_max_s);
    key.kind = kinds[static_cast<std::size_t>(rk.below(static_cast<int>(kinds.size())))];
    key.targets = sample_pose(body, key.kind, rk);
    keys_.push_back(key);
    t += key.hold + key.move;
  }
}

std::size_t SampledMotion::key_at(double seconds) const {
  std::size_t k = 0;
  while (k + 1 < keys_.size() && keys_[k + 1].start <= seconds) ++k;
  return k;
}

PoseTargets SampledMotion::targets_at(double seconds) const {
  const std::size_t k = key_at(seconds);
  const Key& key = keys_[k];
  PoseTargets t = key.targets;
  const double s = (seconds - key.start - key.hold) / key.move;
  if (s > 0 && k + 1 < keys_.size())
    t = blend_targets(key.targets, keys_[k + 1].targets, smoothstep(s));
  // Nobody stands still: a slow sway of the pelvis over the feet.
  const double H = body_.height;
  t.pelvis.x() += 0.006 * H * std::sin(2 * M_PI * 0.23 * seconds + sway_phase_);
  t.pelvis.z() += 0.004 * H * std::sin(2 * M_PI * 0.31 * seconds + 2 * sway_phase_);
  return t;
}

KinectJoints SampledMotion::at(double seconds) const {
  return pose_joints(body_, targets_at(seconds));
}

PoseKind SampledMotion::kind_at(double seconds) const {
  const std::size_t k = key_at(seconds);
  const Key& key = keys_[k];
  if (seconds > key.start + key.hold + 0.5 * key.move && k + 1 < keys_.size())
    return keys_[k + 1].kind;
  return key.kind;
}

}  // namespace mimic::simulate
