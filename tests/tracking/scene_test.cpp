// The scene steps on exact depth of simple rooms: the background (learned, kept while a person
// stands in front, updated when a chair moves) and the segmentation of people (standing on the
// floor, leaning on a wall, present from the first frame, split by someone in front).
#include <gtest/gtest.h>

#include "firmware/tracking/background.hpp"
#include "firmware/tracking/depth_grid.hpp"
#include "firmware/tracking/floor.hpp"
#include "firmware/tracking/segmentation.hpp"
#include "firmware/tracking/user_choice.hpp"
#include "tests/tracking/synthetic_scene.hpp"

namespace mimic::tracking {
namespace {

// The scene steps as the tracker runs them, frame after frame.
struct Scene {
  test::Camera cam;
  DepthGrid grid;
  FloorScratch floor_scratch;
  std::optional<FloorFrame> floor;
  BackgroundModel background;
  BackgroundOptions background_options;
  SegmentationOptions segmentation_options;
  std::vector<std::uint8_t> foreground = std::vector<std::uint8_t>(kGridCells, 0);
  std::vector<std::uint8_t> protect = std::vector<std::uint8_t>(kGridCells, 0);
  Segmentation segmentation;
  std::uint64_t sequence = 0;

  Scene() {
    cam.height_mm = 1100;
    cam.tilt_deg = -8;
    make_depth_grid(cam.K, grid);
    reset_background(background);
    make_segmentation(segmentation);
  }
  // One frame; the person `follow` (an index into this frame's people) is the followed user.
  const Segmentation& step(const test::Room& room, int follow = -1) {
    return step(test::frame_of(cam, room, sequence++), follow);
  }
  const Segmentation& step(const capture::DepthFrame& f, int follow = -1) {
    sample_depth_grid(f.mm, grid);
    const auto plane = find_floor(grid, up_from_gravity(f.gravity), FloorOptions{}, floor_scratch);
    if (plane) floor = floor_frame(*plane);
    foreground_cells(background, grid, background_options, foreground);
    segment_people(grid, floor, foreground, segmentation_options, segmentation);
    for (std::size_t c = 0; c < foreground.size(); ++c) {
      const int k = segmentation.person[c];
      protect[c] = k == 0 ? 0 : k == follow + 1 ? 2 : 1;
    }
    update_background(background, grid, protect, background_options);
    return segmentation;
  }
  int foreground_count() const {
    int n = 0;
    for (const std::uint8_t f : foreground) n += f;
    return n;
  }
  // Foreground cells whose centre pixel lies in a pixel box.
  int foreground_in(int u0, int v0, int u1, int v1) const {
    int n = 0;
    for (int v = v0 / kGridStep; v <= v1 / kGridStep; ++v)
      for (int u = u0 / kGridStep; u <= u1 / kGridStep; ++u)
        n += foreground[static_cast<std::size_t>(v * kGridWidth + u)];
    return n;
  }
  // The pixel box a world box projects to.
  std::array<int, 4> pixels_of(const test::Box& b) const {
    std::array<int, 4> box = {capture::kDepthWidth, capture::kDepthHeight, 0, 0};
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d w(k & 1 ? b.hi.x() : b.lo.x(), k & 2 ? b.hi.y() : b.lo.y(),
                              k & 4 ? b.hi.z() : b.lo.z());
      const Eigen::Vector2d px = capture::project(cam.K, cam.to_camera(w));
      box[0] = std::min(box[0], static_cast<int>(px.x()));
      box[1] = std::min(box[1], static_cast<int>(px.y()));
      box[2] = std::max(box[2], static_cast<int>(px.x()));
      box[3] = std::max(box[3], static_cast<int>(px.y()));
    }
    box[0] = std::clamp(box[0], 0, capture::kDepthWidth - 1);
    box[2] = std::clamp(box[2], 0, capture::kDepthWidth - 1);
    box[1] = std::clamp(box[1], 0, capture::kDepthHeight - 1);
    box[3] = std::clamp(box[3], 0, capture::kDepthHeight - 1);
    return box;
  }
};

// A person leaning back on the wall at z = wall: shoulders against it, feet 300 mm out.
test::WorldJoints leaning_joints(double x, double wall, double stature) {
  test::WorldJoints J = test::standing_joints(x, wall - 0.09 * stature, stature);
  for (int j = 0; j < kJointCount; ++j) {
    const double y = J(j, 1);
    J(j, 2) -= 300 * std::max(0.0, (0.818 * stature - y) / (0.818 * stature));
  }
  return J;
}

TEST(Background, LearnsAnEmptyRoomAndFindsNobody) {
  Scene scene;
  const test::Room room = test::room_with_wall(4200);
  for (int k = 0; k < 10; ++k) scene.step(room);
  EXPECT_EQ(scene.segmentation.person_count, 0);
  EXPECT_GT(scene.background.learned, kGridCells * 9 / 10);
  EXPECT_EQ(scene.foreground_count(), 0);
}

TEST(Background, KeepsTheRoomBehindAFollowedUserStandingStill) {
  Scene scene;
  test::Room room = test::room_with_wall(4200);
  for (int k = 0; k < 10; ++k) scene.step(room);
  test::add_person(room, test::standing_joints(0, 2500, 1750), 1750);
  // Far longer than any settle time: the followed user never becomes part of the room.
  const capture::DepthFrame still = test::frame_of(scene.cam, room, 0);
  for (int k = 0; k < 260; ++k) {
    const Segmentation& s = scene.step(still, 0);
    ASSERT_EQ(s.person_count, 1) << "frame " << k;
  }
  EXPECT_GT(scene.segmentation.people[0].area_m2, 0.4);
}

TEST(Background, APersonShapedThingThatNeverMovesBecomesRoom) {
  Scene scene;
  test::Room room = test::room_with_wall(4200);
  test::add_person(room, test::standing_joints(800, 3300, 1750), 1750);  // a coat stand
  const capture::DepthFrame still = test::frame_of(scene.cam, room, 0);
  EXPECT_EQ(scene.step(still).person_count, 1);
  int frames = 1;
  while (scene.step(still).person_count > 0 && frames < 400) ++frames;
  EXPECT_GE(frames, scene.background_options.settle_person_frames - 5);
  EXPECT_LE(frames, scene.background_options.settle_person_frames + 5);
}

TEST(Background, FollowsAChairThatMoves) {
  Scene scene;
  test::Room room = test::room_with_wall(4200);
  const test::Box chair_a{{-900, 0, 2600}, {-450, 900, 3050}};
  const test::Box chair_b{{350, 0, 2200}, {800, 900, 2650}};
  room.boxes.push_back(chair_a);
  for (int k = 0; k < 10; ++k) scene.step(room);
  ASSERT_EQ(scene.foreground_count(), 0);
  room.boxes[0] = chair_b;
  const auto a = scene.pixels_of(chair_a);
  const auto b = scene.pixels_of(chair_b);
  const capture::DepthFrame moved = test::frame_of(scene.cam, room, 0);
  scene.step(moved);
  EXPECT_GT(scene.foreground_in(b[0], b[1], b[2], b[3]), 50);  // new: in front of the wall
  EXPECT_EQ(scene.segmentation.person_count, 0);               // a chair is no person
  // Where it stood, the wall shows again: farther than the background, learned within frames.
  for (int k = 0; k < scene.background_options.reveal_frames; ++k) scene.step(moved);
  const int behind = scene.foreground_in(a[0], a[1], a[2], a[3]);
  EXPECT_EQ(behind, 0);
  // Where it stands now, it becomes room once it has stood still for settle_frames.
  for (int k = 0; k < scene.background_options.settle_frames; ++k) scene.step(moved);
  EXPECT_EQ(scene.foreground_in(b[0], b[1], b[2], b[3]), 0);
  // The wall cells it uncovered are the wall's depth again.
  const Eigen::Vector2d centre =
      capture::project(scene.cam.K, scene.cam.to_camera(Eigen::Vector3d(-675, 600, 4200)));
  const std::size_t cell =
      static_cast<std::size_t>(static_cast<int>(centre.y()) / kGridStep * kGridWidth +
                               static_cast<int>(centre.x()) / kGridStep);
  const double wall_z = scene.cam.to_camera(Eigen::Vector3d(-675, 600, 4200)).z();
  EXPECT_NEAR(scene.background.depth[cell], wall_z, 60);
}

TEST(Segmentation, APersonStandingOnTheFloor) {
  Scene scene;
  test::Room room = test::room_with_wall(4200);
  test::add_person(room, test::standing_joints(-300, 2600, 1750), 1750);
  const Segmentation& s = scene.step(room);
  ASSERT_EQ(s.person_count, 1);
  const PersonBlob& p = s.people[0];
  EXPECT_NEAR(p.top_mm, 1750 * 0.935 + 105, 60);  // the top of the head
  EXPECT_LT(p.bottom_mm, 150);                    // down to the feet
  const Eigen::Vector3d at = standing_position(p);
  EXPECT_NEAR(at.x(), -300, 120);
  EXPECT_NEAR(at.z(), 2600, 150);
}

TEST(Segmentation, APersonLeaningOnAWallFromTheFirstFrame) {
  Scene scene;
  test::Room room = test::room_with_wall(3400);
  test::add_person(room, leaning_joints(200, 3400, 1750), 1750);
  const capture::DepthFrame still = test::frame_of(scene.cam, room, 0);
  const Segmentation& first = scene.step(still);
  ASSERT_EQ(first.person_count, 1) << "the wall and the person are one blob at first";
  EXPECT_GT(first.peeled_cells, 1000);  // the wall came off as a plane
  EXPECT_GT(first.people[0].area_m2, 0.35);
  EXPECT_LT(first.people[0].area_m2, 1.0);  // not the wall
  const double area = first.people[0].area_m2;
  // While the wall becomes background, the person stays one person of the same size.
  for (int k = 0; k < 60; ++k) {
    const Segmentation& s = scene.step(still, 0);
    ASSERT_EQ(s.person_count, 1) << "frame " << k;
    EXPECT_NEAR(s.people[0].area_m2, area, 0.1) << "frame " << k;
  }
  EXPECT_EQ(scene.segmentation.peeled_cells, 0);  // by now the wall is background
}

TEST(Segmentation, APersonLeaningOnAWallAlreadyKnown) {
  Scene scene;
  test::Room room = test::room_with_wall(3400);
  for (int k = 0; k < 10; ++k) scene.step(room);
  test::add_person(room, leaning_joints(-200, 3400, 1750), 1750);
  const Segmentation& s = scene.step(room);
  ASSERT_EQ(s.person_count, 1);
  EXPECT_GT(s.people[0].area_m2, 0.35);
  EXPECT_LT(s.people[0].area_m2, 1.0);
}

TEST(Segmentation, AChildIsAPersonAndFurnitureIsNot) {
  Scene scene;
  test::Room room = test::room_with_wall(4200);
  test::add_person(room, test::standing_joints(0, 2200, 1200), 1200);
  room.boxes.push_back({{-1300, 0, 2600}, {-850, 950, 3050}});   // a chair's height
  room.boxes.push_back({{800, 0, 2800}, {1300, 600, 3300}});     // a box...
  room.boxes.push_back({{900, 600, 2900}, {1200, 1000, 3200}});  // ...and one on top
  const Segmentation& s = scene.step(room);
  ASSERT_EQ(s.person_count, 1);
  EXPECT_NEAR(standing_position(s.people[0]).x(), 0, 120);
}

TEST(Segmentation, AVisitorCutInTwoByAPasserByInFrontIsStillOnePerson) {
  Scene scene;
  test::Room room = test::room_with_wall(4200);
  for (int k = 0; k < 10; ++k) scene.step(room);
  test::add_person(room, test::standing_joints(0, 3000, 1800, 60), 1800);  // arms out
  // Walking across, seen from the side: a body in profile.
  room.capsules.push_back({{50, 250, 2300}, {50, 1450, 2300}, 160});
  room.capsules.push_back({{50, 1580, 2300}, {50, 1580, 2300}, 110});
  const Segmentation& s = scene.step(room);
  ASSERT_EQ(s.person_count, 2);
  int visitor = -1;
  for (int k = 0; k < 2; ++k)
    if (standing_position(s.people[static_cast<std::size_t>(k)]).z() > 2500) visitor = k;
  ASSERT_GE(visitor, 0);
  const PersonBlob& v = s.people[static_cast<std::size_t>(visitor)];
  // Both of the visitor's sides (left and right of the passer-by) belong to the visitor.
  const PersonBlob& p = s.people[static_cast<std::size_t>(1 - visitor)];
  EXPECT_LT(v.u0, p.u0);
  EXPECT_GT(v.u1, p.u1);
  EXPECT_NEAR(standing_position(v).z(), 3000, 200);
}

TEST(Segmentation, TwoPeopleSideBySideAreTwo) {
  Scene scene;
  test::Room room = test::room_with_wall(4200);
  test::add_person(room, test::standing_joints(-450, 2600, 1750), 1750);
  test::add_person(room, test::standing_joints(450, 2600, 1650), 1650);
  const Segmentation& s = scene.step(room);
  ASSERT_EQ(s.person_count, 2);
  const double x0 = standing_position(s.people[0]).x(), x1 = standing_position(s.people[1]).x();
  EXPECT_NEAR(std::min(x0, x1), -450, 120);
  EXPECT_NEAR(std::max(x0, x1), 450, 120);
}

}  // namespace
}  // namespace mimic::tracking
