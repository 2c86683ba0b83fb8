// `mimic render CHARACTER [--preset P] [--truth truth.csv] [--size WxH] (-o frame.png | -o DIR/)`:
// draws a character offscreen (EGL surfaceless) with the very renderer the kiosk uses, and writes
// PNGs. CHARACTER is a character config (characters/NAME.toml: its cache, colour and [display]) or
// a cache file made by `mimic bake` (drawn as baked: model +y up, facing +z, a neutral colour).
//
// Without --truth: the rest pose, one PNG. With --truth (the truth.csv of `mimic simulate`): every
// frame's 20 joints go the way they will in mimicd: the joint filter (Eq. 4), the preset's mapping
// (Eq. 5-7), the reduced solver (Eq. 8-9), X = W R on the GPU; one PNG a frame,
// DIR/frame_NNNNN.png.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "firmware/config/config.hpp"
#include "firmware/config/handle_regions.hpp"
#include "firmware/core/error.hpp"
#include "firmware/core/log.hpp"
#include "firmware/core/skeleton.hpp"
#include "firmware/deform/cache.hpp"
#include "firmware/deform/reduced_space.hpp"
#include "firmware/deform/solver.hpp"
#include "firmware/deform/solver_quality.hpp"
#include "firmware/motion/motion.hpp"
#include "firmware/render/image.hpp"
#include "firmware/render/png.hpp"
#include "firmware/render/renderer.hpp"
#include "firmware/simulate/scene.hpp"
#include "firmware/simulate/truth_csv.hpp"
#include "platform/display/offscreen_surface.hpp"

namespace mimic::tools {
namespace {

struct RenderArgs {
  std::string character;
  std::string preset;
  std::string truth;
  std::string size = "1280x720";
  std::string output;
  std::string solver = "arap";
  int iterations = deform::SolverOptions{}.iterations;
  bool cpu = false;
  int samples = 4;
};

struct Size {
  int width = 0;
  int height = 0;
};

Size parse_size(const std::string& text) {
  Size s;
  char x = 0;
  char rest = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &s.width, &x, &s.height, &rest) != 3 || x != 'x' ||
      s.width < 1 || s.height < 1 || s.width > 16384 || s.height > 16384)
    throw error_at("--size", fmt::format("'{}' is not WIDTHxHEIGHT (e.g. 1280x720, each side "
                                         "1 .. 16384)",
                                         text));
  return s;
}

// ---- truth.csv ------------------------------------------------------------------------------
// The visitor's (person 0's) joints frame by frame from the simulator's truth.csv (read and
// checked by firmware/simulate/truth_csv.hpp); frames without the visitor go as a lost user.

struct TruthFrame {
  int frame = 0;
  Skeleton skeleton;
};

std::vector<TruthFrame> read_truth(const std::filesystem::path& path) {
  const std::vector<simulate::TruthRow> rows = simulate::read_truth_csv(path);
  if (rows.empty()) throw error_at(path.string(), "the header is there but no row follows");
  const std::vector<Skeleton> skeletons = simulate::truth_skeletons(
      rows, 0, simulate::truth_frame_count(rows), simulate::kSimulatedFps);
  std::vector<TruthFrame> frames;
  for (std::size_t k = 0; k < skeletons.size(); ++k)
    frames.push_back(TruthFrame{static_cast<int>(k), skeletons[k]});
  return frames;
}

// ---- the character --------------------------------------------------------------------------

// The character: its cache (opened, checked fresh against the mesh for a config) and its look.
struct Loaded {
  std::optional<config::Character> config;
  deform::CharacterCache cache;
  render::Look look;
};

Loaded load(const std::string& argument) {
  const std::filesystem::path path(argument);
  if (path.extension() != ".toml") {
    return Loaded{std::nullopt, deform::CharacterCache::open(path), render::Look{}};
  }
  config::Character character = config::load_character(path);
  if (!std::filesystem::exists(character.cache))
    throw error_at(character.cache.string(),
                   fmt::format("no cache for character '{}': run `mimic bake {} -o {}`",
                               character.name, character.mesh.string(), character.cache.string()));
  deform::CacheOpenOptions options;
  options.source_mesh = character.mesh;
  deform::CharacterCache cache = deform::CharacterCache::open(character.cache, options);
  render::Look look;
  look.colour = character.color;
  look.orientation = character.display.rotation.cast<float>();
  look.margin = static_cast<float>(character.display.margin);
  look.zoom = static_cast<float>(character.display.zoom);
  return Loaded{std::move(character), std::move(cache), look};
}

// -o DIR/ (or an existing directory) or a .png file.
struct Output {
  std::filesystem::path path;
  bool directory = false;
};

Output parse_output(const std::string& output) {
  const std::filesystem::path path(output);
  const bool directory = output.ends_with('/') || std::filesystem::is_directory(path);
  if (!directory && path.extension() != ".png")
    throw error_at("-o", fmt::format("'{}' is neither a .png file nor a directory (end it with "
                                     "'/')",
                                     output));
  return Output{path, directory};
}

std::filesystem::path output_file(const Output& output, const std::string& name) {
  if (!output.directory) return output.path;
  std::filesystem::create_directories(output.path);
  return output.path / (name + ".png");
}

