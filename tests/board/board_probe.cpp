// board_probe CHARACTER.toml [FRAMES]: a board program in miniature, until mimicd exists. It does
// what the daemon's frame does minus the Kinect: the scene set-up of one character with all its
// presets (firmware/scene), then FRAMES frames of a waving visitor through the joint filter, the
// mapping and the solver, drawn by the renderer on the offscreen surface, switching preset
// halfway. Its reason to exist is the link check beside it (check_linked_symbols): what a board
// program links when it uses the runtime as the daemon will. ${MIMIC_SAMPLES} and ${MIMIC_CACHE}
// come from the environment, as for the daemon.
#include <charconv>
#include <cstdio>
#include <exception>
#include <string_view>
#include <vector>

#include "firmware/config/config.hpp"
#include "firmware/core/error.hpp"
#include "firmware/render/renderer.hpp"
#include "firmware/scene/scene.hpp"
#include "platform/display/offscreen_surface.hpp"
#include "tests/scene/visitor.hpp"

namespace {

int run(const char* character_file, int frames) {
  using namespace mimic;
  const config::Character character = config::load_character(character_file);
  std::vector<config::Preset> presets;
  for (const auto& file : character.presets)
    presets.push_back(config::load_preset(file, character));
  std::vector<scene::CharacterScene> characters;
  characters.push_back(scene::prepare_character(character, std::move(presets), {}));
  scene::Scene scene = scene::make_scene(std::move(characters));

  display::OffscreenSurface surface(320, 240);
  render::Renderer renderer(surface);
  const scene::CharacterScene& c = scene::current_character(scene);
  renderer.set_character(scene::render_character(c), c.look);
  int drawn = 0;
  for (int f = 0; f < frames; ++f) {
    if (f == frames / 2 && c.presets.size() > 1) scene::select(scene, 0, 1);
    const double t = f / 30.0;
    if (renderer.render(scene::step(scene, test::waving_visitor(t), t))) ++drawn;
  }
  std::printf("board_probe: %s, %zu presets, %d frames drawn\n", character.name.c_str(),
              c.presets.size(), drawn);
  return drawn == frames ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 60;
  if (argc < 2 || argc > 3 ||
      (argc == 3 &&
       (std::from_chars(argv[2], argv[2] + std::string_view(argv[2]).size(), frames).ec !=
            std::errc() ||
        frames < 1))) {
    std::fprintf(stderr, "usage: board_probe CHARACTER.toml [FRAMES >= 1]\n");
    return 2;
  }
  try {
    return run(argv[1], frames);
  } catch (const mimic::Error& e) {
    std::fprintf(stderr, "board_probe: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "board_probe: internal error: %s\n", e.what());
    return 70;
  }
}
