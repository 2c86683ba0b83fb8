#pragma once
// Exact depth images of simple rooms for the scene tests (floor, background, segmentation): a
// camera at a height, tilted and rolled, looking into a room of planes, boxes and people made of
// capsules, ray-cast at every pixel (no sensor noise: the simulator's tests cover that; these
// isolate one step of the tracker each).
//
// World: millimetres, y up, the floor y = 0, the camera at (0, height, 0) looking along +z when
// level, x to its left (core/skeleton.hpp's camera axes at zero tilt and roll).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Geometry>

#include "firmware/capture/depth_frame.hpp"
#include "firmware/capture/sensor_model.hpp"
#include "firmware/core/skeleton.hpp"

namespace mimic::tracking::test {

struct Camera {
  double height_mm = 1000;
  double tilt_deg = 0;  // up positive
  double roll_deg = 0;
  capture::Intrinsics K;
  // Rows: the camera's x, y, z axes in world coordinates.
  Eigen::Matrix3d world_to_camera() const {
    const double t = tilt_deg * M_PI / 180, r = roll_deg * M_PI / 180;
    Eigen::Matrix3d tilt;
    tilt << 1, 0, 0, 0, std::cos(t), -std::sin(t), 0, std::sin(t), std::cos(t);
    const Eigen::Matrix3d roll = Eigen::AngleAxisd(r, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    return roll.transpose() * tilt;
  }
  Eigen::Vector3d position() const { return {0, height_mm, 0}; }
  Eigen::Vector3d to_camera(const Eigen::Vector3d& w) const {
    return world_to_camera() * (w - position());
  }
  // What the accelerometer's gravity reads (m/s^2, camera axes).
  Eigen::Vector3d gravity() const {
    return world_to_camera() * Eigen::Vector3d(0, -capture::kStandardGravity, 0);
  }
};

struct Plane {
  Eigen::Vector3d n;  // unit
  double d;           // n . p = d
};
struct Box {
  Eigen::Vector3d lo, hi;
};
struct Capsule {
  Eigen::Vector3d a, b;
  double radius;
};

struct Room {
  std::vector<Plane> planes;
  std::vector<Box> boxes;
  std::vector<Capsule> capsules;
  void add_floor() { planes.push_back({Eigen::Vector3d::UnitY(), 0}); }
  void add_wall(double z_mm) { planes.push_back({Eigen::Vector3d::UnitZ(), z_mm}); }
};

// An empty room: the floor and a back wall at z = wall_mm.
inline Room room_with_wall(double wall_mm) {
  Room room;
  room.add_floor();
  room.add_wall(wall_mm);
  return room;
}

// Ray-primitive intersections: the nearest t > 0 along origin + t dir, or infinity.
inline double hit_plane(const Plane& p, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  const double den = p.n.dot(d);
  if (std::abs(den) < 1e-12) return std::numeric_limits<double>::infinity();
  const double t = (p.d - p.n.dot(o)) / den;
  return t > 0 ? t : std::numeric_limits<double>::infinity();
}

inline double hit_box(const Box& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double t0 = 0, t1 = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-12) {
      if (o[k] < b.lo[k] || o[k] > b.hi[k]) return std::numeric_limits<double>::infinity();
      continue;
    }
    double a = (b.lo[k] - o[k]) / d[k], c = (b.hi[k] - o[k]) / d[k];
    if (a > c) std::swap(a, c);
    t0 = std::max(t0, a);
    t1 = std::min(t1, c);
    if (t0 > t1) return std::numeric_limits<double>::infinity();
  }
  return t0 > 0 ? t0 : std::numeric_limits<double>::infinity();
}

inline double hit_sphere(const Eigen::Vector3d& c, double r, const Eigen::Vector3d& o,
                         const Eigen::Vector3d& d) {
  const Eigen::Vector3d oc = o - c;
  const double b = oc.dot(d), q = oc.squaredNorm() - r * r, disc = b * b - q;
  if (disc < 0) return std::numeric_limits<double>::infinity();
  const double t = -b - std::sqrt(disc);
  return t > 0 ? t : std::numeric_limits<double>::infinity();
}

