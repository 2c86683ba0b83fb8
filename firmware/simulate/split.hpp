#pragma once
// The split between what the skeleton fit may be trained and tuned on and what its accuracy is
// reported on, so the two never meet (issue 11: "what the fit is tuned on is never what its
// accuracy is reported on").
//
// Debian has three motion-capture clips, two of them from one performer in one session (CMU
// subject 1: 01_01 jumps and turns, 01_03 climbs and jumps) and one from another (Boxing_Toes).
// Every axis of variation is split, not just the recordings:
//   clips    training: the pose sampler (all kinds) and 01_01, plain and mirrored, at any speed,
//            warp and start; held out: 01_03 and Boxing_Toes, plain and mirrored. No frame of a
//            held-out clip, in any form, is ever trained on; a fit that only learned 01_01's
//            moves meets moves it never saw, and Boxing_Toes a performer it never saw.
//   bodies   training: man.off (libcgal-demo) at 1.2 .. 2.0 m and girth 0.85 .. 1.15, and
//            human-blend.off (assimp-testmodels' BLEND/HUMAN.blend); held out: human.off
//            (assimp-testmodels' Collada/human.zae), a body shape the training never saw.
//   cameras  held out: a few placements (kHeldOutCameras); the training draws placements from
//            0.6 .. 1.8 m and -27 .. 27 degrees but never within 0.1 m and 4 degrees of one.
//   rooms    the seeds of clutter, noise, poses and sides: held out from 1,000,000 up, training
//            below.
// The held-out set is a few short recordings (a few hundred frames in all), so CI can make it
// at test time in well under a minute; the training set is as large as asked for, each
// recording drawn from its index alone.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "firmware/simulate/scenarios.hpp"

namespace mimic::simulate {

inline constexpr std::uint64_t kHeldOutSeedBase = 1'000'000;

// Everything a recording is made from, by name (bodies and clips as file names: "man.off",
// "01_01.bvh"), so a split can be listed, compared and checked without loading anything.
struct RecordingSpec {
  std::string name;
  std::string scenario = "stand";  // scenarios.hpp
  std::string body = "man.off";
  double height_m = 1.75, girth = 1.0;
  std::string passer_body;  // other people's ("" the same)
  std::string clip;         // "" the pose sampler
  ClipOptions clip_options;
  PoseKinds poses = kAllPoseKinds;
  double distance_m = 2.5;
  CameraPlacement camera;
  bool clutter = true;
  double room_yaw_deg = 0;
  std::uint64_t seed = 1;
  int frames = 150;
};

// The held-out placements (height m, tilt degrees, roll degrees).
extern const std::vector<CameraPlacement> kHeldOutCameras;

bool held_out_clip(const std::string& clip);
bool held_out_body(const std::string& body);
bool held_out_camera(const CameraPlacement& camera);  // within 0.1 m and 4 degrees of one
bool held_out_seed(std::uint64_t seed);

// The recordings accuracy is reported on.
std::vector<RecordingSpec> held_out_recordings();
// The training recording number `index` (any index, deterministic), and the first `count`.
RecordingSpec training_recording(std::uint64_t index);
std::vector<RecordingSpec> training_recordings(int count);

// Where the named bodies and clips are and how they are read: meshes by file name from the build's
// samples (<build>/samples/meshes: man.off, and human.off and human-blend.off that the build
// converts from assimp-testmodels), clips from assimp-testmodels' BVH folder. Each is read once.
class SplitAssets {
 public:
  explicit SplitAssets(std::string meshes_dir = "",
                       std::string clips_dir = "/usr/share/assimp/models/BVH");
  std::shared_ptr<const geometry::TriMesh> body(const std::string& name);
  std::shared_ptr<const BvhClip> clip(const std::string& name);

 private:
  std::string meshes_dir_, clips_dir_;
  std::vector<std::pair<std::string, std::shared_ptr<const geometry::TriMesh>>> bodies_;
  std::vector<std::pair<std::string, std::shared_ptr<const BvhClip>>> clips_;
};

// The scene of a recording. Throws mimic::Error naming the recording for what cannot be loaded.
SceneSpec recording_scene(const RecordingSpec& recording, SplitAssets& assets);

}  // namespace mimic::simulate
