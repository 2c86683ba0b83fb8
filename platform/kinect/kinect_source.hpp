#pragma once
// The Kinect v1 through libfreenect, as a capture::DepthSource.
//
// One event thread owns every libfreenect call (libfreenect is not thread-safe): it opens the
// device (by camera serial when given), streams 11-bit depth at 640x480 (RGB only when asked),
// applies LED requests, and turns callbacks into events on a bounded queue. When the device stops
// delivering (process_events fails, no frame for `stall_timeout`, a libusb hot-plug "left"
// notification, or the end of a fakenect dump) it reports `lost`, closes everything and re-opens
// every `reopen_interval` (at once on a hot-plug "arrived") until frames flow again, then reports
// `found`. A stall is also judged on the consumer's side, in next(): libfreenect may hold the event
// thread (fakenect sleeps through a recording's gap inside process_events), and the kiosk must not
// wait for it to say the frames stopped. Nothing here blocks longer than the caller's timeout or
// one process_events call.
//
// Under fakenect (the fakenect libfreenect.so first on LD_LIBRARY_PATH, FAKENECT_PATH=DUMP) this
// very code replays a recording; see fakenect_library_dir().
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "firmware/capture/depth_source.hpp"

namespace mimic::kinect {

struct KinectOptions {
  std::string serial;  // camera serial; empty: the first device
  bool rgb = false;    // also stream RGB (attached to the next depth frame)
  std::chrono::milliseconds reopen_interval{1000};
  std::chrono::milliseconds stall_timeout{2000};  // streaming but no frame this long: lost
  std::size_t queue_frames = 8;  // frames kept when the consumer is slow (oldest dropped)
  // The tilt motor's angle, set each time the device is opened (config [kinect] tilt; degrees,
  // up positive, -27 .. 27); nullopt: left as it is.
  std::optional<double> tilt_degrees;
};

class KinectSource final : public capture::DepthSource {
 public:
  explicit KinectSource(KinectOptions options = {});
  ~KinectSource() override;
  KinectSource(const KinectSource&) = delete;
  KinectSource& operator=(const KinectSource&) = delete;

  capture::SourceEvent next(std::chrono::milliseconds timeout) override;
  void set_led(capture::Led led) override;
  std::string describe() const override;
  // Frames dropped because the consumer fell behind.
  std::size_t dropped_frames() const;
  // Hands a frame's buffers back once the consumer is done with it: the next frames reuse them,
  // so a consumer that recycles what it took makes the stream allocation-free once warm.
  void recycle(capture::DepthFrame&& frame);

  struct Device;  // the open libfreenect context and device (RAII), event-thread only

 private:
  void run();
  void post(capture::SourceEvent ev);
  void on_depth(const void* data, std::uint32_t timestamp);
  void on_video(const void* data);
  bool try_open(std::string& why);
  std::string check_replay() const;

  KinectOptions options_;
  mutable std::mutex mutex_;
  std::condition_variable ready_;  // events queued
  std::condition_variable wake_;   // stop or hot-plug arrival
  std::deque<capture::SourceEvent> queue_;
  std::size_t dropped_ = 0;
  bool stop_ = false;
  bool arrived_ = false;               // a hot-plug arrival since the last open attempt
  std::string stop_streaming_reason_;  // set by a hot-plug departure
  std::optional<capture::Led> led_request_;
  capture::Led led_ = capture::Led::green;
  std::string opened_serial_;
  std::vector<capture::DepthFrame> spare_;  // recycled frames (their buffers), a few at most
  // Said by either thread: `lost` posted and no frame since (the next one posts `found`); and
  // when the last frame came while frames flow (next() judges a stall by it: the event thread
  // cannot while libfreenect holds it, as fakenect's pacing does through a recording's gap).
  bool lost_said_ = false;
  bool flowing_ = false;
  std::chrono::steady_clock::time_point last_posted_frame_;

  // Event-thread state.
  std::unique_ptr<Device> device_;
  bool replay_checked_ = false;
  std::string
      replay_refused_;      // why fakenect's dump cannot be played; empty: it can (or no fakenect)
  bool streaming_ = false;  // a frame arrived since the last open
  std::chrono::steady_clock::time_point last_frame_;
  capture::DeviceClock clock_;
  std::uint64_t sequence_ = 0;
  std::vector<std::uint8_t> rgb_;

  std::thread thread_;  // last: started when everything above exists
};

// The folder holding fakenect's libfreenect.so for this machine's libfreenect:
// $MIMIC_FAKENECT_DIR, else <dir of the loaded libfreenect>/fakenect, else
// /usr/lib/<multiarch>/fakenect. Empty when none has a libfreenect.so.
std::filesystem::path fakenect_library_dir();

}  // namespace mimic::kinect
