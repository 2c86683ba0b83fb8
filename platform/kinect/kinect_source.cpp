#include "platform/kinect/kinect_source.hpp"

#include <dlfcn.h>
#include <sys/time.h>

#include <cstdlib>
#include <cstring>
#include <utility>

#include <fmt/ranges.h>
#include <libfreenect.h>

#include "firmware/capture/fakenect_dump.hpp"
#include "firmware/capture/sensor_model.hpp"
#include "firmware/core/error.hpp"
#include "firmware/core/log.hpp"
#include "platform/kinect/usb_hotplug.hpp"

// fakenect's libfreenect.so lacks the device-attribute calls: refer to them weakly so the same
// binary runs against either library (a missing symbol resolves to null).
#pragma weak freenect_list_device_attributes
#pragma weak freenect_free_device_attributes

namespace mimic::kinect {
namespace {

using capture::SourceEvent;

struct ContextDeleter {
  void operator()(freenect_context* c) const { freenect_shutdown(c); }
};
struct DeviceDeleter {
  void operator()(freenect_device* d) const { freenect_close_device(d); }
};

freenect_led_options to_freenect(capture::Led led) {
  switch (led) {
    case capture::Led::off:
      return LED_OFF;
    case capture::Led::green:
      return LED_GREEN;
    case capture::Led::red:
      return LED_RED;
    case capture::Led::yellow:
      return LED_YELLOW;
    case capture::Led::blink_green:
      return LED_BLINK_GREEN;
    case capture::Led::blink_red_yellow:
      return LED_BLINK_RED_YELLOW;
  }
  return LED_GREEN;
}

// Camera serials of the attached devices (empty when the library cannot list them).
std::vector<std::string> list_serials(freenect_context* ctx) {
  std::vector<std::string> serials;
  if (!freenect_list_device_attributes || !freenect_free_device_attributes) return serials;
  freenect_device_attributes* list = nullptr;
  if (freenect_list_device_attributes(ctx, &list) < 0) return serials;
  for (auto* a = list; a; a = a->next)
    serials.emplace_back(a->camera_serial ? a->camera_serial : "");
  freenect_free_device_attributes(list);
  return serials;
}

}  // namespace

// Declared in the header so the thread's state can hold it; destroyed in reverse: streams stop,
// the device closes, then the context shuts down.
struct KinectSource::Device {
  std::unique_ptr<freenect_context, ContextDeleter> ctx;
  std::unique_ptr<freenect_device, DeviceDeleter> dev;
  bool depth_started = false, video_started = false;
  ~Device() {
    if (dev && depth_started) freenect_stop_depth(dev.get());
    if (dev && video_started) freenect_stop_video(dev.get());
    dev.reset();
    ctx.reset();
  }
};

KinectSource::KinectSource(KinectOptions options) : options_(std::move(options)) {
  spare_.reserve(options_.queue_frames + 2);
  thread_ = std::thread([this] { run(); });
}

KinectSource::~KinectSource() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

std::string KinectSource::describe() const {
  std::lock_guard lock(mutex_);
  const std::string& serial = opened_serial_.empty() ? options_.serial : opened_serial_;
  return serial.empty() ? std::string("the first Kinect") : "the Kinect with serial " + serial;
}

std::size_t KinectSource::dropped_frames() const {
  std::lock_guard lock(mutex_);
  return dropped_;
}

void KinectSource::set_led(capture::Led led) {
  std::lock_guard lock(mutex_);
  led_request_ = led;
}

SourceEvent KinectSource::next(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  if (!ready_.wait_for(lock, timeout, [&] { return !queue_.empty(); })) {
    if (!flowing_ || lost_said_ ||
        std::chrono::steady_clock::now() - last_posted_frame_ <= options_.stall_timeout)
      return {};
    // Frames flowed and stopped, and the event thread has not said so (held by libfreenect).
    lost_said_ = true;
    flowing_ = false;
    SourceEvent ev;
    ev.kind = SourceEvent::Kind::lost;
    ev.detail = "no frame for " + std::to_string(options_.stall_timeout.count()) + " ms";
    log::warn("kinect: lost ({}); waiting for frames", ev.detail);
    return ev;
  }
  SourceEvent ev = std::move(queue_.front());
  queue_.pop_front();
  return ev;
}

void KinectSource::post(SourceEvent ev) {
  {
    std::lock_guard lock(mutex_);
    if (ev.kind == SourceEvent::Kind::frame) {
      std::size_t frames = 0;
      for (const auto& e : queue_) frames += e.kind == SourceEvent::Kind::frame;
      if (frames >= options_.queue_frames) {
        for (auto it = queue_.begin(); it != queue_.end(); ++it)
          if (it->kind == SourceEvent::Kind::frame) {
            // Its buffers serve a later frame.
            if (spare_.size() < options_.queue_frames + 2) spare_.push_back(std::move(it->frame));
            queue_.erase(it);
            ++dropped_;
            break;
          }
      }
    }
    queue_.push_back(std::move(ev));
  }
  ready_.notify_one();
}

// Under fakenect, what FAKENECT_PATH names is checked before libfreenect sees it: fakenect ends
// the whole process (exit(1)) when the variable or the folder's INDEX.txt is missing, and crashes
// on a truncated file. Empty when it can be played, or when the real libfreenect is loaded.
std::string KinectSource::check_replay() const {
  Dl_info info{};
  if (!dladdr(reinterpret_cast<void*>(&freenect_init), &info) || !info.dli_fname ||
      std::filesystem::path(info.dli_fname).parent_path().filename() != "fakenect")
    return {};
  const char* dir = std::getenv("FAKENECT_PATH");
  if (!dir || !*dir)
    return "fakenect's libfreenect is loaded but FAKENECT_PATH is not set (expected a dump "
           "folder with an INDEX.txt)";
  try {
    capture::validate_dump(dir);
  } catch (const Error& e) {
    return fmt::format("FAKENECT_PATH={} cannot be replayed: {}", dir, e.what());
  }
  return {};
}

bool KinectSource::try_open(std::string& why) {
  if (!replay_checked_) {  // once: a dump does not mend itself, and checking reads every file
    replay_checked_ = true;
    replay_refused_ = check_replay();
    if (!replay_refused_.empty())
      log::error("kinect: {}; running without depth frames (attract mode)", replay_refused_);
  }
  if (!replay_refused_.empty()) {
    why = replay_refused_;
    return false;
  }
  auto d = std::make_unique<Device>();
  freenect_context* ctx = nullptr;
  if (freenect_init(&ctx, nullptr) < 0 || !ctx) {
    why = "freenect_init failed";
    return false;
  }
  d->ctx.reset(ctx);
  freenect_set_log_level(ctx, FREENECT_LOG_WARNING);
  freenect_select_subdevices(
      ctx, static_cast<freenect_device_flags>(FREENECT_DEVICE_MOTOR | FREENECT_DEVICE_CAMERA));
  const int count = freenect_num_devices(ctx);
  if (count <= 0) {
    why = "no Kinect attached";
    return false;
  }
  freenect_device* dev = nullptr;
  std::string serial = options_.serial;
  if (serial.empty() && count > 1) {
    const auto serials = list_serials(ctx);
    log::warn("kinect: {} devices attached, opening the first{}{}; choose one by serial", count,
              serials.empty() ? "" : " of ", fmt::join(serials, ", "));
  }
  const int rc = serial.empty() ? freenect_open_device(ctx, &dev, 0)
                                : freenect_open_device_by_camera_serial(ctx, &dev, serial.c_str());
  if (rc < 0 || !dev) {
    why =
        serial.empty() ? "cannot open the Kinect" : "cannot open the Kinect with serial " + serial;
    return false;
  }
  d->dev.reset(dev);
  freenect_set_user(dev, this);
  freenect_set_depth_callback(dev, [](freenect_device* dv, void* data, std::uint32_t ts) {
    static_cast<KinectSource*>(freenect_get_user(dv))->on_depth(data, ts);
  });
  if (freenect_set_depth_mode(
          dev, freenect_find_depth_mode(FREENECT_RESOLUTION_MEDIUM, FREENECT_DEPTH_11BIT)) < 0 ||
      freenect_start_depth(dev) < 0) {
    why = "cannot start the 11-bit depth stream";
    return false;
  }
  d->depth_started = true;
  if (options_.rgb) {
    freenect_set_video_callback(dev, [](freenect_device* dv, void* data, std::uint32_t) {
      static_cast<KinectSource*>(freenect_get_user(dv))->on_video(data);
    });
    if (freenect_set_video_mode(
            dev, freenect_find_video_mode(FREENECT_RESOLUTION_MEDIUM, FREENECT_VIDEO_RGB)) < 0 ||
        freenect_start_video(dev) < 0) {
      why = "cannot start the RGB stream";
      return false;
    }
    d->video_started = true;
  }
  freenect_set_led(dev, to_freenect(led_));
  if (options_.tilt_degrees && freenect_set_tilt_degs(dev, *options_.tilt_degrees) < 0)
    log::warn("kinect: cannot set the tilt to {} degrees", *options_.tilt_degrees);
  {
    std::lock_guard lock(mutex_);
    opened_serial_ = serial;
  }
  device_ = std::move(d);
  streaming_ = false;
  last_frame_ = std::chrono::steady_clock::now();
  clock_.reset();
  return true;
}

void KinectSource::recycle(capture::DepthFrame&& frame) {
  std::lock_guard lock(mutex_);
  if (spare_.size() < options_.queue_frames + 2) spare_.push_back(std::move(frame));
}

void KinectSource::on_depth(const void* data, std::uint32_t timestamp) {
  SourceEvent ev;
  ev.kind = SourceEvent::Kind::frame;
  {
    std::lock_guard lock(mutex_);
    if (!spare_.empty()) {
      ev.frame = std::move(spare_.back());
      spare_.pop_back();
    }
  }
  capture::DepthFrame& f = ev.frame;
  f.arrival = std::chrono::steady_clock::now();
  f.raw.resize(capture::kDepthPixels);
  std::memcpy(f.raw.data(), data, capture::kDepthPixels * sizeof(std::uint16_t));
  for (auto& r : f.raw) r &= 0x07ff;  // 11 bits; the upper bits carry nothing
  f.mm.resize(f.raw.size());
  capture::disparity_to_mm(f.raw, f.mm);
  f.device_timestamp = timestamp;
  f.timestamp_us = clock_.unwrap_us(timestamp);
  f.sequence = sequence_++;
  freenect_device* dev = device_->dev.get();
  freenect_update_tilt_state(dev);
  if (const freenect_raw_tilt_state* s = freenect_get_tilt_state(dev)) {
    f.accel.ax = s->accelerometer_x;
    f.accel.ay = s->accelerometer_y;
    f.accel.az = s->accelerometer_z;
    f.accel.tilt_half_degrees = s->tilt_angle;
    f.accel.tilt_status = static_cast<std::int32_t>(s->tilt_status);
  }
  f.gravity = capture::gravity_from_accel(f.accel);
  f.tilt_degrees = f.accel.tilt_half_degrees / 2.0;
  if (options_.rgb) {
    f.rgb = std::move(rgb_);
    rgb_.clear();
  } else {
    f.rgb.clear();
  }
  last_frame_ = std::chrono::steady_clock::now();
  streaming_ = true;
  bool was_lost = false;
  {
    std::lock_guard lock(mutex_);
    was_lost = std::exchange(lost_said_, false);
    flowing_ = true;
    last_posted_frame_ = last_frame_;
  }
  if (was_lost) {
    SourceEvent found;
    found.kind = SourceEvent::Kind::found;
    found.detail = "found again: " + describe() + " delivers frames";
    post(std::move(found));
  }
  post(std::move(ev));
}

void KinectSource::on_video(const void* data) {
  const auto* bytes = static_cast<const std::uint8_t*>(data);
  rgb_.assign(bytes, bytes + capture::kDepthPixels * 3);
}

void KinectSource::run() {
  UsbHotplug hotplug([this](bool arrived) {
    std::lock_guard lock(mutex_);
    if (arrived)
      arrived_ = true;
    else if (device_)
      stop_streaming_reason_ = "USB device left";
  });
  auto report_lost = [&](const std::string& why) {
    device_.reset();
    {
      std::lock_guard lock(mutex_);
      flowing_ = false;
      if (std::exchange(lost_said_, true)) return;  // said already (by next(): a stall)
    }
    log::warn("kinect: lost ({}); re-opening every {} ms", why, options_.reopen_interval.count());
    SourceEvent ev;
    ev.kind = SourceEvent::Kind::lost;
    ev.detail = why;
    post(std::move(ev));
  };
  bool first = true;
  while (true) {
    {
      std::unique_lock lock(mutex_);
      if (stop_) break;
      if (!device_ && !first) {
        // Wait out the re-open interval, cut short by a hot-plug arrival or stop.
        const auto deadline = std::chrono::steady_clock::now() + options_.reopen_interval;
        while (!stop_ && !arrived_ && std::chrono::steady_clock::now() < deadline) {
          lock.unlock();
          hotplug.poll();
          lock.lock();
          wake_.wait_for(lock, std::chrono::milliseconds(50), [&] { return stop_ || arrived_; });
        }
        if (stop_) break;
      }
      arrived_ = false;
    }
    if (!device_) {
      std::string why;
      if (!try_open(why)) {
        device_.reset();
        report_lost(why);  // reported once per loss; the loop keeps trying
        first = false;
        continue;
      }
      first = false;
    }
    hotplug.poll();
    std::string left;
    std::optional<capture::Led> led;
    {
      std::lock_guard lock(mutex_);
      left.swap(stop_streaming_reason_);
      led.swap(led_request_);
    }
    if (!left.empty()) {
      report_lost(left);
      continue;
    }
    if (led) {
      led_ = *led;
      freenect_set_led(device_->dev.get(), to_freenect(led_));
    }
    timeval tv{0, 100000};
    const int rc = freenect_process_events_timeout(device_->ctx.get(), &tv);
    if (rc < 0) {
      report_lost(streaming_ ? "process_events failed (unplugged, or the end of a fakenect dump)"
                             : "the device delivers nothing");
      continue;
    }
    if (std::chrono::steady_clock::now() - last_frame_ > options_.stall_timeout)
      report_lost("no frame for " + std::to_string(options_.stall_timeout.count()) + " ms");
  }
  device_.reset();
}

std::filesystem::path fakenect_library_dir() {
  namespace fs = std::filesystem;
  auto has_library = [](const fs::path& dir) {
    std::error_code ec;
    return !dir.empty() && fs::exists(dir / "libfreenect.so", ec);
  };
  if (const char* env = std::getenv("MIMIC_FAKENECT_DIR"); env && has_library(env)) return env;
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&freenect_init), &info) && info.dli_fname) {
    fs::path dir = fs::path(info.dli_fname).parent_path();
    if (dir.filename() == "fakenect" && has_library(dir)) return dir;  // already running under it
    if (has_library(dir / "fakenect")) return dir / "fakenect";
  }
#if defined(__x86_64__)
  const fs::path guess = "/usr/lib/x86_64-linux-gnu/fakenect";
#elif defined(__aarch64__)
  const fs::path guess = "/usr/lib/aarch64-linux-gnu/fakenect";
#elif defined(__arm__)
  const fs::path guess = "/usr/lib/arm-linux-gnueabihf/fakenect";
#else
  const fs::path guess = "/usr/lib/fakenect";
#endif
  return has_library(guess) ? guess : fs::path();
}

}  // namespace mimic::kinect
