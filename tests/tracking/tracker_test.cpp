// The tracker as a whole on exact depth of simple rooms: whom it follows and what it reports, and
// that nothing crashes or hangs on frames a kiosk can see: an empty room, an all-holes frame,
// nothing but floor, a person at 0.5 m or at 5 m, a recording without gravity.
#include <cmath>

#include <gtest/gtest.h>

#include "firmware/core/error.hpp"
#include "firmware/tracking/extremities.hpp"
#include "firmware/tracking/tracker.hpp"
#include "tests/tracking/synthetic_scene.hpp"

namespace mimic::tracking {
namespace {

test::Camera kiosk_camera() {
  test::Camera cam;
  cam.height_mm = 1000;
  cam.tilt_deg = -5;
  return cam;
}

// The joints' positions in camera space of a person given in world coordinates.
Eigen::Vector3d to_camera(const test::Camera& cam, const test::WorldJoints& J, Joint j) {
  return cam.to_camera(J.row(index(j)).transpose());
}

int labelled(const TrackResult& r, std::uint8_t label) {
  int n = 0;
  for (const std::uint8_t l : r.labels) n += l == label;
  return n;
}

TEST(Tracker, AnEmptyRoomHasNobody) {
  Tracker tracker;
  const test::Camera cam = kiosk_camera();
  const capture::DepthFrame f = test::frame_of(cam, test::room_with_wall(4500), 0);
  for (int k = 0; k < 20; ++k) {
    const TrackResult& r = tracker.track(f);
    EXPECT_FALSE(r.skeleton.tracked);
    EXPECT_EQ(r.user_id, 0u);
    EXPECT_EQ(r.people, 0);
    ASSERT_EQ(r.labels.size(), static_cast<std::size_t>(capture::kDepthPixels));
    EXPECT_EQ(labelled(r, 1), 0);
    EXPECT_TRUE(r.floor_found);
    EXPECT_NEAR(r.floor.w(), cam.height_mm, 25);
    EXPECT_NEAR(r.floor.head<3>().dot(cam.world_to_camera() * Eigen::Vector3d::UnitY()), 1, 1e-3);
  }
}

TEST(Tracker, FollowsAPersonPresentFromTheFirstFrame) {
  Tracker tracker;
  const test::Camera cam = kiosk_camera();
  test::Room room = test::room_with_wall(4500);
  const test::WorldJoints J = test::standing_joints(200, 2400, 1750, 35);
  test::add_person(room, J, 1750);
  const capture::DepthFrame f = test::frame_of(cam, room, 0);
  int first = -1;
  for (int k = 0; k < 10; ++k) {
    const TrackResult& r = tracker.track(f);
    EXPECT_EQ(r.people, 1);
    if (r.skeleton.tracked && first < 0) first = k;
  }
  ASSERT_GE(first, 0);
  EXPECT_LE(first, 4);  // acquired within 5 frames
  const TrackResult& r = tracker.track(f);
  EXPECT_EQ(r.user_id, 1u);
  EXPECT_GT(labelled(r, 1), 10000);
  // The skeleton stands where the person does.
  const Eigen::Vector3d hips = r.skeleton.position.row(index(Joint::HipCenter)).transpose();
  EXPECT_LT((hips - to_camera(cam, J, Joint::HipCenter)).norm(), 150);
  const Eigen::Vector3d head = r.skeleton.position.row(index(Joint::Head)).transpose();
  EXPECT_LT((head - to_camera(cam, J, Joint::Head)).norm(), 150);
  EXPECT_GT(r.body_confidence, 0.2f);
}

// A hand held towards the sensor in front of the torso is seen end on: its cells are nearer than
// everything around them by more than a surface step, so no surface path reaches them and it is
// no geodesic extremity. Here a body seen as a narrow upright strip (so no extremity is a hand)
// with a 3x3-cell blob 300 mm in front of its chest: one hand's proposal falls on the blob.
TEST(Extremities, AHandInFrontOfTheTorsoIsProposedFromItsCells) {
  UserPoints user;
  make_user_points(user);
  user.frame.d = 1000;  // floor frame = camera axes with y raised by the camera's height
  const auto add = [&](int cu, int cv, const Eigen::Vector3f& p) {
    const int c = cv * kGridWidth + cu;
    user.index_of_cell[static_cast<std::size_t>(c)] = static_cast<std::int32_t>(user.size());
    user.cell.push_back(c);
    user.point.push_back(p);
    user.floor.push_back(user.frame.to_floor(p.cast<double>()).cast<float>());
  };
  const Eigen::Vector3f blob(0, 0, 2100);  // 1000 mm over the floor, in front of the chest
  for (int cv = 0; cv < 115; ++cv)
    for (int cu = 79; cu <= 81; ++cu) {
      const float height = 1700.0f - 15.0f * static_cast<float>(cv);
      Eigen::Vector3f p(20.0f * static_cast<float>(cu - 80), height - 1000, 2400);
      if (std::abs(height - 1000) <= 15) p = blob + Eigen::Vector3f(p.x(), p.y(), 0);
      add(cu, cv, p);
    }
  user.top = 1700;
  user.bottom = 0;
  for (const Eigen::Vector3f& q : user.floor) user.centroid += q.cast<double>();
  user.centroid /= static_cast<double>(user.size());
  BodyModel model;
  reset_body_model(model);
  ExtremityScratch scratch;
  make_extremity_scratch(scratch);
  JointProposals out;
  extremity_proposals(user, model, scratch, out);
  const JointProposal& l = out[static_cast<std::size_t>(index(Joint::HandLeft))];
  const JointProposal& r = out[static_cast<std::size_t>(index(Joint::HandRight))];
  ASSERT_EQ((l.confidence > 0) + (r.confidence > 0), 1);
  const JointProposal& hand = l.confidence > 0 ? l : r;
  // On the blob, pushed in by the hand's radius and moved by its learned offset (tens of mm).
  EXPECT_LT((hand.position - blob.cast<double>()).norm(), 120) << hand.position.transpose();
}

TEST(Tracker, NoCrashOnAnAllHolesFrame) {
  Tracker tracker;
  capture::DepthFrame f;
  f.mm.assign(capture::kDepthPixels, 0);
  f.raw.assign(capture::kDepthPixels, capture::kNoReading);
  for (int k = 0; k < 5; ++k) {
    const TrackResult& r = tracker.track(f);
    EXPECT_FALSE(r.skeleton.tracked);
    EXPECT_FALSE(r.floor_found);
    EXPECT_EQ(r.people, 0);
  }
}

TEST(Tracker, NothingButFloor) {
  Tracker tracker;
  test::Camera cam;
  cam.height_mm = 1500;
  cam.tilt_deg = -40;  // looking down at the floor only
  test::Room room;
  room.add_floor();
  const capture::DepthFrame f = test::frame_of(cam, room, 0);
  for (int k = 0; k < 10; ++k) {
    const TrackResult& r = tracker.track(f);
    EXPECT_FALSE(r.skeleton.tracked);
    EXPECT_EQ(r.people, 0);
  }
  EXPECT_TRUE(tracker.track(f).floor_found);
}

TEST(Tracker, APersonAtHalfAMetreOrAtFiveMetres) {
  for (const double z : {500.0, 5000.0}) {
    Tracker tracker;
    const test::Camera cam = kiosk_camera();
    test::Room room;
    room.add_floor();
    room.add_wall(6500);
    test::add_person(room, test::standing_joints(0, z, 1750), 1750);
    const capture::DepthFrame f = test::frame_of(cam, room, 0);
    for (int k = 0; k < 10; ++k) {
      const TrackResult& r = tracker.track(f);
      // Neither is in the play area (0.8 .. 3.5 m): nobody is followed, nothing breaks.
      EXPECT_FALSE(r.skeleton.tracked) << z;
    }
  }
}

TEST(Tracker, ARecordingWithoutGravity) {
  Tracker tracker;
  test::Camera cam = kiosk_camera();
  cam.tilt_deg = -12;
  test::Room room = test::room_with_wall(4500);
  test::add_person(room, test::standing_joints(0, 2500, 1700), 1700);
  const capture::DepthFrame f = test::frame_of(cam, room, 0, false);
  ASSERT_TRUE(f.gravity.isZero());
  bool tracked = false;
  for (int k = 0; k < 6; ++k) tracked = tracker.track(f).skeleton.tracked;
  EXPECT_TRUE(tracked);
  const TrackResult& r = tracker.track(f);
  EXPECT_TRUE(r.floor_found);
  EXPECT_NEAR(r.floor.w(), cam.height_mm, 30);
}

TEST(Tracker, ResetForgetsTheUserAndGivesANewId) {
  Tracker tracker;
  const test::Camera cam = kiosk_camera();
  test::Room room = test::room_with_wall(4500);
  test::add_person(room, test::standing_joints(0, 2500, 1700), 1700);
  const capture::DepthFrame f = test::frame_of(cam, room, 0);
  for (int k = 0; k < 5; ++k) tracker.track(f);
  ASSERT_EQ(tracker.track(f).user_id, 1u);
  tracker.reset();
  EXPECT_FALSE(tracker.track(f).skeleton.tracked);  // seen once since the reset
  for (int k = 0; k < 3; ++k) tracker.track(f);
  EXPECT_EQ(tracker.track(f).user_id, 2u);
}

TEST(Tracker, RefusesWhatItCannotUse) {
  TrackerOptions bad_area;
  bad_area.area.x_min = 1;
  bad_area.area.x_max = -1;
  EXPECT_THROW(Tracker{bad_area}, Error);
  Tracker tracker;
  capture::DepthFrame small;
  small.mm.assign(100, 0);
  try {
    tracker.track(small);
    FAIL() << "a frame of the wrong size was taken";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("640x480"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mimic::tracking
