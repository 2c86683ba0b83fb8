#include "firmware/capture/depth_statistics.hpp"

#include <algorithm>
#include <cmath>

#include "firmware/capture/depth_frame.hpp"
#include "firmware/capture/sensor_model.hpp"

namespace mimic::capture {
namespace {

constexpr int kMaxGap = 40;     // a longer run of holes is not an edge's shadow
constexpr int kEdgeWindow = 3;  // columns each side of an edge

bool is_step(double near_mm, double far_mm) {
  return far_mm - near_mm > std::max(100.0, 0.08 * near_mm);
}

void row_edges(const std::uint16_t* row, DepthStatistics& s) {
  const DisparityTable& mm = disparity_table();
  int prev = -1;  // last valid column
  for (int u = 0; u < kDepthWidth; ++u) {
    if (mm[row[u]] == 0) continue;
    if (prev >= 0) {
      const int gap = u - prev - 1;
      const double a = mm[row[prev]], b = mm[row[u]];
      const bool right_edge = is_step(a, b);  // near on the left, far on the right
      const bool left_edge = is_step(b, a);
      if (gap <= kMaxGap && (right_edge || left_edge)) {
        s.edge_count += 1;
        (right_edge ? s.holes_right : s.holes_left) += gap;
        const int lo = std::max(0, prev - kEdgeWindow),
                  hi = std::min(kDepthWidth - 1, u + kEdgeWindow);
        for (int k = lo; k <= hi; ++k) {
          s.edge_pixels += 1;
          s.edge_holes += mm[row[k]] == 0;
        }
      }
    }
    prev = u;
  }
}

}  // namespace

double DepthStatistics::right_share() const {
  const double total = holes_left + holes_right;
  return total > 0 ? holes_right / total : 0.5;
}
double DepthStatistics::disparity_noise() const {
  return noise_count > 0 ? std::sqrt(noise_sum_sq / noise_count) : 0;
}
double DepthStatistics::edge_hole_fraction() const {
  return edge_pixels > 0 ? edge_holes / edge_pixels : 0;
}
void DepthStatistics::add(const DepthStatistics& o) {
  holes_left += o.holes_left;
  holes_right += o.holes_right;
  edge_count += o.edge_count;
  noise_sum_sq += o.noise_sum_sq;
  noise_count += o.noise_count;
  edge_pixels += o.edge_pixels;
  edge_holes += o.edge_holes;
}

void accumulate_depth_statistics(std::span<const std::uint16_t> raw, DepthStatistics& s) {
  if (raw.size() != static_cast<std::size_t>(kDepthPixels)) return;
  const std::uint16_t* d = raw.data();
  for (int v = 0; v < kDepthHeight; ++v) row_edges(d + v * kDepthWidth, s);
  for (int v = 1; v + 1 < kDepthHeight; ++v)
    for (int u = 1; u + 1 < kDepthWidth; ++u) {
      const int i = v * kDepthWidth + u;
      const int n[4] = {d[i - 1], d[i + 1], d[i - kDepthWidth], d[i + kDepthWidth]};
      if (d[i] >= kNoReading || n[0] >= kNoReading || n[1] >= kNoReading || n[2] >= kNoReading ||
          n[3] >= kNoReading)
        continue;
      const auto [lo, hi] = std::minmax({n[0], n[1], n[2], n[3]});
      if (hi - lo > 2) continue;
      const double r = d[i] - (n[0] + n[1] + n[2] + n[3]) / 4.0;
      s.noise_sum_sq += r * r;
      s.noise_count += 1;
    }
}

}  // namespace mimic::capture
