#pragma once
// libusb hot-plug notification for the Kinect's camera (045e:02ae), where the platform has it.
// poll() dispatches pending notifications without blocking; the callbacks run inside poll().
#include <functional>
#include <memory>

namespace mimic::kinect {

class UsbHotplug {
 public:
  using Callback = std::function<void(bool arrived)>;
  // Registers for arrivals and departures; available() is false when libusb or the platform
  // has no hot-plug support (then the caller polls by re-opening).
  explicit UsbHotplug(Callback callback);
  ~UsbHotplug();
  UsbHotplug(const UsbHotplug&) = delete;
  UsbHotplug& operator=(const UsbHotplug&) = delete;
  bool available() const { return registered_; }
  void poll();

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
  bool registered_ = false;
};

}  // namespace mimic::kinect
