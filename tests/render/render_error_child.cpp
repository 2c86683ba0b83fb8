// The child of render_errors_test: draws one frame offscreen in the environment its parent set
// (Mesa reads it when EGL first loads a driver) and prints the mimic::Error it got, or
// MIMIC-NO-ERROR.
#include <cstdio>

#include "firmware/core/error.hpp"
#include "firmware/render/renderer.hpp"
#include "platform/display/offscreen_surface.hpp"
#include "tests/render/render_support.hpp"

int main() {
  using namespace mimic;
  try {
    display::OffscreenSurface surface(64, 64);
    const render::testing::SkinnedMesh figure = render::testing::generated_figure(4);
    render::Renderer renderer(surface);
    renderer.set_character(figure.character(), render::Look{});
    renderer.render(render::testing::rest_pose(figure));
    std::printf("MIMIC-NO-ERROR\n");
  } catch (const Error& e) {
    std::printf("MIMIC-ERROR: %s\n", e.what());
  }
  return 0;
}
