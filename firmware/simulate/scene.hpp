#pragma once
// What the simulator simulates: a room seen by one Kinect v1 and the people in it over time.
//
// World frame: the sensor's floor frame (tracking::PlayArea's): mm, the origin on the floor below
// the sensor, y up, z away from the sensor along the floor, x across as the camera's x (the
// sensor's left). The camera stands at (0, height, 0), tilted up by `tilt` and turned about its
// optical axis by `roll` (its left side up). The room: the floor, and with clutter a wall behind
// the people, boxes and a chair (from a seed), the lot turned by `yaw` about the vertical through
// (0, 0, distance).
//
// Each person (index = truth.csv's `person`; 0 the visitor the tracker must follow) is a body
// mesh rigged at a height and girth (body_rig.hpp), doing a clip (clip_motion.hpp) or sampled
// poses (pose_sampler.hpp), walking (the walk cycle, pose_model.hpp, blended in as they move)
// along a path of waypoints over the floor: before the first waypoint's time they stand at the
// first, after the last at the last, between two they move in a straight line at constant speed,
// their heading (yaw, degrees, 0 facing the sensor, + turned to their left) interpolated linearly
// (so 0 -> 360 is a full turn). They are in the scene from enter_s to leave_s (scene seconds);
// their motion's time starts when they enter.
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "firmware/geometry/mesh.hpp"
#include "firmware/simulate/body_rig.hpp"
#include "firmware/simulate/bvh.hpp"
#include "firmware/simulate/clip_motion.hpp"
#include "firmware/simulate/pose_sampler.hpp"

namespace mimic::simulate {

inline constexpr double kSimulatedFps = 30.0;
inline constexpr int kMaxPeople = 8;

struct CameraPlacement {
  double height_m = 1.0;  // 0.1 .. 3
  double tilt_deg = 0;    // -30 .. 30, up positive (the Kinect's motor reaches -27 .. 27)
  double roll_deg = 0;    // -20 .. 20, the sensor's left side up positive
};

struct RoomSpec {
  bool clutter = false;  // a wall behind, boxes and a chair
  std::uint64_t seed = 1;
  double distance_m = 2.8;  // where the clutter is laid out around (the visitor's usual place)
  double yaw_deg = 0;       // the room turned about the vertical through (0, 0, distance)
};

struct Waypoint {
  double t_s = 0;
  double x_m = 0, z_m = 2.8;  // on the floor, world frame
  double yaw_deg = 0;
};

struct PersonSpec {
  std::shared_ptr<const geometry::TriMesh> body;
  std::string body_name;  // e.g. "man.off": messages, the split
  BodyOptions body_options;
  std::shared_ptr<const BvhClip> clip;  // null: the pose sampler
  ClipOptions clip_options;
  SamplerOptions sampler;
  bool walk = true;  // the walk cycle while the path moves them
  double enter_s = 0, leave_s = std::numeric_limits<double>::infinity();
  std::vector<Waypoint> path;  // at least one
};

struct SceneSpec {
  CameraPlacement camera;
  RoomSpec room;
  bool noise = true;  // false: exact depth (quantized only), no holes but range
  std::uint64_t noise_seed = 1;
  int frames = 150;                // at 30 Hz
  std::vector<PersonSpec> people;  // 0 .. kMaxPeople
};

// Throws mimic::Error naming the field ("person 1: path: ...", "--camera-height: ...") of the
// first thing out of range: every number finite and within its range, paths with increasing
// times, each person with a body.
void validate_scene(const SceneSpec& scene);

// Where a path takes its person at `seconds`.
struct PathPoint {
  Eigen::Vector2d floor_mm = Eigen::Vector2d::Zero();  // (x, z)
  double yaw_rad = 0;
  double walked_mm = 0;  // distance along the path since its start
};
PathPoint path_at(const std::vector<Waypoint>& path, double seconds);
// Speed over the floor (mm/s) averaged over `window_s` around `seconds`.
double path_speed(const std::vector<Waypoint>& path, double seconds, double window_s = 0.5);

}  // namespace mimic::simulate
