#include "firmware/simulate/depth_sensor.hpp"

#include <algorithm>
#include <cmath>

#include "firmware/core/random.hpp"

namespace mimic::simulate {
namespace {

using capture::kDepthHeight;
using capture::kDepthPixels;
using capture::kDepthWidth;

constexpr float kGrazingStart = 0.26f;            // cos 75 degrees: holes begin
constexpr float kGrazingAll = 0.12f;              // cos 83 degrees: all holes
constexpr float kErodeProbability = 0.5f;         // a near surface's boundary pixel
constexpr float kErodeSecondProbability = 0.25f;  // the pixel next to it
constexpr float kCorrelatedShare = 0.8f;          // of the noise variance (see sense_depth)
constexpr float kNoiseScale = 1.425e-6f;  // capture::axial_noise_sigma_mm(z) = kNoiseScale z^2
constexpr float kDisparityOffset = static_cast<float>(capture::kDisparityOffset);
constexpr float kInverseDisparityScale = static_cast<float>(1.0 / capture::kDisparityScale);

// out = the 3x3 box mean of in (edges clamped), via `tmp`.
void box_filter_3x3(const std::vector<float>& in, std::vector<float>& out,
                    std::vector<float>& tmp) {
  tmp.resize(in.size());
  out.resize(in.size());
  for (int v = 0; v < kDepthHeight; ++v) {
    const float* r = in.data() + v * kDepthWidth;
    float* t = tmp.data() + v * kDepthWidth;
    for (int u = 0; u < kDepthWidth; ++u)
      t[u] = r[std::max(u - 1, 0)] + r[u] + r[std::min(u + 1, kDepthWidth - 1)];
  }
  for (int v = 0; v < kDepthHeight; ++v) {
    const float* up = tmp.data() + std::max(v - 1, 0) * kDepthWidth;
    const float* mid = tmp.data() + v * kDepthWidth;
    const float* down = tmp.data() + std::min(v + 1, kDepthHeight - 1) * kDepthWidth;
    float* o = out.data() + v * kDepthWidth;
    for (int u = 0; u < kDepthWidth; ++u) o[u] = (up[u] + mid[u] + down[u]) * (1.0f / 9.0f);
  }
}

}  // namespace

void sense_depth(const capture::Intrinsics& K, const DepthImage& camera,
                 const DepthImage& projector, bool noise, std::uint64_t seed,
                 SensorScratch& scratch, std::vector<std::uint16_t>& raw) {
  raw.assign(kDepthPixels, capture::kNoReading);
  std::uint16_t* out = raw.data();
  const float* z = camera.z.data();
  const float* c = camera.cosine.data();
  if (!noise) {
    for (int i = 0; i < kDepthPixels; ++i)
      if (z[i] >= capture::kMinRangeMm && z[i] <= capture::kMaxRangeMm)
        out[i] = capture::mm_to_disparity(z[i]);
    return;
  }
  Random rng(seed);
  // The Kinect matches blocks of the speckle pattern, so neighbouring pixels' errors are alike:
  // the noise is a spatially correlated part (white noise box-filtered over 3x3, rescaled to unit
  // variance) plus an independent part, kCorrelatedShare of the variance in the first.
  scratch.white.resize(kDepthPixels);
  for (float& w : scratch.white) w = rng.near_normal_float();
  box_filter_3x3(scratch.white, scratch.smooth, scratch.blur);
  const float* smooth = scratch.smooth.data();
  const float* shadow = projector.z.data();  // what the projector sees first, per pixel
  const float a = std::sqrt(kCorrelatedShare) * 3.0f, b = std::sqrt(1.0f - kCorrelatedShare);
  const float fx_offset = static_cast<float>(K.fx * kProjectorOffsetMm);
  for (int v = 0; v < kDepthHeight; ++v) {
    for (int u = 0; u < kDepthWidth; ++u) {
      const int i = v * kDepthWidth + u;
      const float depth = z[i];
      if (depth < capture::kMinRangeMm || depth > capture::kMaxRangeMm) continue;
      const float cosine = c[i];
      if (cosine < kGrazingAll) continue;
      if (cosine < kGrazingStart &&
          rng.uniform_float() < (kGrazingStart - cosine) / (kGrazingStart - kGrazingAll))
        continue;
      // The projector's ray to this point (same row, column u + fx b / z): a nearer surface there
      // means the point lies in its shadow.
      const int pu = static_cast<int>(std::lround(static_cast<float>(u) + fx_offset / depth));
      if (pu >= 0 && pu < kDepthWidth) {
        const float pz = shadow[v * kDepthWidth + pu];
        if (pz > 0 && pz < depth - std::max(15.0f, 0.01f * depth)) continue;
      }
      // Eroded edges: a pixel on the boundary of a near surface drops out now and then, the next
      // one in less often (the block matcher's window straddles the edge).
      const auto beyond = [&](int j) {
        return j >= 0 && j < kDepthPixels && (z[j] == 0 || z[j] > depth * 1.05f + 50);
      };
      const bool boundary =
          beyond(i - 1) || beyond(i + 1) || beyond(i - kDepthWidth) || beyond(i + kDepthWidth);
      const bool second = !boundary && (beyond(i - 2) || beyond(i + 2) ||
                                        beyond(i - 2 * kDepthWidth) || beyond(i + 2 * kDepthWidth));
      if (boundary && rng.uniform_float() < kErodeProbability) continue;
      if (second && rng.uniform_float() < kErodeSecondProbability) continue;
      const float grazing = 1.0f + 2.0f * (1.0f - cosine) * (1.0f - cosine);
      const float n = a * smooth[i] + b * rng.near_normal_float();
      const float noisy = depth + kNoiseScale * depth * depth * grazing * n;
      // capture::mm_to_disparity, in float (the noise dwarfs the rounding differences).
      const float d = (1000.0f / noisy - kDisparityOffset) * kInverseDisparityScale + 0.5f;
      if (d >= 0.0f && d < capture::kNoReading) out[i] = static_cast<std::uint16_t>(d);
    }
  }
}

}  // namespace mimic::simulate
