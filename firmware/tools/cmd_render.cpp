// `mimic render CHARACTER [--preset P] [--truth truth.csv | --recording DIR] [--size WxH]
//  (-o frame.png | -o DIR/)`:
// draws a character offscreen (EGL surfaceless) with the very renderer the kiosk uses, and writes
// PNGs. CHARACTER is a character config (characters/NAME.toml: its cache, colour and [display]) or
// a cache file made by `mimic bake` (drawn as baked: model +y up, facing +z, a neutral colour).
//
// With --recording DIR (a fakenect dump): the skeleton fit (firmware/tracking) on each depth frame
// drives the character as it does in mimicd, one PNG a frame.
// Without --truth: the rest pose, one PNG. With --truth (the truth.csv of `mimic simulate`): every
// frame's 20 joints go the way they will in mimicd: the joint filter (Eq. 4), the preset's mapping
// (Eq. 5-7), the reduced solver (Eq. 8-9), X = W R on the GPU, through the scene set-up mimicd
// runs (firmware/scene); one PNG a frame, DIR/frame_NNNNN.png.
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "firmware/capture/dump_source.hpp"
#include "firmware/config/config.hpp"
#include "firmware/config/handle_regions.hpp"
#include "firmware/core/atomic_file.hpp"
#include "firmware/core/error.hpp"
#include "firmware/core/index.hpp"
#include "firmware/core/log.hpp"
#include "firmware/core/skeleton.hpp"
#include "firmware/deform/blend.hpp"
#include "firmware/deform/cache.hpp"
#include "firmware/deform/solver.hpp"
#include "firmware/render/image.hpp"
#include "firmware/render/png.hpp"
#include "firmware/render/renderer.hpp"
#include "firmware/scene/scene.hpp"
#include "firmware/simulate/scene.hpp"
#include "firmware/simulate/truth_csv.hpp"
#include "firmware/tools/cli_policy.hpp"
#include "firmware/tools/support_solver.hpp"
#include "firmware/tracking/tracker.hpp"
#include "platform/display/offscreen_surface.hpp"

