#pragma once
// What a rendered frame shows, measured from its pixels alone, for the demos' checks (`mimic
// frames`): where the character is against the backdrop. The backdrop (renderer.hpp) is a
// vertical gradient and a floor, so within one row it is nearly constant; the row's colour is
// taken from its outer columns (the framing keeps the character off them). A pixel that differs
// from it is the character, unless it is that backdrop darkened evenly in all three channels:
// the character's shadow and the contact shade on the floor, which the backdrop pass draws under
// the character's rest footprint whether the character is there or not.
#include "firmware/render/image.hpp"

namespace mimic::render {

struct FrameFigures {
  double coverage = 0.0;  // fraction of the pixels that are the character (not its shadow)
  // Bounding box of those pixels, inclusive; -1 when there is none.
  int left = -1, right = -1, top = -1, bottom = -1;
  bool touches_edge = false;  // the box reaches the frame's border: something may be cut off
};

struct FrameCheckOptions {
  int threshold = 24;             // per-channel difference (0..255) from the row's backdrop
  double shade_spread = 0.04;     // darker by ratios within this of each other: a shade
  double border_fraction = 0.03;  // the outer columns each side that give the row's backdrop
};

// Throws mimic::Error for an image narrower than 8 pixels or empty.
FrameFigures measure_frame(const Image& frame, const FrameCheckOptions& options = {});

}  // namespace mimic::render
