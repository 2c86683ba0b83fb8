// A target without alpha, as a KMS window is (GBM's XRGB8888): the multisampled frame must be
// resolved into it as into the offscreen surface's RGBA target. GLES 3.0's BlitFramebuffer
// refuses a multisampled read buffer whose format is not the draw buffer's, and nothing at all
// was drawn on the emulated board's screen (tests/system) while every offscreen test passed.
#include <GLES3/gl3.h>
#include <gtest/gtest.h>

#include "firmware/render/renderer.hpp"
#include "platform/display/offscreen_surface.hpp"
#include "tests/render/render_support.hpp"

namespace mimic::render {
namespace {

// The offscreen surface's context, drawing into a framebuffer of its own with a GL_RGB8 colour
// buffer (no alpha) instead of the surface's RGBA one.
class OpaqueTargetSurface : public Surface {
 public:
  OpaqueTargetSurface(int width, int height) : inner_(width, height), w_(width), h_(height) {}
  ~OpaqueTargetSurface() override {
    if (inner_.begin_frame()) {
      glDeleteFramebuffers(1, &framebuffer_);
      glDeleteRenderbuffers(1, &colour_);
    }
  }
  OpaqueTargetSurface(const OpaqueTargetSurface&) = delete;
  OpaqueTargetSurface& operator=(const OpaqueTargetSurface&) = delete;

  std::optional<FrameTarget> begin_frame() override {
    if (!inner_.begin_frame()) return std::nullopt;
    if (framebuffer_ == 0) {
      glGenRenderbuffers(1, &colour_);
      glBindRenderbuffer(GL_RENDERBUFFER, colour_);
      glRenderbufferStorage(GL_RENDERBUFFER, GL_RGB8, w_, h_);
      glGenFramebuffers(1, &framebuffer_);
      glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_);
      EXPECT_EQ(glCheckFramebufferStatus(GL_FRAMEBUFFER),
                static_cast<GLenum>(GL_FRAMEBUFFER_COMPLETE));
    }
    return FrameTarget{framebuffer_, w_, h_};
  }
  void present() override { inner_.present(); }
  std::string describe() const override { return "opaque GL_RGB8 target"; }

 private:
  display::OffscreenSurface inner_;
  GLuint framebuffer_ = 0;
  GLuint colour_ = 0;
  int w_;
  int h_;
};

TEST(OpaqueTarget, FrameIsTheOffscreenOne) {
  const testing::SkinnedMesh mesh = testing::generated_figure(6);
  Image expected;
  {
    display::OffscreenSurface surface(160, 120);
    Renderer renderer(surface);
    renderer.set_character(mesh.character(), Look{});
    ASSERT_TRUE(renderer.render(testing::rest_pose(mesh)));
    expected = read_pixels(renderer.last_target());
  }
  OpaqueTargetSurface surface(160, 120);
  Renderer renderer(surface);
  renderer.set_character(mesh.character(), Look{});
  ASSERT_TRUE(renderer.render(testing::rest_pose(mesh)));
  const Image got = read_pixels(renderer.last_target());
  // The backdrop's corner (Look's background_top, about 180 of 255 in red), not black.
  EXPECT_GT(got.at(0, 0, 0), 100);
  int differ = 0;
  for (std::size_t i = 0; i < got.rgb.size(); ++i)
    differ += std::abs(int{got.rgb[i]} - int{expected.rgb[i]}) > 2;
  EXPECT_EQ(differ, 0);
}

}  // namespace
}  // namespace mimic::render
