#include "firmware/render/frame_check.hpp"

#include <algorithm>
#include <array>
#include <cstdlib>
#include <vector>

#include <fmt/format.h>

#include "firmware/core/error.hpp"

namespace mimic::render {

FrameFigures measure_frame(const Image& frame, const FrameCheckOptions& options) {
  if (frame.width < 8 || frame.height < 1 ||
      frame.rgb.size() !=
          static_cast<std::size_t>(frame.width) * static_cast<std::size_t>(frame.height) * 3)
    throw Error(
        fmt::format("measure_frame: a {}x{} image with {} bytes (expected at least 8x1, "
                    "3 bytes a pixel)",
                    frame.width, frame.height, frame.rgb.size()));
  const int border =
      std::max(1, static_cast<int>(options.border_fraction * static_cast<double>(frame.width)));
  FrameFigures f;
  long count = 0;
  std::vector<std::uint8_t> samples;
  for (int y = 0; y < frame.height; ++y) {
    // The row's backdrop: the per-channel median of its outer columns.
    std::array<int, 3> backdrop{};
    for (int c = 0; c < 3; ++c) {
      samples.clear();
      for (int x = 0; x < border; ++x) {
        samples.push_back(frame.at(x, y, c));
        samples.push_back(frame.at(frame.width - 1 - x, y, c));
      }
      std::nth_element(samples.begin(), samples.begin() + static_cast<long>(samples.size() / 2),
                       samples.end());
      backdrop[static_cast<std::size_t>(c)] = samples[samples.size() / 2];
    }
    for (int x = 0; x < frame.width; ++x) {
      int largest = 0;
      double low = 1e9, high = 0;  // the channels' ratios to the backdrop
      for (int c = 0; c < 3; ++c) {
        const int value = frame.at(x, y, c), back = backdrop[static_cast<std::size_t>(c)];
        largest = std::max(largest, std::abs(value - back));
        const double ratio = (value + 1.0) / (back + 1.0);
        low = std::min(low, ratio);
        high = std::max(high, ratio);
      }
      if (largest <= options.threshold) continue;
      if (high <= 1.0 && high - low <= options.shade_spread)
        continue;  // a shade, not the character
      ++count;
      f.left = f.left < 0 ? x : std::min(f.left, x);
      f.right = std::max(f.right, x);
      f.top = f.top < 0 ? y : f.top;
      f.bottom = y;
    }
  }
  f.coverage = static_cast<double>(count) /
               (static_cast<double>(frame.width) * static_cast<double>(frame.height));
  f.touches_edge = count > 0 && (f.left == 0 || f.top == 0 || f.right == frame.width - 1 ||
                                 f.bottom == frame.height - 1);
  return f;
}

}  // namespace mimic::render
