// A stand-in for libgpiod 1.6 (libgpiod.so.2, the v1 C API of gpiod.h), as fakenect stands in for
// libfreenect: put its folder first on LD_LIBRARY_PATH and a program's own libgpiod calls open
// scripted chips whose button lines change level at scripted times, with contact bounce. No
// kernel, no /dev/gpiochip*: this machine kind has no gpio-sim.
//
// Environment:
//   MIMIC_GPIO_SCRIPT  the script (below). Unset: there is no chip (opens fail with ENOENT).
//   MIMIC_GPIO_RECORD  a file to which every value written to an output line is appended as
//                      "TIME_MS LINE VALUE LEVEL" (VALUE as the program set it, LEVEL the wire's,
//                      after an active-low flag), so a test can check what an LED showed.
//
// The script, one statement a line, '#' starts a comment; times are milliseconds after the
// process first opened a chip; levels are the wire's (0 low, 1 high):
//   chip NAME [label LABEL] [lines N]   a chip (/dev/NAME; default 64 lines); the statements
//                                       below refer to the last chip declared
//   idle LINE LEVEL                     the line's level when nothing presses it (default 1: a
//                                       button to ground with a pull-up)
//   busy LINE [CONSUMER]                another consumer holds the line: requests fail with EBUSY
//   bounce COUNT [SPACING_MS]           later presses and releases bounce: COUNT extra returns to
//                                       the old level, SPACING_MS apart (default 1 ms; 0: none)
//   press AT_MS LINE [HOLD_MS]          the line leaves its idle level at AT_MS for HOLD_MS
//                                       (default 100), then returns to it
//   edge AT_MS LINE LEVEL               one level change
// A malformed script is reported on stderr as FILE:LINE: what was expected, and every open then
// fails with EINVAL.
//
// Events follow the kernel's rules: a line requested for edge events reports each level change
// after its request (rising = the value, after an active-low flag, going to 1), with the
// CLOCK_MONOTONIC time of the change; changes before the request only set its level.
#include <gpiod.h>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <functional>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

struct gpiod_line {
  gpiod_chip* chip = nullptr;
  unsigned offset = 0;
  int idle = 1;
  std::string holder;  // another consumer (busy), or ours while requested
  bool requested = false;
  int request_type = 0;
  int flags = 0;
  int out_value = 0;
  // Scheduled level changes (time after the epoch, level), in time order, each a real change.
  std::vector<std::pair<std::int64_t, int>> changes;
  std::size_t next = 0;  // the first change not yet delivered or skipped
};

struct gpiod_chip {
  std::string name, label;
  std::vector<gpiod_line> lines;
  bool open = false;
};

namespace {

struct World {
  std::mutex mutex;
  bool loaded = false;
  bool broken = false;
  std::vector<std::unique_ptr<gpiod_chip>> chips;
  std::int64_t epoch = -1;  // CLOCK_MONOTONIC ns of the first open
  int record_fd = -1;
};

World& world() {
  static World w;
  return w;
}

std::int64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return std::int64_t{ts.tv_sec} * 1'000'000'000 + ts.tv_nsec;
}

