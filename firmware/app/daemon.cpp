#include "firmware/app/daemon.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <ctime>
#include <functional>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "firmware/app/buttons.hpp"
#include "firmware/app/caches.hpp"
#include "firmware/app/kiosk.hpp"
#include "firmware/app/latest_slot.hpp"
#include "firmware/app/pipeline.hpp"
#include "firmware/app/render_loop.hpp"
#include "firmware/app/run_stats.hpp"
#include "firmware/config/validate.hpp"
#include "firmware/core/atomic_file.hpp"
#include "firmware/core/error.hpp"
#include "firmware/core/log.hpp"
#include "platform/gpio/gpio_lines.hpp"
#include "platform/kinect/kinect_source.hpp"
#include "platform/system/service_notify.hpp"

namespace mimic::app {
namespace {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return std::int64_t{ts.tv_sec} * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace

config::LoadOptions daemon_load_options() {
  config::LoadOptions o;
  std::string samples;
  if (const char* env = std::getenv("MIMIC_SAMPLES"); env && *env) {
    samples = env;
  } else {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    samples = (exe.parent_path().parent_path() / "share" / "mimic" / "samples").string();
  }
  o.variables["MIMIC_SAMPLES"] = samples;
  const char* cache = std::getenv("MIMIC_CACHE");
  o.variables["MIMIC_CACHE"] = cache && *cache ? std::string(cache) : samples + "/caches";
  return o;
}

namespace {

log::Level level_of(const std::string& name) {
  if (name == "debug") return log::Level::debug;
  if (name == "warn") return log::Level::warning;
  if (name == "error") return log::Level::error;
  return log::Level::info;
}

// The appliance as `mimic check` judges it (every file, region and preset); false with every
// problem in `diag` when it fails.
bool read_and_check(const fs::path& file, config::Appliance& appliance, config::Diagnostics& diag) {
  appliance = config::read_appliance(file, daemon_load_options(), diag);
  if (diag.ok()) config::check_appliance(appliance, diag);
  return diag.ok();
}

void log_lines(log::Level level, const std::string& head, const std::string& text) {
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    if (end > start) log::write(level, head + text.substr(start, end - start));
    start = end + 1;
  }
}

tracking::TrackerOptions tracker_options(const config::Appliance& a) {
  tracking::TrackerOptions o;
  o.area.x_min = a.tracking.x_min;
  o.area.x_max = a.tracking.x_max;
  o.area.z_min = a.tracking.z_min;
  o.area.z_max = a.tracking.z_max;
  o.model = a.tracking.model;
  return o;
}

// SIGTERM while characters are made ready (a bake can take a while on a board).
struct Stopping : std::exception {
  const char* what() const noexcept override { return "stopping"; }
};

// Every character of the appliance made ready through the scene module; one that cannot be
// (no usable cache and no bake, regions that do not resolve) is skipped with a journal line.
// Throws mimic::Error when none is left, or the tracker refuses its options.
Stage prepare_stage(const config::Appliance& appliance, const fs::path& state_dir,
                    const system::ServiceNotify& notify,
                    const std::function<bool()>& stop_requested) {
  const scene::SceneOptions options = scene::scene_options(appliance);
  std::vector<scene::CharacterScene> characters;
  std::string skipped;
  const Baker baker = bake_program(default_bake_program());
  for (const config::ApplianceCharacter& ac : appliance.characters) {
    const std::string& name = ac.character.name;
    try {
      const auto started = Clock::now();
      if (stop_requested()) throw Stopping();
      const CacheChoice choice =
          choose_cache(ac.character, state_dir, baker, [&](const std::string& what) {
            if (stop_requested()) throw Stopping();
            notify.status("baking " + what);
            notify.extend_timeout(120s);
            log::info("baking {}", what);
          });
      if (choice.source == CacheChoice::Source::state)
        log::warn("{}: the shipped cache cannot be used ({}); using {}", name, choice.refused,
                  choice.path.string());
      if (choice.source == CacheChoice::Source::baked)
        log::warn("{}: the shipped cache cannot be used ({}); baked {} in {:.1f} s", name,
                  choice.refused, choice.path.string(),
                  std::chrono::duration<double>(Clock::now() - started).count());
      config::Character character = ac.character;
      character.cache = choice.path;
      characters.push_back(scene::prepare_character(character, ac.presets, options));
      // Its checks and preparation read the whole cache; the kiosk reads little of it a frame
      // (the pipeline drops it again at every switch), so the start-up's peak stays low too.
      characters.back().cache.release_resident();
      log::info("{}: ready with {} presets ({})", name, ac.presets.size(), choice.path.string());
    } catch (const Error& e) {
      log::error("skipping character {}: {}", name, e.what());
      skipped += (skipped.empty() ? "" : ", ") + name;
    }
  }
  if (characters.empty())
    throw Error(fmt::format("no character can be shown (skipped: {})", skipped));
  Stage stage;
  stage.scene = std::make_shared<scene::Scene>(scene::make_scene(std::move(characters)));
  stage.tracker = std::make_unique<tracking::Tracker>(tracker_options(appliance));
  stage.options = pipeline_options(appliance);
  return stage;
}

// The buttons: the GPIO lines (opened again every few seconds while they cannot be had, said
// once) and the decoder.
class ButtonPanel {
 public:
  explicit ButtonPanel(const config::Buttons& config) : config_(config), decoder_(config) {
    fired_.reserve(16);
  }
  bool configured() const { return config_.configured; }
  bool open() const { return lines_ != nullptr; }

