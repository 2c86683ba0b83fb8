// Clear errors when there is no EGL device, no OpenGL ES 3, or the surface is lost. The first two
// change Mesa's environment before EGL loads a driver, so each runs in a child process of its own.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <future>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "firmware/render/renderer.hpp"
#include "platform/display/offscreen_surface.hpp"
#include "tests/render/render_support.hpp"

namespace mimic::render {
namespace {

// Mesa reads its environment when EGL first loads a driver, and a process with llvmpipe's threads
// cannot fork safely: so each case runs a child program (render_error_child.cpp) with the
// environment set, which draws one frame and prints the mimic::Error it got.
std::string error_in_child(const std::string& environment) {
  const std::string command = environment + " EGL_LOG_LEVEL=fatal " + MIMIC_TEST_EMULATOR + " " +
                              RENDER_ERROR_CHILD + " 2>&1";
  FILE* child = popen(command.c_str(), "r");
  if (child == nullptr) return "popen failed";
  std::string output;
  char buffer[512];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, child)) > 0;)
    output.append(buffer, n);
  pclose(child);
  const std::size_t at = output.find("MIMIC-ERROR: ");
  if (at == std::string::npos) return "no error; child printed: " + output;
  return output.substr(at + 13, output.find('\n', at) - at - 13);
}

TEST(RenderErrors, NoEglDevice) {
  // Mesa finds no driver to load: neither the surfaceless platform nor any EGL device works.
  const std::string message = error_in_child("LIBGL_DRIVERS_PATH=/nonexistent-mimic-test");
  EXPECT_NE(message.find("no EGL display or device"), std::string::npos) << message;
}

TEST(RenderErrors, NoGles3) {
  // Mesa limited to OpenGL ES 2.0, as on old boards: refused with a message that says why.
  const std::string message = error_in_child("MESA_GLES_VERSION_OVERRIDE=2.0");
  EXPECT_NE(message.find("ES 3"), std::string::npos) << message;
}

TEST(RenderErrors, GlesVersionStrings) {
  EXPECT_EQ(parse_gles_version("OpenGL ES 3.2 Mesa 22.3.6").major, 3);
  EXPECT_EQ(parse_gles_version("OpenGL ES 3.1 V3D 4.2").minor, 1);
  EXPECT_EQ(parse_gles_version("OpenGL ES 2.0 Mesa").major, 2);
  EXPECT_EQ(parse_gles_version("4.6 (Core Profile)").major, 0);
  EXPECT_EQ(parse_gles_version(nullptr).major, 0);
}

TEST(RenderErrors, LostSurface) {
  // The surface's context is current on another thread: this thread cannot draw on it any more.
  display::OffscreenSurface surface(64, 64);
  const testing::SkinnedMesh figure = testing::generated_figure(4);
  Renderer renderer(surface);
  renderer.set_character(figure.character(), Look{});
  ASSERT_TRUE(renderer.render(testing::rest_pose(figure)));
  surface.release_current();
  std::promise<void> taken, done;
  std::thread other([&] {
    try {
      surface.begin_frame();
    } catch (const Error& e) {
      ADD_FAILURE() << e.what();
    }
    taken.set_value();
    done.get_future().wait();
    surface.release_current();
  });
  taken.get_future().wait();
  try {
    renderer.render(testing::rest_pose(figure));
    ADD_FAILURE() << "drawing on a lost surface did not throw";
  } catch (const SurfaceLost& e) {
    EXPECT_NE(std::string(e.what()).find("can no longer be made current"), std::string::npos)
        << e.what();
  }
  done.set_value();
  other.join();
  surface.begin_frame();  // the other thread let go: this one can draw again
  EXPECT_TRUE(renderer.render(testing::rest_pose(figure)));
}

TEST(RenderErrors, SizeOutOfRange) {
  EXPECT_THROW(display::OffscreenSurface(0, 10), Error);
  EXPECT_THROW(display::OffscreenSurface(100000, 10), Error);
}

}  // namespace
}  // namespace mimic::render
