#include "platform/display/kms_surface.hpp"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <gbm.h>
#include <xf86drm.h>
#include <xf86drmMode.h>

#include "firmware/core/index.hpp"
#include "firmware/core/log.hpp"
#include "platform/display/egl_context.hpp"

namespace mimic::display {

int choose_mode(const ModeInfo* modes, int count, const KmsOptions& options) {
  if (options.width > 0 && options.height > 0) {
    int best = -1;
    for (int i = 0; i < count; ++i) {
      const ModeInfo& m = modes[i];
      if (m.width != options.width || m.height != options.height) continue;
      if (options.refresh_hz > 0 && m.refresh_hz != options.refresh_hz) continue;
      // Among equal sizes: the preferred one, else the highest refresh.
      if (best < 0 || (m.preferred && !modes[best].preferred) ||
          (m.preferred == modes[best].preferred && m.refresh_hz > modes[best].refresh_hz))
        best = i;
    }
    if (best >= 0) return best;
  }
  int largest = -1;
  for (int i = 0; i < count; ++i) {
    if (modes[i].preferred) return i;
    if (largest < 0 ||
        modes[i].width * modes[i].height > modes[largest].width * modes[largest].height)
      largest = i;
  }
  return largest;
}

namespace {

using Clock = std::chrono::steady_clock;
constexpr auto kProbeInterval = std::chrono::seconds(1);
constexpr int kFlipTimeoutMs = 1000;

std::string errno_text(int code) {
  return std::strerror(code);
}

// RAII for the libdrm allocations.
struct DrmFree {
  void operator()(drmModeRes* p) const { drmModeFreeResources(p); }
  void operator()(drmModeConnector* p) const { drmModeFreeConnector(p); }
  void operator()(drmModeEncoder* p) const { drmModeFreeEncoder(p); }
  void operator()(drmModeCrtc* p) const { drmModeFreeCrtc(p); }
  void operator()(gbm_device* p) const { gbm_device_destroy(p); }
};
template <typename T>
using DrmPtr = std::unique_ptr<T, DrmFree>;

class Fd {
 public:
  Fd() = default;
  explicit Fd(int fd) : fd_(fd) {}
  Fd(Fd&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}
  Fd& operator=(Fd&& other) noexcept {
    if (this != &other) {
      if (fd_ >= 0) close(fd_);
      fd_ = std::exchange(other.fd_, -1);
    }
    return *this;
  }
  ~Fd() {
    if (fd_ >= 0) close(fd_);
  }
  int get() const { return fd_; }

 private:
  int fd_ = -1;
};

std::string connector_name(const drmModeConnector& c) {
  const char* type = drmModeGetConnectorTypeName(c.connector_type);
  return fmt::format("{}-{}", type != nullptr ? type : "Unknown", c.connector_type_id);
}

// Opens `device`, or the first primary node that can do mode setting (kmscube's
// find_drm_device). Throws naming what is missing.
Fd open_card(const std::string& device) {
  if (!device.empty()) {
    Fd fd(open(device.c_str(), O_RDWR | O_CLOEXEC));
    if (fd.get() < 0)
      throw error_at(device, fmt::format("cannot open the DRM card: {} (is the GPU's KMS driver "
                                         "loaded, e.g. vc4 on a Raspberry Pi, and is the user in "
                                         "the 'video' group?)",
                                         errno_text(errno)));
    DrmPtr<drmModeRes> resources(drmModeGetResources(fd.get()));
    if (!resources)
      throw error_at(device, fmt::format("not a KMS (mode-setting) device: {}", errno_text(errno)));
    return fd;
  }
  drmDevicePtr devices[64] = {};
  const int count = drmGetDevices2(0, devices, 64);
  std::string tried;
  Fd found;
  for (int i = 0; i < count && found.get() < 0; ++i) {
    if ((devices[i]->available_nodes & (1 << DRM_NODE_PRIMARY)) == 0) continue;
    const char* node = devices[i]->nodes[DRM_NODE_PRIMARY];
    Fd fd(open(node, O_RDWR | O_CLOEXEC));
    DrmPtr<drmModeRes> resources(fd.get() >= 0 ? drmModeGetResources(fd.get()) : nullptr);
    if (resources) {
      found = std::move(fd);
    } else {
      tried += fmt::format(" {} ({})", node, errno_text(errno));
    }
  }
  if (count > 0) drmFreeDevices(devices, count);
  if (found.get() < 0)
    throw error_at("display (KMS)",
                   count <= 0 ? "no /dev/dri/card* device: no GPU with a display controller "
                                "(is its KMS driver loaded? Use backend = \"surfaceless\" to "
                                "render offscreen)"
                              : "no /dev/dri card can do mode setting:" + tried);
  return found;
}

// A DRM framebuffer for a GBM buffer, made once and kept with the buffer (as kmscube's
// drm_fb_get_from_bo): destroyed with it.
void destroy_framebuffer(gbm_bo* bo, void* data) {
  const auto fb = static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(data));
  if (fb != 0) drmModeRmFB(gbm_device_get_fd(gbm_bo_get_device(bo)), fb);
}

std::uint32_t framebuffer_of(gbm_bo* bo) {
  if (void* data = gbm_bo_get_user_data(bo))
    return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(data));
  const int fd = gbm_device_get_fd(gbm_bo_get_device(bo));
  const std::uint32_t handles[4] = {gbm_bo_get_handle(bo).u32, 0, 0, 0};
  const std::uint32_t strides[4] = {gbm_bo_get_stride(bo), 0, 0, 0};
  const std::uint32_t offsets[4] = {0, 0, 0, 0};
  std::uint32_t fb = 0;
  if (drmModeAddFB2(fd, gbm_bo_get_width(bo), gbm_bo_get_height(bo), gbm_bo_get_format(bo), handles,
                    strides, offsets, &fb, 0) != 0)
    return 0;
  gbm_bo_set_user_data(bo, reinterpret_cast<void*>(static_cast<std::uintptr_t>(fb)),
                       destroy_framebuffer);
  return fb;
}

