#include "firmware/render/skin_attributes.hpp"

#include <cmath>

#include <fmt/format.h>

#include "firmware/core/error.hpp"

namespace mimic::render {

PackedSkin pack_skin(const deform::BlendSkin& skin) {
  const auto V = static_cast<std::size_t>(skin.vertex_count);
  const auto K = static_cast<std::size_t>(skin.slots);
  if (skin.index.size() != V * K || skin.weight.size() != V * K)
    throw error_at("blend skin", fmt::format("index/weight arrays hold {}/{} entries, expected "
                                             "#V x K = {} x {}",
                                             skin.index.size(), skin.weight.size(), V, K));
  PackedSkin packed;
  packed.vertex_count = skin.vertex_count;
  packed.groups = slot_groups(skin.slots);
  const auto stride = static_cast<std::size_t>(packed.groups) * 4;
  packed.words.assign(V * stride, 0u);
  for (std::size_t v = 0; v < V; ++v) {
    for (std::size_t k = 0; k < K; ++k) {
      const float w = skin.weight[v * K + k];
      const std::uint16_t t = skin.index[v * K + k];
      if (!(w >= 0.0f && w <= 1.0f))
        throw error_at("blend skin",
                       fmt::format("vertex {} slot {}: weight {} is not in [0, 1]", v, k, w));
      if (t >= skin.transform_count)
        throw error_at("blend skin", fmt::format("vertex {} slot {}: transform index {} is not "
                                                 "below T = {}",
                                                 v, k, t, skin.transform_count));
      const auto q = static_cast<std::uint32_t>(std::lround(w * 65535.0f));
      packed.words[v * stride + k] = (static_cast<std::uint32_t>(t) << 16) | q;
    }
  }
  return packed;
}

}  // namespace mimic::render
