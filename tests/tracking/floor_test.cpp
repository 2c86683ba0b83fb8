// The floor (tracking/floor.hpp) on exact depth of rooms seen by cameras 0.6 .. 1.8 m high,
// tilted and rolled, with gravity and without it, with people and furniture standing on it.
#include <cmath>

#include <gtest/gtest.h>

#include "firmware/tracking/depth_grid.hpp"
#include "firmware/tracking/floor.hpp"
#include "tests/tracking/synthetic_scene.hpp"

namespace mimic::tracking {
namespace {

struct Placement {
  double height_mm, tilt_deg, roll_deg;
};

std::optional<FloorPlane> floor_seen(const test::Camera& cam, const test::Room& room,
                                     bool with_gravity) {
  const capture::DepthFrame f = test::frame_of(cam, room, 0, with_gravity);
  DepthGrid grid;
  make_depth_grid(cam.K, grid);
  sample_depth_grid(f.mm, grid);
  FloorScratch scratch;
  return find_floor(grid, up_from_gravity(f.gravity), FloorOptions{}, scratch);
}

// The floor in camera axes: normal = world up, d = the camera height.
void expect_floor(const test::Camera& cam, const std::optional<FloorPlane>& floor) {
  ASSERT_TRUE(floor.has_value()) << "height " << cam.height_mm << " tilt " << cam.tilt_deg
                                 << " roll " << cam.roll_deg;
  const Eigen::Vector3d up = cam.world_to_camera() * Eigen::Vector3d::UnitY();
  const double angle = std::acos(std::clamp(floor->normal.dot(up), -1.0, 1.0)) * 180 / M_PI;
  EXPECT_LT(angle, 1.5) << "height " << cam.height_mm << " tilt " << cam.tilt_deg;
  EXPECT_NEAR(floor->d, cam.height_mm, 25) << "tilt " << cam.tilt_deg;
}

test::Room furnished_room() {
  test::Room room;
  room.add_floor();
  room.add_wall(6000);
  room.boxes.push_back({{600, 0, 2500}, {1100, 450, 3000}});      // a box
  room.boxes.push_back({{-1200, 400, 3000}, {-700, 450, 3450}});  // a seat
  test::add_person(room, test::standing_joints(0, 2400, 1750), 1750);
  return room;
}

TEST(Floor, FoundWithGravityAtEveryHeightAndTilt) {
  const test::Room room = furnished_room();
  // Tilted up, a camera sees the floor only when it stands low (the lowest ray meets the floor
  // before the wall at 6 m).
  for (const Placement p : {Placement{600, 0, 0},
                            {600, 10, 0},
                            {1000, 0, 0},
                            {1000, -15, 0},
                            {800, 8, 3},
                            {1400, -20, 0},
                            {1800, -27, 0},
                            {1800, -10, -4}}) {
    test::Camera cam;
    cam.height_mm = p.height_mm;
    cam.tilt_deg = p.tilt_deg;
    cam.roll_deg = p.roll_deg;
    expect_floor(cam, floor_seen(cam, room, true));
  }
}

TEST(Floor, FoundWithoutGravityBySearchingUp) {
  const test::Room room = furnished_room();
  for (const Placement p : {Placement{600, 5, 0}, {1000, -15, 0}, {1200, -8, 6}, {1800, -25, -3}}) {
    test::Camera cam;
    cam.height_mm = p.height_mm;
    cam.tilt_deg = p.tilt_deg;
    cam.roll_deg = p.roll_deg;
    expect_floor(cam, floor_seen(cam, room, false));
  }
}

// Gravity a few degrees off (an accelerometer is not exact): the fit corrects the normal.
TEST(Floor, CorrectsASlightlyWrongGravity) {
  const test::Room room = furnished_room();
  test::Camera cam;
  cam.height_mm = 1200;
  cam.tilt_deg = -12;
  capture::DepthFrame f = test::frame_of(cam, room, 0, true);
  const Eigen::Vector3d off =
      Eigen::AngleAxisd(3 * M_PI / 180, Eigen::Vector3d::UnitX()) * f.gravity;
  DepthGrid grid;
  make_depth_grid(cam.K, grid);
  sample_depth_grid(f.mm, grid);
  FloorScratch scratch;
  expect_floor(cam, find_floor(grid, up_from_gravity(off), FloorOptions{}, scratch));
}

TEST(Floor, NoneWhenTheFloorIsOutOfView) {
  test::Room room;
  room.add_floor();
  room.add_wall(2500);
  test::Camera cam;
  cam.height_mm = 600;
  cam.tilt_deg = 27;  // looking up at a wall: the floor is below the image
  EXPECT_FALSE(floor_seen(cam, room, true).has_value());
  EXPECT_FALSE(floor_seen(cam, room, false).has_value());
}

TEST(Floor, NothingInAnEmptyFrame) {
  DepthGrid grid;
  make_depth_grid(capture::Intrinsics{}, grid);
  std::vector<std::uint16_t> mm(capture::kDepthPixels, 0);
  sample_depth_grid(mm, grid);
  FloorScratch scratch;
  EXPECT_FALSE(find_floor(grid, Eigen::Vector3d::UnitY(), FloorOptions{}, scratch).has_value());
  EXPECT_FALSE(find_floor(grid, Eigen::Vector3d::Zero(), FloorOptions{}, scratch).has_value());
}

TEST(Floor, GravityReadings) {
  EXPECT_TRUE(up_from_gravity(Eigen::Vector3d::Zero()).isZero());     // no reading
  EXPECT_TRUE(up_from_gravity(Eigen::Vector3d(0, -30, 0)).isZero());  // not 1 g: implausible
  EXPECT_TRUE(up_from_gravity(Eigen::Vector3d(0, -9.81, 0)).isApprox(Eigen::Vector3d::UnitY()));
}

TEST(Floor, FloorFrameAxes) {
  FloorPlane level;
  level.d = 1000;
  const FloorFrame f = floor_frame(level);
  // The point below the camera is the origin; x across is camera x; z is the optical axis.
  EXPECT_TRUE(f.to_floor(Eigen::Vector3d(0, -1000, 0)).isZero(1e-9));
  EXPECT_TRUE(
      f.to_floor(Eigen::Vector3d(300, -1000, 2000)).isApprox(Eigen::Vector3d(300, 0, 2000), 1e-9));
  const Eigen::Vector3d p(123, 456, 789);
  EXPECT_TRUE(f.to_camera(f.to_floor(p)).isApprox(p, 1e-9));
}

}  // namespace
}  // namespace mimic::tracking
