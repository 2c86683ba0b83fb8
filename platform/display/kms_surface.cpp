#include "platform/display/kms_surface.hpp"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

#include <drm_fourcc.h>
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

// RAII for every libdrm, GBM and EGL handle of this file: each is released by its owner's
// destructor, in the reverse order of making (an output's buffers, then its EGL surface, then its
// GBM surface; the context, then the EGL display, then the GBM device, then the card).
struct DrmFree {
  void operator()(drmModeRes* p) const { drmModeFreeResources(p); }
  void operator()(drmModeConnector* p) const { drmModeFreeConnector(p); }
  void operator()(drmModeEncoder* p) const { drmModeFreeEncoder(p); }
  void operator()(drmModeCrtc* p) const { drmModeFreeCrtc(p); }
  void operator()(drmModePlaneRes* p) const { drmModeFreePlaneResources(p); }
  void operator()(drmModePlane* p) const { drmModeFreePlane(p); }
  void operator()(drmModeObjectProperties* p) const { drmModeFreeObjectProperties(p); }
  void operator()(drmModePropertyRes* p) const { drmModeFreeProperty(p); }
  void operator()(drmModePropertyBlobRes* p) const { drmModeFreePropertyBlob(p); }
  void operator()(gbm_device* p) const { gbm_device_destroy(p); }
  void operator()(gbm_surface* p) const { gbm_surface_destroy(p); }
  void operator()(char* p) const { std::free(p); }  // drmGetDeviceNameFromFd2's string
};
template <typename T>
using DrmPtr = std::unique_ptr<T, DrmFree>;

// drmGetDevices2's list, freed with drmFreeDevices.
struct DrmDevices {
  drmDevicePtr list[64] = {};
  int count = 0;
  DrmDevices() : count(drmGetDevices2(0, list, 64)) {}
  DrmDevices(const DrmDevices&) = delete;
  DrmDevices& operator=(const DrmDevices&) = delete;
  ~DrmDevices() {
    if (count > 0) drmFreeDevices(list, count);
  }
};

// An EGL display this surface initialized: terminated when it goes (it belongs to our GBM device
// alone, unlike the surfaceless platform's, which the whole process shares).
class EglDisplayOwner {
 public:
  EglDisplayOwner() = default;
  explicit EglDisplayOwner(EGLDisplay display) : display_(display) {}
  EglDisplayOwner(EglDisplayOwner&& other) noexcept
      : display_(std::exchange(other.display_, EGL_NO_DISPLAY)) {}
  EglDisplayOwner& operator=(EglDisplayOwner&& other) noexcept {
    if (this != &other) {
      terminate();
      display_ = std::exchange(other.display_, EGL_NO_DISPLAY);
    }
    return *this;
  }
  EglDisplayOwner(const EglDisplayOwner&) = delete;
  EglDisplayOwner& operator=(const EglDisplayOwner&) = delete;
  ~EglDisplayOwner() { terminate(); }
  EGLDisplay get() const { return display_; }

 private:
  void terminate() {
    if (display_ != EGL_NO_DISPLAY) eglTerminate(display_);
    display_ = EGL_NO_DISPLAY;
  }
  EGLDisplay display_ = EGL_NO_DISPLAY;
};

// An EGL window surface, destroyed with its owner.
class EglWindowSurface {
 public:
  EglWindowSurface(EGLDisplay display, EGLSurface surface) : display_(display), surface_(surface) {}
  EglWindowSurface(const EglWindowSurface&) = delete;
  EglWindowSurface& operator=(const EglWindowSurface&) = delete;
  ~EglWindowSurface() {
    if (surface_ != EGL_NO_SURFACE) eglDestroySurface(display_, surface_);
  }
  EGLSurface get() const { return surface_; }

 private:
  EGLDisplay display_;
  EGLSurface surface_;
};

