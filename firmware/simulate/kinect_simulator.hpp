#pragma once
// The Kinect v1 simulator: a rigged human body (body_rig.hpp: man.off with automatic weights)
// driven by a BVH clip resampled to 30 Hz (joints mapped by kinect_mapping.hpp, which documents
// the BVH-to-Kinect mapping), standing on a floor in front of the sensor with optional clutter
// (two stacked boxes, a chair, a wall), seen through the sensor model (depth_sensor.hpp):
// the scene is z-buffered from the IR camera and from the projector 75 mm beside it, then
// range, shadow, grazing and edge holes, correlated z^2 noise and disparity quantization.
// World frame: y up, floor y = 0, the camera at (0, camera_height, 0) looking along +z, tilted up
// by `tilt`; the person faces the camera at `distance` (turned by `yaw`), scaled to `height`. The
// clip's travel across the room is taken out (a 2 s moving average of the hips over the floor), so
// the visitor stays in front of the sensor while stepping, jumping and turning; the body stands on
// the floor where the clip's feet are. Truth joints are the rig's posed joints in camera space
// (mm, core/skeleton.hpp axes: x the sensor's left, y up, z away from the sensor).
#include <cstdint>
#include <filesystem>
#include <vector>

#include "firmware/capture/sensor_model.hpp"
#include "firmware/simulate/body_rig.hpp"
#include "firmware/simulate/bvh.hpp"
#include "firmware/simulate/depth_render.hpp"
#include "firmware/simulate/depth_sensor.hpp"
#include "firmware/simulate/kinect_mapping.hpp"

namespace mimic::simulate {

inline constexpr double kSimulatedFps = 30.0;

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

struct SimulatedFrame {
  std::vector<std::uint16_t> raw;  // 640*480 11-bit disparity
  KinectJoints truth;              // camera space, mm
};

class KinectSimulator {
 public:
  KinectSimulator(const BvhClip& clip, const geometry::TriMesh& body, const SceneOptions& options);
  // Frames the clip holds at 30 Hz.
  int frame_count() const { return frames_; }
  // Renders frame k (deterministic for a seed and k).
  void render(int k, SimulatedFrame& out);
  const KinectMapping& mapping() const { return mapping_; }
  const capture::Intrinsics& intrinsics() const { return K_; }
  capture::AccelSample accel() const { return capture::accel_for_tilt(options_.tilt_deg); }
  // Camera-space triangles of the static scene (floor is a plane, drawn separately).
  struct Box {
    Eigen::Vector3d lo, hi;
  };

 private:
  Eigen::Vector3d to_camera(const Eigen::Vector3d& world) const;
  KinectJoints placed(double seconds) const;  // the clip's joints in the world, travel included
  KinectJoints targets_at(int k) const;       // frame k's joints, travel taken out
  void render_static(double eye_x, DepthImage& image, bool with_cosine) const;
  void render_body(const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>& body,
                   double eye_x, const DepthImage& scene, DepthImage& image, bool with_cosine);

  const BvhClip& clip_;
  SceneOptions options_;
  capture::Intrinsics K_;
  KinectMapping mapping_;
  BodyRig rig_;
  int frames_ = 0;
  // BVH -> world: scale, rotation about y, translation.
  double scale_ = 1;
  Eigen::Matrix3d bvh_rotation_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d bvh_translation_ = Eigen::Vector3d::Zero();
  // World -> camera.
  Eigen::Matrix3d world_to_camera_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d camera_position_ = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> drift_;  // per frame: the travel taken out (world, mm)
  std::vector<Box> boxes_;              // world
  Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> clutter_V_;  // camera space
  geometry::Faces clutter_F_;
  bool wall_ = false;
  double wall_z_ = 0;
  geometry::Vertices posed_;
  DepthImage static_camera_, static_projector_;  // the scene without the person
  DepthImage camera_, projector_;
  SensorScratch sensor_;
  Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> shifted_;  // the body in one view
};

// Writes `frames` frames (0: the whole clip; past its end the last pose holds) as a fakenect dump
// in `out` (INDEX.txt, a-*.dump with the tilt's gravity, d-*.pgm; wall clock 1/30 s apart from
// 1700000000.0, device timestamps 2,000,000 ticks apart from 1,000,000) plus out/truth.csv:
//   frame,timestamp,HipCenter_x,HipCenter_y,HipCenter_z,Spine_x,...,FootRight_z
// then one line a frame: its index, the d-*.pgm's device timestamp, the 20 joints in
// core/skeleton.hpp order, camera space, mm with one decimal.
int write_simulation(KinectSimulator& sim, const std::filesystem::path& out, int frames,
                     bool overwrite);

// The body surface to simulate: `given` when not empty, else $MIMIC_BODY_MESH, else man.off in the
// samples the build fetched (<build>/samples/meshes, target `samples`) or an installed
// <prefix>/share/mimic/meshes beside the tool. Throws "--body: ..." naming what it tried.
std::filesystem::path find_body_mesh(const std::string& given);

}  // namespace mimic::simulate
