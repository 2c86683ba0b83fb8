#include "firmware/tracking/user_points.hpp"

#include <algorithm>
#include <cstddef>

namespace mimic::tracking {

void make_user_points(UserPoints& u) {
  u.cell.clear();
  u.cell.reserve(kGridCells);
  u.point.clear();
  u.point.reserve(kGridCells);
  u.floor.clear();
  u.floor.reserve(kGridCells);
  u.index_of_cell.assign(kGridCells, -1);
}

void collect_user_points(const DepthGrid& grid, std::span<const std::uint8_t> person,
                         std::uint8_t label, const FloorFrame& frame, UserPoints& u) {
  for (const std::int32_t c : u.cell) u.index_of_cell[static_cast<std::size_t>(c)] = -1;
  u.cell.clear();
  u.point.clear();
  u.floor.clear();
  u.frame = frame;
  u.centroid.setZero();
  u.top = -1e18;
  u.bottom = 1e18;
  int u0 = kGridWidth, u1 = -1, v0 = kGridHeight, v1 = -1;
  for (std::size_t c = 0; c < static_cast<std::size_t>(kGridCells); ++c) {
    if (person[c] != label) continue;
    const Eigen::Vector3f& p = grid.point[c];
    const Eigen::Vector3f q = frame.to_floor(p.cast<double>()).cast<float>();
    u.index_of_cell[c] = static_cast<std::int32_t>(u.cell.size());
    u.cell.push_back(static_cast<std::int32_t>(c));
    u.point.push_back(p);
    u.floor.push_back(q);
    u.centroid += q.cast<double>();
    u.top = std::max(u.top, static_cast<double>(q.y()));
    u.bottom = std::min(u.bottom, static_cast<double>(q.y()));
    const int cu = static_cast<int>(c % kGridWidth), cv = static_cast<int>(c / kGridWidth);
    u0 = std::min(u0, cu), u1 = std::max(u1, cu), v0 = std::min(v0, cv), v1 = std::max(v1, cv);
  }
  if (!u.cell.empty()) u.centroid /= static_cast<double>(u.cell.size());
  u.cut_top = v0 == 0;
  u.cut_bottom = v1 == kGridHeight - 1;
  u.cut_side = u0 == 0 || u1 == kGridWidth - 1;
}

}  // namespace mimic::tracking
