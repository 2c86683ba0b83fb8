// The three statistics the realism test compares (capture/depth_statistics.hpp), on frames built
// here whose answers are known: hole side, 4-neighbour disparity noise, holes near depth edges.
#include "firmware/capture/depth_statistics.hpp"

#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "firmware/capture/depth_frame.hpp"
#include "firmware/capture/sensor_model.hpp"
#include "firmware/core/index.hpp"

namespace mimic::capture {
namespace {

// A wall at 3 m with a near block (1.5 m) in columns [200, 400) and `left`/`right` hole columns
// beside its left and right edges.
std::vector<std::uint16_t> block_frame(int left, int right) {
  std::vector<std::uint16_t> raw(kDepthPixels, mm_to_disparity(3000));
  for (int v = 0; v < kDepthHeight; ++v)
    for (int u = 0; u < kDepthWidth; ++u) {
      auto& p = raw[to_size(v * kDepthWidth + u)];
      if (u >= 200 && u < 400)
        p = mm_to_disparity(1500);
      else if ((u >= 200 - left && u < 200) || (u >= 400 && u < 400 + right))
        p = kNoReading;
    }
  return raw;
}

TEST(DepthStatistics, FindsTheShadowSideOfNearObjects) {
  DepthStatistics s;
  accumulate_depth_statistics(block_frame(12, 0), s);
  EXPECT_EQ(s.edge_count, 2 * kDepthHeight);
  EXPECT_EQ(s.holes_left, 12.0 * kDepthHeight);
  EXPECT_EQ(s.holes_right, 0);
  EXPECT_EQ(s.right_share(), 0);
  DepthStatistics t;
  accumulate_depth_statistics(block_frame(3, 9), t);
  EXPECT_NEAR(t.right_share(), 0.75, 1e-12);
}

TEST(DepthStatistics, EdgeHoleFractionCountsThreeColumnsEachSide) {
  DepthStatistics s;
  accumulate_depth_statistics(block_frame(4, 0), s);
  // Left edge: the 4 holes, the wall and block pixels around them and 3 columns beyond each:
  // 12 pixels, 4 holes. Right edge: the two pixels and 3 columns beyond each: 8, no hole.
  EXPECT_NEAR(s.edge_hole_fraction(), 4.0 / (12 + 8), 1e-12);
  DepthStatistics none;
  accumulate_depth_statistics(block_frame(0, 0), none);
  EXPECT_EQ(none.edge_hole_fraction(), 0);
}

TEST(DepthStatistics, NoiseIsTheResidualAgainstTheFourNeighbourMean) {
  // A flat frame has none; independent +-1 raw noise gives sqrt(1 + 4/16) = 1.118.
  DepthStatistics flat;
  accumulate_depth_statistics(std::vector<std::uint16_t>(kDepthPixels, 700), flat);
  EXPECT_EQ(flat.disparity_noise(), 0);
  std::mt19937 rng(3);
  std::vector<std::uint16_t> raw(kDepthPixels);
  for (auto& r : raw) r = static_cast<std::uint16_t>(700 + (rng() & 1 ? 1 : -1));
  DepthStatistics noisy;
  accumulate_depth_statistics(raw, noisy);
  EXPECT_NEAR(noisy.disparity_noise(), 1.118, 0.01);
  // Pixels whose neighbours span more than 2 raw steps are not smooth surface: skipped.
  DepthStatistics edges;
  accumulate_depth_statistics(block_frame(0, 0), edges);
  EXPECT_EQ(edges.disparity_noise(), 0);
}

}  // namespace
}  // namespace mimic::capture
