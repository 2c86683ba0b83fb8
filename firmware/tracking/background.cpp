#include "firmware/tracking/background.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace mimic::tracking {

void reset_background(BackgroundModel& m) {
  m.depth.assign(kGridCells, 0);
  m.candidate.assign(kGridCells, 0);
  m.count.assign(kGridCells, 0);
  m.learned = 0;
}

double depth_tolerance_mm(double z, double min_tolerance_mm) {
  // One disparity step is about 0.00307 z^2 m (capture/sensor_model.hpp); noise is a fraction of
  // it. Two steps, and never less than the minimum.
  const double step = 3.07e-6 * z * z;
  return std::max(min_tolerance_mm, 2.0 * step + 0.01 * z);
}

void foreground_cells(const BackgroundModel& m, const DepthGrid& grid, const BackgroundOptions& o,
                      std::span<std::uint8_t> out) {
  for (std::size_t c = 0; c < static_cast<std::size_t>(kGridCells); ++c) {
    const std::uint16_t z = grid.z[c];
    const std::uint16_t b = m.depth[c];
    if (z == 0) {
      out[c] = 0;
    } else if (b == 0) {
      out[c] = 1;
    } else {
      out[c] = z + depth_tolerance_mm(z, o.min_tolerance_mm) < b ? 1 : 0;
    }
  }
}

void update_background(BackgroundModel& m, const DepthGrid& grid,
                       std::span<const std::uint8_t> person, const BackgroundOptions& o) {
  int learned = 0;
  for (std::size_t c = 0; c < static_cast<std::size_t>(kGridCells); ++c) {
    const std::uint16_t z = grid.z[c];
    std::uint16_t& b = m.depth[c];
    std::uint16_t& cand = m.candidate[c];
    std::uint8_t& count = m.count[c];
    if (z != 0) {
      const double tol = depth_tolerance_mm(z, o.min_tolerance_mm);
      if (b != 0 && std::abs(static_cast<double>(z) - b) <= tol) {
        // The room as known: follow it slowly (an eighth a frame).
        b = static_cast<std::uint16_t>(std::lround(b + (z - static_cast<double>(b)) / 8.0));
        count = 0;
      } else {
        const bool farther = b != 0 && z > b;
        const bool same = cand != 0 && std::abs(static_cast<double>(z) - cand) <= tol;
        if (farther || person[c] < 2) {
          count = same ? static_cast<std::uint8_t>(std::min(255, count + 1)) : 1;
          if (!same) cand = z;
          const int needed = farther     ? o.reveal_frames
                             : person[c] ? o.settle_person_frames
                             : b == 0    ? o.learn_frames
                                         : o.settle_frames;
          if (count >= needed) {
            b = z;
            count = 0;
          }
        } else {
          count = 0;  // the followed user in front: the room behind them stays as it was
        }
      }
    }
    learned += b != 0;
  }
  m.learned = learned;
}

}  // namespace mimic::tracking
