// Poses without motion capture (pose_model.hpp, pose_sampler.hpp) and clips as motion
// (clip_motion.hpp): bone lengths kept, joints within human ranges, the kinds of pose doing what
// they say, the walk cycle, and the mirrored, time-warped and ping-ponged clips.
#include <cmath>
#include <memory>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "firmware/core/error.hpp"
#include "firmware/simulate/clip_motion.hpp"
#include "firmware/simulate/pose_sampler.hpp"
#include "tests/simulate/simulate_fixtures.hpp"

namespace mimic::simulate {
namespace {
using Vec3 = Eigen::Vector3d;

double bone(const KinectJoints& J, int j) {
  return (J.row(j) - J.row(kJointParent[static_cast<std::size_t>(j)])).norm();
}
// The angle (degrees) between the bones parent->j and j->child: 0 when straight.
double flexion(const KinectJoints& J, Joint parent, Joint j, Joint child) {
  const Vec3 a = (joint_at(J, j) - joint_at(J, parent)).normalized(),
             b = (joint_at(J, child) - joint_at(J, j)).normalized();
  return std::acos(std::clamp(a.dot(b), -1.0, 1.0)) * 180 / M_PI;
}

const BodyMeasures& man_body() {
  static const BodyMeasures body = measure_body(rig_body(test::man(), {}));
  return body;
}

TEST(PoseModel, MeasuresTheRig) {
  const BodyMeasures& b = man_body();
  EXPECT_NEAR(b.height, 1750, 1);
  EXPECT_NEAR(joint_at(b.rest, Joint::HipCenter).x(), 0, 1e-9);
  EXPECT_NEAR(joint_at(b.rest, Joint::HipCenter).z(), 0, 1e-9);
  EXPECT_NEAR((b.upper_arm + b.forearm) / b.height, 0.33, 0.06);
  EXPECT_NEAR((b.thigh + b.shin) / b.height, 0.47, 0.05);
  // The chest's and belly's surface lies some 6-15 cm before the spine.
  EXPECT_GT(b.chest_front, 50);
  EXPECT_LT(b.chest_front, 160);
  EXPECT_GT(b.belly_front, 40);
  EXPECT_LT(b.belly_front, 160);
}

TEST(PoseModel, StandingKeepsBonesFeetAndHangsTheArms) {
  const BodyMeasures& b = man_body();
  const KinectJoints J = pose_joints(b, standing_targets(b));
  for (int j = 1; j < kJointCount; ++j)
    EXPECT_NEAR(bone(J, j), bone(b.rest, j), 1e-6) << kJointNames[static_cast<std::size_t>(j)];
  // The rest skeleton is the rig's limbs, symmetric and square.
  EXPECT_NEAR(bone(b.rest, index(Joint::KneeLeft)), b.thigh, 1e-6);
  EXPECT_NEAR(bone(b.rest, index(Joint::AnkleRight)), b.shin, 1e-6);
  EXPECT_NEAR(bone(b.rest, index(Joint::WristLeft)), b.forearm, 1e-6);
  EXPECT_NEAR(joint_at(b.rest, Joint::ShoulderLeft).x(),
              -joint_at(b.rest, Joint::ShoulderRight).x(), 1e-9);
  EXPECT_NEAR(joint_at(b.rest, Joint::ShoulderLeft).z(), joint_at(b.rest, Joint::ShoulderRight).z(),
              1e-9);
  EXPECT_NEAR(joint_at(b.rest, Joint::HipLeft).z(), joint_at(b.rest, Joint::HipRight).z(), 1e-9);
  EXPECT_NEAR(joint_at(J, Joint::AnkleLeft).y(), joint_at(b.rest, Joint::AnkleLeft).y(), 1.0);
  EXPECT_LT(joint_at(J, Joint::WristLeft).y(), joint_at(J, Joint::HipCenter).y());
  EXPECT_GT(joint_at(J, Joint::WristLeft).x(), joint_at(J, Joint::HipLeft).x());  // left is +x
  EXPECT_LT(joint_at(J, Joint::WristRight).x(), joint_at(J, Joint::HipRight).x());
}

TEST(PoseModel, InverseKinematicsReachesWhatItCanAndNoFurther) {
  const BodyMeasures& b = man_body();
  PoseTargets t = standing_targets(b);
  const Vec3 shoulder = joint_at(b.rest, Joint::ShoulderLeft);
  t.wrist[0] = shoulder + Vec3(0.1, 0.2, 0.3).normalized() * 0.7 * (b.upper_arm + b.forearm);
  KinectJoints J = pose_joints(b, t);
  EXPECT_LT((joint_at(J, Joint::WristLeft) - t.wrist[0]).norm(), 1e-6);
  EXPECT_NEAR(bone(J, index(Joint::ElbowLeft)), b.upper_arm, 1e-6);
  EXPECT_NEAR(bone(J, index(Joint::WristLeft)), b.forearm, 1e-6);
  // Too far: the arm points at the target at full length.
  t.wrist[0] = shoulder + Vec3(0, 0, 3 * b.height);
  J = pose_joints(b, t);
  EXPECT_NEAR((joint_at(J, Joint::WristLeft) - shoulder).norm(), b.upper_arm + b.forearm,
              0.01 * b.height);
  EXPECT_LT(flexion(J, Joint::ShoulderLeft, Joint::ElbowLeft, Joint::WristLeft), 8);
  // Too near: the elbow stops at 150 degrees.
  t.wrist[0] = shoulder;
  J = pose_joints(b, t);
  EXPECT_NEAR(flexion(J, Joint::ShoulderLeft, Joint::ElbowLeft, Joint::WristLeft), 150, 0.5);
}

// Every kind of pose, 40 draws each: the rig's bone lengths, elbows and knees within their ranges,
// feet on the floor (not below it), the hands outside the torso, and what the kind says.
TEST(PoseSampler, EveryKindIsAPlausiblePose) {
  const BodyMeasures& b = man_body();
  const double H = b.height;
  for (int kind = 0; kind < kPoseKindCount; ++kind) {
    const auto name = kPoseKindNames[static_cast<std::size_t>(kind)];
    Random r(static_cast<std::uint64_t>(100 + kind));
    for (int n = 0; n < 40; ++n) {
      const KinectJoints J = pose_joints(b, sample_pose(b, static_cast<PoseKind>(kind), r));
      for (int j = 1; j < kJointCount; ++j)
        ASSERT_NEAR(bone(J, j), bone(b.rest, j), 1e-6)
            << name << " " << kJointNames[static_cast<std::size_t>(j)];
      for (const auto& [s, e, w] :
           {std::tuple{Joint::ShoulderLeft, Joint::ElbowLeft, Joint::WristLeft},
            std::tuple{Joint::ShoulderRight, Joint::ElbowRight, Joint::WristRight}})
        ASSERT_LE(flexion(J, s, e, w), 150.5) << name;
      for (const auto& [h, k, a] :
           {std::tuple{Joint::HipLeft, Joint::KneeLeft, Joint::AnkleLeft},
            std::tuple{Joint::HipRight, Joint::KneeRight, Joint::AnkleRight}})
        ASSERT_LE(flexion(J, h, k, a), 145.5) << name;
      ASSERT_GT(J.col(1).minCoeff(), 0) << name << ": a joint below the floor";
      // The wrists stay out of the torso: farther from the spine's line than its surface.
      const Vec3 lo = joint_at(J, Joint::HipCenter), hi = joint_at(J, Joint::ShoulderCenter);
      for (Joint w : {Joint::WristLeft, Joint::WristRight}) {
        const Vec3 p = joint_at(J, w);
        const double s = std::clamp((p - lo).dot(hi - lo) / (hi - lo).squaredNorm(), 0.0, 1.0);
        ASSERT_GT((p - (lo + s * (hi - lo))).norm(), 0.9 * std::min(b.chest_front, b.belly_front))
            << name << " draw " << n;
      }
      const Vec3 wl = joint_at(J, Joint::WristLeft), wr = joint_at(J, Joint::WristRight);
      const Vec3 sc = joint_at(J, Joint::ShoulderCenter), head = joint_at(J, Joint::Head);
      switch (static_cast<PoseKind>(kind)) {
        case PoseKind::arms_crossed:
          // Each wrist across the chest's midline, in front of it, the forearms crossing.
          EXPECT_LT((wl - sc).dot(joint_at(J, Joint::ShoulderLeft) - sc), 0) << n;
          EXPECT_LT((wr - sc).dot(joint_at(J, Joint::ShoulderRight) - sc), 0) << n;
          EXPECT_GT(wl.z() - sc.z(), 0.5 * b.chest_front) << n;
          break;
        case PoseKind::hands_front:
          EXPECT_LT((wl - wr).norm(), 0.15 * H) << n;
          EXPECT_GT(0.5 * (wl + wr).z() - joint_at(J, Joint::Spine).z(), b.belly_front) << n;
          break;
        case PoseKind::arms_up:
          EXPECT_GT(std::max(wl.y(), wr.y()), head.y()) << n;
          break;
        case PoseKind::reach:
          EXPECT_GT(std::max((wl - joint_at(J, Joint::ShoulderLeft)).norm(),
                             (wr - joint_at(J, Joint::ShoulderRight)).norm()),
                    0.8 * (b.upper_arm + b.forearm))
              << n;
          break;
        case PoseKind::crouch:
          EXPECT_LT(joint_at(J, Joint::HipCenter).y(),
                    joint_at(b.rest, Joint::HipCenter).y() - 0.1 * (b.thigh + b.shin))
              << n;
          EXPECT_GT(flexion(J, Joint::HipLeft, Joint::KneeLeft, Joint::AnkleLeft), 30) << n;
          break;
        case PoseKind::hands_on_hips:
          EXPECT_LT(std::min((wl - joint_at(J, Joint::HipLeft)).norm(),
                             (wr - joint_at(J, Joint::HipRight)).norm()),
                    0.13 * H)
              << n;
          break;
        case PoseKind::stand:
          EXPECT_LT(std::max(wl.y(), wr.y()), joint_at(J, Joint::Spine).y()) << n;
          break;
      }
    }
  }
}

TEST(PoseSampler, MotionIsSmoothDeterministicAndKeepsToItsKinds) {
  const BodyMeasures& b = man_body();
  SamplerOptions o;
  o.seed = 7;
  o.kinds = pose_kinds({PoseKind::arms_crossed, PoseKind::hands_front});
  const SampledMotion a(b, o, 20), same(b, o, 20);
  o.seed = 8;
  const SampledMotion other(b, o, 20);
  EXPECT_EQ(a.at(3.3), same.at(3.3));
  EXPECT_NE(a.at(3.3), other.at(3.3));
  int crossed = 0, front = 0;
  KinectJoints previous = a.at(0);
  for (int k = 1; k <= 600; ++k) {
    const double t = k / 30.0;
    const KinectJoints J = a.at(t);
    // No joint moves faster than 3 m/s (100 mm a frame).
    EXPECT_LT((J - previous).rowwise().norm().maxCoeff(), 100) << "frame " << k;
    previous = J;
    const PoseKind kind = a.kind_at(t);
    ASSERT_TRUE(kind == PoseKind::arms_crossed || kind == PoseKind::hands_front);
    crossed += kind == PoseKind::arms_crossed;
    front += kind == PoseKind::hands_front;
  }
  EXPECT_GT(crossed, 60);
  EXPECT_GT(front, 60);
}

TEST(PoseSampler, ParsesKindsByName) {
  EXPECT_EQ(parse_pose_kinds("all", "--poses"), kAllPoseKinds);
  EXPECT_EQ(parse_pose_kinds("arms-crossed+crouch", "--poses"),
            pose_kinds({PoseKind::arms_crossed, PoseKind::crouch}));
  EXPECT_THAT([] { parse_pose_kinds("arms-crossed+dance", "--poses"); },
              ::testing::ThrowsMessage<Error>(
                  ::testing::HasSubstr("--poses: unknown pose kind 'dance': expected 'all' or "
                                       "kinds joined by '+' of stand, arms-crossed")));
}

TEST(Walk, FeetAlternateOnTheFloorWithTheLegsInReach) {
  const BodyMeasures& b = man_body();
  const double floor = joint_at(b.rest, Joint::AnkleLeft).y();
  int left_up = 0, right_up = 0, both_up = 0;
  for (int k = 0; k < 60; ++k) {
    const double phase = k / 60.0;
    const PoseTargets t = walk_targets(b, phase);
    const KinectJoints J = pose_joints(b, t);
    const bool l = joint_at(J, Joint::AnkleLeft).y() > floor + 5,
               r = joint_at(J, Joint::AnkleRight).y() > floor + 5;
    left_up += l;
    right_up += r;
    both_up += l && r;
    // The IK reaches the targets: no leg is stretched past its length.
    EXPECT_LT((joint_at(J, Joint::AnkleLeft) - t.ankle[0]).norm(), 1.0) << phase;
    EXPECT_LT((joint_at(J, Joint::AnkleRight) - t.ankle[1]).norm(), 1.0) << phase;
  }
  EXPECT_GT(left_up, 15);
  EXPECT_GT(right_up, 15);
  EXPECT_EQ(both_up, 0);
  EXPECT_NEAR(stride_length(b), 0.7 * b.height, 1e-9);
}

class ClipMotionTest : public ::testing::Test {
 protected:
  static std::shared_ptr<const BvhClip> clip() {
    static const auto c = std::make_shared<const BvhClip>(read_bvh(test::bvh_path("01_01.bvh")));
    return c;
  }
};

TEST_F(ClipMotionTest, FacesForwardOnTheFloorWithTheTravelTakenOut) {
  const ClipMotion m(clip(), man_body(), {});
  const KinectJoints first = m.at(0);
  EXPECT_GT(joint_at(first, Joint::HipLeft).x(), joint_at(first, Joint::HipRight).x() + 100);
  double far = 0;
  for (double t = 0; t < clip()->duration(); t += 0.5) {
    const Vec3 hip = joint_at(m.at(t), Joint::HipCenter);
    far = std::max(far, std::hypot(hip.x(), hip.z()));
  }
  // 01_01 jumps forward over metres; what is left is the sway within a second.
  EXPECT_LT(far, 700);
  const double lowest =
      std::min(joint_at(first, Joint::AnkleLeft).y(), joint_at(first, Joint::AnkleRight).y());
  EXPECT_NEAR(lowest,
              std::min(joint_at(man_body().rest, Joint::AnkleLeft).y(),
                       joint_at(man_body().rest, Joint::AnkleRight).y()),
              60);
}

// CMU 01_03 climbs onto things and jumps off: what the performer stands on is taken out (the
// person stands on the floor), the jumps stay (brief flights).
TEST_F(ClipMotionTest, ClimbingStaysOnTheFloorJumpsLeaveIt) {
  const auto climb = std::make_shared<const BvhClip>(read_bvh(test::bvh_path("01_03.bvh")));
  const ClipMotion m(climb, man_body(), {});
  const auto lowest = [](const KinectJoints& J) {
    return std::min({J(index(Joint::FootLeft), 1), J(index(Joint::FootRight), 1),
                     J(index(Joint::AnkleLeft), 1), J(index(Joint::AnkleRight), 1)});
  };
  const double floor = lowest(man_body().rest);
  int grounded = 0, flying = 0, frames = 0;
  for (double t = 0; t < climb->duration(); t += 0.1, ++frames) {
    const double gap = lowest(m.at(t)) - floor;
    EXPECT_GT(gap, -30) << t;
    grounded += gap < 100;
    flying += gap > 150;
  }
  EXPECT_GT(grounded, 0.85 * frames);
  EXPECT_GT(flying, 0);  // it does jump
}

TEST_F(ClipMotionTest, MirrorSwapsSidesExactly) {
  ClipOptions o;
  const ClipMotion plain(clip(), man_body(), o);
  o.mirror = true;
  const ClipMotion mirrored(clip(), man_body(), o);
  for (double t : {0.0, 2.5, 7.1}) {
    const KinectJoints a = plain.at(t), b = mirrored.at(t);
    for (int j = 0; j < kJointCount; ++j) {
      const int m = kJointMirror[static_cast<std::size_t>(j)];
      EXPECT_NEAR(b(j, 0), -a(m, 0), 1e-9);
      EXPECT_NEAR(b(j, 1), a(m, 1), 1e-9);
      EXPECT_NEAR(b(j, 2), a(m, 2), 1e-9);
    }
  }
}

TEST_F(ClipMotionTest, TimeWarpsAndPlaysOnBackwardsPastTheEnd) {
  ClipOptions o;
  o.speed = 2;
  o.start_s = 1;
  const ClipMotion fast(clip(), man_body(), o);
  const ClipMotion normal(clip(), man_body(), {});
  EXPECT_LT((fast.at(1.5) - normal.at(4.0)).cwiseAbs().maxCoeff(), 1e-9);
  const double D = clip()->duration();
  EXPECT_NEAR(normal.clip_time(D + 1), D - 1, 1e-9);
  EXPECT_NEAR(normal.clip_time(2 * D + 1), 1, 1e-9);
  o = {};
  o.warp = 0.5;
  const ClipMotion warped(clip(), man_body(), o);
  double lo = 1e9, hi = 0;
  for (double t = 0; t < 8; t += 0.05) {
    const double rate = (warped.clip_time(t + 0.01) - warped.clip_time(t)) / 0.01;
    lo = std::min(lo, rate);
    hi = std::max(hi, rate);
  }
  EXPECT_NEAR(lo, 0.5, 0.02);
  EXPECT_NEAR(hi, 1.5, 0.02);
  o = {};
  o.speed = 5;
  EXPECT_THAT([&] { ClipMotion(clip(), man_body(), o); },
              ::testing::ThrowsMessage<Error>(::testing::HasSubstr("--speed: 5 is outside")));
}

}  // namespace
}  // namespace mimic::simulate
