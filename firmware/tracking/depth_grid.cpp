#include "firmware/tracking/depth_grid.hpp"

#include <cstddef>

namespace mimic::tracking {

void make_depth_grid(const capture::Intrinsics& K, DepthGrid& grid) {
  grid.intrinsics = K;
  for (int cu = 0; cu < kGridWidth; ++cu)
    grid.ray_x[static_cast<std::size_t>(cu)] =
        static_cast<float>((K.cx - cell_centre_pixel(cu, 0).x()) / K.fx);
  for (int cv = 0; cv < kGridHeight; ++cv)
    grid.ray_y[static_cast<std::size_t>(cv)] =
        static_cast<float>((K.cy - cell_centre_pixel(0, cv).y()) / K.fy);
  grid.z.assign(kGridCells, 0);
  grid.point.assign(kGridCells, Eigen::Vector3f::Zero());
  grid.valid = 0;
}

void sample_depth_grid(std::span<const std::uint16_t> mm, DepthGrid& grid) {
  // Offsets inside the 4x4 block, centre first: a lone hole (edge erosion, speckle) costs nothing.
  constexpr int kTry[4][2] = {{1, 1}, {2, 2}, {2, 1}, {1, 2}};
  int valid = 0;
  std::size_t cell = 0;
  for (int cv = 0; cv < kGridHeight; ++cv) {
    const float ry = grid.ray_y[static_cast<std::size_t>(cv)];
    for (int cu = 0; cu < kGridWidth; ++cu, ++cell) {
      std::uint16_t z = 0;
      for (const auto& t : kTry) {
        const int u = cu * kGridStep + t[0], v = cv * kGridStep + t[1];
        z = mm[static_cast<std::size_t>(v * capture::kDepthWidth + u)];
        if (z != 0) break;
      }
      grid.z[cell] = z;
      if (z == 0) {
        grid.point[cell].setZero();
        continue;
      }
      ++valid;
      const float zf = static_cast<float>(z);
      grid.point[cell] =
          Eigen::Vector3f(grid.ray_x[static_cast<std::size_t>(cu)] * zf, ry * zf, zf);
    }
  }
  grid.valid = valid;
}

}  // namespace mimic::tracking