inline double hit_capsule(const Capsule& s, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double best = std::min(hit_sphere(s.a, s.radius, o, d), hit_sphere(s.b, s.radius, o, d));
  // The cylinder between the caps (d is unit).
  const Eigen::Vector3d axis = s.b - s.a;
  const double len = axis.norm();
  if (len < 1e-9) return best;
  const Eigen::Vector3d w = axis / len;
  const Eigen::Vector3d oc = o - s.a;
  const Eigen::Vector3d dp = d - d.dot(w) * w, op = oc - oc.dot(w) * w;
  const double A = dp.squaredNorm(), B = 2 * dp.dot(op), C = op.squaredNorm() - s.radius * s.radius;
  const double disc = B * B - 4 * A * C;
  if (A > 1e-12 && disc >= 0) {
    const double t = (-B - std::sqrt(disc)) / (2 * A);
    const double along = (oc + t * d).dot(w);
    if (t > 0 && along >= 0 && along <= len) best = std::min(best, t);
  }
  return best;
}

// What render_room reuses from one frame to the next: the pixels' rays for a camera, and the
// static room's (planes and boxes) nearest hits along them. Scenes change their people every frame
// but rarely their camera or walls, and casting every pixel against the walls was most of a
// scenario test's time (many seconds per test under ASan and qemu-user).
struct RayCache {
  bool valid = false;
  double height_mm = 0, tilt_deg = 0, roll_deg = 0;
  capture::Intrinsics K;
  std::vector<Eigen::Vector3d> ray;  // kDepthPixels unit directions, world
  std::vector<double> along;         // ray . the optical axis: t to depth
  std::vector<Plane> planes;
  std::vector<Box> boxes;
  std::vector<double> background;            // nearest t of the planes and boxes, kDepthPixels
  std::vector<std::uint16_t> background_mm;  // their depth (render_room's mm)
  bool same_camera(const Camera& c) const {
    return valid && c.height_mm == height_mm && c.tilt_deg == tilt_deg && c.roll_deg == roll_deg &&
           c.K.fx == K.fx && c.K.fy == K.fy && c.K.cx == K.cx && c.K.cy == K.cy;
  }
};

inline bool same_planes(const std::vector<Plane>& a, const std::vector<Plane>& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](auto& p, auto& q) {
           return p.n == q.n && p.d == q.d;
         });
}
inline bool same_boxes(const std::vector<Box>& a, const std::vector<Box>& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](auto& p, auto& q) {
           return p.lo == q.lo && p.hi == q.hi;
         });
}

// The depth in mm of a hit at t along a ray (along: the ray . the optical axis): 0 beyond 8 m, too
// near, or where nothing is hit.
inline std::uint16_t depth_mm(double t, double along) {
  if (!std::isfinite(t)) return 0;
  const double z = t * along;
  return z > capture::kMinRangeMm && z < 8000 ? static_cast<std::uint16_t>(std::lround(z)) : 0;
}

