#pragma once
// What the installer looks at, both in `mimic track --overlay` and in the daemon's installer view
// (which uploads it as a texture in a corner of the screen): the depth image in grey (near is
// light; no reading is black), the followed user tinted blue, other people orange, the fitted
// skeleton's bones and joints green where tracked and yellow where inferred (not-tracked joints
// and their bones are not drawn) and, when given, the truth's in magenta.
#include <cstdint>
#include <span>
#include <vector>

#include "firmware/capture/depth_frame.hpp"
#include "firmware/capture/sensor_model.hpp"
#include "firmware/core/skeleton.hpp"
#include "firmware/tracking/tracker.hpp"

namespace mimic::tracking {

struct OverlayImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // top row first
};

// The depth image (grey by depth, the followed user and other people tinted), the fitted skeleton
// (bones and joints, coloured by state: tracked / inferred; not-tracked joints not drawn) and,
// when given, the truth in another colour. out is resized to the depth image's size (640x480) or
// to `scale` of it; no allocation once out has its size. K: the camera the joints are projected
// with (the tracker's TrackerOptions::intrinsics).
void draw_overlay(const capture::DepthFrame& frame, const TrackResult& result,
                  const Skeleton* truth, OverlayImage& out, double scale = 1.0,
                  const capture::Intrinsics& K = {});

// Tiles images of one size into a sheet `columns` wide (row by row, dark gaps of `gap` pixels).
void contact_sheet(std::span<const OverlayImage> tiles, int columns, int gap, OverlayImage& out);

}  // namespace mimic::tracking
