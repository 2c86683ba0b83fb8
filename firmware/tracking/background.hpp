#pragma once
// The background: per grid cell, the depth of the fixed room behind whoever stands in front,
// learned from what the cells see while nobody covers them, and kept up to date when the room
// changes (a chair moved away shows what was behind it; one moved in becomes part of the room once
// it has stood still long enough).
//
// Per cell and frame (z the cell's depth, b its background, tol(z) the sensor's depth tolerance):
//   - no reading: nothing changes;
//   - |z - b| <= tol: the background follows slowly (noise averages out);
//   - z farther than b + tol: the room behind shows (something moved away): after
//     reveal_frames such frames in a row the background becomes z;
//   - z nearer than b - tol: something new stands there; it becomes background after
//     settle_frames in a row at about the same depth (learn_frames when b is unknown: the first
//     frames, or a cell a person covered since); a cell of a segmented person only after
//     settle_person_frames (a person-shaped thing that never moves, a coat stand, is furniture);
//     a cell of the followed user never.
// `person` (kGridCells): 0 nobody, 1 a person other than the followed user, 2 the followed user.
// A cell is foreground when it has a reading nearer than its background by more than tol, or no
// background yet.
#include <cstdint>
#include <span>
#include <vector>

#include "firmware/tracking/depth_grid.hpp"

namespace mimic::tracking {

struct BackgroundOptions {
  int reveal_frames = 3;   // a farther depth this many frames in a row: the room behind showed
  int settle_frames = 60;  // a nearer object standing still this long becomes part of the room
  int learn_frames = 6;    // a cell without background learns what it steadily sees this fast
  int settle_person_frames = 200;  // a person (not followed) standing perfectly still this long
  double min_tolerance_mm = 50;
};

struct BackgroundModel {
  std::vector<std::uint16_t> depth;      // kGridCells, mm; 0 = not learned yet
  std::vector<std::uint16_t> candidate;  // kGridCells: the depth a change keeps showing
  std::vector<std::uint8_t> count;       // kGridCells: frames in a row the candidate was seen
  int learned = 0;                       // cells with a background
};

void reset_background(BackgroundModel& model);

// The depth tolerance at depth z (mm): a few times the sensor's noise and disparity step.
double depth_tolerance_mm(double z_mm, double min_tolerance_mm);

// Foreground cells of this frame (1) against the current background; out kGridCells.
void foreground_cells(const BackgroundModel& model, const DepthGrid& grid,
                      const BackgroundOptions& options, std::span<std::uint8_t> out);

// Learns from this frame; `person` (kGridCells: 0 nobody, 1 another person, 2 the followed user)
// keeps people out of the room.
void update_background(BackgroundModel& model, const DepthGrid& grid,
                       std::span<const std::uint8_t> person, const BackgroundOptions& options);

}  // namespace mimic::tracking