// A GBM buffer locked for scan-out (gbm_surface_lock_front_buffer), given back to its surface
// when its owner goes. Movable: the frame's buffer becomes the one on screen.
class LockedBuffer {
 public:
  LockedBuffer() = default;
  LockedBuffer(gbm_surface* surface, gbm_bo* bo) : surface_(surface), bo_(bo) {}
  LockedBuffer(LockedBuffer&& other) noexcept
      : surface_(std::exchange(other.surface_, nullptr)), bo_(std::exchange(other.bo_, nullptr)) {}
  LockedBuffer& operator=(LockedBuffer&& other) noexcept {
    if (this != &other) {
      release();
      surface_ = std::exchange(other.surface_, nullptr);
      bo_ = std::exchange(other.bo_, nullptr);
    }
    return *this;
  }
  LockedBuffer(const LockedBuffer&) = delete;
  LockedBuffer& operator=(const LockedBuffer&) = delete;
  ~LockedBuffer() { release(); }
  gbm_bo* get() const { return bo_; }

 private:
  void release() {
    if (bo_ != nullptr) gbm_surface_release_buffer(surface_, bo_);
    bo_ = nullptr;
  }
  gbm_surface* surface_ = nullptr;
  gbm_bo* bo_ = nullptr;
};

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
  const DrmDevices devices;
  const int count = devices.count;
  std::string tried;
  Fd found;
  for (int i = 0; i < count && found.get() < 0; ++i) {
    if ((devices.list[i]->available_nodes & (1 << DRM_NODE_PRIMARY)) == 0) continue;
    const char* node = devices.list[i]->nodes[DRM_NODE_PRIMARY];
    Fd fd(open(node, O_RDWR | O_CLOEXEC));
    DrmPtr<drmModeRes> resources(fd.get() >= 0 ? drmModeGetResources(fd.get()) : nullptr);
    if (resources) {
      found = std::move(fd);
    } else {
      tried += fmt::format(" {} ({})", node, errno_text(errno));
    }
  }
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

// With the buffer's format modifier and its planes first (drmModeAddFB2WithModifiers, as
// kmscube's drm_fb_get_from_bo), then without: a driver that takes no modifiers still gets the
// buffer's first plane as a linear framebuffer.
std::uint32_t framebuffer_of(gbm_bo* bo) {
  if (void* data = gbm_bo_get_user_data(bo))
    return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(data));
  const int fd = gbm_device_get_fd(gbm_bo_get_device(bo));
  const std::uint32_t width = gbm_bo_get_width(bo), height = gbm_bo_get_height(bo),
                      format = gbm_bo_get_format(bo);
  std::uint32_t fb = 0;
  const std::uint64_t modifier = gbm_bo_get_modifier(bo);
  const int planes = gbm_bo_get_plane_count(bo);
  bool added = false;
  if (modifier != DRM_FORMAT_MOD_INVALID && planes >= 1 && planes <= 4) {
    std::uint32_t handles[4] = {}, strides[4] = {}, offsets[4] = {};
    std::uint64_t modifiers[4] = {};
    for (int p = 0; p < planes; ++p) {
      handles[p] = gbm_bo_get_handle_for_plane(bo, p).u32;
      strides[p] = gbm_bo_get_stride_for_plane(bo, p);
      offsets[p] = gbm_bo_get_offset(bo, p);
      modifiers[p] = modifier;
    }
    added = drmModeAddFB2WithModifiers(fd, width, height, format, handles, strides, offsets,
                                       modifiers, &fb, DRM_MODE_FB_MODIFIERS) == 0;
  }
  if (!added) {
    const std::uint32_t handles[4] = {gbm_bo_get_handle(bo).u32, 0, 0, 0};
    const std::uint32_t strides[4] = {gbm_bo_get_stride(bo), 0, 0, 0};
    const std::uint32_t offsets[4] = {0, 0, 0, 0};
    if (drmModeAddFB2(fd, width, height, format, handles, strides, offsets, &fb, 0) != 0) return 0;
  }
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