  void maintain(Clock::time_point now) {
    if (!config_.configured || lines_ || now < next_try_) return;
    next_try_ = now + 5s;
    gpio::GpioOptions o;
    o.chip = config_.chip;
    for (const auto& b : config_.buttons) o.lines.push_back(b.line);
    o.active_low = config_.active_low;
    o.bias = static_cast<gpio::Bias>(config_.bias);
    o.led_line = config_.led_line;
    o.led_active_low = config_.led_active_low;
    try {
      lines_ = std::make_unique<gpio::GpioLines>(o);
      const std::int64_t t = monotonic_ns();
      for (const auto& b : config_.buttons) decoder_.start(t, b.line, lines_->active(b.line));
      log::info("buttons: {}", lines_->describe());
      said_ = false;
    } catch (const gpio::GpioUnavailable& e) {
      if (!said_) log::warn("running without buttons: {}; trying again every 5 s", e.what());
      said_ = true;
    }
  }

  // Waits at most `timeout` for edges and decides what they (and the time) fire.
  const std::vector<ButtonFire>& poll(std::chrono::milliseconds timeout) {
    fired_.clear();
    if (!lines_) return fired_;
    if (const auto deadline = decoder_.next_deadline()) {
      const auto until = std::chrono::nanoseconds(*deadline - monotonic_ns());
      timeout = std::clamp(std::chrono::duration_cast<std::chrono::milliseconds>(until) + 1ms, 0ms,
                           timeout);
    }
    try {
      const std::size_t n = lines_->wait(timeout, edges_);
      for (std::size_t i = 0; i < n; ++i)
        decoder_.edge({edges_[i].line, edges_[i].active, edges_[i].time_ns}, fired_);
    } catch (const gpio::GpioUnavailable& e) {
      log::warn("buttons lost: {}; trying again every 5 s", e.what());
      lines_.reset();
      said_ = true;
      return fired_;
    }
    decoder_.advance(monotonic_ns(), fired_);
    return fired_;
  }

  void led(bool on) {
    if (!lines_ || (led_known_ && led_ == on)) return;
    try {
      lines_->set_led(on);
      led_ = on;
      led_known_ = true;
    } catch (const gpio::GpioUnavailable& e) {
      log::warn("LED: {}", e.what());
      led_known_ = true;
      led_ = on;
    }
  }

 private:
  config::Buttons config_;
  ButtonDecoder decoder_;
  std::unique_ptr<gpio::GpioLines> lines_;
  Clock::time_point next_try_{};
  bool said_ = false;
  bool led_ = false, led_known_ = false;
  gpio::LineEdge edges_[32];
  std::vector<ButtonFire> fired_;
};

// SIGTERM, SIGINT and SIGHUP as a file descriptor (blocked in every thread first).
class Signals {
 public:
  Signals() {
    sigemptyset(&set_);
    for (int s : {SIGTERM, SIGINT, SIGHUP}) sigaddset(&set_, s);
    pthread_sigmask(SIG_BLOCK, &set_, nullptr);
    fd_ = ::signalfd(-1, &set_, SFD_NONBLOCK | SFD_CLOEXEC);
    if (fd_ < 0) throw Error("signalfd failed");
  }
  ~Signals() { ::close(fd_); }
  int fd() const { return fd_; }
  // The next pending signal, or 0.
  int next() {
    signalfd_siginfo info{};
    if (::read(fd_, &info, sizeof info) != static_cast<ssize_t>(sizeof info)) return 0;
    return static_cast<int>(info.ssi_signo);
  }

