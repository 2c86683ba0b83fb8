#include "firmware/scene/scene.hpp"

#include <filesystem>
#include <utility>

#include <fmt/format.h>

#include "firmware/core/error.hpp"
#include "firmware/deform/blend.hpp"

namespace mimic::scene {

SceneOptions scene_options(const config::Appliance& appliance) {
  SceneOptions options;
  options.solver = appliance.solver;
  options.solver_options.iterations = appliance.solver_iterations;
  return options;
}

render::Look character_look(const config::Character& character) {
  render::Look look;
  look.colour = character.color;
  look.orientation = character.display.rotation.cast<float>();
  look.margin = static_cast<float>(character.display.margin);
  look.zoom = static_cast<float>(character.display.zoom);
  return look;
}

namespace {

deform::CharacterCache open_cache(const config::Character& character) {
  if (!std::filesystem::exists(character.cache))
    throw error_at(character.cache.string(),
                   fmt::format("no cache for character '{}': run `mimic bake {} -o {}`",
                               character.name, character.mesh.string(), character.cache.string()));
  deform::CacheOpenOptions options;
  options.source_mesh = character.mesh;
  return deform::CharacterCache::open(character.cache, options);
}

PresetScene prepare_preset(const CharacterScene& c, config::Preset preset) {
  PresetScene p;
  p.motion = motion::make_motion(c.character, preset, c.rest, c.rest_min, c.rest_max);
  std::vector<deform::Handle> handles;
  handles.reserve(p.motion.setup.handles.size());
  for (const int h : p.motion.setup.handles)
    handles.push_back(deform::Handle{c.regions[static_cast<std::size_t>(h)]});
  try {
    p.system = deform::precompute_handles(c.sections, handles);
  } catch (const Error& e) {
    throw error_at(preset.file.string(), fmt::format("preset '{}' of character '{}': {}",
                                                     preset.name, c.character.name, e.what()));
  }
  p.solve = deform::make_solve_state(p.system);
  p.preset = std::move(preset);
  return p;
}

}  // namespace

CharacterScene prepare_character(const config::Character& character,
                                 std::vector<config::Preset> presets, const SceneOptions& options) {
  CharacterScene c{character, open_cache(character), {}, {}, {}, {}, {}, {}, {}, {}};
  c.sections = deform::solver_sections(c.cache, options.solver, options.solver_options);
  // The baked mesh (checked fresh against character.mesh above): its vertex indices are the ones
  // the solver's handles and the skin refer to.
  const geometry::TriMesh mesh = deform::cache_mesh(c.cache);
  c.regions = config::resolve_handle_regions(character, mesh);
  c.rest = config::region_centroids(mesh, c.regions);
  c.rest_min = mesh.V.colwise().minCoeff();
  c.rest_max = mesh.V.colwise().maxCoeff();
  c.look = character_look(character);
  c.transforms = deform::identity_transforms(c.cache.transform_count());
  c.presets.reserve(presets.size());
  for (config::Preset& preset : presets) c.presets.push_back(prepare_preset(c, std::move(preset)));
  return c;
}

Scene make_scene(std::vector<CharacterScene> characters) {
  if (characters.empty()) throw error_at("scene", "no character to show");
  Scene scene;
  scene.characters = std::move(characters);
  reset(scene);
  return scene;
}

Scene make_scene(const config::Appliance& appliance) {
  const SceneOptions options = scene_options(appliance);
  std::vector<CharacterScene> characters;
  characters.reserve(appliance.characters.size());
  for (const config::ApplianceCharacter& ac : appliance.characters)
    characters.push_back(prepare_character(ac.character, ac.presets, options));
  return make_scene(std::move(characters));
}

void select(Scene& scene, int character, int preset) {
  if (character < 0 || character >= static_cast<int>(scene.characters.size()))
    throw error_at("scene", fmt::format("no character {} (the scene has {})", character,
                                        scene.characters.size()));
  const CharacterScene& c = scene.characters[static_cast<std::size_t>(character)];
  const int presets = static_cast<int>(c.presets.size());
  if (presets == 0 ? preset != 0 : (preset < 0 || preset >= presets))
    throw error_at("scene", fmt::format("character '{}' has no preset {} (it has {})",
                                        c.character.name, preset, presets));
  scene.character = character;
  scene.preset = preset;
  reset(scene);
}

void reset(Scene& scene) {
  CharacterScene& c = scene.characters[static_cast<std::size_t>(scene.character)];
  deform::set_identity(c.transforms);
  if (c.presets.empty()) return;
  PresetScene& p = c.presets[static_cast<std::size_t>(scene.preset)];
  motion::reset(p.motion);
  deform::reset(p.solve);
}

std::span<const float> step(Scene& scene, const Skeleton& skeleton, double time) {
  CharacterScene& c = scene.characters[static_cast<std::size_t>(scene.character)];
  if (c.presets.empty()) return c.transforms;
  PresetScene& p = c.presets[static_cast<std::size_t>(scene.preset)];
  deform::solve(p.system, p.solve, motion::motion_step(p.motion, skeleton, time), c.transforms);
  return c.transforms;
}

const CharacterScene& current_character(const Scene& scene) {
  return scene.characters[static_cast<std::size_t>(scene.character)];
}

render::Character render_character(const CharacterScene& character) {
  return render::Character{character.cache.skin(), character.cache.faces()};
}

}  // namespace mimic::scene
