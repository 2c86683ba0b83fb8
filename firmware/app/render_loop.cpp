#include "firmware/app/render_loop.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>

#include <fmt/format.h>

#include "firmware/core/log.hpp"
#include "firmware/render/image.hpp"
#include "firmware/render/png.hpp"
#include "firmware/render/renderer.hpp"
#include "platform/display/kms_surface.hpp"
#include "platform/display/offscreen_surface.hpp"

namespace mimic::app {
namespace {
using Clock = std::chrono::steady_clock;

double ms_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}
}  // namespace

RenderLoop::RenderLoop(const config::Display& display, LatestSlot<FramePacket>& packets,
                       Samples& latency, Samples& render, StageSamples& stages, double stall_after)
    : display_(display),
      packets_(packets),
      latency_(latency),
      render_(render),
      stages_(stages),
      stall_after_(stall_after) {
  hint_ = text_image("STEP IN FRONT OF ME\nAND MOVE", std::max(2, display_.height / 180));
}

RenderLoop::~RenderLoop() {
  stop();
}

void RenderLoop::start() {
  thread_ = std::thread([this] { run(); });
}

void RenderLoop::stop() {
  stop_ = true;
  packets_.stop();
  if (thread_.joinable()) thread_.join();
}

double RenderLoop::fps() const {
  std::lock_guard lock(mutex_);
  return fps_;
}

std::string RenderLoop::failure() const {
  std::lock_guard lock(mutex_);
  return failure_;
}

bool RenderLoop::wait(std::chrono::milliseconds how_long) {
  const auto end = Clock::now() + how_long;
  while (!stop_ && Clock::now() < end) {
    heartbeat_.beat();
    std::this_thread::sleep_for(std::min<std::chrono::milliseconds>(
        std::chrono::milliseconds(50),
        std::chrono::duration_cast<std::chrono::milliseconds>(end - Clock::now()) +
            std::chrono::milliseconds(1)));
  }
  return !stop_;
}

std::unique_ptr<render::Surface> RenderLoop::open_surface() {
  if (display_.backend == "surfaceless")
    return std::make_unique<display::OffscreenSurface>(display_.width, display_.height);
  display::KmsOptions o;
  o.device = display_.device;
  o.width = display_.width;
  o.height = display_.height;
  o.refresh_hz = display_.fps;
  return std::make_unique<display::KmsSurface>(o);
}

