#pragma once
// Short text as a picture, for what mimicd shows on screen without a font library: attract mode's
// hint and the installer view's caption. A 5 by 7 pixel font (capitals, digits and a little
// punctuation; lower case is drawn as capitals, anything else as '?'), scaled by whole pixels,
// white with a dark shadow on a translucent dark panel.
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace mimic::app {

struct TextImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  // height by width by 4, top row first, straight alpha
};

// Lines split at '\n', each centred. scale >= 1 (font pixels to image pixels).
TextImage text_image(std::string_view text, int scale);

// Draws one line of `text` into an existing RGB image (width by height by 3, top row first) with
// its top-left corner at (x, y), in `rgb` colour with a dark shadow; clipped to the image.
// Allocates nothing (for a caption drawn into every frame of the installer view).
void draw_text(std::span<std::uint8_t> image, int width, int height, int x, int y,
               std::string_view text, int scale, const std::uint8_t (&rgb)[3]);

// The font's 7 rows of 5 bits (bit 4 the leftmost column) for `c`.
const std::uint8_t* glyph(char c);

}  // namespace mimic::app
