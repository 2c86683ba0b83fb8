#pragma once
// The board's display platform: OpenGL ES 3.0 through EGL on GBM, scanned out with DRM/KMS page
// flips, as kmscube does it (drm-common.c, drm-legacy.c: open the card, find a connected
// connector, its mode, a CRTC its encoder can drive; a GBM surface of scan-out buffers; set the
// CRTC on the first frame, then one page flip a frame, waiting for the flip event: vsync).
//
// A monitor unplugged and plugged back: the output is torn down (its GBM surface and EGL window
// surface; the GLES context and with it the renderer's objects stay) when a flip fails or the
// connector reads disconnected (checked about once a second, no forced probe), begin_frame then
// returns nullopt, and the connectors are probed again about once a second until one is
// connected; the next frame sets its mode. Only the device itself going away (the card node
// gone, the context lost) is SurfaceLost.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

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

class KmsSurface final : public render::Surface {
 public:
  // Opens the card and its first output. Throws mimic::Error with what is missing: no
  // /dev/dri card (or the named one cannot be opened), not a mode-setting device, no GBM or
  // EGL on it, no OpenGL ES 3. A card with no monitor connected is fine: frames wait for one.
  explicit KmsSurface(const KmsOptions& options = {});
  ~KmsSurface() override;
  KmsSurface(const KmsSurface&) = delete;
  KmsSurface& operator=(const KmsSurface&) = delete;

  std::optional<render::FrameTarget> begin_frame() override;
  // eglSwapBuffers, then the first frame of an output sets its CRTC, every later one queues a
  // page flip and waits for it (the vertical blank); the buffer scanned out before is released.
  void present() override;
  std::string describe() const override;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace mimic::display
