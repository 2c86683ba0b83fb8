#pragma once
// The EGL part shared by both display platforms (offscreen and GBM/KMS): error names, and a
// GLES 3.0 context made on an initialized display. Internal to platform/display.
#include <string>
#include <string_view>

#include <EGL/egl.h>
#include <EGL/eglext.h>

namespace mimic::display {

// "EGL_BAD_MATCH" for EGL_BAD_MATCH, etc.
std::string egl_error_name(EGLint code);
// "what failed (EGL_BAD_...)" for the last EGL error of this thread.
std::string egl_failure(const std::string& what);

// Whether `name` is one of the space-separated names of `list` (an EGL extension string; null:
// none). A whole name: "EGL_KHR_image" is not found in "EGL_KHR_image_base".
bool extension_listed(const char* list, std::string_view name);
// Whether `display` (initialized) offers the display extension `name`.
bool has_extension(EGLDisplay display, std::string_view name);

// Initializes `display`; throws mimic::Error naming `platform` when EGL cannot.
void initialize_display(EGLDisplay display, const std::string& platform);

// An EGL context and the display it lives on. Destroying it releases the context from this
// thread and destroys it. The display itself is not terminated: EGL hands out one display per
// platform and device to the whole process (Mesa here has no EGL_KHR_display_reference), so
// terminating it would pull it from under every other surface of the process.
class EglContext {
 public:
  EglContext() = default;
  EglContext(EGLDisplay display, EGLConfig config, EGLContext context)
      : display_(display), config_(config), context_(context) {}
  EglContext(EglContext&& other) noexcept { swap(other); }
  EglContext& operator=(EglContext&& other) noexcept {
    EglContext moved(std::move(other));
    swap(moved);
    return *this;
  }
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;
  ~EglContext();

  EGLDisplay display() const { return display_; }
  EGLConfig config() const { return config_; }
  EGLContext get() const { return context_; }

 private:
  void swap(EglContext& other) noexcept;
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLConfig config_ = nullptr;
  EGLContext context_ = EGL_NO_CONTEXT;
};

// Chooses a config for `surface_type` (0 for surfaceless; EGL_WINDOW_BIT for GBM) whose native
// visual is `native_format` when that is not 0 (a GBM format), and creates an OpenGL ES 3.0
// context on it. Throws mimic::Error saying GLES 3 is missing when the driver has no such config
// or refuses the context.
EglContext create_gles3_context(EGLDisplay display, EGLint surface_type, EGLint native_format,
                                const std::string& platform);

}  // namespace mimic::display
