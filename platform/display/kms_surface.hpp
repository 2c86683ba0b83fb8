#pragma once
// The board's display platform: OpenGL ES 3.0 through EGL on GBM, scanned out with DRM/KMS page
// flips, as kmscube does it (drm-common.c, drm-legacy.c: open the card, find a connected
// connector, its mode, a CRTC its encoder can drive; a GBM surface of scan-out buffers; set the
// CRTC on the first frame, then one page flip a frame, waiting for the flip event: vsync).
//
// The scan-out surface is made with the format modifiers the CRTC's primary plane lists for
// XRGB8888 (its IN_FORMATS), and without when that fails or the driver lists none; each buffer's
// framebuffer likewise (drmModeAddFB2WithModifiers, then drmModeAddFB2), as kmscube does.
//
// What begin_frame reports is render/surface.hpp's contract. Here: a monitor unplugged (the
// connector reads disconnected, checked about once a second without a forced probe; or a swap, a
// mode set or a flip fails), not plugged in yet, or plugged back but not usable yet, is nullopt,
// never an exception. The output is torn down then (its GBM surface, EGL window surface and
// buffers; the GLES context and with it the renderer's objects stay), the connectors are probed
// again about once a second, and the first frame on a monitor that is back sets its mode. Only
// the card itself going away (its node gone) or the context lost is SurfaceLost.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "firmware/render/surface.hpp"

namespace mimic::display {

struct KmsOptions {
  // The card node ("/dev/dri/card0"); empty: the first /dev/dri/card* that can do mode setting.
  std::string device;
  // The mode to use when the connector offers it (config [display] width/height/fps); 0: the
  // connector's preferred mode (else its largest).
  int width = 0;
  int height = 0;
  int refresh_hz = 0;  // 0: any refresh at that size
  // A connector by name ("HDMI-A-1"); empty: the first connected one.
  std::string connector;
};

// The mode-choice rule, apart from any device so it can be tested here:
//   modes   what the connector offers (width, height, refresh, preferred flag)
// Returns the index of the mode to use, or -1 when there is none.
struct ModeInfo {
  int width = 0;
  int height = 0;
  int refresh_hz = 0;
  bool preferred = false;
};
int choose_mode(const ModeInfo* modes, int count, const KmsOptions& options);

// The modifiers a plane's IN_FORMATS property blob (struct drm_format_modifier_blob, read as the
// kernel hands it over) lists for the DRM fourcc `format`, in the blob's order, without
// DRM_FORMAT_MOD_INVALID. Empty for a blob that is not of version 1 or whose counts and offsets
// do not fit its length (then the surface is made without modifiers).
std::vector<std::uint64_t> scanout_modifiers(std::span<const std::byte> blob, std::uint32_t format);

class KmsSurface final : public render::Surface {
 public:
  // Opens the card and its first output. Throws mimic::Error with what is missing: no
  // /dev/dri card (or the named one cannot be opened), not a mode-setting device, no GBM or
  // EGL on it, no OpenGL ES 3. A card with no usable monitor is fine: frames wait for one.
  explicit KmsSurface(const KmsOptions& options = {});
  ~KmsSurface() override;
  KmsSurface(const KmsSurface&) = delete;
  KmsSurface& operator=(const KmsSurface&) = delete;

  std::optional<render::FrameTarget> begin_frame() override;
  // eglSwapBuffers, then the first frame of an output sets its CRTC, every later one queues a
  // page flip and waits for it (the vertical blank); the buffer scanned out before is released.
  // Throws nothing: a failure loses the output (the next begin_frame returns nullopt).
  void present() override;
  std::string describe() const override;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace mimic::display
