#pragma once
// The depth-difference features of Shotton et al. 2011 (Eq. 1 there), on the followed user's depth
// at half resolution (320x240):
//
//   f(x; u, v) = d(x + u / d(x)) - d(x + v / d(x))
//
// x a pixel of the user, d(x) its depth in metres, u and v offsets in pixel metres (so a feature
// probes the same distance across the body at any depth); a probe off the user, or off the image,
// reads kFeatureBackground. v = 0 probes the pixel itself (a unary feature). Responses are in mm.
//
//   depth  kFeaturePixels, mm: the user's depth, kFeatureBackground elsewhere (and at holes)
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "firmware/capture/depth_frame.hpp"
#include "firmware/capture/sensor_model.hpp"

namespace mimic::tracking {

inline constexpr int kFeatureScale = 2;  // feature pixels per side of a depth pixel block
inline constexpr int kFeatureWidth = capture::kDepthWidth / kFeatureScale;
inline constexpr int kFeatureHeight = capture::kDepthHeight / kFeatureScale;
inline constexpr int kFeaturePixels = kFeatureWidth * kFeatureHeight;
inline constexpr std::uint16_t kFeatureBackground = 10000;

struct FeatureImage {
  std::vector<std::uint16_t> depth;  // kFeaturePixels
  std::uint16_t at(int x, int y) const {
    return depth[static_cast<std::size_t>(y * kFeatureWidth + x)];
  }
  // A probe: off the image reads background.
  std::uint16_t probe(int x, int y) const {
    if (static_cast<unsigned>(x) >= static_cast<unsigned>(kFeatureWidth) ||
        static_cast<unsigned>(y) >= static_cast<unsigned>(kFeatureHeight))
      return kFeatureBackground;
    return at(x, y);
  }
};

// The part of a feature image that is not background (training keeps thousands of them): the
// same probes as the whole image.
struct FeatureCrop {
  int x0 = 0, y0 = 0, width = 0, height = 0;
  std::vector<std::uint16_t> depth;  // width * height
  std::uint16_t probe(int x, int y) const {
    const int u = x - x0, v = y - y0;
    if (static_cast<unsigned>(u) >= static_cast<unsigned>(width) ||
        static_cast<unsigned>(v) >= static_cast<unsigned>(height))
      return kFeatureBackground;
    return depth[static_cast<std::size_t>(v * width + u)];
  }
};

// The crop of an image's non-background pixels (empty when there are none).
FeatureCrop crop_feature_image(const FeatureImage& image);

// One feature: the two probes' offsets, pixel metres at the feature image's scale.
struct DepthFeature {
  std::int16_t ux = 0, uy = 0, vx = 0, vy = 0;
};

// A box of feature pixels, inclusive.
struct FeatureBox {
  int x0 = 0, y0 = 0, x1 = kFeatureWidth - 1, y1 = kFeatureHeight - 1;
};

// The user's depth from a 640x480 frame (mm) and its labels: each feature pixel takes the first
// pixel of its 2x2 block with a reading and the label `user`. Only `box` is looked at (the user's
// bounding box); everything else reads background.
void make_feature_image(std::span<const std::uint16_t> mm, std::span<const std::uint8_t> labels,
                        std::uint8_t user, const FeatureBox& box, FeatureImage& out);

// f(x; u, v) for the pixel (x, y) of depth d (mm; 1000 / d is precomputed as inv_m), over a
// FeatureImage or a FeatureCrop.
template <typename Image>
inline float feature_response(const Image& image, int x, int y, std::uint16_t d, float inv_m,
                              const DepthFeature& f) {
  const auto offset = [inv_m](std::int16_t o) {
    return static_cast<int>(std::floor(static_cast<float>(o) * inv_m + 0.5f));
  };
  const std::uint16_t a = image.probe(x + offset(f.ux), y + offset(f.uy));
  const std::uint16_t b = (f.vx | f.vy) == 0 ? d : image.probe(x + offset(f.vx), y + offset(f.vy));
  return static_cast<float>(a) - static_cast<float>(b);
}

// The camera of the feature image (the depth camera's intrinsics at half scale).
capture::Intrinsics feature_intrinsics(const capture::Intrinsics& K);

}  // namespace mimic::tracking
