#include "firmware/tracking/depth_features.hpp"

#include <algorithm>
#include <cstddef>

namespace mimic::tracking {

void make_feature_image(std::span<const std::uint16_t> mm, std::span<const std::uint8_t> labels,
                        std::uint8_t user, const FeatureBox& box, FeatureImage& out) {
  out.depth.resize(kFeaturePixels);
  std::fill(out.depth.begin(), out.depth.end(), kFeatureBackground);
  const int x0 = std::max(0, box.x0), x1 = std::min(kFeatureWidth - 1, box.x1);
  const int y0 = std::max(0, box.y0), y1 = std::min(kFeatureHeight - 1, box.y1);
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const std::size_t i = static_cast<std::size_t>(y * kFeatureWidth + x);
      std::uint16_t d = kFeatureBackground;
      for (int k = 0; k < 4 && d == kFeatureBackground; ++k) {
        const std::size_t p =
            static_cast<std::size_t>((2 * y + (k >> 1)) * capture::kDepthWidth + 2 * x + (k & 1));
        if (labels[p] == user && mm[p] != 0) d = mm[p];
      }
      out.depth[i] = d;
    }
}

FeatureCrop crop_feature_image(const FeatureImage& image) {
  int x0 = kFeatureWidth, y0 = kFeatureHeight, x1 = -1, y1 = -1;
  for (int y = 0; y < kFeatureHeight; ++y)
    for (int x = 0; x < kFeatureWidth; ++x)
      if (image.at(x, y) != kFeatureBackground)
        x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  FeatureCrop c;
  if (x1 < 0) return c;
  c.x0 = x0, c.y0 = y0, c.width = x1 - x0 + 1, c.height = y1 - y0 + 1;
  c.depth.resize(static_cast<std::size_t>(c.width * c.height));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      c.depth[static_cast<std::size_t>((y - y0) * c.width + x - x0)] = image.at(x, y);
  return c;
}

capture::Intrinsics feature_intrinsics(const capture::Intrinsics& K) {
  // Feature pixel x covers depth pixels 2x and 2x + 1: its centre is at depth pixel 2x + 0.5.
  return {K.fx / kFeatureScale, K.fy / kFeatureScale, (K.cx - 0.5) / kFeatureScale,
          (K.cy - 0.5) / kFeatureScale};
}

}  // namespace mimic::tracking