// The format modifiers the primary plane of CRTC `crtc_index` scans `format` out with (its
// IN_FORMATS property); empty when the driver does not say (then the surface is made without).
std::vector<std::uint64_t> primary_plane_modifiers(int fd, int crtc_index, std::uint32_t format) {
  if (drmSetClientCap(fd, DRM_CLIENT_CAP_UNIVERSAL_PLANES, 1) != 0) return {};
  DrmPtr<drmModePlaneRes> planes(drmModeGetPlaneResources(fd));
  if (!planes) return {};
  for (std::uint32_t i = 0; i < planes->count_planes; ++i) {
    DrmPtr<drmModePlane> plane(drmModeGetPlane(fd, planes->planes[i]));
    if (!plane || (plane->possible_crtcs & (1u << crtc_index)) == 0) continue;
    DrmPtr<drmModeObjectProperties> properties(
        drmModeObjectGetProperties(fd, plane->plane_id, DRM_MODE_OBJECT_PLANE));
    if (!properties) continue;
    bool primary = false;
    std::uint32_t in_formats = 0;
    for (std::uint32_t k = 0; k < properties->count_props; ++k) {
      DrmPtr<drmModePropertyRes> property(drmModeGetProperty(fd, properties->props[k]));
      if (!property) continue;
      const std::string_view name(property->name);
      if (name == "type") primary = properties->prop_values[k] == DRM_PLANE_TYPE_PRIMARY;
      if (name == "IN_FORMATS") in_formats = static_cast<std::uint32_t>(properties->prop_values[k]);
    }
    if (!primary) continue;
    if (in_formats == 0) return {};
    DrmPtr<drmModePropertyBlobRes> blob(drmModeGetPropertyBlob(fd, in_formats));
    if (!blob) return {};
    return scanout_modifiers(std::span(static_cast<const std::byte*>(blob->data), blob->length),
                             format);
  }
  return {};
}

}  // namespace

std::vector<std::uint64_t> scanout_modifiers(std::span<const std::byte> blob,
                                             std::uint32_t format) {
  // libdrm's iterator trusts the blob's counts and offsets: check them against its length first.
  drm_format_modifier_blob header{};
  if (blob.size() < sizeof header) return {};
  std::memcpy(&header, blob.data(), sizeof header);
  const auto fits = [&](std::uint64_t offset, std::uint64_t count, std::uint64_t size) {
    return offset <= blob.size() && count <= (blob.size() - offset) / size;
  };
  if (header.version != FORMAT_BLOB_CURRENT ||
      !fits(header.formats_offset, header.count_formats, sizeof(std::uint32_t)) ||
      !fits(header.modifiers_offset, header.count_modifiers, sizeof(drm_format_modifier)))
    return {};
  // The iterator reads the blob in place: aligned copy for the 64-bit fields.
  std::vector<std::uint64_t> aligned((blob.size() + 7) / 8);
  std::memcpy(aligned.data(), blob.data(), blob.size());
  drmModePropertyBlobRes res{};
  res.length = static_cast<std::uint32_t>(blob.size());
  res.data = aligned.data();
  std::vector<std::uint64_t> modifiers;
  drmModeFormatModifierIterator it{};
  while (drmModeFormatModifierBlobIterNext(&res, &it)) {
    if (it.fmt == format && it.mod != DRM_FORMAT_MOD_INVALID) modifiers.push_back(it.mod);
  }
  return modifiers;
}

struct KmsSurface::State {
  KmsOptions options;
  std::string device;
  // Declared in the order they are made: destroyed in reverse.
  Fd fd;
  DrmPtr<gbm_device> gbm;
  EglDisplayOwner display;
  EglContext context;
  bool surfaceless = false;  // EGL_KHR_surfaceless_context: current without an output

  // The output (a connected connector and the CRTC driving it); torn down on unplug. Its members
  // are declared in the order they are made, so that they are released in reverse: the buffer on
  // screen, the EGL surface, then the GBM surface they belong to.
  struct Output {
    std::uint32_t connector = 0;
    std::uint32_t crtc = 0;
    drmModeModeInfo mode{};
    std::string name;
    DrmPtr<drmModeCrtc> saved_crtc;  // what was on the CRTC before us, restored at the end
    DrmPtr<gbm_surface> surface;
    std::optional<EglWindowSurface> egl_surface;
    LockedBuffer scanned_out;  // the buffer on screen, released after the next flip
    bool crtc_set = false;
  };
  std::optional<Output> output;
  Clock::time_point next_probe{};
  Clock::time_point next_check{};

