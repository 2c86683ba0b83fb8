#pragma once
// systemd's service protocol for mimicd (sd_notify(3)), the one place libsystemd is used: READY
// once the kiosk shows a character, a STATUS line, WATCHDOG pings, RELOADING and STOPPING, and
// EXTEND_TIMEOUT while caches are baked at start. Without NOTIFY_SOCKET (not started by systemd)
// every call does nothing, so the daemon runs the same by hand.
#include <chrono>
#include <optional>
#include <string_view>

namespace mimic::system {

class ServiceNotify {
 public:
  // Reads NOTIFY_SOCKET and WATCHDOG_USEC / WATCHDOG_PID once.
  ServiceNotify();

  bool enabled() const { return enabled_; }
  // The watchdog's period when systemd asked for pings (WatchdogSec=); ping at half of it.
  std::optional<std::chrono::microseconds> watchdog_interval() const { return watchdog_; }

  void ready(std::string_view status) const;
  void status(std::string_view status) const;
  void watchdog() const;
  // A hang detected by the daemon itself: systemd acts as if the watchdog timed out.
  void watchdog_trigger(std::string_view why) const;
  void reloading() const;
  void stopping() const;
  // Start-up takes longer (a cache is being baked): systemd waits this much more from now.
  void extend_timeout(std::chrono::microseconds more) const;

 private:
  void send(std::string_view message) const;
  bool enabled_ = false;
  std::optional<std::chrono::microseconds> watchdog_;
};

}  // namespace mimic::system
