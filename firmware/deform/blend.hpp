#pragma once
// The two-level interpolation X = W R (paper §3.1, Eq. 8 "X = W R") in the compact form shared by
// the deformation module, the CPU reconstruction and the GPU vertex shader.
//
// The reduced space has T control transforms (one affine 3x4 transform per isoline, or per isoline
// loop). Every vertex blends K of them (K = 2 per field: the isolines below and above its field
// value, with the local fraction s, times the field's global weight w_i of Eq. 2-3):
//   x_v = sum_k weight(v,k) * A_{index(v,k)} * [rest_v; 1]
// so each row of W has K * 4 non-zeros per output coordinate. With identity transforms the rest
// pose comes back exactly (the weights of a vertex sum to 1).
#include <cstdint>
#include <span>
#include <vector>

namespace mimic::deform {

// Transforms: T by 12 floats, row-major 3x4 [A | t] per transform (rows give the x, y, z outputs),
// so the paper's per-coordinate unknown vector R_c (4 numbers per transform) is row c of each.
inline constexpr int kTransformFloats = 12;

// A read-only view; the arrays usually live in a mapped cache file.
struct BlendSkin {
  int vertex_count = 0;                  // #V
  int slots = 0;                         // K, transforms blended per vertex
  int transform_count = 0;               // T
  std::span<const float> rest;           // #V by 3 rest positions
  std::span<const std::uint16_t> index;  // #V by K transform indices (< T)
  std::span<const float> weight;         // #V by K blend weights, each row sums to 1
};

// Identity transforms, the rest pose: T by 12 floats (row-major 3x4 [I | 0] each).
std::vector<float> identity_transforms(int transform_count);
// The same in place, allocating nothing: every 12 floats of `transforms` become [I | 0].
void set_identity(std::span<float> transforms);

// X = W R on the CPU for every vertex: out is #V by 3. Vectorized; the fallback when the GPU blend
// is not available, and the reference the GPU path is tested against.
void blend_vertices(const BlendSkin& skin, std::span<const float> transforms, std::span<float> out);

}  // namespace mimic::deform
