#pragma once
// The per-vertex attributes of the GPU vertex blend (X = W R in the vertex shader).
//
// Each of the K slots of a vertex (deform/blend.hpp) packs into one 32-bit word:
//   bits 31..16  transform index (< T <= 65535)
//   bits 15..0   weight quantized to 1/65535 (the shader renormalizes by the sum, so the rest
//                pose still comes back exactly: identity transforms give the rest position)
// and the words go four to a uvec4 attribute: G = ceil(K / 4) attributes, padded with zero words.
// So K = 16 (8 fields) costs 64 bytes a vertex, once, and the frame uploads only T x 48 bytes.
#include <cstdint>
#include <vector>

#include "firmware/deform/blend.hpp"

namespace mimic::render {

// Packed slot words: #V by 4G, row-major.
struct PackedSkin {
  int vertex_count = 0;
  int groups = 0;  // G uvec4 attributes a vertex
  std::vector<std::uint32_t> words;
};

inline int slot_groups(int slots) {
  return (slots + 3) / 4;
}

// Packs `skin`. Throws mimic::Error when a weight is outside [0, 1] or not finite, or an index is
// not below T.
PackedSkin pack_skin(const deform::BlendSkin& skin);

// Unpacks slot `k` of a packed vertex (for tests and the shader's documentation).
inline std::uint16_t packed_index(std::uint32_t word) {
  return static_cast<std::uint16_t>(word >> 16);
}
inline float packed_weight(std::uint32_t word) {
  return static_cast<float>(word & 0xffffu) * (1.0f / 65535.0f);
}

}  // namespace mimic::render
