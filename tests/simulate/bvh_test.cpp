// BVH reading (Debian's clips, a Mixamo and a Biped skeleton written here, malformed files),
// resampling to 30 Hz, and the mapping of each naming convention onto the 20 Kinect joints.
#include "firmware/simulate/bvh.hpp"

#include <filesystem>
#include <string>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "firmware/core/error.hpp"
#include "firmware/core/index.hpp"
#include "firmware/simulate/kinect_mapping.hpp"
#include "tests/simulate/simulate_fixtures.hpp"

namespace mimic::simulate {
namespace {
using ::testing::HasSubstr;

std::string describe(const KinectMapping& m, Joint j) {
  return m.description[to_size(index(j))];
}

// One joint block: name, offset, rotation channels, children.
std::string joint(const std::string& name, const std::string& offset, const std::string& children,
                  bool root = false) {
  return fmt::format("{} {}\n{{\n OFFSET {}\n CHANNELS {}\n{}}}\n", root ? "ROOT" : "JOINT", name,
                     offset,
                     root ? "6 Xposition Yposition Zposition Zrotation Xrotation Yrotation"
                          : "3 Zrotation Xrotation Yrotation",
                     children);
}
std::string end_site(const std::string& offset) {
  return fmt::format("End Site\n{{\n OFFSET {}\n}}\n", offset);
}

std::string with_motion(const std::string& hierarchy, int channels, int frames, double frame_time) {
  std::string s = "HIERARCHY\n" + hierarchy +
                  fmt::format("MOTION\nFrames: {}\nFrame Time: {}\n", frames, frame_time);
  for (int f = 0; f < frames; ++f) {
    for (int c = 0; c < channels; ++c) s += c == 1 ? "90 " : "0 ";  // hips 90 units up
    s += "\n";
  }
  return s;
}

// A Mixamo export (centimetres, "mixamorig:" prefix, three spine joints, a neck, fingers on the
// hands), y up.
std::string mixamo_skeleton() {
  auto arm = [](const std::string& side, double sx) {
    const std::string p = "mixamorig:" + side;
    return joint(p + "Shoulder", fmt::format("{} 12 0", sx * 6),
                 joint(p + "Arm", fmt::format("{} 0 0", sx * 12),
                       joint(p + "ForeArm", fmt::format("{} 0 0", sx * 27),
                             joint(p + "Hand", fmt::format("{} 0 0", sx * 25),
                                   joint(p + "HandIndex1", fmt::format("{} 0 2", sx * 9),
                                         end_site(fmt::format("{} 0 0", sx * 4))) +
                                       joint(p + "HandThumb1", fmt::format("{} 0 3", sx * 3),
                                             end_site(fmt::format("{} 0 2", sx * 3)))))));
  };
  auto leg = [](const std::string& side, double sx) {
    const std::string p = "mixamorig:" + side;
    return joint(
        p + "UpLeg", fmt::format("{} -6 0", sx * 9),
        joint(p + "Leg", "0 -42 0",
              joint(p + "Foot", "0 -41 0", joint(p + "ToeBase", "0 -7 12", end_site("0 0 5")))));
  };
  const std::string head =
      joint("mixamorig:Neck", "0 14 0", joint("mixamorig:Head", "0 9 0", end_site("0 18 0")));
  const std::string spine =
      joint("mixamorig:Spine", "0 10 0",
            joint("mixamorig:Spine1", "0 12 0",
                  joint("mixamorig:Spine2", "0 13 0", head + arm("Left", 1) + arm("Right", -1))));
  return joint("mixamorig:Hips", "0 0 0", spine + leg("Left", 1) + leg("Right", -1), true);
}
constexpr int kMixamoChannels = 6 + 3 * 25;

TEST(Bvh, ReadsTheCmuClip) {
  const BvhClip clip = read_bvh(test::bvh_path("01_01.bvh"));
  EXPECT_EQ(clip.frame_count(), 2752);
  EXPECT_NEAR(clip.frame_time, 1.0 / 120, 1e-6);
  EXPECT_EQ(clip.joints.front().name, "Hips");
  EXPECT_EQ(clip.joints.front().channels.size(), 6u);
  EXPECT_EQ(clip.motion.cols(), 6 + 3 * 30);
  int end_sites = 0;
  for (const auto& j : clip.joints) end_sites += j.end_site;
  EXPECT_EQ(static_cast<int>(clip.joints.size()) - end_sites, 31);
}

TEST(Bvh, ReadsBoxingToesAndIgnoresItsExtraFrame) {
  // The file declares 3069 frames and holds 3070 rows: whole extra rows are tolerated.
  const BvhClip clip = read_bvh(test::bvh_path("Boxing_Toes.bvh"));
  EXPECT_EQ(clip.frame_count(), 3069);
  EXPECT_NEAR(clip.frame_time, 0.01, 1e-9);
}

TEST(Bvh, MapsTheCmuConvention) {
  const KinectMapping m = map_to_kinect(read_bvh(test::bvh_path("01_01.bvh")));
  EXPECT_EQ(describe(m, Joint::ShoulderLeft), "LeftArm");  // CMU's LeftShoulder is the clavicle
  EXPECT_EQ(describe(m, Joint::ElbowLeft), "LeftForeArm");
  EXPECT_EQ(describe(m, Joint::WristRight), "RightHand");
  EXPECT_EQ(describe(m, Joint::HipLeft), "LeftUpLeg");  // not LHipJoint
  EXPECT_EQ(describe(m, Joint::KneeRight), "RightLeg");
  EXPECT_EQ(describe(m, Joint::AnkleLeft), "LeftFoot");
  EXPECT_EQ(describe(m, Joint::FootLeft), "LeftToeBase");
  EXPECT_EQ(describe(m, Joint::HipCenter), "Hips");
  EXPECT_THAT(describe(m, Joint::ShoulderCenter), HasSubstr("Neck"));
}

TEST(Bvh, MapsTheMotionBuilderConventionOfBoxingToes) {
  const KinectMapping m = map_to_kinect(read_bvh(test::bvh_path("Boxing_Toes.bvh")));
  EXPECT_EQ(describe(m, Joint::ShoulderLeft), "LeftShoulder");  // its clavicle is LeftCollar
  EXPECT_EQ(describe(m, Joint::ElbowLeft), "LeftElbow");
  EXPECT_EQ(describe(m, Joint::WristRight), "RightWrist");
  EXPECT_EQ(describe(m, Joint::HipLeft), "LeftHip");
  EXPECT_EQ(describe(m, Joint::KneeRight), "RightKnee");
  EXPECT_EQ(describe(m, Joint::AnkleLeft), "LeftAnkle");
  EXPECT_EQ(describe(m, Joint::FootRight), "RightToes");
  EXPECT_THAT(describe(m, Joint::Spine), HasSubstr("Ab"));
}

TEST(Bvh, MapsAMixamoSkeletonAndPlacesTheSpineGeometrically) {
  const BvhClip clip =
      parse_bvh(with_motion(mixamo_skeleton(), kMixamoChannels, 3, 1.0 / 30), "mixamo.bvh");
  const KinectMapping m = map_to_kinect(clip);
  EXPECT_EQ(describe(m, Joint::ShoulderLeft), "mixamorig:LeftArm");
  EXPECT_EQ(describe(m, Joint::ElbowRight), "mixamorig:RightForeArm");
  EXPECT_EQ(describe(m, Joint::WristLeft), "mixamorig:LeftHand");
  EXPECT_EQ(describe(m, Joint::KneeLeft), "mixamorig:LeftLeg");
  EXPECT_EQ(describe(m, Joint::FootRight), "mixamorig:RightToeBase");
  // The hand point lies between the wrist and the fingers.
  EXPECT_THAT(describe(m, Joint::HandLeft), HasSubstr("LeftHandIndex1"));
  // Three spine joints and a neck: ShoulderCenter where the chain passes the shoulders' midpoint
  // (height 47 = 10 + 12 + 13 + 12), Spine a fifth of the way up from the hips.
  const KinectJoints J = kinect_joints(m, bvh_rest_pose(clip));  // hips at the origin
  EXPECT_NEAR(J(index(Joint::ShoulderCenter), 1), 47, 1.0);
  EXPECT_NEAR(J(index(Joint::Spine), 1), 0.2 * 47, 1.0);
  EXPECT_NEAR(J(index(Joint::Head), 1), 35 + 14 + 9 + 9, 1.0);  // halfway up the head
  // The motion's first frame lifts the hips 90 units.
  EXPECT_NEAR(kinect_joints(m, bvh_pose(clip, 0))(index(Joint::Head), 1), 90 + 67, 1e-9);
  EXPECT_NEAR(J(index(Joint::ShoulderLeft), 0), 18, 1e-9);
}

TEST(Bvh, MapsBipedSideLettersAndUnderscoreSuffixes) {
  // Side as a lone letter ("L_UpperArm"), as a suffix ("forearm_l"), and calf/thigh for the leg.
  const std::string h = joint(
      "pelvis", "0 0 0",
      joint("spine_01", "0 20 0",
            joint("neck_01", "0 25 0", joint("head", "0 10 0", end_site("0 20 0"))) +
                joint("L_UpperArm", "15 22 0",
                      joint("forearm_l", "28 0 0", joint("hand_l", "26 0 0", end_site("15 0 0")))) +
                joint("R_UpperArm", "-15 22 0",
                      joint("forearm_r", "-28 0 0",
                            joint("hand_r", "-26 0 0", end_site("-15 0 0"))))) +
          joint("L_Thigh", "9 -5 0",
                joint("L_Calf", "0 -42 0", joint("L_Foot", "0 -41 0", end_site("0 -5 14")))) +
          joint("R_Thigh", "-9 -5 0",
                joint("R_Calf", "0 -42 0", joint("R_Foot", "0 -41 0", end_site("0 -5 14")))),
      true);
  const KinectMapping m = map_to_kinect(parse_bvh(with_motion(h, 6 + 3 * 15, 2, 0.04), "ue.bvh"));
  EXPECT_EQ(describe(m, Joint::ShoulderLeft), "L_UpperArm");
  EXPECT_EQ(describe(m, Joint::ElbowRight), "forearm_r");
  EXPECT_EQ(describe(m, Joint::KneeLeft), "L_Calf");
  EXPECT_EQ(describe(m, Joint::HipRight), "R_Thigh");
  EXPECT_EQ(describe(m, Joint::FootLeft), "L_Foot_End");  // no toe joint: the end site
}

TEST(Bvh, RefusesASkeletonWithoutArmsListingWhatIsMissing) {
  const std::string h = joint(
      "Hips", "0 0 0",
      joint("Chest", "0 30 0", joint("Head", "0 30 0", end_site("0 20 0"))) +
          joint("LeftUpLeg", "9 -5 0",
                joint("LeftLeg", "0 -42 0", joint("LeftFoot", "0 -41 0", end_site("0 -5 14")))) +
          joint("RightUpLeg", "-9 -5 0",
                joint("RightLeg", "0 -42 0", joint("RightFoot", "0 -41 0", end_site("0 -5 14")))),
      true);
  const BvhClip clip = parse_bvh(with_motion(h, 6 + 3 * 8, 2, 0.04), "legs-only.bvh");
  try {
    map_to_kinect(clip);
    FAIL() << "a skeleton without arms was accepted";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_THAT(what, HasSubstr("legs-only.bvh"));
    EXPECT_THAT(what, HasSubstr("left elbow"));
    EXPECT_THAT(what, HasSubstr("right elbow"));
    EXPECT_THAT(what, ::testing::Not(HasSubstr("knee")));
    EXPECT_THAT(what, ::testing::Not(HasSubstr("head")));
  }
}

TEST(Bvh, MalformedFilesNameTheLineAndWhatWasExpected) {
  const std::string good = with_motion(mixamo_skeleton(), kMixamoChannels, 2, 0.04);
  auto error_of = [](const std::string& text) {
    try {
      parse_bvh(text, "bad.bvh");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  std::string s = good;
  s.replace(s.find("Zrotation"), 9, "Wrotation");
  EXPECT_THAT(error_of(s), ::testing::MatchesRegex("bad.bvh:5: unknown channel 'Wrotation'.*"));
  EXPECT_THAT(error_of(good.substr(0, good.size() - 40)),
              HasSubstr("the header promises 2 frames"));
  EXPECT_THAT(error_of(good + " 1 2 3"), HasSubstr("3 values after the last of 2 frames"));
  s = good;
  s.replace(s.find("Frame Time: 0.04"), 16, "Frame Time: -1");
  EXPECT_THAT(error_of(s), HasSubstr("frame time must be"));
  s = good;
  s.replace(s.rfind("0 \n"), 1, "x");
  EXPECT_THAT(error_of(s), HasSubstr("expected a number, found 'x'"));
  EXPECT_THAT(error_of("HIERARCHY\nJOINT Hips\n"), HasSubstr("bad.bvh:2: expected ROOT"));
  EXPECT_THAT(error_of(""), HasSubstr("bad.bvh:1: unexpected end of file"));
}

TEST(Bvh, PoseAtAnyTimeBlendsNeighbouringFrames) {
  // A root sliding 1 unit a frame along x and turning 3 degrees a frame about y, at 120 Hz.
  std::string s =
      "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition "
      "Zrotation Xrotation Yrotation\n JOINT Head\n {\n  OFFSET 0 10 0\n  CHANNELS 3 Zrotation "
      "Xrotation Yrotation\n  End Site\n  {\n   OFFSET 0 5 0\n  }\n }\n}\nMOTION\nFrames: 121\n"
      "Frame Time: 0.00833333\n";
  for (int f = 0; f < 121; ++f) s += fmt::format("{} 0 0 0 0 {} 0 0 0\n", f, 3 * f);
  const BvhClip clip = parse_bvh(s, "slide.bvh");
  EXPECT_NEAR(clip.duration(), 1.0, 1e-5);
  // 30 Hz frame k is 120 Hz frame 4k exactly.
  for (int k : {0, 1, 7, 14}) {
    const JointFrames f = bvh_pose(clip, k / 30.0);
    EXPECT_NEAR(f[0].translation().x(), 4 * k, 1e-3) << k;
    const double yaw = std::atan2(f[0].linear()(0, 2), f[0].linear()(0, 0)) * 180 / M_PI;
    EXPECT_NEAR(yaw, 12 * k, 1e-2) << k;
  }
  // Halfway between two frames: translation and rotation halfway.
  const JointFrames half = bvh_pose(clip, 2.5 / 120);
  EXPECT_NEAR(half[0].translation().x(), 2.5, 1e-3);
  EXPECT_NEAR(std::atan2(half[0].linear()(0, 2), half[0].linear()(0, 0)) * 180 / M_PI, 7.5, 1e-2);
  // Past the end: the last frame.
  EXPECT_NEAR(bvh_pose(clip, 5.0)[0].translation().x(), 120, 1e-9);
  // The rest pose ignores the motion.
  EXPECT_NEAR(bvh_rest_pose(clip)[2].translation().y(), 15, 1e-12);
}

}  // namespace
}  // namespace mimic::simulate