// The CRTC for a connector: the one its current encoder drives, else the first one any of its
// encoders can drive (kmscube's find_crtc_for_connector).
std::uint32_t crtc_for(int fd, const drmModeRes& resources, const drmModeConnector& connector) {
  if (connector.encoder_id != 0) {
    DrmPtr<drmModeEncoder> encoder(drmModeGetEncoder(fd, connector.encoder_id));
    if (encoder && encoder->crtc_id != 0) return encoder->crtc_id;
  }
  for (int e = 0; e < connector.count_encoders; ++e) {
    DrmPtr<drmModeEncoder> encoder(drmModeGetEncoder(fd, connector.encoders[e]));
    if (!encoder) continue;
    for (int c = 0; c < resources.count_crtcs; ++c)
      if ((encoder->possible_crtcs & (1u << c)) != 0) return resources.crtcs[c];
  }
  return 0;
}

}  // namespace

struct KmsSurface::State {
  KmsOptions options;
  std::string device;
  Fd fd;
  DrmPtr<gbm_device> gbm;
  EglContext context;
  bool surfaceless = false;  // EGL_KHR_surfaceless_context: current without an output

  // The output (a connected connector and the CRTC driving it); torn down on unplug.
  struct Output {
    std::uint32_t connector = 0;
    std::uint32_t crtc = 0;
    drmModeModeInfo mode{};
    std::string name;
    gbm_surface* surface = nullptr;
    EGLSurface egl_surface = EGL_NO_SURFACE;
    gbm_bo* scanned_out = nullptr;  // the buffer on screen, released after the next flip
    bool crtc_set = false;
    DrmPtr<drmModeCrtc> saved_crtc;  // what was on the CRTC before us, restored at the end
  };
  std::optional<Output> output;
  Clock::time_point next_probe{};
  Clock::time_point next_check{};

  bool flip_done = false;  // set by the page flip event; a member, as a late event may come

  ~State() {
    close_output(true);
    // This display belongs to our GBM device alone: terminate it before the device goes.
    const EGLDisplay display = context.display();
    context = EglContext();
    if (display != EGL_NO_DISPLAY) eglTerminate(display);
  }

