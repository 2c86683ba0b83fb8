// mimic simulate --out DIR [--scenario NAME] [--bvh CLIP] [--person SPEC]... [...]: a Kinect v1
// recording (fakenect dump + truth.csv) of simulated people
// (firmware/simulate/kinect_simulator.hpp, scenarios.hpp), and with --preview pictures of it to
// look at.
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "firmware/core/error.hpp"
#include "firmware/core/log.hpp"
#include "firmware/geometry/mesh_io.hpp"
#include "firmware/render/png.hpp"
#include "firmware/simulate/kinect_simulator.hpp"
#include "firmware/simulate/preview.hpp"
#include "firmware/simulate/scenarios.hpp"
#include "firmware/simulate/split.hpp"
#include "firmware/tools/cli_policy.hpp"

namespace mimic::tools {
namespace {

struct SimulateArgs {
  std::string out, scenario, bvh, body, passer_body, poses, preview, split;
  std::vector<std::string> people;
  int frames = 0;
  double height = 0, girth = 0, distance = 0, yaw = 0;
  double camera_height = 0, tilt = 0, roll = 0, room_yaw = 0;
  double speed = 1, warp = 0, clip_start = 0;
  bool mirror = false;
  std::uint64_t seed = 1;
  bool clutter = false, no_clutter = false, exact = false, force = false;
  int preview_frames = 12;
  CLI::App* cmd = nullptr;
  bool given(const char* option) const { return cmd->count(option) > 0; }
};

// Meshes and clips read once each, by path.
struct Loaded {
  std::map<std::string, std::shared_ptr<const geometry::TriMesh>> meshes;
  std::map<std::string, std::shared_ptr<const simulate::BvhClip>> clips;
  std::shared_ptr<const geometry::TriMesh> mesh(const std::string& path) {
    auto& m = meshes[path];
    if (!m) m = std::make_shared<const geometry::TriMesh>(geometry::read_off(path));
    return m;
  }
  std::shared_ptr<const simulate::BvhClip> clip(const std::string& path) {
    auto& c = clips[path];
    if (!c) c = std::make_shared<const simulate::BvhClip>(simulate::read_bvh(path));
    return c;
  }
};

simulate::SceneSpec build_scene(const SimulateArgs& a, Loaded& loaded) {
  const std::filesystem::path body_path = simulate::find_body_mesh(a.body);
  const auto body = loaded.mesh(body_path.string());
  const std::string body_name = body_path.filename().string();
  std::shared_ptr<const simulate::BvhClip> clip;
  if (!a.bvh.empty()) clip = loaded.clip(a.bvh);
  simulate::ClipOptions clip_options;
  clip_options.mirror = a.mirror;
  clip_options.speed = a.speed;
  clip_options.warp = a.warp;
  clip_options.start_s = a.clip_start;
  simulate::SceneSpec scene;
  if (a.scenario.empty() && clip) {
    // The plain recording: one visitor doing the clip for its whole length.
    simulate::SceneOptions o;
    if (a.given("--height")) o.height_m = a.height;
    if (a.given("--girth")) o.girth = a.girth;
    if (a.given("--distance")) o.distance_m = a.distance;
    if (a.given("--yaw")) o.yaw_deg = a.yaw;
    if (a.given("--camera-height")) o.camera_height_m = a.camera_height;
    if (a.given("--tilt")) o.tilt_deg = a.tilt;
    o.seed = a.seed;
    o.clutter = a.clutter;
    o.noise = !a.exact;
    scene = simulate::single_visitor_scene(clip, body, o);
    scene.people[0].body_name = body_name;
    scene.people[0].clip_options = clip_options;
    scene.camera.roll_deg = a.roll;
    scene.room.yaw_deg = a.room_yaw;
  } else if (!a.scenario.empty()) {
    simulate::ScenarioOptions o;
    o.body = body;
    o.body_name = body_name;
    if (!a.passer_body.empty()) {
      o.passer_body = loaded.mesh(simulate::find_body_mesh(a.passer_body).string());
      o.passer_body_name = std::filesystem::path(a.passer_body).filename().string();
    }
    o.clip = clip;
    o.clip_options = clip_options;
    if (!a.poses.empty()) o.poses = simulate::parse_pose_kinds(a.poses, "--poses");
    if (a.given("--height")) o.height_m = a.height;
    if (a.given("--girth")) o.girth = a.girth;
    if (a.given("--distance")) o.distance_m = a.distance;
    if (a.given("--yaw")) o.yaw_deg = a.yaw;
    if (a.given("--camera-height") || a.given("--tilt") || a.given("--roll"))
      o.camera = simulate::CameraPlacement{a.given("--camera-height") ? a.camera_height : 1.0,
                                           a.tilt, a.roll};
    if (a.clutter) o.clutter = true;
    if (a.no_clutter) o.clutter = false;
    o.seed = a.seed;
    o.noise = !a.exact;
    if (a.frames > 0) o.frames = a.frames;
    scene = simulate::make_scenario(a.scenario, o);
    scene.room.yaw_deg = a.room_yaw;
  } else if (!a.people.empty()) {
    scene.camera = {a.given("--camera-height") ? a.camera_height : 1.0, a.tilt, a.roll};
    scene.room.clutter = a.clutter;
    scene.room.seed = a.seed;
    scene.room.yaw_deg = a.room_yaw;
    if (a.given("--distance")) scene.room.distance_m = a.distance;
    scene.noise = !a.exact;
    scene.noise_seed = a.seed;
    scene.frames = a.frames > 0 ? a.frames : 300;
  } else {
    throw error_at("mimic simulate", "give --scenario NAME, --bvh CLIP or --person SPEC");
  }
  const simulate::PersonLoaders loaders{
      [&](const std::string& p) { return loaded.mesh(simulate::find_body_mesh(p).string()); },
      [&](const std::string& p) { return loaded.clip(p); }};
  for (std::size_t k = 0; k < a.people.size(); ++k)
    scene.people.push_back(simulate::parse_person(a.people[k], fmt::format("--person {}", k + 1),
                                                  body, body_name, loaders,
                                                  simulate::substream(a.seed, 100 + k)));
  if (a.frames > 0) scene.frames = a.frames;
  return scene;
}

void write_previews(simulate::KinectSimulator& sim, const std::filesystem::path& dir, int frames,
                    int count) {
  std::filesystem::create_directories(dir);
  std::vector<simulate::PreviewImage> sheet;
  simulate::SimulatedFrame f;
  simulate::FrameLabels labels;
  const auto write = [](const std::filesystem::path& file, const simulate::PreviewImage& p) {
    render::write_png(file, render::Image{p.width, p.height, p.rgb});
  };
  for (int i = 0; i < count; ++i) {
    const int k = count > 1 ? i * (frames - 1) / (count - 1) : 0;
    sim.render(k, f, &labels);
    const simulate::PreviewImage depth = simulate::depth_preview(sim.intrinsics(), f, &labels);
    write(dir / fmt::format("depth_{:05d}.png", k), depth);
    write(dir / fmt::format("labels_{:05d}.png", k), simulate::label_preview(sim, labels));
    sheet.push_back(depth);
  }
  write(dir / "sheet.png", simulate::contact_sheet(sheet));
}

// --split held-out | training:N: each recording of that side into OUT/NAME/ (and its previews
// into PREVIEW/NAME/).
void run_split(const SimulateArgs& a) {
  std::vector<simulate::RecordingSpec> recordings;
  if (a.split == "held-out") {
    recordings = simulate::held_out_recordings();
  } else if (a.split.starts_with("training:")) {
    int n = 0;
    const std::string count = a.split.substr(9);
    const auto [end, ec] = std::from_chars(count.data(), count.data() + count.size(), n);
    if (ec != std::errc() || end != count.data() + count.size() || n < 1 || n > 100000)
      throw error_at("--split",
                     fmt::format("'{}': expected training:N with N 1 .. 100000", a.split));
    recordings = simulate::training_recordings(n);
  } else {
    throw error_at("--split", fmt::format("'{}': expected held-out or training:N", a.split));
  }
  simulate::SplitAssets assets;
  for (const simulate::RecordingSpec& r : recordings) {
    simulate::KinectSimulator sim(simulate::recording_scene(r, assets));
    const std::filesystem::path dir = std::filesystem::path(a.out) / r.name;
    const int n = simulate::write_simulation(sim, dir, 0, a.force);
    std::printf("%s: %d frames, %d %s -> %s\n", r.name.c_str(), n, sim.person_count(),
                sim.person_count() == 1 ? "person" : "people", dir.c_str());
    if (!a.preview.empty())
      write_previews(sim, std::filesystem::path(a.preview) / r.name, n,
                     std::min(a.preview_frames, n));
  }
}

void run_simulate(const SimulateArgs& a) {
  if (a.frames < 0) throw error_at("--frames", "expected a count >= 0");
  if (!a.split.empty()) {
    run_split(a);
    return;
  }
  if (a.clutter && a.no_clutter) throw error_at("--no-clutter", "contradicts --clutter");
  if (a.preview_frames < 1 || a.preview_frames > 100)
    throw error_at("--preview-frames", "expected 1 .. 100");
  Loaded loaded;
  simulate::KinectSimulator sim(build_scene(a, loaded));
  const int n = simulate::write_simulation(sim, a.out, 0, a.force);
  std::printf("%d frames (%.1f s at 30 Hz), %d %s -> %s (fakenect dump + truth.csv)\n", n, n / 30.0,
              sim.person_count(), sim.person_count() == 1 ? "person" : "people", a.out.c_str());
  if (!a.preview.empty()) {
    write_previews(sim, a.preview, n, std::min(a.preview_frames, n));
    std::printf("previews -> %s (depth_*.png, labels_*.png, sheet.png)\n", a.preview.c_str());
  }
}

std::string scenario_help() {
  std::string text = "\nScenarios (--scenario NAME; the visitor is truth.csv's person 0):\n";
  for (const auto& s : simulate::scenarios())
    text += fmt::format("  {:<15} {}\n", s.name, s.description);
  text += "\nPose kinds (--poses, poses=): all, or joined by '+':";
  for (const auto k : simulate::kPoseKindNames) text += fmt::format(" {}", k);
  text +=
      "\n\n--person SPEC adds a person: comma-separated key=value of body=MESH height=M "
      "girth=G\n  clip=BVH mirror speed=S warp=W start=S poses=KINDS walk=0|1 enter=S leave=S\n"
      "  path=T:X:Z[:YAW]/... (seconds; metres on the floor, x across to the sensor's left, z "
      "away;\n  yaw degrees, 0 facing the sensor, + turned left; without one, facing where they "
      "walk).\n";
  return text;
}

}  // namespace

void register_simulate(CLI::App& app) {
  auto a = std::make_shared<SimulateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "simulate", "Simulate a Kinect v1 recording of people (scenarios, clips, sampled poses)");
  a->cmd = cmd;
  output_dir(
      cmd->add_option("--out", a->out, "Output folder: INDEX.txt, d-*.pgm, a-*.dump, truth.csv"))
      ->required();
  cmd->add_option("--scenario", a->scenario, "What a kiosk sees (listed below)");
  cmd->add_option("--split", a->split,
                  "held-out or training:N: that side of the train/report split (split.hpp), "
                  "each recording into OUT/NAME/");
  cmd->add_option("--bvh", a->bvh,
                  "The visitor's motion capture clip (BVH); alone: one visitor doing it whole; "
                  "with --scenario: instead of sampled poses");
  cmd->add_flag("--mirror", a->mirror, "The clip mirrored (left and right swapped)");
  cmd->add_option("--speed", a->speed, "The clip's speed (0.25 .. 4)")->capture_default_str();
  cmd->add_option("--warp", a->warp, "The clip's speed swing, a share (0 .. 0.9)")
      ->capture_default_str();
  cmd->add_option("--clip-start", a->clip_start, "Where in the clip to start, seconds")
      ->capture_default_str();
  cmd->add_option("--poses", a->poses,
                  "The visitor's sampled pose kinds (default: the scenario's)");
  cmd->add_option(
      "--body", a->body,
      "Body surface (OFF); default: $MIMIC_BODY_MESH, else man.off of the build's samples");
  cmd->add_option("--passer-body", a->passer_body, "Other people's body (default: --body)");
  cmd->add_option("--person", a->people, "Another person: key=value,... (below); repeatable");
  cmd->add_option("--frames", a->frames, "Frames at 30 Hz (default: the scenario's or the clip's)")
      ->check(CLI::Range(0, simulate::kMaxSimulatedFrames));
  cmd->add_option("--height", a->height, "The visitor's height, metres (1.2 .. 2.0)");
  cmd->add_option("--girth", a->girth, "The visitor's girth factor (0.8 .. 1.2)");
  cmd->add_option("--distance", a->distance, "Where the visitor stands, metres from the sensor");
  cmd->add_option("--yaw", a->yaw, "The visitor turned left from facing the sensor, degrees");
  cmd->add_option("--camera-height", a->camera_height,
                  "Sensor height above the floor, metres (0.1 .. 3; default 1.0)");
  cmd->add_option("--tilt", a->tilt, "Sensor tilt, degrees (up positive)");
  cmd->add_option("--roll", a->roll, "Sensor turned about its axis, degrees (left side up +)");
  cmd->add_option("--room-yaw", a->room_yaw, "Wall and clutter turned about the vertical, degrees");
  cmd->add_option("--seed", a->seed, "Noise, clutter, poses and sides seed")->capture_default_str();
  cmd->add_flag("--clutter", a->clutter, "Boxes, a chair and a wall behind (scenarios: default)");
  cmd->add_flag("--no-clutter", a->no_clutter, "An empty room (floor only)");
  cmd->add_flag("--exact", a->exact, "Exact depth: no sensor noise or holes, range and steps only");
  output_dir(cmd->add_option(
      "--preview", a->preview,
      "Also write pictures into this folder: depth with labels and truth, body-part "
      "labels, a contact sheet"));
  cmd->add_option("--preview-frames", a->preview_frames, "How many frames to picture (default 12)");
  cmd->add_flag("--force", a->force, "Replace a dump already in --out");
  cmd->footer(scenario_help());
  cmd->callback([a] { run_simulate(*a); });
}

}  // namespace mimic::tools
