// X = W R on the CPU (firmware/deform/blend.hpp) against a plain per-vertex loop, for slot counts
// that exercise the kernel's paired accumulators and its odd tail.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "firmware/core/index.hpp"
#include "firmware/deform/blend.hpp"

namespace mimic::deform {
namespace {

TEST(Blend, MatchesAPlainLoopForEverySlotCount) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  const int nv = 57, nt = 9;
  for (int slots = 1; slots <= 7; ++slots) {
    std::vector<float> rest(nv * 3), weight(static_cast<std::size_t>(nv * slots)),
        T(nt * kTransformFloats);
    std::vector<std::uint16_t> index(static_cast<std::size_t>(nv * slots));
    for (float& x : rest) x = u(rng);
    for (float& x : T) x = u(rng);
    for (std::size_t i = 0; i < index.size(); ++i) {
      index[i] = static_cast<std::uint16_t>(rng() % nt);
      weight[i] = u(rng);
    }
    const BlendSkin skin{nv, slots, nt, rest, index, weight};
    std::vector<float> out(nv * 3);
    blend_vertices(skin, T, out);
    for (int v = 0; v < nv; ++v)
      for (int r = 0; r < 3; ++r) {
        double x = 0.0;
        const std::size_t at = to_size(3 * v);  // vertex v in rest and out
        for (int k = 0; k < slots; ++k) {
          const std::size_t slot = to_size(v * slots + k);
          const float* t = &T[std::size_t{index[slot]} * kTransformFloats + to_size(4 * r)];
          const double p = t[0] * rest[at] + t[1] * rest[at + 1] + t[2] * rest[at + 2] + t[3];
          x += weight[slot] * p;
        }
        EXPECT_NEAR(out[at + to_size(r)], x, 1e-5) << "slots " << slots << " vertex " << v;
      }
  }
}

}  // namespace
}  // namespace mimic::deform
