#pragma once
// Where the renderer draws: the seam between firmware/render and the display adapters of
// platform/display (EGL on GBM/KMS on the board, EGL surfaceless offscreen for tests and tools).
// The drawing code only ever sees this interface, as kmscube's drawing code only sees its
// struct of backend functions; which platform runs is chosen once, at start-up.
#include <optional>
#include <string>

#include "firmware/core/error.hpp"

namespace mimic::render {

// The GLES framebuffer a frame goes to: 0 for a window surface, an FBO for offscreen.
struct FrameTarget {
  unsigned framebuffer = 0;
  int width = 0;
  int height = 0;
};

// The output went away in a way the surface cannot recover from by itself (its GLES context can
// no longer be made current, the display device disappeared). The message says which and why.
class SurfaceLost : public Error {
 public:
  using Error::Error;
};

class Surface {
 public:
  virtual ~Surface() = default;
  // Makes the surface's GLES 3 context current on the calling thread and returns the target of
  // the next frame. nullopt: nothing to draw on right now (a monitor unplugged; the surface
  // keeps probing and comes back by itself). Throws SurfaceLost when the output is gone for good.
  virtual std::optional<FrameTarget> begin_frame() = 0;
  // Shows the frame drawn since begin_frame: a page flip on the next vertical blank, or for an
  // offscreen surface, finishing the GLES work so the pixels can be read back.
  virtual void present() = 0;
  // For log lines and errors: "offscreen 1280x720 (EGL surfaceless)", "HDMI-A-1 1920x1080@60".
  virtual std::string describe() const = 0;
};

}  // namespace mimic::render
