// The kiosk scenarios (scenarios.hpp) do what they say: the visitor (person 0) walks in, stays and
// leaves, comes back; a second person passes in front or behind or comes nearer; the visitor
// turns, is a child, too close, far, crosses the arms, leaves the image with a hand and the feet;
// the sensor high or low. Checked on the truth of a few frames each (exact depth), plus the
// general --person spec.
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "firmware/core/error.hpp"
#include "firmware/core/index.hpp"
#include "firmware/simulate/kinect_simulator.hpp"
#include "firmware/simulate/scenarios.hpp"
#include "tests/simulate/simulate_fixtures.hpp"

namespace mimic::simulate {
namespace {
using ::testing::HasSubstr;
using Vec3 = Eigen::Vector3d;

ScenarioOptions options(std::uint64_t seed = 1) {
  static const auto body = std::make_shared<const geometry::TriMesh>(test::man());
  ScenarioOptions o;
  o.body = body;
  o.body_name = "man.off";
  o.noise = false;
  o.seed = seed;
  return o;
}

// The truth of person `person` at scene time `seconds`, or null when absent.
class Recording {
 public:
  explicit Recording(const std::string& name, const ScenarioOptions& o = options())
      : sim_(make_scenario(name, o)) {}
  const PersonTruth* at(double seconds, int person = 0) {
    sim_.render(static_cast<int>(std::lround(seconds * kSimulatedFps)), frame_);
    for (const PersonTruth& p : frame_.people)
      if (p.person == person) return &p;
    return nullptr;
  }
  KinectSimulator& sim() { return sim_; }