// Depth in mm along the optical axis (0 beyond 8 m or where nothing is hit), kDepthPixels.
// Planes and boxes are cast at every pixel (once per camera and static room: see RayCache); each
// capsule only over the pixels of its projected bounding box (people are many capsules).
inline void render_room(const Camera& cam, const Room& room, std::vector<std::uint16_t>& mm) {
  thread_local RayCache cache;
  const auto pixel = [](int u, int v) {
    return static_cast<std::size_t>(v * capture::kDepthWidth + u);
  };
  const Eigen::Matrix3d c2w = cam.world_to_camera().transpose();
  const Eigen::Vector3d o = cam.position();
  if (!cache.same_camera(cam)) {
    cache = RayCache{};
    cache.height_mm = cam.height_mm, cache.tilt_deg = cam.tilt_deg, cache.roll_deg = cam.roll_deg;
    cache.K = cam.K;
    cache.ray.resize(static_cast<std::size_t>(capture::kDepthPixels));
    cache.along.resize(cache.ray.size());
    for (int v = 0; v < capture::kDepthHeight; ++v)
      for (int u = 0; u < capture::kDepthWidth; ++u) {
        const Eigen::Vector3d d = (c2w * capture::back_project(cam.K, u, v, 1.0)).normalized();
        cache.ray[pixel(u, v)] = d;
        cache.along[pixel(u, v)] = d.dot(c2w.col(2));
      }
    cache.valid = true;
  }
  if (cache.background.empty() || !same_planes(cache.planes, room.planes) ||
      !same_boxes(cache.boxes, room.boxes)) {
    cache.planes = room.planes;
    cache.boxes = room.boxes;
    cache.background.assign(cache.ray.size(), std::numeric_limits<double>::infinity());
    cache.background_mm.assign(cache.ray.size(), 0);
    for (std::size_t i = 0; i < cache.ray.size(); ++i) {
      double& best = cache.background[i];
      for (const Plane& p : room.planes) best = std::min(best, hit_plane(p, o, cache.ray[i]));
      for (const Box& b : room.boxes) best = std::min(best, hit_box(b, o, cache.ray[i]));
      cache.background_mm[i] = depth_mm(best, cache.along[i]);
    }
  }
  // Start from the static room's depth; recompute only the pixels a capsule came nearer in.
  std::vector<double> t = cache.background;
  std::vector<std::size_t> nearer;
  for (const Capsule& c : room.capsules) {
    // The capsule's pixel box: its end spheres' projections, widened by the radius.
    int u0 = capture::kDepthWidth, v0 = capture::kDepthHeight, u1 = -1, v1 = -1;
    bool behind = false;
    for (const Eigen::Vector3d& e : {c.a, c.b}) {
      const Eigen::Vector3d pc = cam.to_camera(e);
      if (pc.z() < c.radius + 1) {
        behind = true;
        break;
      }
      const Eigen::Vector2d px = capture::project(cam.K, pc);
      const double r = c.radius * cam.K.fx / (pc.z() - c.radius) + 2;
      u0 = std::min(u0, static_cast<int>(px.x() - r));
      u1 = std::max(u1, static_cast<int>(px.x() + r) + 1);
      v0 = std::min(v0, static_cast<int>(px.y() - r));
      v1 = std::max(v1, static_cast<int>(px.y() + r) + 1);
    }
    if (behind) u0 = 0, v0 = 0, u1 = capture::kDepthWidth - 1, v1 = capture::kDepthHeight - 1;
    u0 = std::max(u0, 0), v0 = std::max(v0, 0);
    u1 = std::min(u1, capture::kDepthWidth - 1), v1 = std::min(v1, capture::kDepthHeight - 1);
    for (int v = v0; v <= v1; ++v)
      for (int u = u0; u <= u1; ++u) {
        const std::size_t i = pixel(u, v);
        const double hit = hit_capsule(c, o, cache.ray[i]);
        if (hit < t[i]) t[i] = hit, nearer.push_back(i);
      }
  }
  mm = cache.background_mm;
  for (const std::size_t i : nearer) mm[i] = depth_mm(t[i], cache.along[i]);
}

