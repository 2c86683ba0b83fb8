#include "firmware/app/pipeline.hpp"

#include <pthread.h>

#include <algorithm>
#include <cstdio>
#include <cstring>

#include <fmt/format.h>

#include "firmware/app/text_image.hpp"
#include "firmware/capture/sensor_model.hpp"
#include "firmware/core/log.hpp"
#include "firmware/deform/blend.hpp"

namespace mimic::app {
namespace {
using Clock = std::chrono::steady_clock;

// The installer view's picture: half the depth image's size, enough to judge the fit in a corner.
constexpr double kOverlayScale = 0.5;
// A depth frame with fewer of its pixels in the sensor's range holds nobody (a person at 4.5 m
// covers about 3 % of the image; a real room, floor and walls, far more).
constexpr double kSeenAtLeast = 0.01;
}  // namespace

PipelineOptions pipeline_options(const config::Appliance& appliance) {
  PipelineOptions o;
  o.lost_seconds = appliance.kinect.lost_seconds;
  o.fps = appliance.display.fps;
  o.installer_view = appliance.display.installer_view;
  return o;
}

Pipeline::Pipeline(Stage stage, kinect::KinectSource& source, LatestSlot<FramePacket>& out)
    : source_(source), out_(out), stage_(std::move(stage)) {
  installer_view_ = stage_.options.installer_view;
  pending_actions_.reserve(16);
  character_changed();
  update_names();
}

Pipeline::~Pipeline() {
  stop();
}

void Pipeline::start() {
  thread_ = std::thread([this] {
    // Named, so /proc/PID/task/*/stat (and top -H) split the kiosk's CPU by thread.
    pthread_setname_np(pthread_self(), "mimicd-frame");
    try {
      run();
    } catch (const std::exception& e) {
      log::error("frame thread: {}", e.what());
      std::lock_guard lock(mutex_);
      failure_ = e.what();
    }
  });
}

void Pipeline::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void Pipeline::act(config::ButtonAction action) {
  std::lock_guard lock(mutex_);
  pending_actions_.push_back(action);
}

void Pipeline::replace(Stage stage) {
  std::lock_guard lock(mutex_);
  pending_stage_ = std::make_unique<Stage>(std::move(stage));
}

std::string Pipeline::failure() const {
  std::lock_guard lock(mutex_);
  return failure_;
}

Pipeline::Names Pipeline::names() const {
  std::lock_guard lock(mutex_);
  return names_;
}

// The names for the STATUS line, when the selection changed.
void Pipeline::update_names() {
  const scene::Scene& s = *stage_.scene;
  const scene::CharacterScene& c = scene::current_character(s);
  std::lock_guard lock(mutex_);
  names_.character = c.character.name;
  names_.preset = c.presets.empty() ? std::string("-")
                                    : c.presets[static_cast<std::size_t>(s.preset)].preset.name;
}

// What the render thread and the idle motion need of the current character.
void Pipeline::character_changed() {
  const scene::CharacterScene& c = scene::current_character(*stage_.scene);
  // A frame reads a few megabytes of the shown character's cache (its solver sections; the
  // renderer reads the skin once, to upload it): every cache's mapped pages leave the resident
  // set here, and what the new character reads comes back from the page cache as minor faults.
  // Without it every character once shown stayed resident (docs/architecture.md, figures).
  for (const scene::CharacterScene& other : stage_.scene->characters)
    other.cache.release_resident();
  ++character_key_;
  key_now_ = character_key_;
  character_ = scene::render_character(c);
  // The model's up axis is the view's y row of the display rotation (model -> view); the idle
  // sway turns about it through the bottom of the rest bounding box.
  up_ = c.character.display.rotation.row(1).transpose().cast<float>().normalized();
  const Eigen::Vector3f lo = c.rest_min.transpose().cast<float>();
  const Eigen::Vector3f hi = c.rest_max.transpose().cast<float>();
  const Eigen::Vector3f centre = 0.5f * (lo + hi);
  height_ = std::abs((hi - lo).dot(up_));
  pivot_ = centre - 0.5f * height_ * up_;
}

// The installer view while no depth frame comes: a dark picture that says so. Without it the
// corner kept the last frame's depth picture and "FOLLOWING" as if it were live.
void Pipeline::show_no_depth() {
  const int w = static_cast<int>(capture::kDepthWidth * kOverlayScale);
  const int h = static_cast<int>(capture::kDepthHeight * kOverlayScale);
  overlay_.width = w;
  overlay_.height = h;
  overlay_.rgb.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3, 40);
  const std::uint8_t white[3] = {255, 255, 255};
  draw_text(overlay_.rgb, w, h, 6, 6, "NO DEPTH FRAMES", 2, white);
  draw_text(overlay_.rgb, w, h, 6, 30, "IS THE KINECT PLUGGED IN?", 2, white);
  ++overlay_version_;
}

