#pragma once
// Statistics of raw depth frames that tell a Kinect v1 recording's character (used to hold the
// simulator to a real recording; `mimic dump` prints them):
//   - hole side: holes between a near object and the background behind it, summed over the
//     object's left and right edges along image rows (the projector's shadow falls on one side);
//   - disparity noise: RMS of (raw - mean of its 4 neighbours) where all five are valid and the
//     neighbours lie within 2 raw steps of each other (smooth surfaces);
//   - edge holes: the fraction of holes among pixels within 3 columns of a depth edge.
#include <cstdint>
#include <span>

namespace mimic::capture {

struct DepthStatistics {
  double holes_left = 0;    // hole pixels beside near objects' left edges (image columns)
  double holes_right = 0;   // ... beside their right edges
  double edge_count = 0;    // near/far transitions found
  double noise_sum_sq = 0;  // sum of squared residuals
  double noise_count = 0;
  double edge_pixels = 0;  // pixels within 3 columns of an edge
  double edge_holes = 0;   // of which holes

  // Share of the edge holes on the right side (0.5: even; > 0.5: right).
  double right_share() const;
  double disparity_noise() const;
  double edge_hole_fraction() const;
  void add(const DepthStatistics& other);
};

// raw: 480*640 row-major 11-bit disparities (2047 = hole). Adds into `stats`.
void accumulate_depth_statistics(std::span<const std::uint16_t> raw, DepthStatistics& stats);

}  // namespace mimic::capture
