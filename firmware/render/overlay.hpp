#pragma once
// Pictures drawn over a frame after the character: the installer view (the depth image with the
// fitted skeleton, tracking::draw_overlay) in a corner, the attract mode's hint. Each is an 8-bit
// RGB or RGBA image uploaded as a texture when its content changes (its `version`), then drawn
// as a screen-aligned quad, alpha-blended, every frame until it is taken away.
#include <cstdint>
#include <span>
#include <vector>

namespace mimic::render {

struct Overlay {
  int width = 0, height = 0;             // the image's pixels
  int channels = 3;                      // 3 (RGB) or 4 (RGBA, straight alpha)
  std::span<const std::uint8_t> pixels;  // height by width by channels, top row first
  // Where on the target, in pixels from its top-left corner, and how large the quad is there.
  int x = 0, y = 0;
  int screen_width = 0, screen_height = 0;
  float opacity = 1.0f;
  // Content identity: the texture is re-uploaded only when this differs from the last frame's
  // (the caller bumps it when the pixels change).
  std::uint64_t version = 0;
};

// At most this many overlays a frame.
inline constexpr int kMaxOverlays = 4;

// Where a `width` by `height` image goes in a corner of a `target_width` by `target_height`
// frame, scaled to `fraction` of the frame's width (aspect kept) with `margin` pixels to the
// edges: corner 0 top-left, 1 top-right, 2 bottom-left, 3 bottom-right.
void place_in_corner(Overlay& overlay, int target_width, int target_height, double fraction,
                     int corner, int margin = 16);

}  // namespace mimic::render
