#pragma once
// The Kinect v1 simulator: a scene (scene.hpp: a room, the sensor's placement, people each with a
// rigged body, a motion and a path over the floor) seen through the sensor model, frame by frame.
// Per frame and person: the motion in the person's own frame (a clip, clip_motion.hpp, or sampled
// poses, pose_sampler.hpp, blended into the walk cycle while the path moves them), placed on the
// floor at the path's point and heading, the rig posed onto those joints (pose_rig: the rig's bone
// lengths, the motion's directions) and skinned, standing where the motion's feet are. Then the
// whole scene (floor, wall, clutter, every person) is z-buffered from the IR camera and from the
// projector 75 mm beside it, so people hide each other and the clutter, and cast projector shadows
// on each other, as they would; then the sensor model (depth_sensor.hpp): range, shadow, grazing
// and edge holes, correlated z^2 noise, disparity quantization.
//
// Truth per person present: the posed rig's joints in camera space (mm, core/skeleton.hpp axes),
// whether all are in view, and per joint whether the camera sees this person's body where the
// joint projects (truth_csv.hpp's in_view and visible). On request, per-pixel labels for training
// a detector: which person's body each pixel shows and its nearest body vertex (an index into that
// person's rig(), whose per-vertex bone weights and rest joints define body parts); drawing them
// costs nothing when not asked for.
#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include "firmware/capture/sensor_model.hpp"
#include "firmware/simulate/body_rig.hpp"
#include "firmware/simulate/bvh.hpp"
#include "firmware/simulate/depth_render.hpp"
#include "firmware/simulate/depth_sensor.hpp"
#include "firmware/simulate/kinect_mapping.hpp"
#include "firmware/simulate/scene.hpp"

namespace mimic::simulate {

// One visitor standing in front of the sensor doing a clip: `mimic simulate`'s plain options.
struct SceneOptions {
  double height_m = 1.75;
  double girth = 1.0;
  double distance_m = 2.8;  // camera to the person's hips, along the floor
  double yaw_deg = 0;       // the person turned left (+) from facing the camera
  double camera_height_m = 1.0;
  double tilt_deg = 0;  // sensor tilted up (+) or down (-)
  std::uint64_t seed = 1;
  bool clutter = false;  // boxes, a chair and a wall behind
  bool noise = true;     // false: exact depth (quantized only), no holes but range
};
// That scene, as long as the clip (at 30 Hz).
SceneSpec single_visitor_scene(std::shared_ptr<const BvhClip> clip,
                               std::shared_ptr<const geometry::TriMesh> body,
                               const SceneOptions& options);

struct PersonTruth {
  int person = 0;
  bool in_view = false;
  KinectJoints joints = KinectJoints::Zero();  // camera space, mm
  std::array<bool, kJointCount> visible{};
};

struct SimulatedFrame {
  std::vector<std::uint16_t> raw;   // 640*480 11-bit disparity
  std::vector<PersonTruth> people;  // the people in the scene this frame, ascending `person`
  KinectJoints truth = KinectJoints::Zero();  // the visitor's (person 0's) joints; 0 when absent
};

// Per pixel (640*480, row-major), from the scene before the sensor's holes (mask with raw ==
// kNoReading for what the sensor reports).
struct FrameLabels {
  std::vector<std::uint8_t> person;  // the person whose body the pixel shows; kNoPerson: none
  std::vector<std::int32_t> vertex;  // that body's nearest vertex (rig(person).V row); -1: none
};

class KinectSimulator {
 public:
  // Rigs every body (people sharing a mesh, height and girth share a rig). Throws mimic::Error for
  // a scene validate_scene refuses, a body that is no human, a clip that cannot be mapped.
  explicit KinectSimulator(const SceneSpec& scene);
  KinectSimulator(const BvhClip& clip, const geometry::TriMesh& body, const SceneOptions& options);
  ~KinectSimulator();
  KinectSimulator(const KinectSimulator&) = delete;
  KinectSimulator& operator=(const KinectSimulator&) = delete;

  // The scene's length in frames (any k >= 0 renders: time runs on, clips play on backwards).
  int frame_count() const { return scene_.frames; }
  int person_count() const { return static_cast<int>(people_.size()); }
  // Renders frame k (deterministic for the scene and k); labels, when given, are filled too.
  void render(int k, SimulatedFrame& out, FrameLabels* labels = nullptr);
  // Person p's rig: its rest surface (V, F), rest joints and per-vertex bone weights.
  const BodyRig& rig(int person) const;
  const SceneSpec& scene() const { return scene_; }
  const capture::Intrinsics& intrinsics() const { return K_; }
  // What the accelerometer reads for this placement (tilt and roll; the motor angle = tilt).
  capture::AccelSample accel() const;
  // Is person p in the scene at frame k (enter_s <= k / 30 < leave_s)?
  bool present(int person, int k) const;

 private:
  struct Person;
  Eigen::Vector3d to_camera(const Eigen::Vector3d& world) const;
  KinectJoints world_targets(const Person& p, double seconds) const;
  void build_room();
  void render_static(double eye_x, DepthImage& image, bool with_cosine) const;

  SceneSpec scene_;
  capture::Intrinsics K_;
  std::vector<std::unique_ptr<Person>> people_;
  // World -> camera: rows are the camera axes in world coordinates.
  Eigen::Matrix3d world_to_camera_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d camera_position_ = Eigen::Vector3d::Zero();
  Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> clutter_V_;  // camera space
  geometry::Faces clutter_F_;
  std::optional<Eigen::Vector4d> wall_;          // world plane n . p = d as (n, d)
  DepthImage static_camera_, static_projector_;  // the scene without people
  DepthImage camera_, projector_;
  SensorScratch sensor_;
  geometry::Vertices posed_;
  Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> body_, shifted_;
};

// The longest recording simulated at once: 20 minutes at 30 Hz (about 22 GB of depth frames);
// more would fill a disk without telling anything a shorter one does not.
inline constexpr int kMaxSimulatedFrames = 36000;

// Writes `frames` frames (0: the scene's frame_count()) as a fakenect dump in `out` (INDEX.txt,
// a-*.dump with the placement's gravity, d-*.pgm; wall clock 1/30 s apart from 1700000000.0,
// device timestamps 2,000,000 ticks apart from 1,000,000) plus out/truth.csv (truth_csv.hpp,
// version 2: a row per person present per frame). Refuses a folder holding a dump unless
// `overwrite`, more than kMaxSimulatedFrames, and a folder whose filesystem lacks the space for
// them (checked before the first frame). Returns the frames written.
int write_simulation(KinectSimulator& sim, const std::filesystem::path& out, int frames,
                     bool overwrite);

// The body surface to simulate: `given` when not empty, else $MIMIC_BODY_MESH, else man.off in the
// samples the build fetched (<build>/samples/meshes, target `samples`) or an installed
// <prefix>/share/mimic/meshes beside the tool. Throws "--body: ..." naming what it tried.
std::filesystem::path find_body_mesh(const std::string& given);

}  // namespace mimic::simulate