// The motion path of mimicd for one character and preset: filter -> mapping -> solver.
struct Animation {
  motion::Motion motion;
  std::unique_ptr<deform::Solver> solver;
};

Animation make_animation(const config::Character& character, const config::Preset& preset,
                         const deform::CharacterCache& cache, const RenderArgs& a) {
  // The baked mesh (the cache was checked fresh against character.mesh when it was opened):
  // its vertex indices are the ones the solver's handles refer to.
  const geometry::TriMesh mesh = deform::cache_mesh(cache);
  const std::vector<config::Region> regions = config::resolve_handle_regions(character, mesh);
  const auto centroids = config::region_centroids(mesh, regions);
  Animation animation;
  animation.motion = motion::make_motion(character, preset, centroids, mesh.V.colwise().minCoeff(),
                                         mesh.V.colwise().maxCoeff());
  std::vector<deform::Handle> handles;
  for (const int h : animation.motion.setup.handles)
    handles.push_back(deform::Handle{regions[static_cast<std::size_t>(h)]});
  deform::SolverOptions options;
  options.iterations = a.iterations;
  animation.solver = deform::make_solver(a.solver, cache, options);
  animation.solver->set_handles(handles);
  return animation;
}

void run_render(const RenderArgs& a) {
  const Size size = parse_size(a.size);
  const Output output = parse_output(a.output);
  std::vector<TruthFrame> truth;
  if (!a.truth.empty()) {
    if (!output.directory)
      throw error_at("-o", fmt::format("--truth renders a sequence, one PNG a frame: give a "
                                       "directory (DIR/), not '{}'",
                                       a.output));
    truth = read_truth(a.truth);
  }
  Loaded loaded = load(a.character);
  std::optional<config::Preset> preset;
  if (!a.preset.empty() || !truth.empty()) {
    if (!loaded.config)
      throw error_at(a.preset.empty() ? "--truth" : "--preset",
                     "a preset needs a character config (.toml), not a bare cache");
    if (!a.preset.empty()) {
      preset = config::load_preset_named(*loaded.config, a.preset);  // names real handles
    } else {
      if (loaded.config->presets.empty())
        throw error_at(loaded.config->file.string(),
                       "--truth needs a preset and the character "
                       "lists none: give --preset");
      preset = config::load_preset(loaded.config->presets.front(), *loaded.config);
    }
  }

  display::OffscreenSurface surface(size.width, size.height);
  render::RendererOptions options;
  options.blend = a.cpu ? render::BlendPath::cpu : render::BlendPath::gpu;
  options.samples = a.samples;
  render::Renderer renderer(surface, options);
  renderer.set_character(render::Character{loaded.cache.skin(), loaded.cache.faces()}, loaded.look);
  std::vector<float> transforms = deform::identity_transforms(loaded.cache.transform_count());
  if (truth.empty()) {
    renderer.render(transforms);
    const std::filesystem::path file = output_file(output, "rest");
    render::write_png(file, render::read_pixels(renderer.last_target()));
    log::info("{}: rest pose, {} vertices, {}x{} -> {}", a.character, loaded.cache.vertex_count(),
              size.width, size.height, file.string());
    return;
  }

  Animation animation = make_animation(*loaded.config, *preset, loaded.cache, a);
  for (const TruthFrame& f : truth) {
    const double time = static_cast<double>(f.skeleton.timestamp_us) * 1e-6;
    animation.solver->solve(motion::motion_step(animation.motion, f.skeleton, time), transforms);
    renderer.render(transforms);
    render::write_png(output_file(output, fmt::format("frame_{:05d}", f.frame)),
                      render::read_pixels(renderer.last_target()));
  }
  log::info("{} with preset {}: {} frames of {}, {}x{} -> {}", a.character, preset->name,
            truth.size(), a.truth, size.width, size.height, output.path.string());
}

}  // namespace

void register_render(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand(
      "render", "Draw a character offscreen (EGL surfaceless) to PNG with the kiosk's renderer");
  cmd->add_option("character", args->character,
                  "Character config (characters/NAME.toml) or a cache file from `mimic bake`")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--preset", args->preset,
                  "Mapping preset of the character (name or .toml; default: its first)");
  cmd->add_option("--truth", args->truth,
                  "truth.csv of `mimic simulate`: render the whole sequence, one PNG a frame")
      ->check(CLI::ExistingFile);
  cmd->add_option("--size", args->size, "Frame size WIDTHxHEIGHT (default 1280x720)");
  cmd->add_option("-o,--output", args->output, "frame.png, or DIR/ for one PNG per frame")
      ->required();
  cmd->add_option("--solver", args->solver,
                  "Reduced solver: arap (default; beats paper on every measured pose) or paper")
      ->check(CLI::IsMember({"paper", "arap"}));
  cmd->add_option("--iterations", args->iterations,
                  "Solver iterations a frame (default: the solver's, paper 8, arap 16)")
      ->check(CLI::Range(1, 100));
  cmd->add_flag("--cpu", args->cpu, "Blend on the CPU (the fallback path) instead of the GPU");
  cmd->add_option("--samples", args->samples, "Multisampling (0: none; default 4)")
      ->check(CLI::Range(0, 16));
  cmd->callback([args] { run_render(*args); });
}

}  // namespace mimic::tools
