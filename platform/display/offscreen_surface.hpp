#pragma once
// The headless display platform (as Filament's PlatformEGLHeadless: first-class, not a test hack):
// an OpenGL ES 3.0 context on EGL's surfaceless platform (EGL_PLATFORM_SURFACELESS_MESA, or a
// device of EGL_EXT_platform_device when that is missing) drawing into a framebuffer object that
// read_pixels (firmware/render/image.hpp) reads back. Tests, `mimic render` and the demo use it.
#include <memory>
#include <optional>
#include <string>

#include "firmware/render/surface.hpp"

namespace mimic::display {

class OffscreenSurface final : public render::Surface {
 public:
  // width, height  the framebuffer size in pixels (1 .. GL_MAX_RENDERBUFFER_SIZE).
  // Throws mimic::Error when there is no EGL display or device, no OpenGL ES 3, or the size
  // is out of range.
  OffscreenSurface(int width, int height);
  ~OffscreenSurface() override;
  OffscreenSurface(const OffscreenSurface&) = delete;
  OffscreenSurface& operator=(const OffscreenSurface&) = delete;

  // Reallocates the framebuffer at a new size (the renderer follows on its next frame).
  void resize(int width, int height);

  // Releases the context from the calling thread, so that another thread (a render thread) can
  // make it current with begin_frame.
  void release_current();

  std::optional<render::FrameTarget> begin_frame() override;
  void present() override;
  std::string describe() const override;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace mimic::display