  bool flip_done = false;  // set by the page flip event; a member, as a late event may come

  ~State() { close_output(true); }

  // Finds a connected connector and makes it the output. False when none is connected or the
  // one found cannot be used yet (said in the log; probed again later). SurfaceLost when the
  // card itself is gone.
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
      const auto pick = static_cast<std::size_t>(chosen);
      if (options.width > 0 &&
          (modes[pick].width != options.width || modes[pick].height != options.height))
        log::warn("display: {} offers no {}x{} mode, using {}x{}", name, options.width,
                  options.height, modes[pick].width, modes[pick].height);
      int crtc_index = 0;
      while (crtc_index < resources->count_crtcs && resources->crtcs[crtc_index] != crtc)
        ++crtc_index;
      return open_output(connector->connector_id, crtc, crtc_index, connector->modes[chosen], name);
    }
    return false;
  }

  // The scan-out surface: with the modifiers the primary plane takes for our format first, then
  // without (kmscube's init_gbm: a driver or plane without modifier support gets an implicit
  // layout).
  DrmPtr<gbm_surface> scanout_surface(int crtc_index, const drmModeModeInfo& mode) {
    const std::vector<std::uint64_t> modifiers =
        primary_plane_modifiers(fd.get(), crtc_index, GBM_FORMAT_XRGB8888);
    constexpr std::uint32_t kUse = GBM_BO_USE_SCANOUT | GBM_BO_USE_RENDERING;
    if (!modifiers.empty()) {
      DrmPtr<gbm_surface> surface(gbm_surface_create_with_modifiers2(
          gbm.get(), mode.hdisplay, mode.vdisplay, GBM_FORMAT_XRGB8888, modifiers.data(),
          static_cast<unsigned>(modifiers.size()), kUse));
      if (surface) return surface;
      log::debug("display: no GBM surface with the plane's {} modifiers, trying without",
                 modifiers.size());
    }
    return DrmPtr<gbm_surface>(
        gbm_surface_create(gbm.get(), mode.hdisplay, mode.vdisplay, GBM_FORMAT_XRGB8888, kUse));
  }

  // Makes the output; false (said in the log) when its surfaces cannot be made.
  bool open_output(std::uint32_t connector, std::uint32_t crtc, int crtc_index,
                   const drmModeModeInfo& mode, const std::string& name) {
    Output& o = output.emplace();  // made in place: its handles are not movable
    o.connector = connector;
    o.crtc = crtc;
    o.mode = mode;
    o.name = name;
    o.saved_crtc.reset(drmModeGetCrtc(fd.get(), crtc));
    o.surface = scanout_surface(crtc_index, mode);
    if (!o.surface) {
      log::warn("display: cannot create a {}x{} GBM scan-out surface for {}", mode.hdisplay,
                mode.vdisplay, name);
      output.reset();
      return false;
    }
    const EGLSurface egl =
        eglCreateWindowSurface(context.display(), context.config(),
                               reinterpret_cast<EGLNativeWindowType>(o.surface.get()), nullptr);
    if (egl == EGL_NO_SURFACE) {
      log::warn("display: {}",
                egl_failure(fmt::format("cannot make an EGL window surface on {}", name)));
      output.reset();
      return false;
    }
    o.egl_surface.emplace(context.display(), egl);
    log::info("display: {} {}x{}@{} on {}", name, mode.hdisplay, mode.vdisplay, mode.vrefresh,
              device);
    next_check = Clock::now() + kProbeInterval;
    return true;
  }

  // Drops the output: after an unplug or a failed flip (the context stays), or at the end
  // (restore: put back what the CRTC showed before). Its handles go with it (Output's members).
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
  const DrmPtr<char> name(drmGetDeviceNameFromFd2(s.fd.get()));
  s.device = name ? name.get() : options.device;
  s.gbm.reset(gbm_create_device(s.fd.get()));
  if (!s.gbm) throw error_at(s.device, "cannot create a GBM device on the DRM card");
  auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (get_display == nullptr)
    throw error_at(s.device, "EGL has no eglGetPlatformDisplayEXT (EGL_EXT_platform_base)");
  const EGLDisplay display = get_display(EGL_PLATFORM_GBM_KHR, s.gbm.get(), nullptr);
  initialize_display(display, s.device + " (EGL on GBM)");
  s.display = EglDisplayOwner(display);
  s.context = create_gles3_context(display, EGL_WINDOW_BIT, GBM_FORMAT_XRGB8888,
                                   s.device + " (EGL on GBM)");
  s.surfaceless = has_extension(display, "EGL_KHR_surfaceless_context");
  if (!s.probe()) {
    log::warn("display: no usable monitor on {}; waiting for one", s.device);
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
  if (s.output && !eglMakeCurrent(s.context.display(), s.output->egl_surface->get(),
                                  s.output->egl_surface->get(), s.context.get())) {
    const EGLint code = eglGetError();
    if (code == EGL_CONTEXT_LOST)
      throw render::SurfaceLost(s.device + ": the GLES context is lost (EGL_CONTEXT_LOST)");
    // The window surface went with its monitor: the output is lost, not the surface.
    s.lose_output(fmt::format("its EGL surface cannot be made current ({})", egl_error_name(code)));
  }
  if (!s.output) {
    // Keep the context current anyway when EGL allows it (the renderer may free its objects).
    if (s.surfaceless)
      eglMakeCurrent(s.context.display(), EGL_NO_SURFACE, EGL_NO_SURFACE, s.context.get());
    return std::nullopt;
  }
  return render::FrameTarget{0, s.output->mode.hdisplay, s.output->mode.vdisplay};
}

