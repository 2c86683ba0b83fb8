#pragma once
// The depth-source seam: the daemon and the tools read frames through this interface; the
// libfreenect adapter (platform/kinect, which also replays fakenect dumps through libfreenect's
// own fakenect library) and the dump reader (DumpSource, for offline tools) implement it.
#include <chrono>
#include <string>

#include "firmware/capture/depth_frame.hpp"

namespace mimic::capture {

// The Kinect's front LED, as the daemon uses it to show its state.
enum class Led { off, green, red, yellow, blink_green, blink_red_yellow };

struct SourceEvent {
  enum class Kind {
    frame,     // `frame` holds the next depth frame
    lost,      // the device stopped delivering (unplugged, process_events failed, end of a
               // fakenect dump); the source keeps trying to re-open it, once a second
    found,     // the device is back (frames follow)
    timeout,   // nothing happened within the wait
    finished,  // a finite source (DumpSource) has delivered everything
  };
  Kind kind = Kind::timeout;
  DepthFrame frame;
  std::string detail;  // why a device was lost, which device was found
};

class DepthSource {
 public:
  virtual ~DepthSource() = default;
  // Waits at most `timeout` for the next event; never blocks longer.
  virtual SourceEvent next(std::chrono::milliseconds timeout) = 0;
  // Best effort: sources without an LED ignore it.
  virtual void set_led(Led led) = 0;
  // A human-readable name for logs ("kinect A00364A11093104A", "dump /path").
  virtual std::string describe() const = 0;
};

// Tracks the device clock across its 32-bit wrap (every 71.6 s at 60 MHz).
class DeviceClock {
 public:
  std::uint64_t unwrap_us(std::uint32_t ticks) {
    if (started_ && ticks < last_ && last_ - ticks > 0x80000000u) high_ += 1ULL << 32;
    started_ = true;
    last_ = ticks;
    return static_cast<std::uint64_t>(static_cast<double>(high_ + ticks) / kDeviceTicksPerSecond *
                                      1e6);
  }
  void reset() {
    started_ = false;
    high_ = 0;
    last_ = 0;
  }

 private:
  bool started_ = false;
  std::uint32_t last_ = 0;
  std::uint64_t high_ = 0;
};

}  // namespace mimic::capture
