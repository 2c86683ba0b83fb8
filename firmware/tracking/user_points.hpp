#pragma once
// The followed user's cells, the input of the body fit: each cell's camera-space point and its
// position in the floor frame, with the box they span.
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "firmware/tracking/depth_grid.hpp"
#include "firmware/tracking/floor.hpp"

namespace mimic::tracking {

struct UserPoints {
  std::vector<std::int32_t> cell;           // grid cell of each point
  std::vector<Eigen::Vector3f> point;       // camera mm
  std::vector<Eigen::Vector3f> floor;       // floor frame mm (x across, y height, z forward)
  std::vector<std::int32_t> index_of_cell;  // kGridCells: the point of a cell, -1 none
  FloorFrame frame;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // floor frame
  double top = 0, bottom = 0;                          // heights over the floor
  bool cut_top = false, cut_bottom = false, cut_side = false;
  std::size_t size() const { return cell.size(); }
};

void make_user_points(UserPoints& u);

// Collects the cells labelled `label` in `person` (kGridCells).
void collect_user_points(const DepthGrid& grid, std::span<const std::uint8_t> person,
                         std::uint8_t label, const FloorFrame& frame, UserPoints& out);

}  // namespace mimic::tracking
