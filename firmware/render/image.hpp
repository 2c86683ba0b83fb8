#pragma once
// An 8-bit RGB image, top row first, and the read-back of a rendered frame.
#include <cstdint>
#include <vector>

#include "firmware/render/surface.hpp"

namespace mimic::render {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // height by width by 3, row-major, top row first

  std::uint8_t at(int x, int y, int c) const {
    return rgb[(static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                static_cast<std::size_t>(x)) *
                   3 +
               static_cast<std::size_t>(c)];
  }
};

// Reads `target` back with glReadPixels (the context that drew it must be current, as it is
// after Renderer::render on an offscreen surface). GL's bottom-up rows are flipped.
Image read_pixels(const FrameTarget& target);

}  // namespace mimic::render
