#pragma once
// A DepthSource over a fakenect dump read by our own validating reader (fakenect_dump.hpp), for
// offline tools (track, bench, tests): no libfreenect, no pacing by default, a bad file is an Error
// naming it (thrown once: the next call goes on after it, and a damaged depth file keeps its
// sequence number, so the frames after it keep theirs), the end of the dump is a `finished` event.
#include <filesystem>

#include "firmware/capture/depth_source.hpp"
#include "firmware/capture/fakenect_dump.hpp"

namespace mimic::capture {

struct DumpSourceOptions {
  bool with_rgb = false;  // attach r-*.ppm frames (the latest before each depth frame)
  bool paced = false;     // sleep so frames arrive at the recording's wall-clock rate
};

class DumpSource final : public DepthSource {
 public:
  explicit DumpSource(const std::filesystem::path& dir, DumpSourceOptions options = {});
  SourceEvent next(std::chrono::milliseconds timeout) override;
  void set_led(Led) override {}
  std::string describe() const override { return "dump " + index_.dir.string(); }
  const DumpIndex& index() const { return index_; }

 private:
  DumpIndex index_;
  DumpSourceOptions options_;
  std::size_t cursor_ = 0;
  std::uint64_t sequence_ = 0;
  AccelSample accel_{};  // zeros (no reading) until the dump's first a-*.dump, as libfreenect
  std::vector<std::uint8_t> rgb_;
  DeviceClock clock_;
  double first_wallclock_ = -1;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace mimic::capture