// A standing person of `stature` (mm) with the hip centre above (x, z) on the floor, facing the
// camera (their left towards -x), arms hanging (or raised sideways by arm_deg): the 20 joints in
// world coordinates.
using WorldJoints = Eigen::Matrix<double, kJointCount, 3, Eigen::RowMajor>;
inline WorldJoints standing_joints(double x, double z, double stature, double arm_deg = 20) {
  WorldJoints J;
  const double H = stature;
  const auto put = [&](Joint j, double px, double py, double pz) {
    J.row(index(j)) << x + px * H, py * H, z + pz * H;
  };
  const double a = arm_deg * M_PI / 180;
  put(Joint::HipCenter, 0, 0.53, 0);
  put(Joint::Spine, 0, 0.588, 0);
  put(Joint::ShoulderCenter, 0, 0.818, 0);
  put(Joint::Head, 0, 0.935, 0);
  for (int side : {-1, 1}) {  // -1 left (towards -x), +1 right
    const bool left = side < 0;
    const double sx = side * 0.105;
    const auto arm = [&](double along) {
      return Eigen::Vector2d(sx + side * along * std::sin(a), 0.818 - along * std::cos(a));
    };
    const Eigen::Vector2d e = arm(0.186), w = arm(0.332), h = arm(0.382);
    put(left ? Joint::ShoulderLeft : Joint::ShoulderRight, sx, 0.818, 0);
    put(left ? Joint::ElbowLeft : Joint::ElbowRight, e.x(), e.y(), 0);
    put(left ? Joint::WristLeft : Joint::WristRight, w.x(), w.y(), 0);
    put(left ? Joint::HandLeft : Joint::HandRight, h.x(), h.y(), 0);
    put(left ? Joint::HipLeft : Joint::HipRight, side * 0.06, 0.51, 0);
    put(left ? Joint::KneeLeft : Joint::KneeRight, side * 0.065, 0.285, 0);
    put(left ? Joint::AnkleLeft : Joint::AnkleRight, side * 0.065, 0.045, 0);
    put(left ? Joint::FootLeft : Joint::FootRight, side * 0.065, 0.025, -0.06);
  }
  return J;
}

// Capsules along the bones of a joint set (world), radii scaled with the stature.
inline void add_person(Room& room, const WorldJoints& J, double stature) {
  const auto joint = [&](Joint j) { return Eigen::Vector3d(J.row(index(j)).transpose()); };
  const double s = stature / 1750.0;
  const auto limb = [&](Joint a, Joint b, double r) {
    room.capsules.push_back({joint(a), joint(b), r * s});
  };
  limb(Joint::HipCenter, Joint::ShoulderCenter, 150);
  limb(Joint::ShoulderLeft, Joint::ShoulderRight, 70);
  limb(Joint::HipLeft, Joint::HipRight, 100);
  room.capsules.push_back({joint(Joint::Head), joint(Joint::Head), 105 * s});
  for (const auto& [a, b] : {std::pair{Joint::ShoulderLeft, Joint::ElbowLeft},
                             {Joint::ElbowLeft, Joint::WristLeft},
                             {Joint::ShoulderRight, Joint::ElbowRight},
                             {Joint::ElbowRight, Joint::WristRight}})
    limb(a, b, 45);
  limb(Joint::WristLeft, Joint::HandLeft, 40);
  limb(Joint::WristRight, Joint::HandRight, 40);
  for (const auto& [a, b] : {std::pair{Joint::HipLeft, Joint::KneeLeft},
                             {Joint::KneeLeft, Joint::AnkleLeft},
                             {Joint::HipRight, Joint::KneeRight},
                             {Joint::KneeRight, Joint::AnkleRight}})
    limb(a, b, 65);
  limb(Joint::AnkleLeft, Joint::FootLeft, 45);
  limb(Joint::AnkleRight, Joint::FootRight, 45);
}

// A depth frame of a room as the tracker receives it (raw disparity filled from mm).
inline capture::DepthFrame frame_of(const Camera& cam, const Room& room, std::uint64_t sequence,
                                    bool with_gravity = true) {
  capture::DepthFrame f;
  render_room(cam, room, f.mm);
  // mm -> raw disparity for every depth render_room can give (0 .. 8 m), made once.
  static const std::vector<std::uint16_t> raw_of = [] {
    std::vector<std::uint16_t> table(8001, capture::kNoReading);
    for (std::size_t z = 1; z < table.size(); ++z)
      table[z] = capture::mm_to_disparity(static_cast<double>(z));
    return table;
  }();
  f.raw.resize(f.mm.size());
  for (std::size_t i = 0; i < f.mm.size(); ++i) f.raw[i] = raw_of[f.mm[i]];
  f.sequence = sequence;
  f.timestamp_us = sequence * 33333;
  if (with_gravity) f.gravity = cam.gravity();
  return f;
}

}  // namespace mimic::tracking::test
