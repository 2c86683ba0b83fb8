#pragma once
// What mimicd's pipeline thread hands its render thread for one frame (through a LatestSlot):
// the character to draw and its T transforms, the kiosk's state, the installer view's picture,
// and when the depth frame behind it arrived. Every buffer is sized once at start, so filling a
// packet allocates nothing.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <vector>

#include "firmware/app/kiosk.hpp"
#include "firmware/render/renderer.hpp"

namespace mimic::app {

struct FramePacket {
  // Keeps alive what `character` points into (the scene with its mapped caches) while it is
  // drawn, even after a reload replaced it.
  std::shared_ptr<const void> keep;
  std::uint64_t character_key = 0;  // changes whenever the character to draw changes
  render::Character character;
  render::Look look;
  std::vector<float> transforms;  // T by 12 of that character (capacity: the largest T)

  KioskMode mode = KioskMode::attract;
  bool kinect_present = false;

  // The installer view: the depth image with the fitted skeleton and a caption, RGB.
  bool installer_view = false;
  int overlay_width = 0, overlay_height = 0;
  std::vector<std::uint8_t> overlay_rgb;  // capacity: the full-size image
  std::uint64_t overlay_version = 0;

  // Latency: the depth frame's arrival (none for a frame the pipeline clocked itself, with no
  // new depth frame: nobody to follow, no Kinect).
  bool from_depth = false;
  std::chrono::steady_clock::time_point arrival{};
  // The frame thread's stages for that depth frame, so the render thread can tell where a
  // frame's latency went: taken from the Kinect adapter's queue, fitted (tracking), and
  // published after filter, retarget and solve (motion + deform).
  std::chrono::steady_clock::time_point picked{}, tracked{}, published{};
  // The last depth frame fitted (numbered from 0; 0 also before the first): the one a pose held
  // between depth frames comes from too, so frames.csv tells what each frame shows even when the
  // render, drawing only the newest packet, skipped the one that brought the depth frame.
  std::uint64_t sequence = 0;
  int character_index = 0, preset_index = 0;
};

// A thread's sign of life for the watchdog: bumped every turn of its loop.
struct Heartbeat {
  std::atomic<std::uint64_t> beats{0};
  void beat() { beats.fetch_add(1, std::memory_order_relaxed); }
  std::uint64_t read() const { return beats.load(std::memory_order_relaxed); }
};

}  // namespace mimic::app
