#pragma once
// The depth image at the scene's reduced resolution: one cell per 4x4 pixels (160 by 120 cells).
// Floor, background and segmentation work on cells: a person 4 m away is still some 40 cells tall,
// and a frame costs a sixteenth of the pixels.
//
//   z      kGridCells depth in mm of the cell's pixel (0 = no reading), row-major, top row first
//   point  kGridCells camera-space points (mm, core/skeleton.hpp axes) of those depths (zero
//          where z is 0)
// A cell's depth is that of the first pixel with a reading among four fixed ones of its block
// (the block's centre first), so a cell is a hole only when most of its block is.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "firmware/capture/depth_frame.hpp"
#include "firmware/capture/sensor_model.hpp"

namespace mimic::tracking {

inline constexpr int kGridStep = 4;
inline constexpr int kGridWidth = capture::kDepthWidth / kGridStep;    // 160
inline constexpr int kGridHeight = capture::kDepthHeight / kGridStep;  // 120
inline constexpr int kGridCells = kGridWidth * kGridHeight;

struct DepthGrid {
  capture::Intrinsics intrinsics;
  std::array<float, kGridWidth> ray_x{};   // (cx - u) / fx at each cell column's centre
  std::array<float, kGridHeight> ray_y{};  // (cy - v) / fy at each cell row's centre
  std::vector<std::uint16_t> z;            // kGridCells
  std::vector<Eigen::Vector3f> point;      // kGridCells
  int valid = 0;                           // cells with a reading
};

// Sizes the grid and its ray tables for a camera.
void make_depth_grid(const capture::Intrinsics& K, DepthGrid& grid);

// Fills the grid from a 640x480 depth image in mm (kDepthPixels).
void sample_depth_grid(std::span<const std::uint16_t> mm, DepthGrid& grid);

// The pixel at the centre of a cell's block (for projecting cells back into the image).
inline Eigen::Vector2d cell_centre_pixel(int cu, int cv) {
  return {cu * kGridStep + 0.5 * (kGridStep - 1), cv * kGridStep + 0.5 * (kGridStep - 1)};
}

}  // namespace mimic::tracking
