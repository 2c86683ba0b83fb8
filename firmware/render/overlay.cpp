#include "firmware/render/overlay.hpp"

#include <algorithm>
#include <cmath>

namespace mimic::render {

void place_in_corner(Overlay& overlay, int target_width, int target_height, double fraction,
                     int corner, int margin) {
  const double aspect = overlay.width > 0 ? static_cast<double>(overlay.height) / overlay.width : 1;
  const int w = std::max(1, static_cast<int>(std::lround(target_width * fraction)));
  const int h = std::max(1, static_cast<int>(std::lround(w * aspect)));
  overlay.screen_width = w;
  overlay.screen_height = h;
  overlay.x = corner % 2 == 0 ? margin : target_width - margin - w;
  overlay.y = corner < 2 ? margin : target_height - margin - h;
}

}  // namespace mimic::render