void Pipeline::apply(config::ButtonAction action) {
  scene::Scene& s = *stage_.scene;
  if (action == config::ButtonAction::installer_view) {
    installer_view_ = !installer_view_;
    if (installer_view_ && !kinect_present_) show_no_depth();
    log::info("installer view {}", installer_view_ ? "on" : "off");
    return;
  }
  if (action == config::ButtonAction::reset) {
    scene::reset(s);
    log::info("back to rest: {}", scene::current_character(s).character.name);
    return;
  }
  std::vector<int>& counts = preset_counts_;
  counts.clear();
  for (const auto& c : s.characters) counts.push_back(static_cast<int>(c.presets.size()));
  const Selection now{s.character, s.preset};
  const Selection next = select(now, action, counts);
  if (next == now) return;
  scene::select(s, next.character, next.preset);
  if (next.character != now.character) character_changed();
  update_names();
  const scene::CharacterScene& c = scene::current_character(s);
  log::info("now {} / {}", c.character.name,
            c.presets.empty() ? std::string("-")
                              : c.presets[static_cast<std::size_t>(s.preset)].preset.name);
}

bool Pipeline::apply_pending() {
  std::unique_ptr<Stage> stage;
  {
    std::lock_guard lock(mutex_);
    stage = std::move(pending_stage_);
    std::swap(actions_, pending_actions_);
  }
  if (stage) {
    stage_ = std::move(*stage);
    installer_view_ = stage_.options.installer_view;
    character_changed();
    update_names();
    log::info("configuration reloaded: {} characters", stage_.scene->characters.size());
  }
  const bool any = stage || !actions_.empty();
  for (const auto a : actions_) apply(a);
  actions_.clear();
  return any;
}

void Pipeline::publish(std::span<const float> transforms, bool from_depth,
                       const capture::DepthFrame* frame, double time, double dt) {
  FramePacket& p = out_.back();
  const scene::Scene& s = *stage_.scene;
  p.keep = stage_.scene;
  p.character_key = character_key_;
  p.character = character_;
  p.look = scene::current_character(s).look;
  p.transforms.assign(transforms.begin(), transforms.end());
  // Attract mode idles; the motion eases out over a second when someone is followed.
  sway_ = ease_towards(sway_, mode_ == KioskMode::attract ? 1.0 : 0.0, dt, 1.0);
  idle_sway(p.transforms, time, sway_, pivot_, up_, height_);
  p.mode = mode_;
  p.kinect_present = kinect_present_;
  p.installer_view = installer_view_;
  if (installer_view_ && overlay_.width > 0) {
    p.overlay_width = overlay_.width;
    p.overlay_height = overlay_.height;
    p.overlay_rgb.assign(overlay_.rgb.begin(), overlay_.rgb.end());
    p.overlay_version = overlay_version_;
  }
  p.from_depth = from_depth;
  p.arrival = frame ? frame->arrival : Clock::time_point{};
  p.picked = picked_;
  p.tracked = tracked_;
  p.sequence = fitted_sequence_;
  p.character_index = s.character;
  p.preset_index = s.preset;
  p.published = Clock::now();
  out_.publish();
}

