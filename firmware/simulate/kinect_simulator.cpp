#include "firmware/simulate/kinect_simulator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>

#include <fmt/format.h>

#include "firmware/capture/fakenect_dump.hpp"
#include "firmware/core/atomic_file.hpp"
#include "firmware/core/error.hpp"
#include "firmware/core/index.hpp"
#include "firmware/core/log.hpp"

namespace mimic::simulate {
namespace {

using Vec3 = Eigen::Vector3d;
using FloatVertices = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;
using capture::kDepthHeight;
using capture::kDepthPixels;
using capture::kDepthWidth;

constexpr std::uint32_t kTicksPerFrame = 2000000;  // 60 MHz / 30 Hz
Vec3 row(const KinectJoints& J, Joint j) {
  return J.row(index(j)).transpose();
}

void add_box(const Vec3& lo, const Vec3& hi, std::vector<Vec3>& V,
             std::vector<Eigen::Vector3i>& F) {
  const int base = static_cast<int>(V.size());
  for (int k = 0; k < 8; ++k)
    V.emplace_back(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(), k & 4 ? hi.z() : lo.z());
  static const int quads[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1},
                                  {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
  for (const auto& q : quads) {
    F.emplace_back(base + q[0], base + q[1], base + q[2]);
    F.emplace_back(base + q[0], base + q[2], base + q[3]);
  }
}

}  // namespace

KinectSimulator::KinectSimulator(const BvhClip& clip, const geometry::TriMesh& body,
                                 const SceneOptions& o)
    : clip_(clip), options_(o), mapping_(map_to_kinect(clip)) {
  if (!(o.distance_m >= 0.5 && o.distance_m <= 8))
    throw error_at("--distance", "expected 0.5 .. 8 m");
  if (!(o.camera_height_m >= 0.1 && o.camera_height_m <= 3))
    throw error_at("--camera-height", "expected 0.1 .. 3 m");
  if (!(std::abs(o.tilt_deg) <= 30))
    throw error_at("--tilt", "the Kinect's motor tilts -27 .. 27 degrees; expected -30 .. 30");
  BodyOptions bo;
  bo.height_mm = o.height_m * 1000;
  bo.girth = o.girth;
  rig_ = rig_body(body, bo);
  frames_ = static_cast<int>(std::floor(clip.duration() * kSimulatedFps)) + 1;

  // BVH -> world. Up: the rest pose's hips-to-head direction, snapped to an axis.
  const KinectJoints rest = kinect_joints(mapping_, bvh_rest_pose(clip));
  const Vec3 up_vec = row(rest, Joint::Head) - row(rest, Joint::HipCenter);
  int up_axis = 1;
  up_vec.cwiseAbs().maxCoeff(&up_axis);
  const double up_sign = up_vec[up_axis] >= 0 ? 1 : -1;
  Eigen::Matrix3d to_y_up = Eigen::Matrix3d::Identity();
  if (up_axis != 1 || up_sign < 0)
    to_y_up = Eigen::Quaterniond::FromTwoVectors(up_sign * Vec3::Unit(up_axis), Vec3::UnitY())
                  .toRotationMatrix();
  // Scale: the rig's and the clip's head-to-ankle spans at rest.
  const auto span = [](const KinectJoints& J, const Eigen::Matrix3d& R) {
    const double ankles = 0.5 * (R * row(J, Joint::AnkleLeft) + R * row(J, Joint::AnkleRight)).y();
    return (R * row(J, Joint::Head)).y() - ankles;
  };
  const double bvh_span = span(rest, to_y_up);
  if (!(bvh_span > 0))
    throw Error(clip.path.string() + ": the rest pose's head is not above its ankles");
  scale_ = span(rig_.joints, Eigen::Matrix3d::Identity()) / bvh_span;
  // Facing at the first frame: turn the clip so the person faces the camera (-z), then by yaw.
  const KinectJoints first = kinect_joints(mapping_, bvh_pose(clip, 0));
  Vec3 left = to_y_up * (row(first, Joint::HipLeft) - row(first, Joint::HipRight));
  left.y() = 0;
  if (left.norm() < 1e-9) left = Vec3::UnitX();
  const Vec3 facing = left.normalized().cross(Vec3::UnitY());  // left x up... facing = left x up
  const double yaw = o.yaw_deg * M_PI / 180;
  const Vec3 want(-std::sin(yaw), 0, -std::cos(yaw));
  const double angle = std::atan2(facing.cross(want).y(), facing.dot(want));
  bvh_rotation_ = Eigen::AngleAxisd(angle, Vec3::UnitY()).toRotationMatrix() * to_y_up;
  // Place: the first frame's hips at (0, ., distance); the clip's lowest foot on the rig's foot
  // height.
  const Vec3 hips = scale_ * (bvh_rotation_ * row(first, Joint::HipCenter));
  double lowest = 1e300;
  for (Joint j : {Joint::FootLeft, Joint::FootRight, Joint::AnkleLeft, Joint::AnkleRight})
    lowest = std::min(lowest, scale_ * (bvh_rotation_ * row(first, j)).y());
  const double rig_low =
      std::min({rig_.joints(index(Joint::FootLeft), 1), rig_.joints(index(Joint::FootRight), 1),
                rig_.joints(index(Joint::AnkleLeft), 1), rig_.joints(index(Joint::AnkleRight), 1)});
  bvh_translation_ = Vec3(-hips.x(), rig_low - lowest, o.distance_m * 1000 - hips.z());

  // World -> camera: rows are the camera axes in world coordinates.
  const double t = o.tilt_deg * M_PI / 180;
  world_to_camera_.row(0) = Vec3(1, 0, 0).transpose();
  world_to_camera_.row(1) = Vec3(0, std::cos(t), -std::sin(t)).transpose();
  world_to_camera_.row(2) = Vec3(0, std::sin(t), std::cos(t)).transpose();
  camera_position_ = Vec3(0, o.camera_height_m * 1000, 0);

  if (o.clutter) {
    std::mt19937_64 rng(o.seed * 7919 + 17);
    std::uniform_real_distribution<double> U(0, 1);
    const double D = o.distance_m * 1000;
    const double side = U(rng) < 0.5 ? 1 : -1;
    // A box and a stack beside the person, a chair on the other side, a wall behind.
    const double bx = side * (700 + 400 * U(rng)), bz = D + 300 + 700 * U(rng),
                 bs = 350 + 250 * U(rng);
    boxes_.push_back({Vec3(bx - bs / 2, 0, bz - bs / 2), Vec3(bx + bs / 2, bs, bz + bs / 2)});
    boxes_.push_back(
        {Vec3(bx - bs / 3, bs, bz - bs / 3), Vec3(bx + bs / 3, bs + 2 * bs / 3, bz + bs / 3)});
    const double cx = -side * (700 + 400 * U(rng)), cz = D + 200 + 600 * U(rng);
    const double w = 450, leg = 40, seat = 450;
    boxes_.push_back({Vec3(cx - w / 2, seat - 50, cz - w / 2), Vec3(cx + w / 2, seat, cz + w / 2)});
    for (int k = 0; k < 4; ++k) {
      const double lx = cx + (k & 1 ? w / 2 - leg : -w / 2),
                   lz = cz + (k & 2 ? w / 2 - leg : -w / 2);
      boxes_.push_back({Vec3(lx, 0, lz), Vec3(lx + leg, seat - 50, lz + leg)});
    }
    boxes_.push_back(
        {Vec3(cx - w / 2, seat, cz + w / 2 - leg), Vec3(cx + w / 2, seat + 500, cz + w / 2)});
    wall_ = true;
    wall_z_ = D + 1000 + 700 * U(rng);
  }
  std::vector<Vec3> cv;
  std::vector<Eigen::Vector3i> cf;
  for (const Box& b : boxes_) add_box(b.lo, b.hi, cv, cf);
  clutter_V_.resize(static_cast<Eigen::Index>(cv.size()), 3);
  for (Eigen::Index k = 0; k < clutter_V_.rows(); ++k)
    clutter_V_.row(k) = to_camera(cv[to_size(k)]).cast<float>().transpose();
  clutter_F_.resize(static_cast<Eigen::Index>(cf.size()), 3);
  for (Eigen::Index k = 0; k < clutter_F_.rows(); ++k)
    clutter_F_.row(k) = cf[to_size(k)].transpose();

  // A visitor stays in front of the kiosk: the clip's travel over the floor (CMU's subjects jump
  // and walk metres across the room) is taken out, keeping the sway and steps of the last second
  // either side. drift_[k] is the moving average (2 s window) of the hips' floor position at frame
  // k less its value at frame 0.
  std::vector<Vec3> travel(to_size(frames_));
  for (int k = 0; k < frames_; ++k) {
    Vec3& on_floor = travel[to_size(k)];
    on_floor = row(placed(k / kSimulatedFps), Joint::HipCenter);
    on_floor.y() = 0;
  }
  const int half = static_cast<int>(kSimulatedFps);
  drift_.assign(to_size(frames_), Vec3::Zero());
  for (int k = 0; k < frames_; ++k) {
    Vec3 sum = Vec3::Zero();
    int n = 0;
    for (int j = std::max(0, k - half); j <= std::min(frames_ - 1, k + half); ++j)
      sum += travel[to_size(j)], ++n;
    drift_[to_size(k)] = sum / n;
  }
  const Vec3 start = drift_[0];
  for (Vec3& d : drift_) d -= start;

  // The static scene (floor, wall, clutter) seen from the camera and the projector, once.
  render_static(0.0, static_camera_, true);
  if (options_.noise) render_static(kProjectorOffsetMm, static_projector_, false);
}

Vec3 KinectSimulator::to_camera(const Vec3& world) const {
  return world_to_camera_ * (world - camera_position_);
}

KinectJoints KinectSimulator::placed(double seconds) const {
  const KinectJoints J = kinect_joints(mapping_, bvh_pose(clip_, seconds));
  KinectJoints W;
  for (int j = 0; j < kJointCount; ++j)
    W.row(j) = (scale_ * (bvh_rotation_ * Vec3(J.row(j))) + bvh_translation_).transpose();
  return W;
}

KinectJoints KinectSimulator::targets_at(int k) const {
  KinectJoints W = placed(k / kSimulatedFps);
  W.rowwise() -= drift_[to_size(std::clamp(k, 0, frames_ - 1))].transpose();
  return W;
}

void KinectSimulator::render_static(double eye_x, DepthImage& image, bool with_cosine) const {
  image.clear();
  const Eigen::RowVector3f shift(static_cast<float>(eye_x), 0, 0);
  if (clutter_V_.rows() > 0) {
    const FloatVertices c = clutter_V_.rowwise() - shift;
    draw_triangles(K_, c, clutter_F_, image, with_cosine);
  }
  // Planes n . p = d in this view: the floor (world y = 0) and the wall (world z = wall_z_).
  const Vec3 eye(eye_x, 0, 0);
  const Vec3 floor_n = world_to_camera_ * Vec3::UnitY();
  const Vec3 floor_p = to_camera(Vec3::Zero()) - eye;
  draw_plane(K_, floor_n, floor_n.dot(floor_p), image, with_cosine);
  if (wall_) {
    const Vec3 wall_n = world_to_camera_ * Vec3::UnitZ();
    const Vec3 wall_p = to_camera(Vec3(0, 0, wall_z_)) - eye;
    draw_plane(K_, wall_n, wall_n.dot(wall_p), image, with_cosine);
  }
}

void KinectSimulator::render_body(const FloatVertices& body, double eye_x, const DepthImage& scene,
                                  DepthImage& image, bool with_cosine) {
  image = scene;
  const Eigen::RowVector3f shift(static_cast<float>(eye_x), 0, 0);
  shifted_ = body.rowwise() - shift;
  draw_triangles(K_, shifted_, rig_.F, image, with_cosine);
}

void KinectSimulator::render(int k, SimulatedFrame& out) {
  const KinectJoints targets = targets_at(k);
  RigPose pose = pose_rig(rig_, targets);
  // The rig's legs are not the clip's: stand the posed body where the clip's feet are (hanging it
  // from the hips would leave it floating or sunk into the floor).
  const auto lowest = [](const KinectJoints& J) {
    return std::min({J(index(Joint::FootLeft), 1), J(index(Joint::FootRight), 1),
                     J(index(Joint::AnkleLeft), 1), J(index(Joint::AnkleRight), 1)});
  };
  pose.joints.col(1).array() += lowest(targets) - lowest(pose.joints);
  skin(rig_, pose, posed_);
  FloatVertices body(posed_.rows(), 3);
  for (Eigen::Index i = 0; i < posed_.rows(); ++i)
    body.row(i) = to_camera(Vec3(posed_.row(i))).cast<float>().transpose();
  for (int j = 0; j < kJointCount; ++j)
    out.truth.row(j) = to_camera(Vec3(pose.joints.row(j))).transpose();
  render_body(body, 0.0, static_camera_, camera_, true);
  if (options_.noise) render_body(body, kProjectorOffsetMm, static_projector_, projector_, false);
  sense_depth(K_, camera_, projector_, options_.noise,
              options_.seed * std::uint64_t{1000003} + static_cast<std::uint64_t>(k), sensor_,
              out.raw);
}

int write_simulation(KinectSimulator& sim, const std::filesystem::path& out, int frames,
                     bool overwrite) {
  const int n = frames > 0 ? frames : sim.frame_count();
  capture::DumpWriter writer(out, overwrite);
  std::string csv = "frame,timestamp";
  for (const auto& name : kJointNames) csv += fmt::format(",{0}_x,{0}_y,{0}_z", name);
  csv += '\n';
  const double wall0 = 1700000000.0;
  const std::uint32_t tick0 = 1000000;
  const capture::AccelSample accel = sim.accel();
  SimulatedFrame f;
  for (int k = 0; k < n; ++k) {
    // Clips shorter than the frames asked for hold their last pose.
    sim.render(std::min(k, sim.frame_count() - 1), f);
    const double wall = wall0 + k / kSimulatedFps;
    const std::uint32_t ticks = tick0 + kTicksPerFrame * static_cast<std::uint32_t>(k);
    writer.add_accel(wall, ticks, accel);
    writer.add_depth(wall, ticks, f.raw);
    csv += fmt::format("{},{}", k, ticks);
    for (int j = 0; j < kJointCount; ++j)
      csv += fmt::format(",{:.1f},{:.1f},{:.1f}", f.truth(j, 0), f.truth(j, 1), f.truth(j, 2));
    csv += '\n';
    if (k % 30 == 29) writer.flush();
  }
  writer.finish();
  write_file_atomic(out / "truth.csv", csv);
  log::info("simulate: {} frames into {}", n, out.string());
  return n;
}

std::filesystem::path find_body_mesh(const std::string& given) {
  namespace fs = std::filesystem;
  if (!given.empty()) {
    if (!fs::is_regular_file(given)) throw error_at("--body", given + ": no such file");
    return given;
  }
  if (const char* env = std::getenv("MIMIC_BODY_MESH"); env && *env) {
    if (!fs::is_regular_file(env))
      throw error_at("MIMIC_BODY_MESH", std::string(env) + ": no such file");
    return env;
  }
  std::error_code ec;
  std::vector<fs::path> candidates = {fs::path(MIMIC_BUILD_SAMPLES_DIR) / "meshes/man.off"};
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back(exe.parent_path() / "../share/mimic/meshes/man.off");
  std::string tried;
  for (const fs::path& c : candidates) {
    if (fs::is_regular_file(c, ec)) return c.lexically_normal();
    tried += "\n  " + c.lexically_normal().string();
  }
  throw error_at("--body",
                 "no body mesh given and man.off not found (build the `samples` target, pass "
                 "--body MESH or set MIMIC_BODY_MESH); tried:" +
                     tried);
}

}  // namespace mimic::simulate
