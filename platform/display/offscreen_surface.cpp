#include "platform/display/offscreen_surface.hpp"

#include <vector>

#include <GLES3/gl3.h>
#include <fmt/format.h>

#include "firmware/core/log.hpp"
#include "platform/display/egl_context.hpp"

namespace mimic::display {
namespace {

constexpr const char* kWhere = "display (EGL surfaceless)";

PFNEGLGETPLATFORMDISPLAYEXTPROC platform_display_function() {
  auto function = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (function == nullptr)
    throw error_at(kWhere, "EGL has no eglGetPlatformDisplayEXT (EGL_EXT_platform_base)");
  return function;
}

// The surfaceless platform first (Mesa's, any GPU or llvmpipe); then each EGL device in turn.
EGLDisplay open_headless_display() {
  const auto get_display = platform_display_function();
  std::string reasons;
  EGLDisplay display = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  EGLint major = 0, minor = 0;
  if (display != EGL_NO_DISPLAY && eglInitialize(display, &major, &minor)) return display;
  reasons += egl_failure("surfaceless platform: eglInitialize failed");

  auto query_devices =
      reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  EGLint count = 0;
  if (query_devices != nullptr && query_devices(0, nullptr, &count) && count > 0) {
    std::vector<EGLDeviceEXT> devices(static_cast<std::size_t>(count));
    query_devices(count, devices.data(), &count);
    for (EGLDeviceEXT device : devices) {
      display = get_display(EGL_PLATFORM_DEVICE_EXT, device, nullptr);
      if (display != EGL_NO_DISPLAY && eglInitialize(display, &major, &minor)) return display;
    }
  }
  reasons += fmt::format("; device platform: {} EGL device(s), none initialized", count);
  throw error_at(kWhere, "no EGL display or device: " + reasons);
}

}  // namespace

struct OffscreenSurface::State {
  EglContext context;
  GLuint framebuffer = 0;
  GLuint colour = 0;
  GLuint depth = 0;
  int width = 0;
  int height = 0;

  void make_current() const {
    if (!eglMakeCurrent(context.display(), EGL_NO_SURFACE, EGL_NO_SURFACE, context.get()))
      throw render::SurfaceLost(
          std::string(kWhere) + ": " +
          egl_failure("the GLES context can no longer be made current on this thread (it may be "
                      "current on another thread, or the device is gone)"));
  }

  void release_framebuffer() {
    if (framebuffer != 0) glDeleteFramebuffers(1, &framebuffer);
    if (colour != 0) glDeleteRenderbuffers(1, &colour);
    if (depth != 0) glDeleteRenderbuffers(1, &depth);
    framebuffer = colour = depth = 0;
  }

  void allocate(int w, int h) {
    GLint max_size = 0;
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
    if (w < 1 || h < 1 || w > max_size || h > max_size)
      throw error_at(kWhere, fmt::format("size {}x{} out of range: each side must be 1 .. {}", w, h,
                                         max_size));
    release_framebuffer();
    glGenRenderbuffers(1, &colour);
    glBindRenderbuffer(GL_RENDERBUFFER, colour);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    glGenRenderbuffers(1, &depth);
    glBindRenderbuffer(GL_RENDERBUFFER, depth);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
    glGenFramebuffers(1, &framebuffer);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE)
      throw error_at(kWhere,
                     fmt::format("framebuffer {}x{} incomplete (status 0x{:04x})", w, h, status));
    width = w;
    height = h;
  }
};

OffscreenSurface::OffscreenSurface(int width, int height) : state_(std::make_unique<State>()) {
  EGLDisplay display = open_headless_display();
  if (!has_extension(display, "EGL_KHR_surfaceless_context"))
    throw error_at(kWhere, "EGL lacks EGL_KHR_surfaceless_context (a context without a surface)");
  state_->context = create_gles3_context(display, 0, 0, kWhere);
  state_->make_current();
  state_->allocate(width, height);
  log::debug("display: offscreen {}x{}, {}", width, height,
             reinterpret_cast<const char*>(glGetString(GL_RENDERER)));
}

OffscreenSurface::~OffscreenSurface() {
  if (eglMakeCurrent(state_->context.display(), EGL_NO_SURFACE, EGL_NO_SURFACE,
                     state_->context.get()))
    state_->release_framebuffer();
}

void OffscreenSurface::resize(int width, int height) {
  state_->make_current();
  state_->allocate(width, height);
}

void OffscreenSurface::release_current() {
  if (eglGetCurrentContext() == state_->context.get())
    eglMakeCurrent(state_->context.display(), EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
}

std::optional<render::FrameTarget> OffscreenSurface::begin_frame() {
  state_->make_current();
  return render::FrameTarget{state_->framebuffer, state_->width, state_->height};
}

void OffscreenSurface::present() {
  // Nothing to show: the frame stays in the framebuffer for read_pixels; glFinish makes a frame
  // time measured around present() the time the GPU (llvmpipe) really took.
  glFinish();
}

std::string OffscreenSurface::describe() const {
  return fmt::format("offscreen {}x{} (EGL surfaceless)", state_->width, state_->height);
}

}  // namespace mimic::display
