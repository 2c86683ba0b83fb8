#include "firmware/capture/record.hpp"

#include "firmware/core/log.hpp"

namespace mimic::capture {
namespace {
double wall_seconds() {
  using namespace std::chrono;
  return duration<double>(system_clock::now().time_since_epoch()).count();
}
}  // namespace

RecordResult record_dump(DepthSource& source, DumpWriter& writer, const RecordOptions& options,
                         const std::atomic<bool>* stop) {
  RecordResult result;
  auto last = std::chrono::steady_clock::now();
  while (options.frames == 0 || result.frames < options.frames) {
    if (stop && stop->load()) {
      result.ended = "stopped";
      break;
    }
    const auto limit = result.frames == 0 ? options.first_frame_wait : options.frame_wait;
    if (std::chrono::steady_clock::now() - last > limit) {
      result.ended = "no frame for " + std::to_string(limit.count()) + " ms";
      break;
    }
    SourceEvent ev = source.next(std::chrono::milliseconds(100));
    if (ev.kind == SourceEvent::Kind::lost) {
      result.ended = "lost: " + ev.detail;
      break;
    }
    if (ev.kind == SourceEvent::Kind::finished) {
      result.ended = "finished";
      break;
    }
    if (ev.kind != SourceEvent::Kind::frame) continue;
    last = std::chrono::steady_clock::now();
    const DepthFrame& f = ev.frame;
    const double now = wall_seconds();
    if (!f.rgb.empty()) writer.add_rgb(now, f.device_timestamp, f.rgb);
    writer.add_depth(now, f.device_timestamp, f.raw);
    writer.add_accel(now, f.device_timestamp, f.accel);
    ++result.frames;
    if (result.frames % 30 == 0) writer.flush();  // an interrupted recording stays playable
  }
  if (result.ended.empty()) result.ended = "frames";
  writer.finish();
  log::info("record: {} frames into {} ({})", result.frames, writer.dir().string(), result.ended);
  return result;
}

}  // namespace mimic::capture