void RenderLoop::run() {
  std::unique_ptr<render::Surface> surface;
  std::unique_ptr<render::Renderer> renderer;
  std::string last_problem;
  std::chrono::milliseconds backoff(1000);
  std::uint64_t drawn_key = 0;
  std::shared_ptr<const void> drawn_keep;  // what the renderer's character points into
  const bool write_frames = !display_.frames_dir.empty() && display_.backend == "surfaceless";
  std::ofstream frames_csv;
  if (write_frames) {
    std::error_code ec;
    std::filesystem::create_directories(display_.frames_dir, ec);
    frames_csv.open(display_.frames_dir / "frames.csv", std::ios::trunc);
    frames_csv << "file,presented,sequence,character,preset,mode,from_depth,time_ms\n";
  }
  fps_since_ = Clock::now();
  std::array<render::Overlay, 2> overlays;
  // The first frame shown (then the daemon says READY and opens the buttons): frames.csv's
  // time_ms and MIMIC_STALL's clock count from it.
  Clock::time_point first_shown{};
  while (!stop_) {
    if (stall_after_ >= 0 && first_shown != Clock::time_point{} &&
        std::chrono::duration<double>(Clock::now() - first_shown).count() > stall_after_) {
      log::warn("render thread: stalling on purpose (MIMIC_STALL)");
      while (!stop_) std::this_thread::sleep_for(std::chrono::milliseconds(50));
      break;
    }
    heartbeat_.beat();
    if (!surface) {
      try {
        surface = open_surface();
        render::RendererOptions options;
        options.samples = display_.samples;
        renderer = std::make_unique<render::Renderer>(*surface, options);
        drawn_key = 0;
        log::info("display: {}", surface->describe());
        last_problem.clear();
        backoff = std::chrono::milliseconds(1000);
      } catch (const Error& e) {
        renderer.reset();
        surface.reset();
        display_present_ = false;
        starting_ = false;
        if (e.what() != last_problem)
          log::warn("display: none ({}); trying again, at most every 30 s", e.what());
        last_problem = e.what();
        if (!wait(backoff)) break;
        backoff = std::min(backoff * 2, std::chrono::milliseconds(30000));
        continue;
      }
    }
    if (!packets_.take(std::chrono::milliseconds(100))) continue;
    const auto taken = Clock::now();
    FramePacket& p = packets_.front();
    try {
      if (p.character_key != drawn_key) {
        renderer->set_character(p.character, p.look);
        drawn_key = p.character_key;
        drawn_keep = p.keep;
      }
      std::size_t n = 0;
      if (p.installer_view && p.overlay_width > 0) {
        render::Overlay& o = overlays[n++];
        o = render::Overlay{};
        o.width = p.overlay_width;
        o.height = p.overlay_height;
        o.channels = 3;
        o.pixels = {p.overlay_rgb.data(), static_cast<std::size_t>(p.overlay_width) *
                                              static_cast<std::size_t>(p.overlay_height) * 3};
        o.version = p.overlay_version;
        render::place_in_corner(o, display_.width, display_.height, 0.3, 1);
      }
      if (display_.hint && p.mode == KioskMode::attract) {
        render::Overlay& o = overlays[n++];
        o = render::Overlay{};
        o.width = hint_.width;
        o.height = hint_.height;
        o.channels = 4;
        o.pixels = hint_.rgba;
        o.version = 1;
        o.screen_width = hint_.width;
        o.screen_height = hint_.height;
        o.x = (display_.width - hint_.width) / 2;
        o.y = display_.height - hint_.height - display_.height / 20;
        // A slow pulse, so the eye finds it.
        const double t = std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
        o.opacity = static_cast<float>(0.75 + 0.25 * std::sin(2 * 3.14159265358979 * t / 2.5));
      }
      renderer->set_overlays({overlays.data(), n});
      const auto submit = Clock::now();
      const bool shown = renderer->render(p.transforms);
      const auto done = Clock::now();
      if (p.from_depth) {
        latency_.add(ms_between(p.arrival, submit));
        stages_.queue.add(ms_between(p.arrival, p.picked));
        stages_.tracking.add(ms_between(p.picked, p.tracked));
        stages_.solve.add(ms_between(p.tracked, p.published));
        stages_.handoff.add(ms_between(p.published, taken));
        stages_.prepare.add(ms_between(taken, submit));
      }
      render_.add(ms_between(submit, done));
      if (!shown) {
        starting_ = false;
        if (display_present_.exchange(false)) log::warn("display: no monitor connected; waiting");
        continue;
      }
      if (!display_present_.exchange(true) && presented_ > 0) log::info("display: back");
      const std::uint64_t presented = ++presented_;
      starting_ = false;
      if (presented == 1) first_shown = done;
      presented_key_ = p.character_key;
      if (write_frames &&
          (presented - 1) % static_cast<std::uint64_t>(display_.frames_every) == 0) {
        const std::string file = fmt::format("frame_{:06d}.png", written_);
        render::write_png(display_.frames_dir / file, render::read_pixels(renderer->last_target()));
        frames_csv << fmt::format("{},{},{},{},{},{},{},{:.0f}\n", file, presented, p.sequence,
                                  p.character_index, p.preset_index, mode_name(p.mode),
                                  p.from_depth ? 1 : 0, ms_between(first_shown, done))
                   << std::flush;
        ++written_;
      }
      // The rate counts from the first frame shown (the display's opening is no frame time).
      if (presented == 1) fps_since_ = done;
      if (presented > 1) ++fps_frames_;
      const double since = std::chrono::duration<double>(done - fps_since_).count();
      if (since >= 1.0) {
        std::lock_guard lock(mutex_);
        fps_ = static_cast<double>(fps_frames_) / since;
        fps_frames_ = 0;
        fps_since_ = done;
      }
    } catch (const render::SurfaceLost& e) {
      log::warn("display: lost ({}); opening it again", e.what());
      renderer.reset();
      surface.reset();
      display_present_ = false;
      last_problem = e.what();
    } catch (const Error& e) {
      log::error("display: {}", e.what());
      std::lock_guard lock(mutex_);
      failure_ = e.what();
      break;
    }
  }
  renderer.reset();  // before its surface: it needs the context
  surface.reset();
}

}  // namespace mimic::app