  // Finds a connected connector and makes it the output. False when none is connected.
  bool probe() {
    DrmPtr<drmModeRes> resources(drmModeGetResources(fd.get()));
    if (!resources) {
      const int code = errno;
      if (code == ENODEV || code == ENOENT)
        throw render::SurfaceLost(
            fmt::format("{}: the DRM card is gone ({})", device, errno_text(code)));
      log::warn("display: {}: cannot read the KMS resources: {}", device, errno_text(code));
      return false;
    }
    for (int i = 0; i < resources->count_connectors; ++i) {
      DrmPtr<drmModeConnector> connector(drmModeGetConnector(fd.get(), resources->connectors[i]));
      if (!connector || connector->connection != DRM_MODE_CONNECTED || connector->count_modes == 0)
        continue;
      const std::string name = connector_name(*connector);
      if (!options.connector.empty() && name != options.connector) continue;
      std::vector<ModeInfo> modes;
      for (int m = 0; m < connector->count_modes; ++m) {
        const drmModeModeInfo& mode = connector->modes[m];
        modes.push_back(ModeInfo{mode.hdisplay, mode.vdisplay, static_cast<int>(mode.vrefresh),
                                 (mode.type & DRM_MODE_TYPE_PREFERRED) != 0});
      }
      const int chosen = choose_mode(modes.data(), static_cast<int>(modes.size()), options);
      const std::uint32_t crtc = crtc_for(fd.get(), *resources, *connector);
      if (chosen < 0 || crtc == 0) {
        log::warn("display: {} is connected but has {}", name, chosen < 0 ? "no mode" : "no CRTC");
        continue;
      }
      const ModeInfo& picked = modes[to_size(chosen)];
      if (options.width > 0 && (picked.width != options.width || picked.height != options.height))
        log::warn("display: {} offers no {}x{} mode, using {}x{}", name, options.width,
                  options.height, picked.width, picked.height);
      open_output(connector->connector_id, crtc, connector->modes[chosen], name);
      return true;
    }
    return false;
  }

  void open_output(std::uint32_t connector, std::uint32_t crtc, const drmModeModeInfo& mode,
                   const std::string& name) {
    Output o;
    o.connector = connector;
    o.crtc = crtc;
    o.mode = mode;
    o.name = name;
    o.saved_crtc.reset(drmModeGetCrtc(fd.get(), crtc));
    o.surface = gbm_surface_create(gbm.get(), mode.hdisplay, mode.vdisplay, GBM_FORMAT_XRGB8888,
                                   GBM_BO_USE_SCANOUT | GBM_BO_USE_RENDERING);
    if (o.surface == nullptr)
      throw error_at(device, fmt::format("cannot create a {}x{} GBM scan-out surface for {}",
                                         mode.hdisplay, mode.vdisplay, name));
    o.egl_surface =
        eglCreateWindowSurface(context.display(), context.config(),
                               reinterpret_cast<EGLNativeWindowType>(o.surface), nullptr);
    if (o.egl_surface == EGL_NO_SURFACE) {
      gbm_surface_destroy(o.surface);
      throw error_at(device,
                     egl_failure(fmt::format("cannot make an EGL window surface on {}", name)));
    }
    log::info("display: {} {}x{}@{} on {}", name, mode.hdisplay, mode.vdisplay, mode.vrefresh,
              device);
    output = std::move(o);
    next_check = Clock::now() + kProbeInterval;
  }

  // Drops the output: after an unplug or a failed flip (the context stays), or at the end
  // (restore: put back what the CRTC showed before).
  void close_output(bool restore) {
    if (!output) return;
    Output& o = *output;
    eglMakeCurrent(context.display(), EGL_NO_SURFACE, EGL_NO_SURFACE,
                   surfaceless ? context.get() : EGL_NO_CONTEXT);
    if (restore && o.saved_crtc && o.crtc_set) {
      const drmModeCrtc& c = *o.saved_crtc;
      drmModeSetCrtc(fd.get(), c.crtc_id, c.buffer_id, c.x, c.y, &o.connector, 1,
                     c.mode_valid ? &o.saved_crtc->mode : nullptr);
    }
    if (o.egl_surface != EGL_NO_SURFACE) eglDestroySurface(context.display(), o.egl_surface);
    if (o.scanned_out != nullptr) gbm_surface_release_buffer(o.surface, o.scanned_out);
    if (o.surface != nullptr) gbm_surface_destroy(o.surface);
    output.reset();
  }

  void lose_output(const std::string& why) {
    log::warn("display: {} lost ({}); waiting for a monitor", output ? output->name : device, why);
    close_output(false);
    next_probe = Clock::now() + kProbeInterval;
  }

  // Waits for the flip event of the frame just queued: the vertical blank.
  bool wait_for_flip() {
    drmEventContext events{};
    events.version = 2;
    events.page_flip_handler = [](int, unsigned, unsigned, unsigned, void* data) {
      *static_cast<bool*>(data) = true;
    };
    while (!flip_done) {
      pollfd p{fd.get(), POLLIN, 0};
      const int ready = poll(&p, 1, kFlipTimeoutMs);
      if (ready < 0 && errno == EINTR) continue;
      if (ready <= 0) return false;
      if (drmHandleEvent(fd.get(), &events) != 0) return false;
    }
    return true;
  }
};

