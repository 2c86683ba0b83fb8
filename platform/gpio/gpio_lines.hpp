#pragma once
// The buttons' GPIO lines through libgpiod 1.6 (the v1 C API Debian 12 ships): opens a chip by
// name, path, label or number, requests the button lines for both-edge events (with the active-low
// and bias flags, so the kernel reports "pressed" as a rising edge) and an optional LED line as an
// output, and hands out edges with the kernel's timestamps. The button logic is firmware/app's.
//
// Tested like the Kinect: a stand-in libgpiod.so.2 with the same C API (platform/gpio/standin)
// is put first on LD_LIBRARY_PATH and replays a scripted sequence of edges; this code is the
// production code either way.
#include <chrono>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "firmware/core/error.hpp"

namespace mimic::gpio {

enum class Bias { as_is, disable, pull_up, pull_down };

struct GpioOptions {
  std::string chip = "gpiochip0";  // "gpiochip0", "/dev/gpiochip0", a label or a number
  std::vector<int> lines;          // the button lines (offsets on the chip)
  bool active_low = true;          // pressed = the line reads low
  Bias bias = Bias::pull_up;
  int led_line = -1;  // an output line for the status LED; -1: none
  bool led_active_low = false;
  std::string consumer = "mimicd";  // as the kernel shows it (gpioinfo)
};

// Why the lines cannot be had: the chip is not there, or a line is taken (errno ENOENT, EBUSY,
// EACCES, ...). The message says which chip, which line, and who holds it when the kernel says.
class GpioUnavailable : public Error {
 public:
  GpioUnavailable(const std::string& what, int error_number) : Error(what), errno_(error_number) {}
  int error_number() const { return errno_; }

 private:
  int errno_ = 0;
};

struct LineEdge {
  int line = 0;
  bool active = false;       // pressed (after active_low)
  std::int64_t time_ns = 0;  // the kernel's timestamp (CLOCK_MONOTONIC)
};

class GpioLines {
 public:
  // Opens the chip and requests every line. Throws GpioUnavailable.
  explicit GpioLines(const GpioOptions& options);
  ~GpioLines();
  GpioLines(const GpioLines&) = delete;
  GpioLines& operator=(const GpioLines&) = delete;

  // A button line's level now (pressed = true), for the decoder's start.
  bool active(int line) const;

  // Waits at most `timeout` for edges on the button lines and stores them in `out` in time order;
  // returns how many (0: none came). Throws GpioUnavailable when the chip went away.
  std::size_t wait(std::chrono::milliseconds timeout, std::span<LineEdge> out);

  // The LED line (nothing when there is none).
  void set_led(bool on);

  // "gpiochip0 [pinctrl-bcm2711] lines 17, 27, 22, LED 18"
  std::string describe() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace mimic::gpio
