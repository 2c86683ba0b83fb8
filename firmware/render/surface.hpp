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

// The surface can never draw again (its GLES context is lost or can no longer be made current,
// the display device disappeared): the caller destroys the renderer and the surface and makes new
// ones. The message says which and why. An unplugged monitor is not this (begin_frame).
class SurfaceLost : public Error {
 public:
  using Error::Error;
};

class Surface {
 public:
  virtual ~Surface() = default;
  // Makes the surface's GLES 3 context current on the calling thread and returns the target of
  // the next frame. What the caller sees, and nothing else:
  //   a target     draw into it, then present();
  //   nullopt      nothing to draw on right now: no monitor (unplugged, not plugged in yet, or
  //                plugged back and not usable yet). Returns at once, without waiting for a
  //                vertical blank: the caller paces its own loop. The surface keeps probing by
  //                itself (about once a second) and a later begin_frame returns a target again;
  //                the GLES context and every object made in it survive. An unplugged monitor is
  //                always this, never an exception;
  //   SurfaceLost  the surface can never draw again (see SurfaceLost).
  virtual std::optional<FrameTarget> begin_frame() = 0;
  // Shows the frame drawn since begin_frame: a page flip on the next vertical blank, or for an
  // offscreen surface, finishing the GLES work so the pixels can be read back. Throws nothing: a
  // monitor lost while showing makes the next begin_frame return nullopt.
  virtual void present() = 0;
  // For log lines and errors: "offscreen 1280x720 (EGL surfaceless)", "HDMI-A-1 1920x1080@60".
  virtual std::string describe() const = 0;
};

}  // namespace mimic::render
