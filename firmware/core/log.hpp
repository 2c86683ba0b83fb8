#pragma once
// The one logger of mimic: leveled lines on stderr. Under systemd (JOURNAL_STREAM set) each line
// carries an sd-daemon "<N>" priority prefix so journald files it at the right level.
#include <string_view>

#include <fmt/format.h>

namespace mimic::log {

enum class Level { debug = 7, info = 6, warning = 4, error = 3 };

void set_threshold(Level level);
Level threshold();
void write(Level level, std::string_view message);

template <typename... Args>
void debug(fmt::format_string<Args...> f, Args&&... a) {
  if (threshold() >= Level::debug) write(Level::debug, fmt::format(f, std::forward<Args>(a)...));
}
template <typename... Args>
void info(fmt::format_string<Args...> f, Args&&... a) {
  if (threshold() >= Level::info) write(Level::info, fmt::format(f, std::forward<Args>(a)...));
}
template <typename... Args>
void warn(fmt::format_string<Args...> f, Args&&... a) {
  write(Level::warning, fmt::format(f, std::forward<Args>(a)...));
}
template <typename... Args>
void error(fmt::format_string<Args...> f, Args&&... a) {
  write(Level::error, fmt::format(f, std::forward<Args>(a)...));
}

}  // namespace mimic::log
