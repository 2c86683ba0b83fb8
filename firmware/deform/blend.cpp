#include "firmware/deform/blend.hpp"

#include <fmt/format.h>

#include "firmware/core/error.hpp"

namespace mimic::deform {
namespace {

// On x86-64 the loop is also compiled for AVX2+FMA and picked at load time (the bench machines and
// desktops have it); the board (aarch64) gets NEON from the plain build.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
#define MIMIC_BLEND_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define MIMIC_BLEND_CLONES
#endif

// x_v = (sum_k w_k A_k) [rest_v; 1]: blend the K 3x4 transforms first (12 lanes, vectorized by
// the compiler), then apply the blended transform once.
MIMIC_BLEND_CLONES
void blend_kernel(int vertex_count, int slots, const float* __restrict rest,
                  const std::uint16_t* __restrict index, const float* __restrict weight,
                  const float* __restrict transforms, float* __restrict out) {
  for (int v = 0; v < vertex_count; ++v) {
    float a[kTransformFloats] = {};
    const std::uint16_t* idx = index + static_cast<std::ptrdiff_t>(v) * slots;
    const float* w = weight + static_cast<std::ptrdiff_t>(v) * slots;
    for (int k = 0; k < slots; ++k) {
      const float* t = transforms + static_cast<std::ptrdiff_t>(idx[k]) * kTransformFloats;
      const float wk = w[k];
      for (int j = 0; j < kTransformFloats; ++j) a[j] += wk * t[j];
    }
    const float x = rest[3 * v], y = rest[3 * v + 1], z = rest[3 * v + 2];
    for (int r = 0; r < 3; ++r)
      out[3 * v + r] = a[4 * r] * x + a[4 * r + 1] * y + a[4 * r + 2] * z + a[4 * r + 3];
  }
}

}  // namespace

void blend_vertices(const BlendSkin& skin, std::span<const float> transforms, std::span<float> out) {
  const auto nv = static_cast<std::size_t>(skin.vertex_count);
  const auto nk = nv * static_cast<std::size_t>(skin.slots);
  if (skin.rest.size() != nv * 3 || skin.index.size() != nk || skin.weight.size() != nk)
    throw Error(fmt::format("blend_vertices: skin arrays do not match {} vertices by {} slots",
                            skin.vertex_count, skin.slots));
  if (transforms.size() != static_cast<std::size_t>(skin.transform_count) * kTransformFloats)
    throw Error(fmt::format("blend_vertices: {} transform floats, expected {} by {}",
                            transforms.size(), skin.transform_count, kTransformFloats));
  if (out.size() != nv * 3)
    throw Error(fmt::format("blend_vertices: output holds {} floats, expected {} by 3", out.size(),
                            skin.vertex_count));
  blend_kernel(skin.vertex_count, skin.slots, skin.rest.data(), skin.index.data(),
               skin.weight.data(), transforms.data(), out.data());
}

}  // namespace mimic::deform
