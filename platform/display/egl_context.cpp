#include "platform/display/egl_context.hpp"

#include <utility>
#include <vector>

#include <fmt/format.h>

#include "firmware/core/error.hpp"

namespace mimic::display {

std::string egl_error_name(EGLint code) {
  switch (code) {
    case EGL_SUCCESS:
      return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED:
      return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS:
      return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC:
      return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
      return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG:
      return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT:
      return "EGL_BAD_CONTEXT";
    case EGL_BAD_CURRENT_SURFACE:
      return "EGL_BAD_CURRENT_SURFACE";
    case EGL_BAD_DISPLAY:
      return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH:
      return "EGL_BAD_MATCH";
    case EGL_BAD_NATIVE_PIXMAP:
      return "EGL_BAD_NATIVE_PIXMAP";
    case EGL_BAD_NATIVE_WINDOW:
      return "EGL_BAD_NATIVE_WINDOW";
    case EGL_BAD_PARAMETER:
      return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE:
      return "EGL_BAD_SURFACE";
    case EGL_CONTEXT_LOST:
      return "EGL_CONTEXT_LOST";
    default:
      return fmt::format("EGL error 0x{:04x}", code);
  }
}

std::string egl_failure(const std::string& what) {
  return fmt::format("{} ({})", what, egl_error_name(eglGetError()));
}

bool extension_listed(const char* list, std::string_view name) {
  if (list == nullptr || name.empty()) return false;
  const std::string_view all(list);
  for (std::size_t at = all.find(name); at != std::string_view::npos; at = all.find(name, at + 1)) {
    const std::size_t end = at + name.size();
    if ((at == 0 || all[at - 1] == ' ') && (end == all.size() || all[end] == ' ')) return true;
  }
  return false;
}

bool has_extension(EGLDisplay display, std::string_view name) {
  return extension_listed(eglQueryString(display, EGL_EXTENSIONS), name);
}

void initialize_display(EGLDisplay display, const std::string& platform) {
  if (display == EGL_NO_DISPLAY)
    throw error_at(platform, egl_failure("no EGL display for this platform"));
  EGLint major = 0, minor = 0;
  if (!eglInitialize(display, &major, &minor))
    throw error_at(platform, egl_failure("eglInitialize failed: no usable EGL driver or device"));
}

EglContext::~EglContext() {
  if (context_ == EGL_NO_CONTEXT) return;
  if (eglGetCurrentContext() == context_)
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(display_, context_);
}

void EglContext::swap(EglContext& other) noexcept {
  std::swap(display_, other.display_);
  std::swap(config_, other.config_);
  std::swap(context_, other.context_);
}

namespace {

EGLConfig choose_config(EGLDisplay display, EGLint surface_type, EGLint native_format,
                        const std::string& platform) {
  const EGLint attributes[] = {EGL_RENDERABLE_TYPE,
                               EGL_OPENGL_ES3_BIT,
                               EGL_SURFACE_TYPE,
                               surface_type,
                               EGL_RED_SIZE,
                               8,
                               EGL_GREEN_SIZE,
                               8,
                               EGL_BLUE_SIZE,
                               8,
                               EGL_NONE};
  EGLint count = 0;
  if (!eglChooseConfig(display, attributes, nullptr, 0, &count) || count == 0)
    throw error_at(platform,
                   "no EGL config renders OpenGL ES 3 (EGL_OPENGL_ES3_BIT): this driver "
                   "offers no GLES 3.0, which the renderer needs");
  std::vector<EGLConfig> configs(static_cast<std::size_t>(count));
  eglChooseConfig(display, attributes, configs.data(), count, &count);
  if (native_format == 0) return configs[0];
  // GBM scan-out buffers have a fixed format: the config's native visual must match it.
  for (EGLConfig config : configs) {
    EGLint visual = 0;
    if (eglGetConfigAttrib(display, config, EGL_NATIVE_VISUAL_ID, &visual) &&
        visual == native_format)
      return config;
  }
  throw error_at(platform, fmt::format("no GLES 3 EGL config has the scan-out format 0x{:08x}",
                                       static_cast<unsigned>(native_format)));
}

}  // namespace

EglContext create_gles3_context(EGLDisplay display, EGLint surface_type, EGLint native_format,
                                const std::string& platform) {
  if (!eglBindAPI(EGL_OPENGL_ES_API))
    throw error_at(platform, egl_failure("eglBindAPI(EGL_OPENGL_ES_API) failed"));
  EGLConfig config = choose_config(display, surface_type, native_format, platform);
  const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 0,
                               EGL_NONE};
  EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, attributes);
  if (context == EGL_NO_CONTEXT)
    throw error_at(platform, egl_failure("the driver refused an OpenGL ES 3.0 context, which the "
                                         "renderer needs"));
  return EglContext(display, config, context);
}

}  // namespace mimic::display