namespace mimic::tools {
namespace {

struct RenderArgs {
  std::string character;
  std::string preset;
  std::string truth;
  std::string recording;
  std::string size = "1280x720";
  std::string output;
  deform::SolverKind solver = deform::kDefaultSolver;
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

// ---- --recording -----------------------------------------------------------------------------
// The skeleton fit (firmware/tracking) on a fakenect dump's depth, read through the capture's
// DumpSource as mimicd reads it: the followed user's skeleton a frame (untracked when nobody is
// followed). A damaged file is skipped, saying so, as `mimic track` does.
std::vector<TruthFrame> track_recording(const std::filesystem::path& dir) {
  capture::DumpSource source(dir);
  if (source.index().depth_count() == 0)
    throw error_at(dir.string(), "the dump lists no depth frame (d-*.pgm)");
  tracking::Tracker tracker;
  std::vector<TruthFrame> frames;
  for (;;) {
    capture::SourceEvent ev;
    try {
      ev = source.next(std::chrono::milliseconds(1000));
    } catch (const Error& e) {
      log::warn("render: skipped a damaged file: {}", e.what());
      continue;
    }
    if (ev.kind == capture::SourceEvent::Kind::finished) break;
    if (ev.kind != capture::SourceEvent::Kind::frame) continue;
    Skeleton skeleton = tracker.track(ev.frame).skeleton;
    skeleton.timestamp_us = ev.frame.timestamp_us;
    frames.push_back(TruthFrame{static_cast<int>(ev.frame.sequence), skeleton});
  }
  if (frames.empty()) throw error_at(dir.string(), "no depth frame could be read");
  return frames;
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

// The character to draw: a bare cache (drawn as baked) or a character config, set up as mimicd
// sets it up (firmware/scene: its cache checked fresh, its regions, the preset's motion and
// solver).
struct Drawn {
  std::optional<deform::CharacterCache> bare;
  std::optional<scene::Scene> scene;
};

Drawn load(const RenderArgs& a, bool sequence) {
  const std::filesystem::path path(a.character);
  if (path.extension() != ".toml") {
    if (!a.preset.empty() || sequence)
      throw error_at(a.preset.empty() ? "--truth" : "--preset",
                     "a preset needs a character config (.toml), not a bare cache");
    return Drawn{deform::CharacterCache::open(path), std::nullopt};
  }
  config::Character character = config::load_character(path);
  std::vector<config::Preset> presets;
  if (!a.preset.empty()) {
    presets.push_back(config::load_preset_named(character, a.preset));  // names real handles
  } else if (sequence) {
    if (character.presets.empty())
      throw error_at(character.file.string(),
                     "--truth needs a preset and the character lists none: give --preset");
    presets.push_back(config::load_preset(character.presets.front(), character));
  }
  scene::SceneOptions options;
  options.solver = a.solver;
  options.solver_options.iterations = a.iterations;
  std::vector<scene::CharacterScene> characters;
  characters.push_back(scene::prepare_character(character, std::move(presets), options));
  return Drawn{std::nullopt, scene::make_scene(std::move(characters))};
}

void run_render(const RenderArgs& a) {
  const Size size = parse_size(a.size);
  const Output output = parse_output(a.output);
  std::vector<TruthFrame> truth;
  if (!a.truth.empty() || !a.recording.empty()) {
    const char* option = a.truth.empty() ? "--recording" : "--truth";
    if (!output.directory)
      throw error_at("-o", fmt::format("{} renders a sequence, one PNG a frame: give a "
                                       "directory (DIR/), not '{}'",
                                       option, a.output));
    truth = a.truth.empty() ? track_recording(a.recording) : read_truth(a.truth);
  }
  Drawn drawn = load(a, !truth.empty());

  display::OffscreenSurface surface(size.width, size.height);
  render::RendererOptions options;
  options.blend = a.cpu ? render::BlendPath::cpu : render::BlendPath::gpu;
  options.samples = a.samples;
  render::Renderer renderer(surface, options);
  if (drawn.bare) {
    renderer.set_character(render::Character{drawn.bare->skin(), drawn.bare->faces()},
                           render::Look{});
  } else {
    const scene::CharacterScene& c = scene::current_character(*drawn.scene);
    renderer.set_character(scene::render_character(c), c.look);
  }
  if (truth.empty()) {
    if (drawn.bare)
      renderer.render(deform::identity_transforms(drawn.bare->transform_count()));
    else
      renderer.render(scene::current_character(*drawn.scene).transforms);
    const std::filesystem::path file = output_file(output, "rest");
    render::write_png(file, render::read_pixels(renderer.last_target()));
    log::info("{}: rest pose, {} vertices, {}x{} -> {}", a.character,
              drawn.bare ? drawn.bare->vertex_count()
                         : scene::current_character(*drawn.scene).cache.vertex_count(),
              size.width, size.height, file.string());
    return;
  }

  for (const TruthFrame& f : truth) {
    const double time = static_cast<double>(f.skeleton.timestamp_us) * 1e-6;
    renderer.render(scene::step(*drawn.scene, f.skeleton, time));
    render::write_png(output_file(output, fmt::format("frame_{:05d}", f.frame)),
                      render::read_pixels(renderer.last_target()));
  }
  const scene::CharacterScene& c = scene::current_character(*drawn.scene);
  log::info("{} with preset {}: {} frames of {}, {}x{} -> {}", a.character,
            c.presets.front().preset.name, truth.size(), a.truth.empty() ? a.recording : a.truth,
            size.width, size.height, output.path.string());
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
  cmd->add_option("--recording", args->recording,
                  "A fakenect dump (`mimic record`, `mimic simulate`): the skeleton fit on its "
                  "depth drives the character, one PNG a frame")
      ->check(CLI::ExistingDirectory)
      ->excludes("--truth");
  cmd->add_option("--size", args->size, "Frame size WIDTHxHEIGHT (default 1280x720)");
  output_file_or_dir(
      cmd->add_option("-o,--output", args->output, "frame.png, or DIR/ for one PNG per frame"))
      ->required();
  cmd->add_option("--solver", args->solver,
                  "Reduced solver: arap (default; beats paper on every measured pose) or paper")
      ->transform(CLI::CheckedTransformer(solver_kind_names()));
  cmd->add_option("--iterations", args->iterations,
                  "Solver iterations a frame (default: the solver's, paper 8, arap 16)")
      ->check(CLI::Range(1, 100));
  cmd->add_flag("--cpu", args->cpu, "Blend on the CPU (the fallback path) instead of the GPU");
  cmd->add_option("--samples", args->samples, "Multisampling (0: none; default 4)")
      ->check(CLI::Range(0, 16));
  cmd->callback([args] { run_render(*args); });
}

}  // namespace mimic::tools