 private:
  KinectSimulator sim_;
  SimulatedFrame frame_;
};

// Facing the sensor: the visitor's left shoulder on the sensor's right (-x).
bool faces_sensor(const PersonTruth& p) {
  return joint_at(p.joints, Joint::ShoulderLeft).x() <
         joint_at(p.joints, Joint::ShoulderRight).x() - 150;
}
int visible_count(const PersonTruth& p) {
  return static_cast<int>(std::count(p.visible.begin(), p.visible.end(), true));
}

TEST(Scenarios, EveryPresetBuildsWithTheVisitorFirst) {
  for (const Scenario& s : scenarios()) {
    const SceneSpec scene = make_scenario(s.name, options());
    EXPECT_NO_THROW(validate_scene(scene)) << s.name;
    ASSERT_FALSE(scene.people.empty()) << s.name;
    EXPECT_GE(scene.frames, 150) << s.name;
    EXPECT_NEAR(scene.people[0].body_options.height_mm, s.name == "child" ? 1200 : 1750, 1e-9)
        << s.name;
  }
  EXPECT_THAT([] { make_scenario("dance", options()); },
              ::testing::ThrowsMessage<Error>(
                  HasSubstr("--scenario: unknown 'dance'; one of stand, walk-in, return")));
}

TEST(Scenarios, WalkInStaysAndLeaves) {
  Recording run("walk-in");
  EXPECT_EQ(run.at(0), nullptr);  // the empty room first
  const PersonTruth* p = run.at(1.5);
  ASSERT_NE(p, nullptr);
  EXPECT_FALSE(p->in_view);  // still beside the image
  p = run.at(6);
  ASSERT_NE(p, nullptr);
  EXPECT_TRUE(p->in_view);
  EXPECT_TRUE(faces_sensor(*p));
  EXPECT_NEAR(joint_at(p->joints, Joint::HipCenter).x(), 0, 150);
  EXPECT_NEAR(joint_at(p->joints, Joint::HipCenter).z(), 2800, 200);
  p = run.at(11.8);
  ASSERT_NE(p, nullptr);
  EXPECT_FALSE(p->in_view);  // walked out by the other side
  EXPECT_EQ(run.at(12.45), nullptr);
}

TEST(Scenarios, ReturnComesBack) {
  Recording run("return");
  ASSERT_NE(run.at(5), nullptr);
  EXPECT_TRUE(run.at(5)->in_view);
  EXPECT_FALSE(run.at(10.5)->in_view);  // away
  EXPECT_TRUE(run.at(18.5)->in_view);   // back
  EXPECT_TRUE(faces_sensor(*run.at(19)));
}

TEST(Scenarios, PassFrontHidesTheVisitorAndPassBehindIsHidden) {
  for (const bool front : {true, false}) {
    Recording run(front ? "pass-front" : "pass-behind");
    EXPECT_EQ(run.at(1.0, 1), nullptr) << front;  // not yet in the scene
    int hidden_frames = 0;
    for (double t = 2.0; t < 8.0; t += 0.2) {
      const PersonTruth* passer = run.at(t, 1);
      if (!passer) continue;
      const PersonTruth* visitor = run.at(t, 0);
      ASSERT_NE(visitor, nullptr);
      const double zp = joint_at(passer->joints, Joint::HipCenter).z(),
                   zv = joint_at(visitor->joints, Joint::HipCenter).z();
      EXPECT_EQ(zp < zv, front) << t;
      const PersonTruth& behind = front ? *visitor : *passer;
      if (std::abs(joint_at(passer->joints, Joint::HipCenter).x()) < 200)
        hidden_frames += visible_count(behind) < 14;
    }
    EXPECT_GE(hidden_frames, 1) << (front ? "pass-front" : "pass-behind");
    EXPECT_EQ(run.at(7.9, 1), nullptr) << front;  // crossed and gone
  }
}

TEST(Scenarios, SomeoneCloserStandsNearerOffToOneSide) {
  Recording run("someone-closer");
  const PersonTruth* other = run.at(6.0, 1);
  ASSERT_NE(other, nullptr);
  const PersonTruth* visitor = run.at(6.0, 0);
  EXPECT_LT(joint_at(other->joints, Joint::HipCenter).z(),
            joint_at(visitor->joints, Joint::HipCenter).z() - 800);
  EXPECT_NEAR(std::abs(joint_at(other->joints, Joint::HipCenter).x()), 550, 150);
  EXPECT_TRUE(faces_sensor(*other));
}

TEST(Scenarios, TurnGoesSidewaysAndBack) {
  Recording run("turn");
  EXPECT_TRUE(faces_sensor(*run.at(1.0)));
  const PersonTruth* side = run.at(3.5);  // turned 90 degrees to the left: the left shoulder far
  EXPECT_GT(joint_at(side->joints, Joint::ShoulderLeft).z(),
            joint_at(side->joints, Joint::ShoulderRight).z() + 200);
  EXPECT_TRUE(faces_sensor(*run.at(6.0)));
  const PersonTruth* other = run.at(9.0);  // to the right
  EXPECT_LT(joint_at(other->joints, Joint::ShoulderLeft).z(),
            joint_at(other->joints, Joint::ShoulderRight).z() - 200);
  EXPECT_TRUE(faces_sensor(*run.at(12.5)));
}

TEST(Scenarios, ChildTooCloseAndFar) {
  {
    Recording run("child");
    // The head joint of a 1.2 m child stands about 1.1 m above the floor (the camera is 1 m high)
    // when not crouching.
    double head = -1e9;
    for (double t = 0; t < 10; t += 0.5)
      head = std::max(head, joint_at(run.at(t)->joints, Joint::Head).y());
    EXPECT_NEAR(head, 1120 - 1000, 80);
  }
  {
    Recording run("too-close");
    EXPECT_NEAR(joint_at(run.at(1.0)->joints, Joint::HipCenter).z(), 2600, 150);
    const PersonTruth* p = run.at(6.0);
    EXPECT_NEAR(joint_at(p->joints, Joint::HipCenter).z(), 800, 120);
    EXPECT_FALSE(p->in_view);
    EXPECT_FALSE(p->visible[index(Joint::AnkleLeft)]);
    EXPECT_NEAR(joint_at(run.at(11.5)->joints, Joint::HipCenter).z(), 2600, 150);  // stepped back
  }
  {
    Recording run("far");
    EXPECT_NEAR(joint_at(run.at(2.0)->joints, Joint::HipCenter).z(), 4000, 200);
  }
}

TEST(Scenarios, ArmsAndOutOfImage) {
  EXPECT_EQ(make_scenario("arms", options()).people[0].sampler.kinds,
            pose_kinds({PoseKind::arms_crossed, PoseKind::hands_front}));
  Recording run("out-of-image");
  int hand_out = 0, feet_out = 0, frames = 0;
  for (double t = 0; t < 10; t += 0.25, ++frames) {
    const PersonTruth* p = run.at(t);
    hand_out += !p->visible[index(Joint::HandLeft)] || !p->visible[index(Joint::HandRight)];
    feet_out += !p->visible[index(Joint::FootLeft)] && !p->visible[index(Joint::FootRight)];
  }
  EXPECT_GT(hand_out, frames / 4);
  EXPECT_GT(feet_out, frames / 2);
}

TEST(Scenarios, HighAndLowCamerasSayTheirTilt) {
  Recording high("high-camera"), low("low-camera");
  EXPECT_EQ(high.sim().accel().tilt_half_degrees, -40);
  EXPECT_EQ(low.sim().accel().tilt_half_degrees, 20);
  for (Recording* run : {&high, &low}) {
    const PersonTruth* p = run->at(3.0);
    for (Joint j : {Joint::Head, Joint::HipCenter, Joint::FootLeft, Joint::FootRight})
      EXPECT_TRUE(p->visible[to_size(index(j))]) << kJointNames[to_size(index(j))];
  }
  // The options move the camera of any preset.
  ScenarioOptions o = options();
  o.camera = CameraPlacement{1.7, -12, 2};
  EXPECT_NEAR(make_scenario("walk-in", o).camera.tilt_deg, -12, 1e-12);
}

TEST(Scenarios, PersonSpecsParseAndSayWhatIsWrong) {
  const auto body = options().body;
  PersonLoaders loaders{[&](const std::string&) { return body; },
                        [](const std::string& p) -> std::shared_ptr<const BvhClip> {
                          return std::make_shared<const BvhClip>(read_bvh(p));
                        }};
  const PersonSpec p = parse_person(
      "height=1.6,girth=1.1,poses=crouch+reach,enter=1,leave=5,path=1:-2:2/4:2:2/5:2:2:30",
      "--person 1", body, "man.off", loaders, 3);
  EXPECT_NEAR(p.body_options.height_mm, 1600, 1e-9);
  EXPECT_EQ(p.sampler.kinds, pose_kinds({PoseKind::crouch, PoseKind::reach}));
  ASSERT_EQ(p.path.size(), 3u);
  EXPECT_NEAR(p.path[0].yaw_deg, -90, 1e-9);  // facing where they walk: +x
  EXPECT_NEAR(p.path[1].yaw_deg, -90, 1e-9);  // no move next: the heading kept
  EXPECT_NEAR(p.path[2].yaw_deg, 30, 1e-9);
  const PersonSpec clip =
      parse_person("clip=" + test::bvh_path("01_03.bvh").string() + ",mirror,speed=1.5",
                   "--person 2", body, "man.off", loaders, 3);
  ASSERT_TRUE(clip.clip);
  EXPECT_TRUE(clip.clip_options.mirror);
  const auto error = [&](const std::string& text) {
    try {
      parse_person(text, "--person 1", body, "man.off", loaders, 3);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error("heigth=1.6"), HasSubstr("--person 1: unknown key 'heigth'"));
  EXPECT_EQ(error("height=tall"), "--person 1: height: expected a number, found 'tall'");
  EXPECT_THAT(error("path=0:1"), HasSubstr("--person 1: path: waypoint 1 '0:1': expected T:X:Z"));
  EXPECT_THAT(error("poses=jump"), HasSubstr("unknown pose kind 'jump'"));
}

}  // namespace
}  // namespace mimic::simulate
