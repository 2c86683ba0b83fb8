// mimic simulate --bvh CLIP.bvh --out DIR [...]: a Kinect v1 recording (fakenect dump + truth.csv)
// of a rigged human body driven by motion capture (firmware/simulate/kinect_simulator.hpp).
#include <cstdio>
#include <filesystem>
#include <memory>

#include <CLI/CLI.hpp>

#include "firmware/core/error.hpp"
#include "firmware/geometry/mesh_io.hpp"
#include "firmware/simulate/kinect_simulator.hpp"

namespace mimic::tools {
namespace {

struct SimulateArgs {
  std::string bvh, out, body;
  int frames = 0;
  simulate::SceneOptions scene;
  bool force = false;
};

void run_simulate(const SimulateArgs& a) {
  if (a.frames < 0) throw error_at("--frames", "expected a count >= 0");
  const simulate::BvhClip clip = simulate::read_bvh(a.bvh);
  const geometry::TriMesh body = geometry::read_off(simulate::find_body_mesh(a.body));
  simulate::KinectSimulator sim(clip, body, a.scene);
  const int n = simulate::write_simulation(sim, a.out, a.frames, a.force);
  std::printf("%d frames (%.1f s at 30 Hz) -> %s (fakenect dump + truth.csv)\n", n, n / 30.0,
              a.out.c_str());
}

}  // namespace

void register_simulate(CLI::App& app) {
  auto a = std::make_shared<SimulateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "simulate", "Simulate a Kinect v1 recording of a body driven by a BVH clip");
  cmd->add_option("--bvh", a->bvh, "Motion capture clip (BVH)")->required();
  cmd->add_option("--out", a->out, "Output folder: INDEX.txt, d-*.pgm, a-*.dump, truth.csv")
      ->required();
  cmd->add_option(
      "--body", a->body,
      "Body surface (OFF); default: $MIMIC_BODY_MESH, else man.off of the build's samples");
  cmd->add_option("--frames", a->frames, "Frames at 30 Hz (default: the whole clip)");
  cmd->add_option("--height", a->scene.height_m, "Body height in metres (1.2 .. 2.0)")
      ->capture_default_str();
  cmd->add_option("--girth", a->scene.girth, "Body girth factor (0.8 .. 1.2)")
      ->capture_default_str();
  cmd->add_option("--distance", a->scene.distance_m, "Distance from the sensor, metres")
      ->capture_default_str();
  cmd->add_option("--yaw", a->scene.yaw_deg, "Person turned left from facing the sensor, degrees")
      ->capture_default_str();
  cmd->add_option("--camera-height", a->scene.camera_height_m,
                  "Sensor height above the floor, metres")
      ->capture_default_str();
  cmd->add_option("--tilt", a->scene.tilt_deg, "Sensor tilt, degrees (up positive)")
      ->capture_default_str();
  cmd->add_option("--seed", a->scene.seed, "Noise and clutter seed")->capture_default_str();
  cmd->add_flag("--clutter", a->scene.clutter, "Add boxes, a chair and a wall behind");
  cmd->add_flag("--force", a->force, "Replace a dump already in --out");
  cmd->callback([a] { run_simulate(*a); });
}

}  // namespace mimic::tools