void KmsSurface::present() {
  State& s = *state_;
  if (!s.output) return;
  State::Output& o = *s.output;
  if (!eglSwapBuffers(s.context.display(), o.egl_surface->get())) {
    s.lose_output(egl_failure("eglSwapBuffers failed"));
    return;
  }
  LockedBuffer next(o.surface.get(), gbm_surface_lock_front_buffer(o.surface.get()));
  // Shows `next`; the reason when it cannot (then the output is lost: the monitor went away).
  const auto show = [&]() -> std::optional<std::string> {
    const std::uint32_t fb = next.get() != nullptr ? framebuffer_of(next.get()) : 0;
    if (fb == 0) return fmt::format("no framebuffer for the frame: {}", errno_text(errno));
    if (!o.crtc_set) {
      // The first frame of this output: set the mode (kmscube's drmModeSetCrtc before its loop).
      if (drmModeSetCrtc(s.fd.get(), o.crtc, fb, 0, 0, &o.connector, 1, &o.mode) != 0)
        return fmt::format("cannot set the mode: {}", errno_text(errno));
      o.crtc_set = true;
      return std::nullopt;
    }
    s.flip_done = false;
    if (drmModePageFlip(s.fd.get(), o.crtc, fb, DRM_MODE_PAGE_FLIP_EVENT, &s.flip_done) != 0)
      return fmt::format("page flip refused: {}", errno_text(errno));
    if (!s.wait_for_flip()) return std::string("no vertical blank within a second");
    return std::nullopt;
  };
  if (const std::optional<std::string> failure = show()) {
    next = LockedBuffer();  // back to its surface before the output (and the surface) goes
    s.lose_output(*failure);
    return;
  }
  o.scanned_out = std::move(next);  // the buffer shown before goes back to the surface
}

std::string KmsSurface::describe() const {
  const State& s = *state_;
  if (!s.output) return fmt::format("{} (KMS): no monitor", s.device);
  return fmt::format("{} {}x{}@{} (KMS on {})", s.output->name, s.output->mode.hdisplay,
                     s.output->mode.vdisplay, s.output->mode.vrefresh, s.device);
}

}  // namespace mimic::display
