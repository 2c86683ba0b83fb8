#include "platform/system/service_notify.hpp"

#include <systemd/sd-daemon.h>

#include <cstdlib>
#include <string>

#include <fmt/format.h>

#include "firmware/core/log.hpp"

namespace mimic::system {

ServiceNotify::ServiceNotify() {
  const char* socket = std::getenv("NOTIFY_SOCKET");
  enabled_ = socket && *socket;
  std::uint64_t usec = 0;
  if (sd_watchdog_enabled(0, &usec) > 0 && usec > 0)
    watchdog_ = std::chrono::microseconds(static_cast<std::int64_t>(usec));
}

void ServiceNotify::send(std::string_view message) const {
  if (!enabled_) return;
  const std::string text(message);
  // A failed notification is worth a debug line, no more: the service manager may be gone
  // (shutdown) and the kiosk keeps running either way.
  if (const int rc = sd_notify(0, text.c_str()); rc < 0)
    log::debug("sd_notify failed ({}): {}", rc, text);
}

namespace {
// A STATUS= value is one line: newlines would end it early.
std::string one_line(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    if (c == '\n' || c == '\r') c = ' ';
  return out;
}
}  // namespace

void ServiceNotify::ready(std::string_view status) const {
  send(fmt::format("READY=1\nSTATUS={}", one_line(status)));
}

void ServiceNotify::status(std::string_view status) const {
  send(fmt::format("STATUS={}", one_line(status)));
}

void ServiceNotify::watchdog() const {
  send("WATCHDOG=1");
}

void ServiceNotify::watchdog_trigger(std::string_view why) const {
  send(fmt::format("WATCHDOG=trigger\nSTATUS={}", one_line(why)));
}

void ServiceNotify::reloading() const {
  send("RELOADING=1");
}

void ServiceNotify::stopping() const {
  send("STOPPING=1");
}

void ServiceNotify::extend_timeout(std::chrono::microseconds more) const {
  send(fmt::format("EXTEND_TIMEOUT_USEC={}", more.count()));
}

}  // namespace mimic::system
