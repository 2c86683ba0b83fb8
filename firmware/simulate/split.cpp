#include "firmware/simulate/split.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "firmware/core/error.hpp"
#include "firmware/geometry/mesh_io.hpp"
#include "firmware/simulate/random.hpp"

namespace mimic::simulate {
namespace {

constexpr double kCameraHeightMargin = 0.1;  // m
constexpr double kCameraTiltMargin = 4.0;    // degrees

const char* const kTrainingClip = "01_01.bvh";
const char* const kHeldOutClips[] = {"01_03.bvh", "Boxing_Toes.bvh"};
const char* const kTrainingBodies[] = {"man.off", "human-blend.off"};
const char* const kHeldOutBody = "human.off";

// Clip lengths (s) for drawing starts; checked against the files by the split's test.
constexpr double kTrainingClipSeconds = 22.9;

}  // namespace

const std::vector<CameraPlacement> kHeldOutCameras = {
    {1.45, -8, 0}, {0.75, 6, 0}, {1.15, 0, 3}, {1.3, -5, 0}};

bool held_out_clip(const std::string& clip) {
  for (const char* c : kHeldOutClips)
    if (clip == c) return true;
  return false;
}

bool held_out_body(const std::string& body) {
  return body == kHeldOutBody;
}

bool held_out_camera(const CameraPlacement& camera) {
  for (const CameraPlacement& c : kHeldOutCameras)
    if (std::abs(camera.height_m - c.height_m) < kCameraHeightMargin &&
        std::abs(camera.tilt_deg - c.tilt_deg) < kCameraTiltMargin)
      return true;
  return false;
}

bool held_out_seed(std::uint64_t seed) {
  return seed >= kHeldOutSeedBase;
}

std::vector<RecordingSpec> held_out_recordings() {
  std::vector<RecordingSpec> out;
  {
    RecordingSpec r;
    r.name = "heldout-boxing-stand";
    r.clip = "Boxing_Toes.bvh";
    r.clip_options.start_s = 2;
    r.body = kHeldOutBody;
    r.height_m = 1.72;
    r.distance_m = 3.1;
    r.camera = kHeldOutCameras[0];
    r.seed = kHeldOutSeedBase + 1;
    r.frames = 180;
    out.push_back(r);
  }
  {
    RecordingSpec r;
    r.name = "heldout-0103-mirrored-walk-in";
    r.scenario = "walk-in";
    r.clip = "01_03.bvh";
    r.clip_options.mirror = true;
    r.clip_options.start_s = 5;
    r.body = kHeldOutBody;
    r.height_m = 1.84;
    r.girth = 1.1;
    r.distance_m = 2.8;
    r.camera = kHeldOutCameras[1];
    r.seed = kHeldOutSeedBase + 2;
    r.frames = 240;  // in, facing the sensor, staying: cut before leaving
    out.push_back(r);
  }
  {
    RecordingSpec r;
    r.name = "heldout-boxing-mirrored-pass-front";
    r.scenario = "pass-front";
    r.clip = "Boxing_Toes.bvh";
    r.clip_options.mirror = true;
    r.clip_options.speed = 0.9;
    r.clip_options.start_s = 11;
    r.body = kHeldOutBody;
    r.passer_body = kHeldOutBody;
    r.height_m = 1.62;
    r.girth = 0.92;
    r.distance_m = 3.2;
    r.camera = kHeldOutCameras[2];
    r.seed = kHeldOutSeedBase + 3;
    r.frames = 210;
    out.push_back(r);
  }
  {
    RecordingSpec r;
    r.name = "heldout-0103-child";
    r.scenario = "child";
    r.clip = "01_03.bvh";
    r.clip_options.speed = 0.8;
    r.clip_options.start_s = 12;
    r.body = kHeldOutBody;
    r.height_m = 1.25;
    r.girth = 0.9;
    r.distance_m = 2.8;
    r.camera = kHeldOutCameras[3];
    r.seed = kHeldOutSeedBase + 4;
    r.frames = 150;
    out.push_back(r);
  }
  return out;
}

RecordingSpec training_recording(std::uint64_t index) {
  Random r(substream(0x5eed'7a1e, index));
  RecordingSpec s;
  s.name = fmt::format("train-{:05d}", index);
  s.seed = 1 + index % (kHeldOutSeedBase - 1);
  // What kiosks mostly see: someone standing; then the others.
  static const char* const kScenarios[] = {
      "stand", "stand",          "stand", "walk-in", "pass-front",  "pass-behind",
      "turn",  "someone-closer", "arms",  "child",   "out-of-image"};
  s.scenario = kScenarios[r.below(static_cast<int>(std::size(kScenarios)))];
  s.body = kTrainingBodies[r.chance(0.7) ? 0 : 1];
  s.passer_body = kTrainingBodies[r.chance(0.5) ? 0 : 1];
  s.height_m = s.scenario == std::string("child") ? r.uniform(1.2, 1.45) : r.uniform(1.45, 2.0);
  if (r.chance(0.1)) s.height_m = r.uniform(1.2, 1.45);
  s.girth = r.uniform(0.85, 1.15);
  if (r.chance(0.4)) {
    s.clip = kTrainingClip;
    s.clip_options.mirror = r.chance(0.5);
    s.clip_options.speed = r.uniform(0.7, 1.4);
    s.clip_options.warp = r.uniform(0.0, 0.4);
    s.clip_options.start_s = r.uniform(0.0, kTrainingClipSeconds - 1);
  }
  s.distance_m = r.uniform(1.2, 4.0);
  // A placement aimed roughly at the visitor's chest, never near a held-out one.
  do {
    s.camera.height_m = r.uniform(0.6, 1.8);
    const double aim = std::atan2(0.6 * s.height_m - s.camera.height_m, s.distance_m) * 180 / M_PI;
    s.camera.tilt_deg = std::clamp(aim + r.uniform(-6, 6), -27.0, 27.0);
    s.camera.roll_deg = r.chance(0.2) ? r.uniform(-4, 4) : 0.0;
  } while (held_out_camera(s.camera));
  s.clutter = r.chance(0.85);
  s.room_yaw_deg = r.uniform(-25, 25);
  return s;
}

std::vector<RecordingSpec> training_recordings(int count) {
  std::vector<RecordingSpec> out;
  for (int k = 0; k < count; ++k) out.push_back(training_recording(static_cast<std::uint64_t>(k)));
  return out;
}

SplitAssets::SplitAssets(std::string meshes_dir, std::string clips_dir)
    : meshes_dir_(meshes_dir.empty() ? std::string(MIMIC_BUILD_SAMPLES_DIR) + "/meshes"
                                     : std::move(meshes_dir)),
      clips_dir_(std::move(clips_dir)) {}

std::shared_ptr<const geometry::TriMesh> SplitAssets::body(const std::string& name) {
  for (const auto& [n, m] : bodies_)
    if (n == name) return m;
  const std::filesystem::path path = std::filesystem::path(meshes_dir_) / name;
  if (!std::filesystem::is_regular_file(path))
    throw error_at(path.string(), "no such body mesh (build the `samples` target)");
  bodies_.emplace_back(name, std::make_shared<const geometry::TriMesh>(geometry::read_off(path)));
  return bodies_.back().second;
}

std::shared_ptr<const BvhClip> SplitAssets::clip(const std::string& name) {
  for (const auto& [n, c] : clips_)
    if (n == name) return c;
  clips_.emplace_back(
      name, std::make_shared<const BvhClip>(read_bvh(std::filesystem::path(clips_dir_) / name)));
  return clips_.back().second;
}

SceneSpec recording_scene(const RecordingSpec& r, SplitAssets& assets) {
  try {
    ScenarioOptions o;
    o.body = assets.body(r.body);
    o.body_name = r.body;
    if (!r.passer_body.empty()) {
      o.passer_body = assets.body(r.passer_body);
      o.passer_body_name = r.passer_body;
    }
    if (!r.clip.empty()) o.clip = assets.clip(r.clip);
    o.clip_options = r.clip_options;
    o.poses = r.poses;
    o.height_m = r.height_m;
    o.girth = r.girth;
    o.distance_m = r.distance_m;
    o.camera = r.camera;
    o.clutter = r.clutter;
    o.seed = r.seed;
    o.frames = r.frames;
    SceneSpec scene = make_scenario(r.scenario, o);
    scene.room.yaw_deg = r.room_yaw_deg;
    validate_scene(scene);
    return scene;
  } catch (const Error& e) {
    throw Error(fmt::format("recording {}: {}", r.name, e.what()));
  }
}

}  // namespace mimic::simulate