 private:
  sigset_t set_{};
  int fd_ = -1;
};

struct ReloadResult {
  std::string error;  // empty: ok
  config::Appliance appliance;
  Stage stage;
};

// MIMIC_STALL=frame:SECONDS or render:SECONDS: that thread hangs on purpose after SECONDS (the
// watchdog's test): the frame thread counts from its start, the render thread from its first
// frame shown; anything else is ignored with a warning.
struct Stall {
  double frame = -1, render = -1;
};
Stall stall_from_environment() {
  Stall s;
  const char* env = std::getenv("MIMIC_STALL");
  if (!env || !*env) return s;
  const std::string v(env);
  const auto colon = v.find(':');
  char* end = nullptr;
  const double seconds = colon == std::string::npos ? -1 : std::strtod(v.c_str() + colon + 1, &end);
  const std::string which = v.substr(0, colon);
  if (seconds < 0 || !end || *end != '\0' || (which != "frame" && which != "render")) {
    log::warn("MIMIC_STALL='{}' ignored (expected frame:SECONDS or render:SECONDS)", v);
    return s;
  }
  (which == "frame" ? s.frame : s.render) = seconds;
  log::warn("MIMIC_STALL: the {} thread will hang after {} s (a fault injected for a test)", which,
            seconds);
  return s;
}

std::string json_samples(const Samples& s) {
  return fmt::format("{{\"count\": {}, \"median\": {:.4f}, \"p95\": {:.4f}}}", s.count(),
                     s.median(), s.percentile(0.95));
}

}  // namespace

int run_daemon(const DaemonOptions& options) {
  Signals signals;  // before any thread exists, so every thread has them blocked
  const system::ServiceNotify notify;
  const auto started = Clock::now();
  const CpuTimes cpu_at_start = process_cpu_times();

  config::Appliance appliance;
  config::Diagnostics diag;
  if (!read_and_check(options.config, appliance, diag)) {
    log_lines(log::Level::error, "configuration: ", diag.str());
    notify.status("bad configuration: " + diag.items.front().where.str() + ": " +
                  diag.items.front().message);
    return kExitConfig;
  }
  log::set_threshold(level_of(appliance.logging.level));
  fs::path state_dir = options.state_dir;
  if (state_dir.empty()) {
    const char* env = std::getenv("STATE_DIRECTORY");  // systemd's, possibly a list
    state_dir = env && *env ? fs::path(std::string(env).substr(0, std::string(env).find(':')))
                            : fs::path("/var/lib/mimic");
  }
  log::info("mimicd: {} ({} characters), state in {}", appliance.file.string(),
            appliance.characters.size(), state_dir.string());

  // A SIGTERM before the threads run ends the start-up at the next character or bake phase.
  bool stop_early = false;
  auto stop_requested = [&] {
    for (int s; (s = signals.next()) != 0;) stop_early = stop_early || s != SIGHUP;
    return stop_early;
  };
  Stage stage;
  try {
    stage = prepare_stage(appliance, state_dir, notify, stop_requested);
  } catch (const Stopping&) {
    log::info("stopping during start-up");
    return 0;
  } catch (const Error& e) {
    log::error("cannot start: {}", e.what());
    notify.status(std::string("cannot start: ") + e.what());
    return kExitConfig;
  }

  kinect::KinectOptions kinect_options;
  kinect_options.queue_frames = 1;  // the newest frame wins: no backlog
  if (appliance.kinect.tilt_degrees != 0)
    kinect_options.tilt_degrees = appliance.kinect.tilt_degrees;
  kinect::KinectSource source(kinect_options);

  // Packets sized for the largest character, so filling one never allocates. The three buffers
  // are copies of this one, and a vector's copy keeps its size, not its capacity: hence sized,
  // not reserved (the reserves made here stayed in this packet alone, 0.9 MB held all the run
  // for nothing, and every buffer allocated at its first fills). The installer view's picture
  // (a quarter of the depth image) is sized at its first use, once a buffer, as it already was.
  std::size_t most = 0;
  for (const auto& c : stage.scene->characters)
    most = std::max<std::size_t>(most, c.transforms.size());
  LatestSlot<FramePacket> packets([most] {
    FramePacket initial;
    initial.transforms.assign(most, 0.0f);
    return initial;
  }());
  Samples latency, render_ms;
  StageSamples stages;
  const Stall stall = stall_from_environment();
  stage.options.stall_after = stall.frame;
  RenderLoop render(appliance.display, packets, latency, render_ms, stages, stall.render);
  Pipeline pipeline(std::move(stage), source, packets);
  render.start();
  pipeline.start();
  const auto threads_started = Clock::now();

  auto panel = std::make_unique<ButtonPanel>(appliance.buttons);
  if (!appliance.buttons.configured) log::info("no [buttons] in the configuration");
  const auto watchdog = notify.watchdog_interval();
  Clock::time_point last_ping = started, last_status_time{};
  std::uint64_t pipeline_beats = 0, render_beats = 0;
  Clock::time_point pipeline_moved = threads_started, render_moved = threads_started;
  // systemd arms the watchdog once start-up is complete (READY): pings, and the judgement of
  // a stalled thread, begin there. Before it, the first display open and frame (EGL set-up and
  // shader compiles, seconds on a loaded board) fall under TimeoutStartSec instead.
  bool ready = false, running = false, stuck_said = false;
  Clock::time_point switching_until{};
  std::string last_status;
  std::optional<std::future<ReloadResult>> reload;
  int status = 0;
  // The figures of the running kiosk, from READY on (start-up's preparation apart).
  Clock::time_point running_since{};
  CpuTimes cpu_at_ready;
  std::uint64_t running_rss = 0;
  std::uint64_t published_at_ready = 0;

  while (true) {
    // Wait for input: the buttons' edges, or the signals.
    const auto& fired = panel->open() ? panel->poll(20ms) : panel->poll(0ms);
    if (!panel->open()) {
      pollfd p{signals.fd(), POLLIN, 0};
      ::poll(&p, 1, 20);
    }
    const auto now = Clock::now();
    bool stop = false;
    for (int s; (s = signals.next()) != 0;) {
      if (s == SIGHUP) {
        if (reload) {
          log::info("SIGHUP: a reload is already under way");
          continue;
        }
        log::info("SIGHUP: reloading {}", options.config.string());
        notify.reloading();
        reload = std::async(std::launch::async, [&options, &state_dir, &notify] {
          ReloadResult r;
          config::Diagnostics d;
          if (!read_and_check(options.config, r.appliance, d)) {
            r.error = d.str();
            return r;
          }
          try {
            r.stage = prepare_stage(r.appliance, state_dir, notify, [] { return false; });
          } catch (const Error& e) {
            r.error = e.what();
          }
          return r;
        });
      } else {
        log::info("{}: stopping", s == SIGTERM ? "SIGTERM" : "SIGINT");
        stop = true;
      }
    }
    if (stop) break;
    // The buttons open once the kiosk is ready (a frame shown, READY): a press before that would
    // act on a picture nobody has seen yet.
    if (running) panel->maintain(now);

    for (const ButtonFire& f : fired) {
      log::info("button {}", f.describe());
      if (f.action != config::ButtonAction::installer_view &&
          f.action != config::ButtonAction::reset)
        switching_until = now + 600ms;  // the LED says the press was taken
      pipeline.act(f.action);
    }

    if (reload && reload->wait_for(0s) == std::future_status::ready) {
      ReloadResult r = reload->get();
      reload.reset();
      if (!r.error.empty()) {
        log_lines(log::Level::error, "reload refused, the running configuration stays: ", r.error);
      } else {
        if (r.appliance.display.backend != appliance.display.backend ||
            r.appliance.display.width != appliance.display.width ||
            r.appliance.display.height != appliance.display.height ||
            r.appliance.display.samples != appliance.display.samples ||
            r.appliance.display.device != appliance.display.device ||
            r.appliance.display.frames_dir != appliance.display.frames_dir ||
            r.appliance.display.hint != appliance.display.hint)
          log::warn("reload: [display] changes take effect at the next start");
        log::set_threshold(level_of(r.appliance.logging.level));
        pipeline.replace(std::move(r.stage));
        panel = std::make_unique<ButtonPanel>(r.appliance.buttons);
        if (running) panel->maintain(now);
        appliance = std::move(r.appliance);
      }
      last_status.clear();  // READY again with the status (systemd left the reloading state)
      ready = false;
    }

    if (const std::string why = render.failure() + pipeline.failure(); !why.empty()) {
      log::error("stopping: {}", why);
      status = kExitFailure;
      break;
    }

    KioskMode mode = pipeline.mode();
    if (now < switching_until || render.presented_key() != pipeline.character_key())
      mode = KioskMode::switching;
    panel->led(led_lit(led_pattern(mode, pipeline.kinect_present()), monotonic_ns()));

    // READY once a frame is shown (or 5 s after the threads started without a display: the
    // start-up's bakes do not count), then the STATUS line when it changed, at most once a
    // second. Not while the first display opening and frame are still under way: READY arms
    // the watchdog, and a first frame slower than 5 s (seen under ASan on a loaded machine)
    // was judged a stalled render thread; that wait is TimeoutStartSec's.
    const bool due =
        !ready ? (render.presented() > 0 || (now - threads_started > 5s && !render.starting()))
               : now - last_status_time >= 1s;
    if (due) {
      const Pipeline::Names names = pipeline.names();
      const std::string line =
          status_line({names.character, names.preset, mode, pipeline.kinect_present(),
                       render.display_present(), render.fps()});
      if (!ready) {
        notify.ready(line);
        ready = true;
        if (!running) {
          last_ping = now;  // the first ping half a period after READY
          running_since = now;
          cpu_at_ready = process_cpu_times();
          published_at_ready = packets.published();
        }
        running = true;
        log::info("ready: {}", line);
      } else if (line != last_status) {
        notify.status(line);
      }
      last_status = line;
      last_status_time = now;
      if (running) running_rss = process_memory().rss;  // steady state, for --stats
    }

    // The watchdog: pinged at half its period, and only while both threads move.
    if (pipeline.heartbeat().read() != pipeline_beats) {
      pipeline_beats = pipeline.heartbeat().read();
      pipeline_moved = now;
    }
    if (render.heartbeat().read() != render_beats) {
      render_beats = render.heartbeat().read();
      render_moved = now;
    }
    if (watchdog && running && now - last_ping >= *watchdog / 2) {
      const auto still = std::max(now - pipeline_moved, now - render_moved);
      if (still < *watchdog / 2) {
        notify.watchdog();
        last_ping = now;
        stuck_said = false;
      } else if (!stuck_said) {
        log::error(
            "the {} thread has not moved for {:.1f} s: no watchdog ping (systemd restarts "
            "mimicd)",
            now - pipeline_moved > now - render_moved ? "frame" : "render",
            std::chrono::duration<double>(still).count());
        stuck_said = true;
      }
    }
  }

  notify.stopping();
  const auto stopping = Clock::now();
  // Before the threads end: llvmpipe's threads' times are only there while they live.
  const CpuTimes cpu_at_stop = process_cpu_times();
  pipeline.stop();
  render.stop();
  if (reload) reload->wait();
  const double wall = std::chrono::duration<double>(Clock::now() - started).count();
  const CpuTimes cpu = process_cpu_times();
  const Memory mem = process_memory();
  log::info(
      "mimicd: {} frames in {:.1f} s; depth frame to submission median {:.2f} ms (p95 {:.2f}); "
      "renderer {:.2f} ms median; CPU {:.1f} % of a core ({:.1f} % in llvmpipe); peak RSS "
      "{:.0f} MB; stopped in {:.0f} ms",
      render.presented(), wall, latency.median(), latency.percentile(0.95), render_ms.median(),
      100 * (cpu.total - cpu_at_start.total) / wall,
      100 * (cpu.llvmpipe - cpu_at_start.llvmpipe) / wall, static_cast<double>(mem.peak) / 1e6,
      std::chrono::duration<double, std::milli>(Clock::now() - stopping).count());
  if (!options.stats.empty()) {
    const double run =
        running ? std::chrono::duration<double>(stopping - running_since).count() : 0;
    const CpuTimes run_cpu = running ? cpu_at_stop : cpu_at_ready;
    try {
      write_file_atomic(
          options.stats,
          fmt::format(
              "{{\"frames\": {}, \"wall_seconds\": {:.3f}, \"latency_ms\": {}, "
              "\"render_ms\": {}, \"queue_ms\": {}, \"tracking_ms\": {}, \"solve_ms\": {}, "
              "\"handoff_ms\": {}, \"prepare_ms\": {}, \"cpu_seconds\": {:.3f}, "
              "\"llvmpipe_seconds\": {:.3f}, \"run_seconds\": {:.3f}, \"run_cpu_seconds\": {:.3f}, "
              "\"run_llvmpipe_seconds\": {:.3f}, \"rss_bytes\": {}, \"running_rss_bytes\": {}, "
              "\"peak_rss_bytes\": {}, \"run_published_packets\": {}, \"dropped_packets\": {}, "
              "\"dropped_depth_frames\": {}}}\n",
              render.presented(), wall, json_samples(latency), json_samples(render_ms),
              json_samples(stages.queue), json_samples(stages.tracking), json_samples(stages.solve),
              json_samples(stages.handoff), json_samples(stages.prepare),
              cpu.total - cpu_at_start.total, cpu.llvmpipe - cpu_at_start.llvmpipe, run,
              run_cpu.total - cpu_at_ready.total, run_cpu.llvmpipe - cpu_at_ready.llvmpipe, mem.rss,
              running_rss, mem.peak, packets.published() - published_at_ready, packets.dropped(),
              source.dropped_frames()));
    } catch (const Error& e) {
      log::warn("stats: {}", e.what());
    }
  }
  return status;
}

}  // namespace mimic::app
