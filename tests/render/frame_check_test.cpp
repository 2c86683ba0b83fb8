// What `mimic frames` measures (render/frame_check.hpp), on frames the renderer draws here: the
// character on screen covers part of the frame inside its border, a character moved out of view
// leaves the backdrop alone, and a bend changes the pixels a pair of frames compares.
#include <gtest/gtest.h>

#include <vector>

#include "firmware/core/error.hpp"
#include "firmware/render/frame_check.hpp"
#include "firmware/render/image_compare.hpp"
#include "platform/display/offscreen_surface.hpp"
#include "tests/render/render_support.hpp"

namespace mimic::render {
namespace {

class FrameCheck : public ::testing::Test {
 protected:
  FrameCheck() : surface_(320, 240), renderer_(surface_) {
    renderer_.set_character(figure_.character(), Look{});
  }
  Image draw(const std::vector<float>& transforms) {
    renderer_.render(transforms);
    return read_pixels(renderer_.last_target());
  }
  testing::SkinnedMesh figure_ = testing::generated_figure(6);
  display::OffscreenSurface surface_;
  Renderer renderer_;
};

TEST_F(FrameCheck, TheCharacterIsOnScreenInsideTheBorder) {
  const FrameFigures f = measure_frame(draw(testing::rest_pose(figure_)));
  EXPECT_GT(f.coverage, 0.03);
  EXPECT_LT(f.coverage, 0.8);
  EXPECT_FALSE(f.touches_edge) << f.left << " " << f.top << " " << f.right << " " << f.bottom;
  EXPECT_GT(f.left, 0);
  EXPECT_LT(f.right, 319);
  EXPECT_LT(f.left, f.right);
  EXPECT_LT(f.top, f.bottom);
}

TEST_F(FrameCheck, ACharacterOutOfViewLeavesTheBackdrop) {
  draw(testing::rest_pose(figure_));  // framed at rest; then every transform moves it far away
  std::vector<float> away = testing::rest_pose(figure_);
  for (std::size_t t = 0; t < away.size(); t += 12) away[t + 3] += 1000.0f;
  const FrameFigures f = measure_frame(draw(away));
  EXPECT_LT(f.coverage, 0.001);
}

TEST_F(FrameCheck, ABendChangesThePixels) {
  const Image rest = draw(testing::rest_pose(figure_));
  const Image again = draw(testing::rest_pose(figure_));
  const Image bent = draw(testing::bend_pose(figure_, 60.0f));
  EXPECT_EQ(compare_images(rest, again, 16).fraction_over, 0.0);
  EXPECT_GT(compare_images(rest, bent, 16).fraction_over, 0.01);
}

TEST(FrameFigures, RefuseAnImageTooSmall) {
  Image tiny;
  tiny.width = 4;
  tiny.height = 4;
  tiny.rgb.assign(48, 0);
  EXPECT_THROW(measure_frame(tiny), Error);
  Image broken;
  broken.width = 16;
  broken.height = 2;
  EXPECT_THROW(measure_frame(broken), Error);
}

}  // namespace
}  // namespace mimic::render
