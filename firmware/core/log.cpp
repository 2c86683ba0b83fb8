#include "firmware/core/log.hpp"

#include <cstdio>
#include <cstdlib>
#include <mutex>

namespace mimic::log {
namespace {
// The daemon's logger state; the only global of the logging module, set once at start-up.
Level g_threshold = Level::info;
std::mutex g_mutex;

bool under_journal() {
  static const bool journal = std::getenv("JOURNAL_STREAM") != nullptr;
  return journal;
}

const char* label(Level level) {
  switch (level) {
    case Level::debug:
      return "debug";
    case Level::info:
      return "info";
    case Level::warning:
      return "warning";
    case Level::error:
      return "error";
  }
  return "?";
}
}  // namespace

void set_threshold(Level level) {
  g_threshold = level;
}
Level threshold() {
  return g_threshold;
}

void write(Level level, std::string_view message) {
  if (level > g_threshold) return;
  std::lock_guard lock(g_mutex);
  if (under_journal()) {
    std::fprintf(stderr, "<%d>%.*s\n", static_cast<int>(level), static_cast<int>(message.size()),
                 message.data());
  } else {
    std::fprintf(stderr, "%s: %.*s\n", label(level), static_cast<int>(message.size()),
                 message.data());
  }
}

}  // namespace mimic::log
