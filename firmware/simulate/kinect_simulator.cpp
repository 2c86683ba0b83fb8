#include "firmware/simulate/kinect_simulator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <random>
#include <tuple>

#include <fmt/format.h>

#include "firmware/capture/fakenect_dump.hpp"
#include "firmware/core/error.hpp"
#include "firmware/core/file_policy.hpp"
#include "firmware/core/log.hpp"
#include "firmware/core/smoothstep.hpp"
#include "firmware/simulate/truth_csv.hpp"

namespace mimic::simulate {
namespace {

using Vec3 = Eigen::Vector3d;
using FloatVertices = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;
using capture::kDepthHeight;
using capture::kDepthWidth;

constexpr std::uint32_t kTicksPerFrame = 2000000;  // 60 MHz / 30 Hz
// The walk cycle blends in between these speeds over the floor (mm/s): below, a person shuffles or
// turns on the spot; above, they walk.
constexpr double kWalkFrom = 150, kWalkFull = 600;

double lowest_foot(const KinectJoints& J) {
  return std::min({J(index(Joint::FootLeft), 1), J(index(Joint::FootRight), 1),
                   J(index(Joint::AnkleLeft), 1), J(index(Joint::AnkleRight), 1)});
}

// A box's 8 corners (turned by R about `pivot`) and its 12 triangles.
void add_box(const Vec3& lo, const Vec3& hi, const Eigen::Matrix3d& R, const Vec3& pivot,
             std::vector<Vec3>& V, std::vector<Eigen::Vector3i>& F) {
  const int base = static_cast<int>(V.size());
  for (int k = 0; k < 8; ++k)
    V.push_back(pivot + R * (Vec3(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(),
                                  k & 4 ? hi.z() : lo.z()) -
                             pivot));
  static const int quads[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1},
                                  {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
  for (const auto& q : quads) {
    F.emplace_back(base + q[0], base + q[1], base + q[2]);
    F.emplace_back(base + q[0], base + q[2], base + q[3]);
  }
}

}  // namespace

struct KinectSimulator::Person {
  PersonSpec spec;
  std::shared_ptr<const BodyRig> rig;
  BodyMeasures body;
  std::optional<ClipMotion> clip;
  std::optional<SampledMotion> sampled;
};

SceneSpec single_visitor_scene(std::shared_ptr<const BvhClip> clip,
                               std::shared_ptr<const geometry::TriMesh> body,
                               const SceneOptions& o) {
  if (!(o.distance_m >= 0.5 && o.distance_m <= 8))
    throw error_at("--distance", fmt::format("{} m is outside 0.5 .. 8 m", o.distance_m));
  SceneSpec s;
  s.camera.height_m = o.camera_height_m;
  s.camera.tilt_deg = o.tilt_deg;
  s.room.clutter = o.clutter;
  s.room.seed = o.seed;
  s.room.distance_m = o.distance_m;
  s.noise = o.noise;
  s.noise_seed = o.seed;
  s.frames = static_cast<int>(std::floor(clip->duration() * kSimulatedFps)) + 1;
  PersonSpec p;
  p.body = std::move(body);
  p.body_name = "body";
  p.body_options.height_mm = o.height_m * 1000;
  p.body_options.girth = o.girth;
  p.clip = std::move(clip);
  p.path = {Waypoint{0, 0, o.distance_m, o.yaw_deg}};
  s.people.push_back(std::move(p));
  return s;
}

KinectSimulator::KinectSimulator(const BvhClip& clip, const geometry::TriMesh& body,
                                 const SceneOptions& options)
    : KinectSimulator(single_visitor_scene(std::make_shared<const BvhClip>(clip),
                                           std::make_shared<const geometry::TriMesh>(body),
                                           options)) {}

KinectSimulator::~KinectSimulator() = default;

KinectSimulator::KinectSimulator(const SceneSpec& scene) : scene_(scene) {
  validate_scene(scene_);
  // World -> camera: tilted up by `tilt` about x, then turned by `roll` about the optical axis.
  const double t = scene_.camera.tilt_deg * M_PI / 180, r = scene_.camera.roll_deg * M_PI / 180;
  const Vec3 x1(1, 0, 0), y1(0, std::cos(t), -std::sin(t)), z1(0, std::sin(t), std::cos(t));
  world_to_camera_.row(0) = (std::cos(r) * x1 + std::sin(r) * y1).transpose();
  world_to_camera_.row(1) = (-std::sin(r) * x1 + std::cos(r) * y1).transpose();
  world_to_camera_.row(2) = z1.transpose();
  camera_position_ = Vec3(0, scene_.camera.height_m * 1000, 0);

  // Rigs, shared by people of one mesh, height and girth.
  std::map<std::tuple<const geometry::TriMesh*, double, double>, std::shared_ptr<const BodyRig>>
      rigs;
  const double duration = scene_.frames / kSimulatedFps;
  for (std::size_t k = 0; k < scene_.people.size(); ++k) {
    const PersonSpec& spec = scene_.people[k];
    auto person = std::make_unique<Person>();
    person->spec = spec;
    const auto key =
        std::make_tuple(spec.body.get(), spec.body_options.height_mm, spec.body_options.girth);
    auto& rig = rigs[key];
    try {
      if (!rig) rig = std::make_shared<const BodyRig>(rig_body(*spec.body, spec.body_options));
      person->rig = rig;
      person->body = measure_body(*rig);
      if (spec.clip)
        person->clip.emplace(spec.clip, person->body, spec.clip_options);
      else
        person->sampled.emplace(person->body, spec.sampler, duration + 1);
    } catch (const Error& e) {
      throw Error(fmt::format("person {} ({}): {}", k, spec.body_name, e.what()));
    }
    people_.push_back(std::move(person));
  }
  build_room();
  // The static scene (floor, wall, clutter) seen from the camera and the projector, once.
  render_static(0.0, static_camera_, true);
  if (scene_.noise) render_static(kProjectorOffsetMm, static_projector_, false);
}

void KinectSimulator::build_room() {
  const RoomSpec& room = scene_.room;
  if (!room.clutter) return;
  // The layout of the one-visitor simulator (same seed, same room): a box and a stack beside the
  // visitor's place, a chair on the other side, a wall behind; then turned by the room's yaw.
  std::mt19937_64 rng(room.seed * 7919 + 17);
  std::uniform_real_distribution<double> U(0, 1);
  const double D = room.distance_m * 1000;
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(room.yaw_deg * M_PI / 180, Vec3::UnitY()).toRotationMatrix();
  const Vec3 pivot(0, 0, D);
  struct Box {
    Vec3 lo, hi;
  };
  std::vector<Box> boxes;
  const double side = U(rng) < 0.5 ? 1 : -1;
  const double bx = side * (700 + 400 * U(rng)), bz = D + 300 + 700 * U(rng),
               bs = 350 + 250 * U(rng);
  boxes.push_back({Vec3(bx - bs / 2, 0, bz - bs / 2), Vec3(bx + bs / 2, bs, bz + bs / 2)});
  boxes.push_back(
      {Vec3(bx - bs / 3, bs, bz - bs / 3), Vec3(bx + bs / 3, bs + 2 * bs / 3, bz + bs / 3)});
  const double cx = -side * (700 + 400 * U(rng)), cz = D + 200 + 600 * U(rng);
  const double w = 450, leg = 40, seat = 450;
  boxes.push_back({Vec3(cx - w / 2, seat - 50, cz - w / 2), Vec3(cx + w / 2, seat, cz + w / 2)});
  for (int k = 0; k < 4; ++k) {
    const double lx = cx + (k & 1 ? w / 2 - leg : -w / 2), lz = cz + (k & 2 ? w / 2 - leg : -w / 2);
    boxes.push_back({Vec3(lx, 0, lz), Vec3(lx + leg, seat - 50, lz + leg)});
  }
  boxes.push_back(
      {Vec3(cx - w / 2, seat, cz + w / 2 - leg), Vec3(cx + w / 2, seat + 500, cz + w / 2)});
  const double wall_z = D + 1000 + 700 * U(rng);
  const Vec3 wall_n = R * Vec3::UnitZ();
  wall_ = Eigen::Vector4d(wall_n.x(), wall_n.y(), wall_n.z(),
                          wall_n.dot(pivot + R * (Vec3(0, 0, wall_z) - pivot)));
  std::vector<Vec3> cv;
  std::vector<Eigen::Vector3i> cf;
  for (const Box& b : boxes) add_box(b.lo, b.hi, R, pivot, cv, cf);
  clutter_V_.resize(static_cast<Eigen::Index>(cv.size()), 3);
  for (std::size_t k = 0; k < cv.size(); ++k)
    clutter_V_.row(static_cast<Eigen::Index>(k)) = to_camera(cv[k]).cast<float>().transpose();
  clutter_F_.resize(static_cast<Eigen::Index>(cf.size()), 3);
  for (std::size_t k = 0; k < cf.size(); ++k)
    clutter_F_.row(static_cast<Eigen::Index>(k)) = cf[k].transpose();
}

Vec3 KinectSimulator::to_camera(const Vec3& world) const {
  return world_to_camera_ * (world - camera_position_);
}

capture::AccelSample KinectSimulator::accel() const {
  // The accelerometer reads the specific force, 1 g up, in camera axes (sensor_model.hpp).
  const Vec3 up = world_to_camera_ * Vec3::UnitY() * capture::kAccelCountsPerG;
  capture::AccelSample a;
  a.ax = static_cast<std::int16_t>(std::lround(up.x()));
  a.ay = static_cast<std::int16_t>(std::lround(up.y()));
  a.az = static_cast<std::int16_t>(std::lround(up.z()));
  a.tilt_half_degrees = static_cast<std::int8_t>(std::lround(2.0 * scene_.camera.tilt_deg));
  return a;
}

const BodyRig& KinectSimulator::rig(int person) const {
  if (person < 0 || person >= person_count())
    throw Error(fmt::format("person {}: the scene has {} people", person, person_count()));
  return *people_[static_cast<std::size_t>(person)]->rig;
}

bool KinectSimulator::present(int person, int k) const {
  const PersonSpec& s = people_[static_cast<std::size_t>(person)]->spec;
  const double t = k / kSimulatedFps;
  return t >= s.enter_s - 1e-9 && t < s.leave_s - 1e-9;
}

KinectJoints KinectSimulator::world_targets(const Person& p, double seconds) const {
  const double motion_time = seconds - p.spec.enter_s;
  KinectJoints local = p.clip ? p.clip->at(motion_time) : p.sampled->at(motion_time);
  const PathPoint where = path_at(p.spec.path, seconds);
  if (p.spec.walk) {
    const double w =
        smoothstep((path_speed(p.spec.path, seconds) - kWalkFrom) / (kWalkFull - kWalkFrom));
    if (w > 0) {
      // Stepping backwards runs the cycle backwards.
      const Eigen::Vector2d moved = path_at(p.spec.path, seconds + 0.1).floor_mm -
                                    path_at(p.spec.path, seconds - 0.1).floor_mm;
      const Eigen::Vector2d facing(-std::sin(where.yaw_rad), -std::cos(where.yaw_rad));
      const double direction = moved.dot(facing) < 0 ? -1.0 : 1.0;
      const KinectJoints walking = pose_joints(
          p.body, walk_targets(p.body, direction * where.walked_mm / stride_length(p.body)));
      local = (1 - w) * local + w * walking;
    }
  }
  // Local (facing +z) -> world: facing the sensor (-z) at yaw 0, turned left by yaw.
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(where.yaw_rad + M_PI, Vec3::UnitY()).toRotationMatrix();
  const Vec3 at(where.floor_mm.x(), 0, where.floor_mm.y());
  KinectJoints W;
  for (int j = 0; j < kJointCount; ++j)
    W.row(j) = (R * Vec3(local.row(j).transpose()) + at).transpose();
  return W;
}

void KinectSimulator::render_static(double eye_x, DepthImage& image, bool with_cosine) const {
  image.clear();
  const Eigen::RowVector3f shift(static_cast<float>(eye_x), 0, 0);
  if (clutter_V_.rows() > 0) {
    const FloatVertices c = clutter_V_.rowwise() - shift;
    draw_triangles(K_, c, clutter_F_, image, with_cosine);
  }
  // Planes n . p = d in this view: the floor (world y = 0) and the wall.
  const Vec3 eye(eye_x, 0, 0);
  const auto plane = [&](const Vec3& n_world, double d_world) {
    // A world point p with n . p = d sits at q = W (p - c) - eye in this view.
    const Vec3 n = world_to_camera_ * n_world;
    const double d = d_world - n_world.dot(camera_position_) - n.dot(eye);
    draw_plane(K_, n, d, image, with_cosine);
  };
  plane(Vec3::UnitY(), 0);
  if (wall_) plane(wall_->head<3>(), (*wall_)(3));
}

void KinectSimulator::render(int k, SimulatedFrame& out, FrameLabels* labels) {
  const double seconds = k / kSimulatedFps;
  const bool want_vertex = labels != nullptr;
  camera_.z = static_camera_.z;
  camera_.cosine = static_camera_.cosine;
  camera_.person = static_camera_.person;
  if (want_vertex)
    camera_.vertex.assign(static_camera_.z.size(), -1);
  else
    camera_.vertex.clear();
  if (scene_.noise) projector_.z = static_projector_.z;
  out.people.clear();
  out.truth.setZero();
  for (std::size_t i = 0; i < people_.size(); ++i) {
    const int id = static_cast<int>(i);
    if (!present(id, k)) continue;
    const Person& p = *people_[i];
    const KinectJoints targets = world_targets(p, seconds);
    RigPose pose = pose_rig(*p.rig, targets);
    // The rig's legs are not the motion's: stand the posed body where the motion's feet are
    // (hanging it from the hips would leave it floating or sunk into the floor).
    pose.joints.col(1).array() += lowest_foot(targets) - lowest_foot(pose.joints);
    skin(*p.rig, pose, posed_);
    body_.resize(posed_.rows(), 3);
    for (Eigen::Index v = 0; v < posed_.rows(); ++v)
      body_.row(v) = to_camera(Vec3(posed_.row(v).transpose())).cast<float>().transpose();
    PersonTruth truth;
    truth.person = id;
    for (int j = 0; j < kJointCount; ++j)
      truth.joints.row(j) = to_camera(Vec3(pose.joints.row(j).transpose())).transpose();
    out.people.push_back(truth);
    DrawLabels l;
    l.person = true;
    l.person_id = static_cast<std::uint8_t>(id);
    l.vertex = want_vertex;
    draw_triangles(K_, body_, p.rig->F, camera_, l);
    if (scene_.noise) {
      shifted_ = body_.rowwise() - Eigen::RowVector3f(static_cast<float>(kProjectorOffsetMm), 0, 0);
      draw_triangles(K_, shifted_, p.rig->F, projector_, false);
    }
  }
  // In view and visible: in the image, in range, and (visible) this person's body at the pixel.
  for (PersonTruth& truth : out.people) {
    truth.in_view = true;
    for (int j = 0; j < kJointCount; ++j) {
      const Vec3 p = truth.joints.row(j).transpose();
      const Eigen::Vector2d uv = capture::project(K_, p);
      const long u = std::lround(uv.x()), v = std::lround(uv.y());
      const bool inside = p.z() >= capture::kMinRangeMm && p.z() <= capture::kMaxRangeMm &&
                          u >= 0 && u < kDepthWidth && v >= 0 && v < kDepthHeight;
      truth.in_view = truth.in_view && inside;
      truth.visible[static_cast<std::size_t>(j)] =
          inside && camera_.person[static_cast<std::size_t>(v * kDepthWidth + u)] == truth.person;
    }
    if (truth.person == 0) out.truth = truth.joints;
  }
  sense_depth(K_, camera_, projector_, scene_.noise,
              scene_.noise_seed * std::uint64_t{1000003} + static_cast<std::uint64_t>(k), sensor_,
              out.raw);
  if (labels) {
    labels->person = camera_.person;
    labels->vertex = camera_.vertex;
  }
}

int write_simulation(KinectSimulator& sim, const std::filesystem::path& out, int frames,
                     bool overwrite) {
  if (frames < 0) throw error_at("--frames", fmt::format("{}: expected a count >= 0", frames));
  const int n = frames > 0 ? frames : sim.frame_count();
  if (n > kMaxSimulatedFrames)
    throw error_at("--frames", fmt::format("{} frames: expected at most {} ({} minutes at 30 Hz)",
                                           n, kMaxSimulatedFrames, kMaxSimulatedFrames / 1800));
  // A depth frame (PGM, 16-bit 640x480) plus its accelerometer sample and truth rows.
  const std::uintmax_t frame_bytes = 640 * 480 * 2 + 4096;
  check_free_space(out, static_cast<std::uintmax_t>(n) * frame_bytes);
  // The truth of the recording replaced goes before its frames (the writer removes those) and the
  // new one is written only at the end, so a run killed at any point leaves the old dump without
  // its truth, or a shorter new one without truth: never frames beside another recording's
  // truth. Not when the writer will refuse the folder (a dump there, no overwrite).
  if (overwrite || !std::filesystem::exists(out / "INDEX.txt")) {
    std::error_code ec;
    std::filesystem::remove(out / "truth.csv", ec);
    if (ec)
      throw error_at((out / "truth.csv").string(),
                     "cannot remove the replaced recording's truth: " + ec.message());
  }
  capture::DumpWriter writer(out, overwrite);
  const double wall0 = 1700000000.0;
  const std::uint32_t tick0 = 1000000;
  const capture::AccelSample accel = sim.accel();
  std::vector<TruthRow> rows;
  SimulatedFrame f;
  for (int k = 0; k < n; ++k) {
    sim.render(k, f);
    const double wall = wall0 + k / kSimulatedFps;
    const std::uint32_t ticks = tick0 + kTicksPerFrame * static_cast<std::uint32_t>(k);
    writer.add_accel(wall, ticks, accel);
    writer.add_depth(wall, ticks, f.raw);
    for (const PersonTruth& p : f.people) {
      TruthRow row;
      row.frame = k;
      row.timestamp = ticks;
      row.person = p.person;
      row.in_view = p.in_view;
      row.joints = p.joints;
      row.visible = p.visible;
      rows.push_back(row);
    }
    if (k % 30 == 29) writer.flush();
  }
  writer.finish();
  write_truth_csv(out / "truth.csv", rows);
  log::info("simulate: {} frames, {} people into {}", n, sim.person_count(), out.string());
  return n;
}

std::filesystem::path find_body_mesh(const std::string& given) {
  namespace fs = std::filesystem;
  if (!given.empty()) {
    if (!fs::is_regular_file(given))
      throw error_at("--body", given + ": " + what_is(given), ErrorKind::no_input);
    return given;
  }
  if (const char* env = std::getenv("MIMIC_BODY_MESH"); env && *env) {
    if (!fs::is_regular_file(env))
      throw error_at("MIMIC_BODY_MESH", std::string(env) + ": " + what_is(env),
                     ErrorKind::no_input);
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
