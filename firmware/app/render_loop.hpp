#pragma once
// mimicd's render thread: owns the display (GBM/KMS on the board, the offscreen surface for runs
// to look at) and the renderer, draws the newest frame packet with its overlays (the installer
// view in a corner, the attract hint), and presents it (a page flip on vsync on the board). A
// display that is missing or goes away is retried with back-off, said once per change of state;
// frames go on being made meanwhile. With config [display] frames_dir, every Nth frame is also
// written there as a PNG, listed in frames.csv (file, presented, sequence, character, preset,
// mode, from_depth, time_ms: when it was presented, in milliseconds after the first frame was;
// the daemon says READY and opens the buttons just after that first frame).
#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "firmware/app/frame_packet.hpp"
#include "firmware/app/latest_slot.hpp"
#include "firmware/app/run_stats.hpp"
#include "firmware/app/text_image.hpp"
#include "firmware/config/config.hpp"
#include "firmware/render/surface.hpp"

namespace mimic::app {

class RenderLoop {
 public:
  // latency: a frame's arrival to its submission (ms); render: the renderer's own time a frame
  // (ms; with llvmpipe, its raster time).
  // stall_after: fault injection for the watchdog's test (MIMIC_STALL=render:SECONDS): the
  // thread stops moving this long after its first frame was shown (when the daemon says READY
  // and the watchdog starts), however long the display took to open; < 0: never.
  RenderLoop(const config::Display& display, LatestSlot<FramePacket>& packets, Samples& latency,
             Samples& render, double stall_after = -1);
  ~RenderLoop();
  RenderLoop(const RenderLoop&) = delete;
  RenderLoop& operator=(const RenderLoop&) = delete;

  void start();
  void stop();  // joins

  const Heartbeat& heartbeat() const { return heartbeat_; }
  bool display_present() const { return display_present_.load(); }
  // True once the thread found no display to show on (an open that failed, or a card without a
  // monitor), false again from the next frame shown; false while the first open is under way.
  bool display_missing() const { return display_missing_.load(); }
  std::uint64_t presented() const { return presented_.load(); }
  // The character_key of the last frame presented (the kiosk is switching until it is the
  // pipeline's).
  std::uint64_t presented_key() const { return presented_key_.load(); }
  // Frames presented a second, over the last second or so.
  double fps() const;
  // Why the thread gave up (an error no retry mends: no GLES 3, a shader that does not build);
  // empty while it runs.
  std::string failure() const;

 private:
  void run();
  std::unique_ptr<render::Surface> open_surface();
  bool wait(std::chrono::milliseconds how_long);  // false: stopping

  config::Display display_;
  LatestSlot<FramePacket>& packets_;
  Samples& latency_;
  Samples& render_;
  double stall_after_ = -1;
  Heartbeat heartbeat_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> display_present_{false};
  std::atomic<bool> display_missing_{false};
  std::atomic<std::uint64_t> presented_{0};
  std::atomic<std::uint64_t> presented_key_{0};
  mutable std::mutex mutex_;
  std::string failure_;
  std::chrono::steady_clock::time_point fps_since_{};
  std::uint64_t fps_frames_ = 0;
  double fps_ = 0;
  TextImage hint_;
  std::uint64_t written_ = 0;
  std::thread thread_;
};

}  // namespace mimic::app
