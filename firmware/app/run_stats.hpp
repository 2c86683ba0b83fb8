#pragma once
// What mimicd measures about itself while it runs, for its summary line at exit and for the
// daemon benchmark (tests/benchmarks): a frame's latency from the depth frame's arrival to its
// submission to the GPU and the renderer's own time apart (with llvmpipe that is the raster
// time), frames presented, and the process's CPU time per thread kind and resident memory.
#include <array>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <string>

namespace mimic::app {

// A fixed ring of the latest samples (milliseconds) with their median and 95th percentile.
class Samples {
 public:
  void add(double ms);
  std::size_t count() const;  // all ever added
  double median() const;      // over the ring (0 when empty)
  double percentile(double p) const;

 private:
  static constexpr std::size_t kRing = 4096;
  mutable std::mutex mutex_;
  std::array<double, kRing> ring_{};
  std::size_t count_ = 0;
};

// Where a depth frame's latency goes, stage by stage (ms, frames that made a frame shown): in the
// Kinect adapter's queue until the frame thread takes it (queue), the skeleton fit (tracking),
// filter, retarget and the reduced solve up to the hand-off (solve), in the hand-off until the
// render thread takes the packet (handoff), and the render thread's own work before it submits
// (prepare: character switch, overlays). Their sum is the latency RenderLoop reports.
struct StageSamples {
  Samples queue, tracking, solve, handoff, prepare;
};

// CPU seconds of this process (getrusage), and of the threads Mesa's llvmpipe starts
// ("llvmpipe-N", from /proc/self/task/*/stat; zero where /proc cannot be read).
struct CpuTimes {
  double total = 0;
  double llvmpipe = 0;
};
CpuTimes process_cpu_times();

// Resident memory of this process now and at its peak, bytes (/proc/self/status VmRSS, VmHWM).
struct Memory {
  std::uint64_t rss = 0;
  std::uint64_t peak = 0;
};
Memory process_memory();

}  // namespace mimic::app