KmsSurface::KmsSurface(const KmsOptions& options) : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.options = options;
  s.fd = open_card(options.device);
  char* name = drmGetDeviceNameFromFd2(s.fd.get());
  s.device = name != nullptr ? name : options.device;
  std::free(name);
  s.gbm.reset(gbm_create_device(s.fd.get()));
  if (!s.gbm) throw error_at(s.device, "cannot create a GBM device on the DRM card");
  auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (get_display == nullptr)
    throw error_at(s.device, "EGL has no eglGetPlatformDisplayEXT (EGL_EXT_platform_base)");
  EGLDisplay display = get_display(EGL_PLATFORM_GBM_KHR, s.gbm.get(), nullptr);
  initialize_display(display, s.device + " (EGL on GBM)");
  s.context = create_gles3_context(display, EGL_WINDOW_BIT, GBM_FORMAT_XRGB8888,
                                   s.device + " (EGL on GBM)");
  const char* extensions = eglQueryString(display, EGL_EXTENSIONS);
  s.surfaceless =
      extensions != nullptr && std::strstr(extensions, "EGL_KHR_surfaceless_context") != nullptr;
  if (!s.probe()) {
    log::warn("display: no monitor connected to {}; waiting for one", s.device);
    s.next_probe = Clock::now() + kProbeInterval;
  }
}

KmsSurface::~KmsSurface() = default;

std::optional<render::FrameTarget> KmsSurface::begin_frame() {
  State& s = *state_;
  const auto now = Clock::now();
  if (s.output && now >= s.next_check) {
    // Unplugged? The cached state (no forced probe: that would read the EDID every second).
    s.next_check = now + kProbeInterval;
    DrmPtr<drmModeConnector> c(drmModeGetConnectorCurrent(s.fd.get(), s.output->connector));
    if (!c || c->connection == DRM_MODE_DISCONNECTED) s.lose_output("connector disconnected");
  }
  if (!s.output && now >= s.next_probe) {
    if (!s.probe()) s.next_probe = now + kProbeInterval;
  }
  if (!s.output) {
    // Keep the context current anyway when EGL allows it (the renderer may free its objects).
    if (s.surfaceless)
      eglMakeCurrent(s.context.display(), EGL_NO_SURFACE, EGL_NO_SURFACE, s.context.get());
    return std::nullopt;
  }
  if (!eglMakeCurrent(s.context.display(), s.output->egl_surface, s.output->egl_surface,
                      s.context.get()))
    throw render::SurfaceLost(s.device + ": " +
                              egl_failure("the GLES context can no longer be made current"));
  return render::FrameTarget{0, s.output->mode.hdisplay, s.output->mode.vdisplay};
}

void KmsSurface::present() {
  State& s = *state_;
  if (!s.output) return;
  State::Output& o = *s.output;
  if (!eglSwapBuffers(s.context.display(), o.egl_surface)) {
    s.lose_output(egl_failure("eglSwapBuffers failed"));
    return;
  }
  gbm_bo* next = gbm_surface_lock_front_buffer(o.surface);
  const std::uint32_t fb = next != nullptr ? framebuffer_of(next) : 0;
  if (fb == 0) {
    if (next != nullptr) gbm_surface_release_buffer(o.surface, next);
    s.lose_output(fmt::format("no framebuffer for the frame: {}", errno_text(errno)));
    return;
  }
  if (!o.crtc_set) {
    // The first frame of this output: set the mode (kmscube's drmModeSetCrtc before its loop).
    if (drmModeSetCrtc(s.fd.get(), o.crtc, fb, 0, 0, &o.connector, 1, &o.mode) != 0) {
      gbm_surface_release_buffer(o.surface, next);
      s.lose_output(fmt::format("cannot set the mode: {}", errno_text(errno)));
      return;
    }
    o.crtc_set = true;
  } else {
    s.flip_done = false;
    if (drmModePageFlip(s.fd.get(), o.crtc, fb, DRM_MODE_PAGE_FLIP_EVENT, &s.flip_done) != 0) {
      gbm_surface_release_buffer(o.surface, next);
      s.lose_output(fmt::format("page flip refused: {}", errno_text(errno)));
      return;
    }
    if (!s.wait_for_flip()) {
      gbm_surface_release_buffer(o.surface, next);
      s.lose_output("no vertical blank within a second");
      return;
    }
  }
  if (o.scanned_out != nullptr) gbm_surface_release_buffer(o.surface, o.scanned_out);
  o.scanned_out = next;
}

std::string KmsSurface::describe() const {
  const State& s = *state_;
  if (!s.output) return fmt::format("{} (KMS): no monitor", s.device);
  return fmt::format("{} {}x{}@{} (KMS on {})", s.output->name, s.output->mode.hdisplay,
                     s.output->mode.vdisplay, s.output->mode.vrefresh, s.device);
}

}  // namespace mimic::display
