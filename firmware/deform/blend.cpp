#include "firmware/deform/blend.hpp"

#include <algorithm>
#include <cstring>

#include <fmt/format.h>

#include "firmware/core/error.hpp"

namespace mimic::deform {
namespace {

// On x86-64 the loop is also compiled for AVX2+FMA and picked at load time (the bench machines and
// desktops have it); the board (aarch64) gets NEON from the plain build.
// Not under a sanitizer: the clones' resolver is instrumented and runs while the loader relocates
// the program, before the sanitizer's runtime is up (under TSan, test_mimicd crashed there).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && \
    !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#define MIMIC_BLEND_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define MIMIC_BLEND_CLONES
#endif

// GCC/Clang vector types: AVX (8 lanes) on x86-64-v3, two SSE or NEON registers elsewhere.
typedef float Lanes8 __attribute__((vector_size(32)));
typedef float Lanes4 __attribute__((vector_size(16)));

// x_v = (sum_k w_k A_k) [rest_v; 1]: blend the K 3x4 transforms first (rows 0-1 in 8 lanes, row 2
// in 4), then apply the blended transform once. Two accumulator pairs (even and odd slots) halve
// the chain of dependent adds, which otherwise bounds the loop (one add latency per slot).
MIMIC_BLEND_CLONES
void blend_kernel(int vertex_count, int slots, const float* __restrict rest,
                  const std::uint16_t* __restrict index, const float* __restrict weight,
                  const float* __restrict transforms, float* __restrict out) {
  auto load = [&](int slot_index, Lanes8& r01, Lanes4& r2) {
    const float* t = transforms + static_cast<std::ptrdiff_t>(slot_index) * kTransformFloats;
    std::memcpy(&r01, t, sizeof r01);  // unaligned loads
    std::memcpy(&r2, t + 8, sizeof r2);
  };
  for (int v = 0; v < vertex_count; ++v) {
    Lanes8 a01 = {}, b01 = {};
    Lanes4 a2 = {}, b2 = {};
    const std::uint16_t* idx = index + static_cast<std::ptrdiff_t>(v) * slots;
    const float* w = weight + static_cast<std::ptrdiff_t>(v) * slots;
    int k = 0;
    for (; k + 1 < slots; k += 2) {
      Lanes8 r01, s01;
      Lanes4 r2, s2;
      load(idx[k], r01, r2);
      load(idx[k + 1], s01, s2);
      a01 += w[k] * r01;
      a2 += w[k] * r2;
      b01 += w[k + 1] * s01;
      b2 += w[k + 1] * s2;
    }
    if (k < slots) {
      Lanes8 r01;
      Lanes4 r2;
      load(idx[k], r01, r2);
      a01 += w[k] * r01;
      a2 += w[k] * r2;
    }
    a01 += b01;
    a2 += b2;
    const float x = rest[3 * v], y = rest[3 * v + 1], z = rest[3 * v + 2];
    out[3 * v + 0] = a01[0] * x + a01[1] * y + a01[2] * z + a01[3];
    out[3 * v + 1] = a01[4] * x + a01[5] * y + a01[6] * z + a01[7];
    out[3 * v + 2] = a2[0] * x + a2[1] * y + a2[2] * z + a2[3];
  }
}

}  // namespace

std::vector<float> identity_transforms(int transform_count) {
  std::vector<float> T(static_cast<std::size_t>(std::max(transform_count, 0)) * kTransformFloats);
  set_identity(T);
  return T;
}

void set_identity(std::span<float> transforms) {
  for (std::size_t i = 0; i < transforms.size(); ++i) {
    const std::size_t k = i % kTransformFloats;  // row k / 4, column k % 4
    transforms[i] = (k == 0 || k == 5 || k == 10) ? 1.0f : 0.0f;
  }
}

void blend_vertices(const BlendSkin& skin, std::span<const float> transforms,
                    std::span<float> out) {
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
