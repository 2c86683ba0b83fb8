#include "platform/gpio/gpio_lines.hpp"

#include <gpiod.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include <fmt/format.h>

namespace mimic::gpio {
namespace {

struct ChipDeleter {
  void operator()(gpiod_chip* chip) const { gpiod_chip_close(chip); }
};
using ChipPtr = std::unique_ptr<gpiod_chip, ChipDeleter>;

bool all_digits(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// A path, a number, a name under /dev, or a label, tried in that order as gpiodetect shows them.
ChipPtr open_chip(const std::string& chip) {
  errno = 0;
  if (chip.starts_with('/')) return ChipPtr(gpiod_chip_open(chip.c_str()));
  if (all_digits(chip))
    return ChipPtr(gpiod_chip_open_by_number(static_cast<unsigned>(std::stoul(chip))));
  ChipPtr c(gpiod_chip_open_by_name(chip.c_str()));
  if (c || errno != ENOENT) return c;
  return ChipPtr(gpiod_chip_open_by_label(chip.c_str()));
}

int request_flags(const GpioOptions& o) {
  int flags = o.active_low ? GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW : 0;
  switch (o.bias) {
    case Bias::as_is:
      break;
    case Bias::disable:
      flags |= GPIOD_LINE_REQUEST_FLAG_BIAS_DISABLE;
      break;
    case Bias::pull_up:
      flags |= GPIOD_LINE_REQUEST_FLAG_BIAS_PULL_UP;
      break;
    case Bias::pull_down:
      flags |= GPIOD_LINE_REQUEST_FLAG_BIAS_PULL_DOWN;
      break;
  }
  return flags;
}

std::int64_t to_ns(const timespec& ts) {
  return std::int64_t{ts.tv_sec} * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace

struct GpioLines::State {
  GpioOptions options;
  ChipPtr chip;
  std::string name, label;
  std::vector<gpiod_line*> buttons;  // owned by the chip; same order as options.lines
  gpiod_line* led = nullptr;
  std::vector<gpiod_line_event> events;  // read buffer, sized once

  ~State() {
    for (gpiod_line* l : buttons) gpiod_line_release(l);
    if (led) gpiod_line_release(led);
  }

  [[noreturn]] void fail(const std::string& what) const {
    const int e = errno;
    throw GpioUnavailable(fmt::format("GPIO chip {}: {} ({})", name, what, std::strerror(e)), e);
  }

  gpiod_line* line(int offset) {
    const unsigned lines = gpiod_chip_num_lines(chip.get());
    if (offset < 0 || static_cast<unsigned>(offset) >= lines) {
      errno = EINVAL;
      fail(fmt::format("line {} does not exist (the chip has lines 0 .. {})", offset,
                       static_cast<int>(lines) - 1));
    }
    gpiod_line* l = gpiod_chip_get_line(chip.get(), static_cast<unsigned>(offset));
    if (!l) fail(fmt::format("cannot get line {}", offset));
    return l;
  }

  void request(gpiod_line* l, int offset, int type, int flags, int value, const char* role) {
    const gpiod_line_request_config config{options.consumer.c_str(), type, flags};
    if (gpiod_line_request(l, &config, value) == 0) return;
    if (errno == EBUSY) {
      const char* holder = gpiod_line_consumer(l);
      fail(fmt::format("line {} ({}) is already taken{}", offset, role,
                       holder && *holder ? fmt::format(" by '{}'", holder) : std::string()));
    }
    fail(fmt::format("cannot request line {} ({})", offset, role));
  }
};

GpioLines::GpioLines(const GpioOptions& options) : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.options = options;
  s.name = options.chip;
  if (options.lines.size() > GPIOD_LINE_BULK_MAX_LINES) {
    errno = EINVAL;
    s.fail(fmt::format("{} button lines (at most {})", options.lines.size(),
                       GPIOD_LINE_BULK_MAX_LINES));
  }
  s.chip = open_chip(options.chip);
  if (!s.chip) {
    if (errno == ENOENT || errno == 0) {
      errno = ENOENT;
      s.fail(
          "no such chip (expected a name under /dev such as gpiochip0, a path, a label or a "
          "number, as gpiodetect lists them)");
    }
    s.fail(errno == EACCES ? "cannot open it: the service user needs the gpio group"
                           : "cannot open it");
  }
  if (const char* n = gpiod_chip_name(s.chip.get())) s.name = n;
  if (const char* l = gpiod_chip_label(s.chip.get())) s.label = l;
  const int flags = request_flags(options);
  for (const int offset : options.lines) {
    gpiod_line* l = s.line(offset);
    s.request(l, offset, GPIOD_LINE_REQUEST_EVENT_BOTH_EDGES, flags, 0, "a button");
    s.buttons.push_back(l);
  }
  if (options.led_line >= 0) {
    gpiod_line* l = s.line(options.led_line);
    s.request(l, options.led_line, GPIOD_LINE_REQUEST_DIRECTION_OUTPUT,
              options.led_active_low ? GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW : 0, 0, "the LED");
    s.led = l;
  }
  s.events.resize(16);
}

GpioLines::~GpioLines() = default;

bool GpioLines::active(int line) const {
  const State& s = *state_;
  for (std::size_t i = 0; i < s.buttons.size(); ++i)
    if (s.options.lines[i] == line) {
      const int v = gpiod_line_get_value(s.buttons[i]);
      if (v < 0) s.fail(fmt::format("cannot read line {}", line));
      return v == 1;
    }
  return false;
}

std::size_t GpioLines::wait(std::chrono::milliseconds timeout, std::span<LineEdge> out) {
  State& s = *state_;
  if (s.buttons.empty() || out.empty()) return 0;
  gpiod_line_bulk bulk;
  gpiod_line_bulk_init(&bulk);
  for (gpiod_line* l : s.buttons) gpiod_line_bulk_add(&bulk, l);
  gpiod_line_bulk ready;
  gpiod_line_bulk_init(&ready);
  const auto ms = std::max<std::int64_t>(0, timeout.count());
  const timespec ts{static_cast<time_t>(ms / 1000), static_cast<long>(ms % 1000 * 1'000'000)};
  const int rc = gpiod_line_event_wait_bulk(&bulk, &ts, &ready);
  if (rc < 0) s.fail("waiting for button events failed");
  if (rc == 0) return 0;
  std::size_t n = 0;
  for (unsigned i = 0; i < gpiod_line_bulk_num_lines(&ready) && n < out.size(); ++i) {
    gpiod_line* l = gpiod_line_bulk_get_line(&ready, i);
    const auto room = std::min(out.size() - n, s.events.size());
    const int got = gpiod_line_event_read_multiple(l, s.events.data(), static_cast<unsigned>(room));
    if (got < 0) s.fail(fmt::format("reading events of line {} failed", gpiod_line_offset(l)));
    for (int e = 0; e < got; ++e) {
      const auto& ev = s.events[static_cast<std::size_t>(e)];
      out[n++] = LineEdge{static_cast<int>(gpiod_line_offset(l)),
                          ev.event_type == GPIOD_LINE_EVENT_RISING_EDGE, to_ns(ev.ts)};
    }
  }
  std::stable_sort(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(n),
                   [](const LineEdge& a, const LineEdge& b) { return a.time_ns < b.time_ns; });
  return n;
}

void GpioLines::set_led(bool on) {
  State& s = *state_;
  if (!s.led) return;
  if (gpiod_line_set_value(s.led, on ? 1 : 0) < 0)
    s.fail(fmt::format("cannot set the LED line {}", s.options.led_line));
}

std::string GpioLines::describe() const {
  const State& s = *state_;
  std::string lines;
  for (const int l : s.options.lines) lines += (lines.empty() ? "" : ", ") + std::to_string(l);
  std::string out = s.name;
  if (!s.label.empty() && s.label != s.name) out += " [" + s.label + "]";
  out += " lines " + (lines.empty() ? std::string("none") : lines);
  if (s.led) out += fmt::format(", LED {}", s.options.led_line);
  return out;
}

}  // namespace mimic::gpio
