#pragma once
// One scene set-up for every program that animates a character: the daemon mimicd, `mimic render`
// and the tests. From the configuration to what the renderer draws:
//
//   character config -> cache (mapped, checked fresh against its mesh) -> handle regions on the
//   cache's mesh -> per preset: motion (joint filter, mapping) and the solver's handle system
//   (factored) -> per frame: skeleton -> T control transforms (X = W R) -> the renderer
//
// Everything that costs time or memory happens when a scene is made: every character's cache is
// mapped and every (character, preset) pair gets its own factored handle system and run state,
// so a switch of character or preset factors nothing and allocates nothing (select), and a frame
// allocates nothing either (step).
//
// Lifetimes: a CharacterScene owns its mapped cache; the solver sections and the render inputs
// point into that mapping and stay valid while the scene lives (moving it keeps them valid).
#include <span>
#include <vector>

#include <Eigen/Core>

#include "firmware/config/config.hpp"
#include "firmware/config/handle_regions.hpp"
#include "firmware/core/skeleton.hpp"
#include "firmware/deform/cache.hpp"
#include "firmware/deform/solver.hpp"
#include "firmware/motion/motion.hpp"
#include "firmware/render/renderer.hpp"

namespace mimic::scene {

struct SceneOptions {
  deform::SolverKind solver = deform::kDefaultSolver;
  deform::SolverOptions solver_options;  // iterations 0: the kind's default
};

// The appliance's choice: `solver` and `solver_iterations` of mimic.toml.
SceneOptions scene_options(const config::Appliance& appliance);

// One (character, preset) pair made ready to run.
struct PresetScene {
  config::Preset preset;
  motion::Motion motion;        // the mapping (motion.setup) and its run state
  deform::HandleSystem system;  // factored for motion.setup.handles, in that order
  deform::SolveState solve;     // the solver's warm start
};

struct CharacterScene {
  config::Character character;
  deform::CharacterCache cache;           // mapped, checked fresh against character.mesh
  deform::SolverSections sections;        // the solver kind's sections of `cache`
  std::vector<config::Region> regions;    // per character handle: vertices of the cache's mesh
  motion::Targets rest;                   // #handles by 3 rest centroids of the regions
  Eigen::RowVector3d rest_min, rest_max;  // the rest bounding box (model units)
  render::Look look;                      // colour and [display] of the character config
  std::vector<PresetScene> presets;       // in the order given (the appliance's button order)
  std::vector<float> transforms;          // T by 12: the last frame's (identity at rest)
};

struct Scene {
  std::vector<CharacterScene> characters;
  int character = 0;  // the current one
  int preset = 0;     // the current preset of the current character
};

// Maps the character's cache and prepares it with `presets` (none: it only stands at rest).
// Throws mimic::Error naming the file and what is wrong: no cache (with the command that bakes
// it), a stale or corrupt cache, handle regions that do not resolve on its mesh, a preset the
// solver cannot factor.
CharacterScene prepare_character(const config::Character& character,
                                 std::vector<config::Preset> presets, const SceneOptions& options);

// A scene of prepared characters, at the first character's first preset, at rest.
// Throws mimic::Error for an empty list.
Scene make_scene(std::vector<CharacterScene> characters);

// Every character of the appliance with its presets (what mimicd does at start). Throws on the
// first character that cannot be prepared (prepare_character one by one to skip such a one).
Scene make_scene(const config::Appliance& appliance);

// Switches to `character` and its `preset`, at rest (reset). Factors nothing, allocates nothing;
// the next step is the new pair's first frame. Throws mimic::Error for indices out of range.
void select(Scene& scene, int character, int preset);

// The current pair back to its rest pose at once: filter and mapping restart (the next tracked
// skeleton is a new user), the solver's warm start and the transforms are the identity.
// Allocates nothing. (A skeleton with tracked = false instead eases back to rest over the
// preset's rest_seconds: motion/retarget.hpp.)
void reset(Scene& scene);

// One frame: the skeleton (camera mm) taken at `time` seconds (monotonic) drives the current
// pair: joint filter, mapping, solve. Returns the current character's T by 12 transforms (valid
// until the next step, select or reset). Allocates nothing. A character without presets stays at
// rest.
std::span<const float> step(Scene& scene, const Skeleton& skeleton, double time);

const CharacterScene& current_character(const Scene& scene);

// What the renderer draws of a character (pointing into its mapped cache) and how it looks.
render::Character render_character(const CharacterScene& character);
render::Look character_look(const config::Character& character);

}  // namespace mimic::scene
