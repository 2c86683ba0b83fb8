#include "firmware/capture/dump_source.hpp"

#include <thread>

#include "firmware/capture/sensor_model.hpp"

namespace mimic::capture {

DumpSource::DumpSource(const std::filesystem::path& dir, DumpSourceOptions options)
    : index_(read_dump_index(dir)), options_(options) {}

SourceEvent DumpSource::next(std::chrono::milliseconds timeout) {
  SourceEvent ev;
  while (cursor_ < index_.entries.size()) {
    const DumpEntry& e = index_.entries[cursor_];
    const std::filesystem::path path = index_.dir / e.file;
    // The cursor moves past each file before it is read: a damaged file throws once, and the
    // next call goes on with the files after it (a damaged depth file still uses its sequence
    // number, so later frames keep their place in the recording).
    if (e.gap) {  // the device gone for a while: the last reading holds, the next frame is due
      ++cursor_;  // at its own wall-clock time
      continue;
    }
    if (e.type == 'a') {
      ++cursor_;
      accel_ = read_accel_file(path);
      continue;
    }
    if (e.type == 'r') {
      ++cursor_;
      if (options_.with_rgb) rgb_ = read_rgb_file(path);
      continue;
    }
    if (options_.paced) {
      const auto now = std::chrono::steady_clock::now();
      if (first_wallclock_ < 0) {
        first_wallclock_ = e.wallclock;
        start_ = now;
      }
      const auto due = start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                    std::chrono::duration<double>(e.wallclock - first_wallclock_));
      if (due > now + timeout) {
        std::this_thread::sleep_for(timeout);
        return ev;  // timeout: the frame is not due yet
      }
      std::this_thread::sleep_until(due);
    }
    ++cursor_;
    ev.kind = SourceEvent::Kind::frame;
    DepthFrame& f = ev.frame;
    const std::uint64_t sequence = sequence_++;
    f.raw = read_depth_file(path);
    f.mm.resize(f.raw.size());
    disparity_to_mm(f.raw, f.mm);
    f.device_timestamp = e.timestamp;
    f.timestamp_us = clock_.unwrap_us(e.timestamp);
    f.sequence = sequence;
    f.accel = accel_;
    f.gravity = gravity_from_accel(accel_);
    f.tilt_degrees = accel_.tilt_half_degrees / 2.0;
    if (options_.with_rgb) f.rgb = rgb_;
    return ev;
  }
  ev.kind = SourceEvent::Kind::finished;
  return ev;
}

}  // namespace mimic::capture
