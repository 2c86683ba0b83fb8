// The simulator end to end on the real inputs (man.off, Debian's BVH clips): the rig, the truth
// joints (bone lengths, feet on the floor, facing, in view, matching the depth image), the 30 Hz
// resampling, and the dump it writes (INDEX.txt pacing, accelerometer, truth.csv).
#include "firmware/simulate/kinect_simulator.hpp"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <sstream>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "firmware/capture/fakenect_dump.hpp"
#include "firmware/core/atomic_file.hpp"
#include "firmware/core/error.hpp"
#include "firmware/core/index.hpp"
#include "tests/simulate/simulate_fixtures.hpp"

namespace mimic::simulate {
namespace {
namespace fs = std::filesystem;
using ::testing::HasSubstr;

Eigen::Vector3d at(const KinectJoints& J, Joint j) {
  return J.row(index(j)).transpose();
}
double bone(const KinectJoints& J, Joint a, Joint b) {
  return (at(J, a) - at(J, b)).norm();
}

TEST(BodyRig, JointsSitInsideTheBodyAtHumanProportions) {
  const BodyRig rig = rig_body(test::man(), {});
  const double H = 1750;
  EXPECT_NEAR(rig.V.col(1).maxCoeff(), H, 1.0);
  EXPECT_NEAR(rig.V.col(1).minCoeff(), 0, 1.0);
  for (int s = 0; s < 2; ++s) {
    const Joint sh = s ? Joint::ShoulderRight : Joint::ShoulderLeft,
                el = s ? Joint::ElbowRight : Joint::ElbowLeft,
                wr = s ? Joint::WristRight : Joint::WristLeft,
                hi = s ? Joint::HipRight : Joint::HipLeft,
                kn = s ? Joint::KneeRight : Joint::KneeLeft,
                an = s ? Joint::AnkleRight : Joint::AnkleLeft;
    EXPECT_NEAR(bone(rig.joints, sh, el) / H, 0.17, 0.055)
        << "upper arm " << s;  // man.off bends its left arm
    EXPECT_NEAR(bone(rig.joints, el, wr) / H, 0.15, 0.04) << "forearm " << s;
    EXPECT_NEAR(bone(rig.joints, hi, kn) / H, 0.23, 0.04) << "thigh " << s;
    EXPECT_NEAR(bone(rig.joints, kn, an) / H, 0.24, 0.04) << "shin " << s;
    // The body's left is +x in the rig's frame.
    EXPECT_GT(at(rig.joints, sh).x() * (s ? -1 : 1), 0.05 * H);
  }
  // Every vertex is weighted to at most kInfluences bones, the weights summing to 1, the largest
  // first.
  for (std::size_t i = 0; i < rig.weight.size(); ++i) {
    float sum = 0;
    for (std::size_t k = 0; k < kInfluences; ++k) sum += rig.weight[i][k];
    ASSERT_NEAR(sum, 1.0f, 1e-5f) << "vertex " << i;
    ASSERT_GE(rig.weight[i][0], rig.weight[i][1]);
    ASSERT_GE(rig.bone[i][0], 1);
  }
  // The rest pose skins to the rest mesh.
  const RigPose rest = pose_rig(rig, rig.joints);
  geometry::Vertices out;
  skin(rig, rest, out);
  EXPECT_LT((out - rig.V).cwiseAbs().maxCoeff(), 1e-3);
}

// Posed by each of Debian's clips, the skin does not tear: no edge of the mesh stretches past 4
// times its rest length and 5 cm (neighbours weighted to unrelated bones would).
TEST(BodyRig, SkinDoesNotTearWhenPosed) {
  const BodyRig rig = rig_body(test::man(), {});
  for (const char* name : {"01_01.bvh", "01_03.bvh", "Boxing_Toes.bvh"}) {
    const BvhClip clip = read_bvh(test::bvh_path(name));
    SceneOptions o;
    o.noise = false;
    KinectSimulator sim(clip, test::man(), o);
    SimulatedFrame f;
    int torn = 0;
    for (int k = 0; k < std::min(sim.frame_count(), 300); k += 25) {
      sim.render(k, f);
      const RigPose pose = pose_rig(rig, f.truth);
      geometry::Vertices out;
      skin(rig, pose, out);
      for (Eigen::Index t = 0; t < rig.F.rows(); ++t)
        for (int e = 0; e < 3; ++e) {
          const int i = rig.F(t, e), j = rig.F(t, (e + 1) % 3);
          const double rest = (rig.V.row(i) - rig.V.row(j)).norm(),
                       posed = (out.row(i) - out.row(j)).norm();
          torn += posed > 50 && posed > 4 * rest;
        }
    }
    EXPECT_LE(torn, 20) << name;  // a few creases at armpits and groin are linear blend skinning's
  }
}

TEST(BodyRig, RefusesOutOfRangeHeightAndGirth) {
  BodyOptions o;
  o.height_mm = 2300;
  EXPECT_THAT([&] { rig_body(test::man(), o); },
              ::testing::ThrowsMessage<Error>(HasSubstr("--height")));
  o.height_mm = 1700;
  o.girth = 1.5;
  EXPECT_THAT([&] { rig_body(test::man(), o); },
              ::testing::ThrowsMessage<Error>(HasSubstr("--girth")));
}

Eigen::Vector3d mid_head(const BodyRig& rig) {
  // The middle of the head's cross-section at the head joint's height (within 3 % of stature).
  const double H = rig.V.col(1).maxCoeff(), y = rig.joints(index(Joint::Head), 1);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (Eigen::Index i = 0; i < rig.V.rows(); ++i)
    if (std::abs(rig.V(i, 1) - y) < 0.03 * H && std::abs(rig.V(i, 0)) < 0.1 * H) {
      lo = lo.cwiseMin(rig.V.row(i).transpose());
      hi = hi.cwiseMax(rig.V.row(i).transpose());
    }
  return 0.5 * (lo + hi);
}

// Other humans: human.off and human-blend.off (assimp-testmodels, human.off in five parts: the
// body, eyes and their corneas) rig with arms of human proportions hanging at their sides and the
// head joint in the middle of the head; what the rig cannot place is refused saying so.
TEST(BodyRig, RigsOtherHumansAndRefusesWhatIsNoStandingHuman) {
  MIMIC_NEED_CONVERTED_SAMPLES();
  for (const char* name : {"man.off", "human.off", "human-blend.off"}) {
    const BodyRig rig = rig_body(geometry::read_off(test::sample_path(name)), {});
    const double H = 1750;
    for (int s = 0; s < 2; ++s) {
      const double side = s ? -1 : 1;
      const Joint sh = s ? Joint::ShoulderRight : Joint::ShoulderLeft,
                  el = s ? Joint::ElbowRight : Joint::ElbowLeft,
                  wr = s ? Joint::WristRight : Joint::WristLeft;
      EXPECT_NEAR(bone(rig.joints, sh, el) / H, 0.17, 0.05) << name << " upper arm " << s;
      EXPECT_NEAR(bone(rig.joints, el, wr) / H, 0.15, 0.04) << name << " forearm " << s;
      EXPECT_GT(at(rig.joints, el).x() * side, at(rig.joints, sh).x() * side - 0.02 * H) << name;
      EXPECT_LT(at(rig.joints, wr).y(), at(rig.joints, el).y()) << name;
      EXPECT_LT(at(rig.joints, el).y(), at(rig.joints, sh).y()) << name;
    }
    EXPECT_LT((at(rig.joints, Joint::Head) - mid_head(rig)).norm(), 0.01 * H) << name;
  }
  // homer.off is a cartoon (the head a third of his height, stubby arms before a belly wider
  // than his shoulders) and mannequin-devil.off a head: the landmarks cannot place their joints.
  EXPECT_THAT([] { rig_body(geometry::read_off(test::sample_path("homer.off")), {}); },
              ::testing::ThrowsMessage<Error>(HasSubstr("not a standing human")));
  EXPECT_THAT([] { rig_body(geometry::read_off(test::sample_path("mannequin-devil.off")), {}); },
              ::testing::ThrowsMessage<Error>(HasSubstr("not a standing human")));
}

// Truth over the first three seconds of each of Debian's clips, every 10th frame.
class TruthTest : public ::testing::TestWithParam<const char*> {};

TEST_P(TruthTest, JointsArePlausible) {
  const BvhClip clip = read_bvh(test::bvh_path(GetParam()));
  SceneOptions o;
  o.noise = false;
  KinectSimulator sim(clip, test::man(), o);
  // 30 Hz: one frame per 1/30 s of the clip.
  EXPECT_EQ(sim.frame_count(), static_cast<int>(std::floor(clip.duration() * 30)) + 1);
  SimulatedFrame f;
  std::vector<double> upper_arm, shin, floor_gap;
  const double floor_y = -o.camera_height_m * 1000;  // tilt 0: the floor is y = -camera height
  for (int k = 0; k < 90; k += 10) {
    sim.render(k, f);
    upper_arm.push_back(bone(f.truth, Joint::ShoulderLeft, Joint::ElbowLeft));
    shin.push_back(bone(f.truth, Joint::KneeRight, Joint::AnkleRight));
    double lowest = 1e9;
    for (Joint j : {Joint::FootLeft, Joint::FootRight, Joint::AnkleLeft, Joint::AnkleRight})
      lowest = std::min(lowest, at(f.truth, j).y());
    floor_gap.push_back(lowest - floor_y);
    for (int j = 0; j < kJointCount; ++j) {
      const std::string_view name = kJointNames[to_size(j)];
      const Eigen::Vector3d p = f.truth.row(j).transpose();
      const Eigen::Vector2d uv = capture::project(sim.intrinsics(), p);
      EXPECT_TRUE(uv.x() >= 0 && uv.x() < 640 && uv.y() >= 0 && uv.y() < 480)
          << name << " out of the image at frame " << k << ": " << uv.transpose();
      EXPECT_GT(p.z(), 1500) << name << " frame " << k;
      EXPECT_LT(p.z(), 4000) << name << " frame " << k;
    }
    // The head above the shoulders above the hips above the knees (these clips stand upright).
    EXPECT_GT(at(f.truth, Joint::Head).y(), at(f.truth, Joint::ShoulderCenter).y());
    EXPECT_GT(at(f.truth, Joint::ShoulderCenter).y(), at(f.truth, Joint::HipCenter).y());
    EXPECT_GT(at(f.truth, Joint::HipCenter).y(), at(f.truth, Joint::KneeLeft).y());
    // The depth image sees the body just in front of its spine: the belly, or a forearm before
    // it (01_03's hands come together there).
    const Eigen::Vector2d s = capture::project(sim.intrinsics(), at(f.truth, Joint::Spine));
    const double depth =
        capture::disparity_to_mm(f.raw[to_size(std::lround(s.y()) * 640 + std::lround(s.x()))]);
    EXPECT_LT(depth, at(f.truth, Joint::Spine).z()) << "frame " << k;
    EXPECT_GT(depth, at(f.truth, Joint::Spine).z() - 400) << "frame " << k;
    EXPECT_TRUE(f.people.at(0).visible[index(Joint::Spine)]) << "frame " << k;
  }
  // Bones keep their length (the rig's) while the clip moves.
  for (double l : upper_arm) EXPECT_NEAR(l, upper_arm.front(), 1.0);
  for (double l : shin) EXPECT_NEAR(l, shin.front(), 1.0);
  EXPECT_NEAR(upper_arm.front(), 0.17 * 1750, 0.04 * 1750);
  // Feet on the floor: the lowest foot joint within 12 cm of it in most frames (01_01 jumps).
  int grounded = 0;
  for (double g : floor_gap) {
    EXPECT_GT(g, -30) << "a foot below the floor";
    grounded += g < 120;
  }
  EXPECT_GE(grounded, 6) << "of 9 frames";
}

INSTANTIATE_TEST_SUITE_P(DebianClips, TruthTest,
                         ::testing::Values("01_01.bvh", "01_03.bvh", "Boxing_Toes.bvh"));

TEST(Simulator, FacesTheCameraTurnsByYawAndScalesToHeight) {
  const BvhClip clip = read_bvh(test::bvh_path("01_03.bvh"));
  auto truth = [&](double yaw, double height) {
    SceneOptions o;
    o.noise = false;
    o.yaw_deg = yaw;
    o.height_m = height;
    KinectSimulator sim(clip, test::man(), o);
    SimulatedFrame f;
    sim.render(0, f);
    return f.truth;
  };
  // Facing the sensor, the person's left is the sensor's right (-x).
  const KinectJoints front = truth(0, 1.75);
  EXPECT_LT(at(front, Joint::ShoulderLeft).x(), at(front, Joint::ShoulderRight).x() - 200);
  const KinectJoints back = truth(180, 1.75);
  EXPECT_GT(at(back, Joint::ShoulderLeft).x(), at(back, Joint::ShoulderRight).x() + 200);
  // Turned 90 degrees to the left: the left shoulder is the far one.
  const KinectJoints side = truth(90, 1.75);
  EXPECT_GT(at(side, Joint::ShoulderLeft).z(), at(side, Joint::ShoulderRight).z() + 200);
  auto span = [](const KinectJoints& J) {
    return at(J, Joint::Head).y() - at(J, Joint::AnkleLeft).y();
  };
  EXPECT_NEAR(span(truth(0, 2.0)) / span(truth(0, 1.2)), 2.0 / 1.2, 0.05);
}

TEST(Simulator, IsDeterministicForASeed) {
  const BvhClip clip = read_bvh(test::bvh_path("Boxing_Toes.bvh"));
  SceneOptions o;
  o.clutter = true;
  KinectSimulator a(clip, test::man(), o), b(clip, test::man(), o);
  o.seed = 2;
  KinectSimulator c(clip, test::man(), o);
  SimulatedFrame fa, fb, fc;
  a.render(12, fa);
  b.render(12, fb);
  c.render(12, fc);
  EXPECT_EQ(fa.raw, fb.raw);
  EXPECT_NE(fa.raw, fc.raw);
  EXPECT_EQ(fa.truth, fc.truth);  // the seed moves noise and clutter, not the person
}

class DumpTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mimic-simulate-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(DumpTest, WritesAFakenectDumpPacedAt30HzWithTiltAndTruth) {
  const BvhClip clip = read_bvh(test::bvh_path("01_01.bvh"));
  SceneOptions o;
  o.tilt_deg = -10;
  o.camera_height_m = 1.3;
  KinectSimulator sim(clip, test::man(), o);
  ASSERT_EQ(write_simulation(sim, dir_, 12, false), 12);
  const capture::DumpIndex index = capture::validate_dump(dir_);
  ASSERT_EQ(index.depth_count(), 12);
  std::vector<const capture::DumpEntry*> depth;
  for (const auto& e : index.entries) {
    if (e.type == 'd') depth.push_back(&e);
    if (e.type == 'a') {
      const capture::AccelSample a = capture::read_accel_file(dir_ / e.file);
      EXPECT_EQ(a.tilt_half_degrees, -20);
      const Eigen::Vector3d g = capture::gravity_from_accel(a);
      EXPECT_NEAR(std::atan2(-g.z(), -g.y()) * 180 / M_PI, -10, 0.2);
    }
  }
  for (std::size_t k = 1; k < depth.size(); ++k) {
    EXPECT_NEAR(depth[k]->wallclock - depth[k - 1]->wallclock, 1 / 30.0, 1e-5);
    EXPECT_EQ(depth[k]->timestamp - depth[k - 1]->timestamp, 2000000u);
  }
  // truth.csv (version 2): a header and one line a frame for the one visitor, who is in view:
  // frame, timestamp, person 0, in_view 1, 20 x 3 coordinates, visibility.
  std::istringstream csv(read_file(dir_ / "truth.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_THAT(line,
              ::testing::StartsWith(
                  "frame,timestamp,person,in_view,HipCenter_x,HipCenter_y,HipCenter_z,Spine_x"));
  EXPECT_THAT(line, ::testing::EndsWith("FootRight_x,FootRight_y,FootRight_z,visible"));
  int rows = 0;
  while (std::getline(csv, line)) {
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 64) << line;
    EXPECT_THAT(line, ::testing::StartsWith(
                          fmt::format("{},{},0,1,", rows, depth[to_size(rows)]->timestamp)));
    ++rows;
  }
  EXPECT_EQ(rows, 12);
  // The tilted sensor sees the floor where the accelerometer says: rows of the image's bottom
  // hold a plane whose points lie 1.3 m below the camera along gravity.
  const auto raw = capture::read_depth_file(dir_ / depth[0]->file);
  const Eigen::Vector3d down =
      -Eigen::Vector3d(0, std::cos(-10 * M_PI / 180), std::sin(-10 * M_PI / 180));
  int on_floor = 0, seen = 0;
  for (int u = 20; u < 620; u += 40) {
    const int v = 470;
    const double mm = capture::disparity_to_mm(raw[to_size(v * 640 + u)]);
    if (mm == 0) continue;
    ++seen;
    on_floor += std::abs(capture::back_project(sim.intrinsics(), u, v, mm).dot(down) - 1300) < 60;
  }
  EXPECT_GT(seen, 8);
  EXPECT_GE(on_floor, seen - 2);
  // An existing dump is not replaced unless asked.
  EXPECT_THROW(write_simulation(sim, dir_, 2, false), Error);
  EXPECT_EQ(write_simulation(sim, dir_, 2, true), 2);
  EXPECT_EQ(capture::validate_dump(dir_).depth_count(), 2);
}

TEST(Simulator, FindsTheBodyMeshOrSaysWhereItLooked) {
  EXPECT_EQ(find_body_mesh(test::man_path().string()), test::man_path());
  EXPECT_THAT(
      [] { find_body_mesh("/nonexistent/body.off"); },
      ::testing::ThrowsMessage<Error>(HasSubstr("--body: /nonexistent/body.off: does not exist")));
  // The default is the build's samples (this test runs in that build).
  ::unsetenv("MIMIC_BODY_MESH");
  EXPECT_TRUE(fs::equivalent(find_body_mesh(""), test::man_path()));
}

}  // namespace
}  // namespace mimic::simulate
