#pragma once
// Recording what a depth source delivers as a fakenect dump (what `mimic record` does): per frame
// an r-*.ppm (when the frame carries colour), the d-*.pgm with the device timestamp, and the
// a-*.dump accelerometer state, named with the host's wall clock as fakenect-record names them.
#include <atomic>
#include <chrono>
#include <string>

#include "firmware/capture/depth_source.hpp"
#include "firmware/capture/fakenect_dump.hpp"

namespace mimic::capture {

struct RecordOptions {
  int frames = 0;  // stop after this many depth frames (0: until lost, finished or stopped)
  std::chrono::milliseconds first_frame_wait{10000};  // give up when nothing arrives this long
  std::chrono::milliseconds frame_wait{3000};         // ... or when frames stop this long
};

struct RecordResult {
  int frames = 0;
  std::string ended;  // why recording stopped ("frames", "lost: ...", "finished", "stopped", ...)
};

RecordResult record_dump(DepthSource& source, DumpWriter& writer, const RecordOptions& options,
                         const std::atomic<bool>* stop = nullptr);

}  // namespace mimic::capture
