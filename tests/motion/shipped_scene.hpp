#pragma once
// The setup both motion end-to-end tests share: a shipped character (configs/characters/NAME.toml)
// with one of its presets, baked into a test folder from the build tree's samples, its cache
// opened (and checked fresh against the mesh), its handle regions resolved, its motion made and
// a solver given the mapped handles.
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "firmware/config/config.hpp"
#include "firmware/config/handle_regions.hpp"
#include "firmware/deform/bake.hpp"
#include "firmware/deform/cache.hpp"
#include "firmware/deform/solver.hpp"
#include "firmware/deform/solver_quality.hpp"
#include "firmware/motion/motion.hpp"

namespace mimic::motion::e2e {

// The solver's handle system and its run state, solved together.
struct ShippedSolver {
  deform::HandleSystem system;
  deform::SolveState state;
  void solve(const deform::Targets& targets, std::span<float> transforms) {
    deform::solve(system, state, targets, transforms);
  }
};

struct ShippedScene {
  config::Character character;
  config::Preset preset;
  deform::CharacterCache cache;
  geometry::TriMesh mesh;                         // the cache's rest mesh
  std::vector<config::Region> regions;            // per character handle
  Eigen::Matrix<double, Eigen::Dynamic, 3> rest;  // their rest centroids
  Eigen::RowVector3d lo, hi;                      // the rest bbox
  Motion motion;
  std::unique_ptr<ShippedSolver> solver;  // handles set, in motion.setup.handles order
};

// Empty when the sample mesh NAME.off is there, else why the test skips.
inline std::string shipped_samples_missing(const std::string& name) {
  const std::filesystem::path samples(MIMIC_SAMPLES_DIR);
  if (std::filesystem::exists(samples / "meshes" / (name + ".off"))) return {};
  return "no sample meshes in " + samples.string() + " (build the `samples` target)";
}

// folder: below <build>/tests/motion, where the cache is baked.
inline std::unique_ptr<ShippedScene> load_shipped_scene(
    const std::string& name, const std::string& preset, const std::string& folder,
    deform::SolverKind solver = deform::SolverKind::paper) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(MIMIC_BINARY_DIR) / "tests" / "motion" / folder;
  fs::create_directories(dir);
  config::LoadOptions options;
  options.variables["MIMIC_SAMPLES"] = MIMIC_SAMPLES_DIR;
  options.variables["MIMIC_CACHE"] = dir.string();
  config::Character character = config::load_character(
      fs::path(MIMIC_SOURCE_DIR) / "configs" / "characters" / (name + ".toml"), options);
  config::Preset chosen = config::load_preset_named(character, preset, options);
  deform::bake(config::read_rest_mesh(character.mesh), {},
               deform::source_hash(character.mesh, deform::bake_params({})), character.cache);
  deform::CacheOpenOptions open;
  open.source_mesh = character.mesh;
  deform::CharacterCache cache = deform::CharacterCache::open(character.cache, open);
  auto scene = std::unique_ptr<ShippedScene>(new ShippedScene{
      std::move(character), std::move(chosen), std::move(cache), {}, {}, {}, {}, {}, {}, {}});
  scene->mesh = deform::cache_mesh(scene->cache);
  scene->regions = config::resolve_handle_regions(scene->character, scene->mesh);
  scene->rest = config::region_centroids(scene->mesh, scene->regions);
  scene->lo = scene->mesh.V.colwise().minCoeff();
  scene->hi = scene->mesh.V.colwise().maxCoeff();
  scene->motion = make_motion(scene->character, scene->preset, scene->rest, scene->lo, scene->hi);
  std::vector<deform::Handle> handles;
  for (const int h : scene->motion.setup.handles)
    handles.push_back({scene->regions[static_cast<std::size_t>(h)]});
  scene->solver = std::make_unique<ShippedSolver>();
  scene->solver->system =
      deform::precompute_handles(deform::solver_sections(scene->cache, solver), handles);
  scene->solver->state = deform::make_solve_state(scene->solver->system);
  return scene;
}

}  // namespace mimic::motion::e2e