void Pipeline::run() {
  const auto period = std::chrono::milliseconds(1000 / std::max(1, stage_.options.fps));
  // Attract mode draws a third as often (10 a second at 30): the idle sway turns at most 4.5
  // degrees a second, under half a degree a frame (2 px at the edge of a character 900 px tall,
  // the breath half a pixel), which still reads as a smooth idle; every frame not drawn is
  // llvmpipe's (or the GPU's) work saved while nobody looks: the kiosk's most of its time. Depth
  // frames are still fitted as they come, so a visitor is followed from the frame that finds
  // them; a button's action is drawn at once.
  const auto attract_period = 3 * period;
  const auto slack = std::chrono::milliseconds(5);  // depth frames come at 33.3 ms, not 33
  const Clock::time_point start = Clock::now();
  Clock::time_point last_step = start;
  actions_.reserve(16);
  preset_counts_.reserve(64);
  while (!stop_) {
    if (stage_.options.stall_after >= 0 &&
        std::chrono::duration<double>(Clock::now() - start).count() > stage_.options.stall_after) {
      log::warn("frame thread: stalling on purpose (MIMIC_STALL)");
      while (!stop_) std::this_thread::sleep_for(std::chrono::milliseconds(50));
      break;
    }
    heartbeat_.beat();
    const bool acted = apply_pending();
    capture::SourceEvent ev = source_.next(period);
    const Clock::time_point now = Clock::now();
    picked_ = tracked_ = now;
    const double time = std::chrono::duration<double>(now - start).count();
    const double dt = std::chrono::duration<double>(now - last_step).count();
    const capture::DepthFrame* frame = nullptr;
    // Between depth frames, the visitor's last fit holds the pose (the Kinect gives 30 a second,
    // the display's clock may tick between two; a Kinect that slows down, drops frames or is
    // replayed slower than real time gives fewer): stepping with nobody would ease the character
    // towards rest between every two frames.
    const Skeleton* skeleton = user_present_ ? &held_ : &nobody_;
    bool blind = false;
    switch (ev.kind) {
      case capture::SourceEvent::Kind::frame: {
        if (!kinect_present_) log::info("kinect: frames are coming");
        kinect_present_ = true;
        frame = &ev.frame;
        const tracking::TrackResult& r = stage_.tracker->track(ev.frame);
        // Next to nothing in the sensor's range (covered, blinded, garbage): nobody can be there,
        // so the tracker's hold of a visitor through an occlusion (1.5 s) is not waited out and
        // attract mode comes after lost_seconds.
        blind = capture::in_range_fraction(ev.frame.mm) < kSeenAtLeast;
        skeleton = blind ? &nobody_ : &r.skeleton;
        held_ = *skeleton;
        fitted_sequence_ = ev.frame.sequence;
        tracked_ = Clock::now();
        if (r.skeleton.tracked && !blind) last_user_ = now;
        if (installer_view_) {
          tracking::draw_overlay(ev.frame, r, nullptr, overlay_, kOverlayScale);
          char caption[96];
          std::snprintf(caption, sizeof caption, "PEOPLE %d  %s %.2f", r.people,
                        r.skeleton.tracked ? "FOLLOWING" : "NOBODY FOLLOWED",
                        static_cast<double>(r.body_confidence));
          const std::uint8_t white[3] = {255, 255, 255};
          draw_text(overlay_.rgb, overlay_.width, overlay_.height, 6, 6, caption, 2, white);
          ++overlay_version_;
        }
        if (blind) stage_.tracker->reset();  // after the overlay: it reads the tracker's labels
        break;
      }
      case capture::SourceEvent::Kind::lost:
        kinect_present_ = false;
        held_ = nobody_;
        skeleton = &nobody_;
        stage_.tracker->reset();
        show_no_depth();
        break;
      case capture::SourceEvent::Kind::found:
        kinect_present_ = true;
        stage_.tracker->reset();
        log::info("kinect: {}", ev.detail);
        break;
      case capture::SourceEvent::Kind::timeout:
      case capture::SourceEvent::Kind::finished:
        break;
    }
    const bool present =
        kinect_present_ && last_user_ != Clock::time_point{} &&
        std::chrono::duration<double>(now - last_user_).count() <= stage_.options.lost_seconds;
    if (present != user_present_) {
      user_present_ = present;
      log::info("{}", present ? "a visitor in front" : "nobody in front");
    }
    mode_ = user_present_ ? KioskMode::tracking : KioskMode::attract;
    // Without a depth frame, step only on the self-clock; in attract mode only at its rate.
    const bool due = mode_ == KioskMode::attract ? now - last_step >= attract_period - slack
                                                 : frame || now - last_step >= period;
    if (due || acted) {
      const std::span<const float> transforms = scene::step(*stage_.scene, *skeleton, time);
      publish(transforms, frame != nullptr, frame, time, dt);
      last_step = now;
    }
    if (ev.kind == capture::SourceEvent::Kind::frame) source_.recycle(std::move(ev.frame));
    mode_now_ = static_cast<int>(mode_);
    kinect_now_ = kinect_present_;
    key_now_ = character_key_;
  }
}

}  // namespace mimic::app
