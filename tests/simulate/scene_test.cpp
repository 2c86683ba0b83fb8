// Scenes of several people (scene.hpp, kinect_simulator.hpp): paths over the floor and presence
// in time, people hiding each other and the clutter in the camera's and the projector's z-buffers,
// the truth's in_view and visible, the per-pixel labels for training, the accelerometer of a tilted
// and rolled sensor, and the version-2 truth.csv that write_simulation puts beside the dump.
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "firmware/capture/fakenect_dump.hpp"
#include "firmware/core/error.hpp"
#include "firmware/core/index.hpp"
#include "firmware/simulate/kinect_simulator.hpp"
#include "firmware/simulate/truth_csv.hpp"
#include "tests/simulate/simulate_fixtures.hpp"

namespace mimic::simulate {
namespace {
namespace fs = std::filesystem;
using ::testing::HasSubstr;
using Vec3 = Eigen::Vector3d;
using capture::kDepthWidth;

std::shared_ptr<const geometry::TriMesh> man() {
  static const auto mesh = std::make_shared<const geometry::TriMesh>(test::man());
  return mesh;
}

PersonSpec standing(double x_m, double z_m, double yaw_deg = 0, double height_m = 1.75) {
  PersonSpec p;
  p.body = man();
  p.body_name = "man.off";
  p.body_options.height_mm = 1000 * height_m;
  p.sampler.kinds = pose_kinds({PoseKind::stand});
  p.path = {Waypoint{0, x_m, z_m, yaw_deg}};
  return p;
}

SceneSpec empty_scene(int frames = 30) {
  SceneSpec s;
  s.noise = false;
  s.frames = frames;
  return s;
}

const PersonTruth* find(const SimulatedFrame& f, int person) {
  for (const PersonTruth& p : f.people)
    if (p.person == person) return &p;
  return nullptr;
}

std::size_t pixel_of(const KinectSimulator& sim, const Vec3& p) {
  const Eigen::Vector2d uv = capture::project(sim.intrinsics(), p);
  return static_cast<std::size_t>(std::lround(uv.y()) * kDepthWidth + std::lround(uv.x()));
}

TEST(Scene, RefusesWhatIsOutOfRangeNamingTheField) {
  SceneSpec s = empty_scene();
  s.camera.height_m = 5;
  EXPECT_THAT(
      [&] { validate_scene(s); },
      ::testing::ThrowsMessage<Error>(HasSubstr("--camera-height: 5 m is outside 0.1 .. 3 m")));
  s = empty_scene();
  s.camera.roll_deg = 45;
  EXPECT_THAT([&] { validate_scene(s); }, ::testing::ThrowsMessage<Error>(HasSubstr("--roll")));
  s = empty_scene();
  s.people.push_back(standing(0, 2));
  s.people.push_back(standing(0, 3));
  s.people[1].path.push_back(Waypoint{0, 1, 3, 0});  // the same time again
  EXPECT_THAT([&] { validate_scene(s); },
              ::testing::ThrowsMessage<Error>(HasSubstr("person 1: path: waypoint 2: time 0 s")));
  s.people[1].path.pop_back();
  s.people[1].body_options.height_mm = 2300;
  EXPECT_THAT([&] { validate_scene(s); },
              ::testing::ThrowsMessage<Error>(HasSubstr("person 1: height: 2.3 m is outside")));
  s.people[1].body_options.height_mm = 1700;
  s.people[1].leave_s = 0;
  EXPECT_THAT(
      [&] { validate_scene(s); },
      ::testing::ThrowsMessage<Error>(HasSubstr("person 1: enters at 0 s and leaves at 0 s")));
  s.people[1].leave_s = 1;
  s.people[1].body = nullptr;
  EXPECT_THAT([&] { validate_scene(s); },
              ::testing::ThrowsMessage<Error>(HasSubstr("person 1: no body mesh")));
}

TEST(Scene, PathsMoveInStraightLinesAtConstantSpeed) {
  const std::vector<Waypoint> path = {{1, 0, 2, 0}, {3, 2, 2, 90}, {4, 2, 2, 90}};
  EXPECT_EQ(path_at(path, 0).floor_mm, Eigen::Vector2d(0, 2000));  // before: at the first
  const PathPoint mid = path_at(path, 2);
  EXPECT_NEAR(mid.floor_mm.x(), 1000, 1e-9);
  EXPECT_NEAR(mid.yaw_rad, 45 * M_PI / 180, 1e-12);
  EXPECT_NEAR(mid.walked_mm, 1000, 1e-9);
  EXPECT_NEAR(path_at(path, 10).walked_mm, 2000, 1e-9);  // after: at the last
  EXPECT_NEAR(path_speed(path, 2), 1000, 1e-6);
  EXPECT_NEAR(path_speed(path, 3.6), 0, 1e-6);
}

// A person 1.3 m from the sensor in front of one at 2.6 m: the near one wins the pixels where
// both are, its joints are visible and the far one's behind it are not; the depth there is the
// near one's; the projector's shadow of the near one falls on the far one.
TEST(Scene, PeopleHideEachOtherInTheCameraAndTheProjector) {
  SceneSpec s = empty_scene(1);
  s.people.push_back(standing(0, 2.6));
  s.people.push_back(standing(0.05, 1.3, 90));
  s.noise = true;
  KinectSimulator sim(s);
  SimulatedFrame f;
  FrameLabels labels;
  sim.render(0, f, &labels);
  ASSERT_EQ(f.people.size(), 2u);
  const PersonTruth &far = f.people[0], &near = f.people[1];
  EXPECT_EQ(far.person, 0);
  EXPECT_EQ(near.person, 1);
  // The far one's spine is behind the near one (seen from the side at 1.3 m, 5 cm off centre).
  EXPECT_FALSE(far.visible[index(Joint::Spine)]);
  EXPECT_TRUE(near.visible[index(Joint::Spine)]);
  EXPECT_EQ(labels.person[pixel_of(sim, joint_at(far.joints, Joint::Spine))], 1);
  // Its hands, hanging beside its hips, are beside the near one's body and seen.
  EXPECT_TRUE(far.visible[index(Joint::HandLeft)] || far.visible[index(Joint::HandRight)]);
  // Depth of near-person pixels is the near person's: about 1.2 .. 1.5 m.
  int near_pixels = 0, far_pixels = 0, shadowed = 0;
  for (std::size_t i = 0; i < labels.person.size(); ++i) {
    if (labels.person[i] == 1) {
      ++near_pixels;
      const double mm = capture::disparity_to_mm(f.raw[i]);
      if (mm > 0) {
        EXPECT_LT(mm, 1600) << i;
      }
    }
    if (labels.person[i] == 0) {
      ++far_pixels;
      shadowed += f.raw[i] == capture::kNoReading;
    }
  }
  EXPECT_GT(near_pixels, 5000);
  EXPECT_GT(far_pixels, 1000);
  // The projector 75 mm to the sensor's right leaves a band of the far person's pixels unlit
  // beside the near one's edge: fx b (1/1.3 - 1/2.6) = 17 columns.
  EXPECT_GT(shadowed, 200);
  // Without the near person, the far one's spine is seen.
  SceneSpec alone = s;
  alone.people.pop_back();
  KinectSimulator sim_alone(alone);
  sim_alone.render(0, f);
  EXPECT_TRUE(f.people[0].visible[index(Joint::Spine)]);
}

TEST(Scene, ClutterInFrontHidesAPersonsJoints) {
  // The one-visitor room has a box and a chair beside the visitor's place; a person standing
  // behind where the box is: find a seed whose box is on the +x side, stand behind it.
  SceneSpec s = empty_scene(1);
  s.room.clutter = true;
  s.room.distance_m = 2.0;
  s.people.push_back(standing(0, 2.0));
  KinectSimulator probe(s);
  SimulatedFrame f;
  FrameLabels labels;
  probe.render(0, f, &labels);
  // Where the floor-level clutter is nearer than the floor: the widest run of such columns on
  // row 400 is a box (or the chair). Put a child behind its middle.
  int best_start = -1, best_length = 0;
  for (int u = 0, start = -1; u <= kDepthWidth; ++u) {
    const std::size_t i =
        static_cast<std::size_t>(400 * kDepthWidth + std::min(u, kDepthWidth - 1));
    const double mm = capture::disparity_to_mm(f.raw[i]);
    const bool clutter = u < kDepthWidth && labels.person[i] == kNoPerson && mm > 0 && mm < 3200;
    if (clutter && start < 0) start = u;
    if (!clutter && start >= 0) {
      if (u - start > best_length) best_start = start, best_length = u - start;
      start = -1;
    }
  }
  ASSERT_GT(best_length, 20) << "no box in the image";
  const double box_u = best_start + 0.5 * best_length;
  // The box spans z 2.3 .. 3.0 m: a child at 3.4 m right behind its middle column.
  const double x = (probe.intrinsics().cx - box_u) * 3400 / probe.intrinsics().fx / 1000;
  s.people[0] = standing(x, 3.4, 0, 1.2);
  KinectSimulator sim(s);
  sim.render(0, f, &labels);
  const PersonTruth& child = f.people[0];
  EXPECT_TRUE(child.in_view);
  int hidden = 0;
  for (const bool v : child.visible) hidden += !v;
  EXPECT_GT(hidden, 0) << "the box hides none of the child's joints";
  EXPECT_TRUE(child.visible[index(Joint::Head)]);
}

TEST(Scene, PeopleAreInTheSceneFromEnterToLeave) {
  SceneSpec s = empty_scene(90);
  PersonSpec p = standing(0, 2.9);  // feet in view from 2.7 m with the sensor 1 m high
  p.enter_s = 1.0;
  p.leave_s = 2.0;
  s.people.push_back(p);
  KinectSimulator sim(s);
  SimulatedFrame f;
  sim.render(29, f);
  EXPECT_TRUE(f.people.empty());
  EXPECT_EQ(f.truth, KinectJoints::Zero());
  sim.render(30, f);
  ASSERT_EQ(f.people.size(), 1u);
  EXPECT_TRUE(f.people[0].in_view);
  sim.render(59, f);
  EXPECT_EQ(f.people.size(), 1u);
  sim.render(60, f);
  EXPECT_TRUE(f.people.empty());
  // An empty room is nobody's.
  FrameLabels labels;
  sim.render(0, f, &labels);
  EXPECT_EQ(std::count(labels.person.begin(), labels.person.end(), kNoPerson),
            capture::kDepthPixels);
  EXPECT_EQ(std::count(labels.vertex.begin(), labels.vertex.end(), -1), capture::kDepthPixels);
}

// A visitor at 0.8 m: the legs are below the image, the torso in it.
TEST(Scene, TooCloseIsNotInViewAndItsLegsAreNotVisible) {
  SceneSpec s = empty_scene(1);
  s.people.push_back(standing(0, 0.8));
  KinectSimulator sim(s);
  SimulatedFrame f;
  sim.render(0, f);
  const PersonTruth& p = f.people[0];
  EXPECT_FALSE(p.in_view);
  EXPECT_TRUE(p.visible[index(Joint::Spine)]);
  for (Joint j : {Joint::KneeLeft, Joint::AnkleRight, Joint::FootLeft})
    EXPECT_FALSE(p.visible[to_size(index(j))]) << kJointNames[to_size(index(j))];
}

// Each labelled pixel's vertex lies on the body near a bone it is weighted to: the point the
// pixel sees is within 20 cm of the segment of the vertex's largest-weight bone (the chest's and
// the head's surface lie up to 17 cm from theirs).
TEST(Scene, VertexLabelsNameTheBodySurfaceThePixelShows) {
  SceneSpec s = empty_scene(1);
  s.people.push_back(standing(-0.4, 2.2, 20));
  s.people.push_back(standing(0.6, 3.0, -30, 1.6));
  KinectSimulator sim(s);
  SimulatedFrame f;
  FrameLabels labels;
  sim.render(0, f, &labels);
  int checked = 0, near_bone = 0;
  for (std::size_t i = 0; i < labels.person.size(); i += 7) {
    if (labels.person[i] == kNoPerson) {
      EXPECT_EQ(labels.vertex[i], -1);
      continue;
    }
    const int person = labels.person[i];
    ASSERT_LT(person, 2);
    const BodyRig& rig = sim.rig(person);
    ASSERT_GE(labels.vertex[i], 0);
    ASSERT_LT(labels.vertex[i], rig.V.rows());
    const int u = static_cast<int>(i % kDepthWidth), v = static_cast<int>(i / kDepthWidth);
    const Vec3 p =
        capture::back_project(sim.intrinsics(), u, v, capture::disparity_to_mm(f.raw[i]));
    const int bone = rig.bone[static_cast<std::size_t>(labels.vertex[i])][0];
    const PersonTruth& t = *find(f, person);
    const Vec3 a = t.joints.row(kJointParent[static_cast<std::size_t>(bone)]).transpose(),
               b = t.joints.row(bone).transpose();
    const double s_along = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    ++checked;
    near_bone += (p - (a + s_along * (b - a))).norm() < 200;
  }
  EXPECT_GT(checked, 1000);
  EXPECT_GT(near_bone, 0.99 * checked);
  // Without labels asked for, the frame is the same.
  SimulatedFrame plain;
  sim.render(0, plain);
  EXPECT_EQ(plain.raw, f.raw);
}

TEST(Scene, AccelerometerAndFloorSayHowTheSensorIsTiltedAndRolled) {
  SceneSpec s = empty_scene(1);
  s.camera = {1.6, -15, 6};
  KinectSimulator sim(s);
  const Vec3 g = capture::gravity_from_accel(sim.accel());
  EXPECT_EQ(sim.accel().tilt_half_degrees, -30);
  // Gravity in camera axes: down, tilted and rolled as placed.
  const double t = -15 * M_PI / 180, r = 6 * M_PI / 180;
  const Vec3 up_world_in_camera(std::sin(r) * std::cos(t), std::cos(r) * std::cos(t), std::sin(t));
  EXPECT_LT((g.normalized() + up_world_in_camera).norm(), 0.01);
  // The floor's points seen lie 1.6 m below the camera along gravity.
  SimulatedFrame f;
  sim.render(0, f);
  int seen = 0, on_floor = 0;
  for (int v = 300; v < 480; v += 30)
    for (int u = 20; u < 640; u += 60) {
      const double mm =
          capture::disparity_to_mm(f.raw[static_cast<std::size_t>(v * kDepthWidth + u)]);
      if (mm == 0) continue;
      ++seen;
      on_floor += std::abs(capture::back_project(sim.intrinsics(), u, v, mm).dot(g.normalized()) -
                           1600) < 40;
    }
  EXPECT_GT(seen, 30);
  EXPECT_EQ(on_floor, seen);
}

class SceneDumpTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mimic-scene-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

// Rows per present person and frame, ascending, frames with nobody absent; what the frames said.
TEST_F(SceneDumpTest, TruthCsvHasARowPerPersonPresent) {
  SceneSpec s = empty_scene(20);
  PersonSpec visitor = standing(0, 2.5);
  visitor.enter_s = 5 / 30.0;
  s.people.push_back(visitor);
  PersonSpec passer = standing(1.5, 1.8, 90);
  passer.enter_s = 10 / 30.0;
  passer.leave_s = 15 / 30.0;
  s.people.push_back(passer);
  KinectSimulator sim(s);
  ASSERT_EQ(write_simulation(sim, dir_, 0, false), 20);
  EXPECT_EQ(capture::validate_dump(dir_).depth_count(), 20);
  const std::vector<TruthRow> rows = read_truth_csv(dir_ / "truth.csv");
  ASSERT_EQ(rows.size(), 15u + 5u);
  EXPECT_EQ(rows.front().frame, 5);
  EXPECT_EQ(rows.front().timestamp, 1000000u + 5 * 2000000u);
  int passer_rows = 0;
  SimulatedFrame f;
  for (const TruthRow& row : rows) {
    passer_rows += row.person == 1;
    if (row.person == 1) {
      EXPECT_TRUE(row.frame >= 10 && row.frame < 15) << row.frame;
    }
    sim.render(row.frame, f);
    const PersonTruth* p = find(f, row.person);
    ASSERT_NE(p, nullptr);
    EXPECT_EQ(row.in_view, p->in_view);
    EXPECT_EQ(row.visible, p->visible);
    EXPECT_LT((row.joints - p->joints).cwiseAbs().maxCoeff(), 0.051);
  }
  EXPECT_EQ(passer_rows, 5);
}

// Labels cost nothing when not asked for: the rendering with labels is the same scene, and a
// simulator never asked keeps no vertex buffer.
TEST(Scene, IsDeterministicAndLabelsDoNotChangeTheDepth) {
  SceneSpec s = empty_scene(5);
  s.noise = true;
  s.room.clutter = true;
  s.people.push_back(standing(0, 2.5));
  PersonSpec p = standing(0.8, 1.9, 45);
  p.sampler.kinds = kAllPoseKinds;
  p.sampler.seed = 4;
  s.people.push_back(p);
  KinectSimulator a(s), b(s);
  SimulatedFrame fa, fb;
  FrameLabels la;
  a.render(3, fa, &la);
  b.render(3, fb);
  EXPECT_EQ(fa.raw, fb.raw);
  ASSERT_EQ(fa.people.size(), fb.people.size());
  for (std::size_t k = 0; k < fa.people.size(); ++k) {
    EXPECT_EQ(fa.people[k].joints, fb.people[k].joints);
    EXPECT_EQ(fa.people[k].visible, fb.people[k].visible);
  }
}

}  // namespace
}  // namespace mimic::simulate