void sleep_until(std::int64_t t) {
  const timespec ts{static_cast<time_t>(t / 1'000'000'000), static_cast<long>(t % 1'000'000'000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

// One press or edge before the levels are worked out.
struct Step {
  std::int64_t at = 0;
  int level = 0;
  std::size_t order = 0;  // script order, to keep equal times stable
};

bool parse_script(const char* path, World& w) {
  std::ifstream in(path);
  if (!in) {
    std::fprintf(stderr, "gpiod stand-in: %s: cannot read the script (MIMIC_GPIO_SCRIPT)\n", path);
    return false;
  }
  std::vector<std::vector<std::vector<Step>>> steps;  // per chip, per line
  int bounce = 0;
  double spacing_ms = 1.0;
  std::string text;
  int number = 0;
  std::size_t order = 0;
  auto fail = [&](const std::string& what) {
    std::fprintf(stderr, "gpiod stand-in: %s:%d: %s\n", path, number, what.c_str());
    return false;
  };
  while (std::getline(in, text)) {
    ++number;
    if (const auto hash = text.find('#'); hash != std::string::npos) text.erase(hash);
    std::istringstream words(text);
    std::string verb;
    if (!(words >> verb)) continue;
    auto line_of = [&](long line) -> gpiod_line* {
      if (w.chips.empty()) return nullptr;
      auto& lines = w.chips.back()->lines;
      if (line < 0 || static_cast<std::size_t>(line) >= lines.size()) return nullptr;
      return &lines[static_cast<std::size_t>(line)];
    };
    if (verb == "chip") {
      auto chip = std::make_unique<gpiod_chip>();
      long count = 64;
      if (!(words >> chip->name)) return fail("expected 'chip NAME [label LABEL] [lines N]'");
      std::string key;
      while (words >> key) {
        if (key == "label" && (words >> chip->label)) continue;
        if (key == "lines" && (words >> count) && count > 0 && count <= 1024) continue;
        return fail("expected 'chip NAME [label LABEL] [lines N]' (N in 1 .. 1024)");
      }
      chip->lines.resize(static_cast<std::size_t>(count));
      for (std::size_t i = 0; i < chip->lines.size(); ++i) {
        chip->lines[i].chip = chip.get();
        chip->lines[i].offset = static_cast<unsigned>(i);
      }
      steps.emplace_back(chip->lines.size());
      w.chips.push_back(std::move(chip));
      continue;
    }
    if (w.chips.empty()) return fail("expected a 'chip' statement before '" + verb + "'");
    if (verb == "idle") {
      long line = -1;
      int level = -1;
      words >> line >> level;
      gpiod_line* l = line_of(line);
      if (!l || (level != 0 && level != 1))
        return fail("expected 'idle LINE 0|1' (a line of the chip)");
      l->idle = level;
    } else if (verb == "busy") {
      long line = -1;
      words >> line;
      gpiod_line* l = line_of(line);
      if (!l) return fail("expected 'busy LINE [CONSUMER]' (a line of the chip)");
      if (!(words >> l->holder)) l->holder = "other";
    } else if (verb == "bounce") {
      if (!(words >> bounce) || bounce < 0 || bounce > 100)
        return fail("expected 'bounce COUNT [SPACING_MS]' (COUNT 0 .. 100)");
      spacing_ms = 1.0;
      if (words >> spacing_ms && (spacing_ms <= 0 || spacing_ms > 100))
        return fail("expected a bounce spacing in (0, 100] ms");
    } else if (verb == "press" || verb == "edge") {
      double at = -1;
      long line = -1;
      words >> at >> line;
      gpiod_line* l = line_of(line);
      if (!l || at < 0)
        return fail("expected '" + verb +
                    (verb == "press" ? " AT_MS LINE [HOLD_MS]'" : " AT_MS LINE 0|1'") +
                    " (a time >= 0, a line of the chip)");
      auto& list = steps.back()[static_cast<std::size_t>(line)];
      auto add = [&](double ms, int level) {
        list.push_back({static_cast<std::int64_t>(ms * 1e6), level, order++});
      };
      auto with_bounce = [&](double ms, int level) {
        add(ms, level);
        for (int i = 0; i < bounce; ++i) {
          add(ms + (i + 0.5) * spacing_ms, 1 - level);
          add(ms + (i + 1) * spacing_ms, level);
        }
      };
      if (verb == "edge") {
        int level = -1;
        if (!(words >> level) || (level != 0 && level != 1))
          return fail("expected 'edge AT_MS LINE 0|1'");
        with_bounce(at, level);
      } else {
        double hold = 100;
        if (words >> hold && hold <= 0) return fail("expected a hold time > 0 ms");
        with_bounce(at, 1 - l->idle);
        with_bounce(at + hold, l->idle);
      }
    } else {
      return fail("unknown statement '" + verb +
                  "' (expected chip, idle, busy, bounce, press or edge)");
    }
    std::string extra;
    if (words >> extra && verb != "chip")
      return fail("unexpected '" + extra + "' after the statement");
  }
  // Steps in time order become level changes (a step that changes nothing is no edge).
  for (std::size_t c = 0; c < w.chips.size(); ++c)
    for (std::size_t i = 0; i < w.chips[c]->lines.size(); ++i) {
      auto& list = steps[c][i];
      std::sort(list.begin(), list.end(), [](const Step& a, const Step& b) {
        return a.at != b.at ? a.at < b.at : a.order < b.order;
      });
      gpiod_line& l = w.chips[c]->lines[i];
      int level = l.idle;
      for (const Step& s : list)
        if (s.level != level) {
          l.changes.emplace_back(s.at, s.level);
          level = s.level;
        }
    }
  return true;
}

// Loads the script once (under the world's mutex).
void load(World& w) {
  if (w.loaded) return;
  w.loaded = true;
  if (const char* script = std::getenv("MIMIC_GPIO_SCRIPT"); script && *script)
    w.broken = !parse_script(script, w);
  if (w.broken) w.chips.clear();
  if (const char* rec = std::getenv("MIMIC_GPIO_RECORD"); rec && *rec)
    w.record_fd = ::open(rec, O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
}

gpiod_chip* open_where(const std::function<bool(const gpiod_chip&)>& match) {
  World& w = world();
  std::lock_guard lock(w.mutex);
  load(w);
  if (w.broken) {
    errno = EINVAL;
    return nullptr;
  }
  for (auto& c : w.chips)
    if (match(*c)) {
      if (w.epoch < 0) w.epoch = now_ns();
      c->open = true;
      return c.get();
    }
  errno = ENOENT;
  return nullptr;
}

// The wire's level of a line at absolute time t, and so its value after the active-low flag.
int level_at(const gpiod_line& l, std::int64_t t) {
  int level = l.idle;
  const std::int64_t epoch = world().epoch;
  for (const auto& [at, lv] : l.changes) {
    if (epoch + at > t) break;
    level = lv;
  }
  return level;
}

int value_of(const gpiod_line& l, int level) {
  return (l.flags & GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW) ? 1 - level : level;
}

bool wants(const gpiod_line& l, int value) {
  switch (l.request_type) {
    case GPIOD_LINE_REQUEST_EVENT_BOTH_EDGES:
      return true;
    case GPIOD_LINE_REQUEST_EVENT_RISING_EDGE:
      return value == 1;
    case GPIOD_LINE_REQUEST_EVENT_FALLING_EDGE:
      return value == 0;
    default:
      return false;
  }
}

bool is_event_line(const gpiod_line& l) {
  return l.requested && (l.request_type == GPIOD_LINE_REQUEST_EVENT_BOTH_EDGES ||
                         l.request_type == GPIOD_LINE_REQUEST_EVENT_RISING_EDGE ||
                         l.request_type == GPIOD_LINE_REQUEST_EVENT_FALLING_EDGE);
}

// Skips the changes this line's request does not report; the absolute time of the next one it
// does, or -1.
std::int64_t next_event_time(gpiod_line& l) {
  const std::int64_t epoch = world().epoch;
  while (l.next < l.changes.size() && !wants(l, value_of(l, l.changes[l.next].second))) ++l.next;
  return l.next < l.changes.size() ? epoch + l.changes[l.next].first : -1;
}

void record(const gpiod_line& l, int value) {
  World& w = world();
  if (w.record_fd < 0) return;
  const double ms = static_cast<double>(now_ns() - w.epoch) / 1e6;
  char buf[96];
  const int n =
      std::snprintf(buf, sizeof buf, "%.1f %u %d %d\n", ms, l.offset, value, value_of(l, value));
  if (n > 0) (void)!::write(w.record_fd, buf, static_cast<std::size_t>(n));
}

}  // namespace

extern "C" {

const char* gpiod_version_string(void) {
  return "1.6.3 (mimic stand-in)";
}

gpiod_chip* gpiod_chip_open(const char* path) {
  const std::string p = path ? path : "";
  return open_where([&](const gpiod_chip& c) { return p == "/dev/" + c.name; });
}

gpiod_chip* gpiod_chip_open_by_name(const char* name) {
  const std::string n = name ? name : "";
  return open_where([&](const gpiod_chip& c) { return n == c.name; });
}

gpiod_chip* gpiod_chip_open_by_number(unsigned int num) {
  const std::string n = "gpiochip" + std::to_string(num);
  return open_where([&](const gpiod_chip& c) { return n == c.name; });
}

gpiod_chip* gpiod_chip_open_by_label(const char* label) {
  const std::string n = label ? label : "";
  return open_where([&](const gpiod_chip& c) { return !c.label.empty() && n == c.label; });
}

gpiod_chip* gpiod_chip_open_lookup(const char* descr) {
  const std::string d = descr ? descr : "";
  return open_where([&](const gpiod_chip& c) {
    return d == c.name || d == "/dev/" + c.name || (!c.label.empty() && d == c.label) ||
           d == c.name.substr(std::min(c.name.size(), std::size_t{8}));
  });
}

void gpiod_chip_close(gpiod_chip* chip) {
  if (!chip) return;
  std::lock_guard lock(world().mutex);
  for (auto& l : chip->lines)
    if (l.requested) {
      l.requested = false;
      l.holder.clear();
    }
  chip->open = false;
}

const char* gpiod_chip_name(gpiod_chip* chip) {
  return chip->name.c_str();
}

const char* gpiod_chip_label(gpiod_chip* chip) {
  return chip->label.empty() ? chip->name.c_str() : chip->label.c_str();
}

unsigned int gpiod_chip_num_lines(gpiod_chip* chip) {
  return static_cast<unsigned>(chip->lines.size());
}

gpiod_line* gpiod_chip_get_line(gpiod_chip* chip, unsigned int offset) {
  if (offset >= chip->lines.size()) {
    errno = EINVAL;
    return nullptr;
  }
  return &chip->lines[offset];
}

unsigned int gpiod_line_offset(gpiod_line* line) {
  return line->offset;
}

const char* gpiod_line_name(gpiod_line*) {
  return nullptr;  // unnamed lines, as most boards' are
}

const char* gpiod_line_consumer(gpiod_line* line) {
  return line->holder.empty() ? nullptr : line->holder.c_str();
}

bool gpiod_line_is_used(gpiod_line* line) {
  return !line->holder.empty();
}

int gpiod_line_request(gpiod_line* line, const gpiod_line_request_config* config, int default_val) {
  std::lock_guard lock(world().mutex);
  if (!line || !config) {
    errno = EINVAL;
    return -1;
  }
  if (!line->holder.empty()) {
    errno = EBUSY;
    return -1;
  }
  line->requested = true;
  line->holder = config->consumer && *config->consumer ? config->consumer : "?";
  line->request_type = config->request_type;
  line->flags = config->flags;
  // Changes before the request only set the level.
  const std::int64_t now = now_ns();
  line->next = 0;
  while (line->next < line->changes.size() &&
         world().epoch + line->changes[line->next].first <= now)
    ++line->next;
  if (config->request_type == GPIOD_LINE_REQUEST_DIRECTION_OUTPUT) {
    line->out_value = default_val ? 1 : 0;
    record(*line, line->out_value);
  }
  return 0;
}

void gpiod_line_release(gpiod_line* line) {
  if (!line) return;
  std::lock_guard lock(world().mutex);
  if (!line->requested) return;
  line->requested = false;
  line->holder.clear();
}

int gpiod_line_get_value(gpiod_line* line) {
  std::lock_guard lock(world().mutex);
  if (!line->requested) {
    errno = EPERM;
    return -1;
  }
  if (line->request_type == GPIOD_LINE_REQUEST_DIRECTION_OUTPUT) return line->out_value;
  return value_of(*line, level_at(*line, now_ns()));
}

int gpiod_line_set_value(gpiod_line* line, int value) {
  std::lock_guard lock(world().mutex);
  if (!line->requested || line->request_type != GPIOD_LINE_REQUEST_DIRECTION_OUTPUT) {
    errno = EPERM;
    return -1;
  }
  line->out_value = value ? 1 : 0;
  record(*line, line->out_value);
  return 0;
}

int gpiod_line_event_wait_bulk(gpiod_line_bulk* bulk, const timespec* timeout,
                               gpiod_line_bulk* event_bulk) {
  const std::int64_t limit =
      now_ns() + (timeout ? std::int64_t{timeout->tv_sec} * 1'000'000'000 + timeout->tv_nsec
                          : std::int64_t{1} << 62);
  std::unique_lock lock(world().mutex);
  for (unsigned i = 0; i < bulk->num_lines; ++i)
    if (!is_event_line(*bulk->lines[i])) {
      errno = EPERM;
      return -1;
    }
  while (true) {
    std::int64_t earliest = -1;
    const std::int64_t now = now_ns();
    if (event_bulk) gpiod_line_bulk_init(event_bulk);
    bool ready = false;
    for (unsigned i = 0; i < bulk->num_lines; ++i) {
      const std::int64_t t = next_event_time(*bulk->lines[i]);
      if (t < 0) continue;
      if (t <= now) {
        ready = true;
        if (event_bulk) gpiod_line_bulk_add(event_bulk, bulk->lines[i]);
      } else if (earliest < 0 || t < earliest) {
        earliest = t;
      }
    }
    if (ready) return 1;
    if (now >= limit) return 0;
    lock.unlock();
    sleep_until(earliest < 0 ? limit : std::min(earliest, limit));
    lock.lock();
  }
}

int gpiod_line_event_wait(gpiod_line* line, const timespec* timeout) {
  gpiod_line_bulk bulk;
  gpiod_line_bulk_init(&bulk);
  gpiod_line_bulk_add(&bulk, line);
  return gpiod_line_event_wait_bulk(&bulk, timeout, nullptr);
}

int gpiod_line_event_read_multiple(gpiod_line* line, gpiod_line_event* events,
                                   unsigned int num_events) {
  std::unique_lock lock(world().mutex);
  if (!is_event_line(*line)) {
    errno = EPERM;
    return -1;
  }
  // Blocks for the first event, as a read of the kernel's event file does.
  std::int64_t t = next_event_time(*line);
  if (t < 0) {
    std::fprintf(stderr,
                 "gpiod stand-in: line %u has no more scripted events: a read would "
                 "block forever\n",
                 line->offset);
    errno = EAGAIN;
    return -1;
  }
  if (t > now_ns()) {
    lock.unlock();
    sleep_until(t);
    lock.lock();
  }
  unsigned n = 0;
  const std::int64_t now = now_ns();
  while (n < num_events && (t = next_event_time(*line)) >= 0 && t <= now) {
    const int value = value_of(*line, line->changes[line->next].second);
    events[n].ts.tv_sec = static_cast<time_t>(t / 1'000'000'000);
    events[n].ts.tv_nsec = static_cast<long>(t % 1'000'000'000);
    events[n].event_type = value ? GPIOD_LINE_EVENT_RISING_EDGE : GPIOD_LINE_EVENT_FALLING_EDGE;
    ++n;
    ++line->next;
  }
  return static_cast<int>(n);
}

int gpiod_line_event_read(gpiod_line* line, gpiod_line_event* event) {
  return gpiod_line_event_read_multiple(line, event, 1) == 1 ? 0 : -1;
}

}  // extern "C"
