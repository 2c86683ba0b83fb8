// Overlays drawn after the character (firmware/render/overlay.hpp): where they land, that they
// cover what is under them (blended by alpha), that a new version re-uploads the pixels and the
// same version does not, and that bad images are refused.
#include <gtest/gtest.h>

#include "firmware/render/renderer.hpp"
#include "platform/display/offscreen_surface.hpp"
#include "tests/render/render_support.hpp"

namespace mimic::render {
namespace {

std::vector<std::uint8_t> solid(int w, int h, int channels, std::uint8_t r, std::uint8_t g,
                                std::uint8_t b, std::uint8_t a = 255) {
  std::vector<std::uint8_t> px(static_cast<std::size_t>(w * h * channels));
  for (std::size_t i = 0; i < px.size(); i += static_cast<std::size_t>(channels)) {
    px[i] = r;
    px[i + 1] = g;
    px[i + 2] = b;
    if (channels == 4) px[i + 3] = a;
  }
  return px;
}

class OverlayTest : public ::testing::Test {
 protected:
  OverlayTest() : surface_(320, 240), renderer_(surface_), mesh_(testing::generated_figure(6)) {
    renderer_.set_character(mesh_.character(), Look{});
  }
  Image frame() {
    EXPECT_TRUE(renderer_.render(testing::rest_pose(mesh_)));
    return read_pixels(renderer_.last_target());
  }
  display::OffscreenSurface surface_;
  Renderer renderer_;
  testing::SkinnedMesh mesh_;
};

TEST_F(OverlayTest, LandsWhereItIsPlacedAndNowhereElse) {
  const Image plain = frame();
  std::vector<std::uint8_t> red = solid(16, 12, 3, 250, 10, 10);
  Overlay o{16, 12, 3, red, 0, 0, 0, 0, 1.0f, 1};
  place_in_corner(o, 320, 240, 0.25, 1, 10);  // top right, 80 by 60
  EXPECT_EQ(o.x, 230);
  EXPECT_EQ(o.y, 10);
  EXPECT_EQ(o.screen_width, 80);
  EXPECT_EQ(o.screen_height, 60);
  renderer_.set_overlays({&o, 1});
  const Image with = frame();
  int inside = 0, outside_changed = 0;
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 320; ++x) {
      const bool in = x >= 232 && x < 308 && y >= 12 && y < 68;  // away from the edges
      const bool edge = x >= 228 && x < 312 && y >= 8 && y < 72;
      if (in) {
        inside += with.at(x, y, 0) >= 245 && with.at(x, y, 1) <= 15 && with.at(x, y, 2) <= 15;
      } else if (!edge) {
        outside_changed += with.at(x, y, 0) != plain.at(x, y, 0) ||
                           with.at(x, y, 1) != plain.at(x, y, 1) ||
                           with.at(x, y, 2) != plain.at(x, y, 2);
      }
    }
  EXPECT_EQ(inside, 76 * 56);
  EXPECT_EQ(outside_changed, 0);
  // Taken away: the frame is the plain one again.
  renderer_.set_overlays({});
  const Image again = frame();
  EXPECT_EQ(again.rgb, plain.rgb);
}

TEST_F(OverlayTest, ANewVersionUploadsTheSameDoesNot) {
  std::vector<std::uint8_t> px = solid(8, 8, 4, 0, 200, 0);
  Overlay o{8, 8, 4, px, 100, 100, 40, 40, 1.0f, 7};
  renderer_.set_overlays({&o, 1});
  EXPECT_EQ(frame().at(120, 120, 1), 200);
  px = solid(8, 8, 4, 0, 0, 200);  // new pixels, same version: still the old texture
  o.pixels = px;
  renderer_.set_overlays({&o, 1});
  Image f = frame();
  EXPECT_EQ(f.at(120, 120, 1), 200);
  EXPECT_EQ(f.at(120, 120, 2), 0);
  o.version = 8;
  renderer_.set_overlays({&o, 1});
  f = frame();
  EXPECT_EQ(f.at(120, 120, 1), 0);
  EXPECT_EQ(f.at(120, 120, 2), 200);
}

TEST_F(OverlayTest, AlphaAndOpacityBlend) {
  const Image plain = frame();
  std::vector<std::uint8_t> px = solid(4, 4, 4, 255, 255, 255, 128);
  Overlay o{4, 4, 4, px, 20, 20, 40, 40, 1.0f, 1};
  renderer_.set_overlays({&o, 1});
  const Image half = frame();
  const int under = plain.at(40, 40, 0);
  EXPECT_NEAR(half.at(40, 40, 0), under + (255 - under) * 128 / 255, 2);
  o.opacity = 0.0f;
  renderer_.set_overlays({&o, 1});
  EXPECT_EQ(frame().at(40, 40, 0), under);
}

TEST_F(OverlayTest, BadImagesAreRefused) {
  std::vector<std::uint8_t> px(10);
  Overlay o{4, 4, 3, px, 0, 0, 4, 4, 1.0f, 1};
  try {
    renderer_.set_overlays({&o, 1});
    FAIL() << "accepted 10 bytes for a 4x4 RGB image";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "renderer: overlay 0: 10 bytes for a 4x4 image of 3 channels (expected width x "
                 "height x 3 or 4, each > 0)");
  }
  std::vector<Overlay> many(kMaxOverlays + 1, o);
  EXPECT_THROW(renderer_.set_overlays(many), Error);
}

}  // namespace
}  // namespace mimic::render
