// The text pictures of the on-screen hint and captions: sizes, the font's pixels, centring.
#include "firmware/app/text_image.hpp"

#include <gtest/gtest.h>

namespace mimic::app {
namespace {

// Whether the pixel (x, y) of the image is a letter's (white).
bool ink(const TextImage& img, int x, int y) {
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) +
                         static_cast<std::size_t>(x)) *
                        4;
  return img.rgba[i] == 255 && img.rgba[i + 3] == 255;
}

TEST(TextImage, SizeFollowsTheTextAndScale) {
  const TextImage one = text_image("HI", 1);
  // 2 letters of 5 + 1 column between, 3 of panel each side; 7 rows + 3 + 3.
  EXPECT_EQ(one.width, 2 * 6 - 1 + 6);
  EXPECT_EQ(one.height, 7 + 6);
  EXPECT_EQ(one.rgba.size(), static_cast<std::size_t>(one.width * one.height * 4));
  const TextImage big = text_image("HI\nTHERE", 3);
  EXPECT_EQ(big.width, (5 * 6 - 1 + 6) * 3);
  EXPECT_EQ(big.height, (2 * 10 - 3 + 6) * 3);
}

TEST(TextImage, DrawsTheFontsPixels) {
  const TextImage img = text_image("H", 2);
  const std::uint8_t* h = glyph('H');
  for (int r = 0; r < 7; ++r)
    for (int c = 0; c < 5; ++c) {
      const bool on = h[r] & (0x10 >> c);
      // Font pixel (3 + c, 3 + r), scaled by 2.
      EXPECT_EQ(ink(img, (3 + c) * 2, (3 + r) * 2), on) << r << "," << c;
      EXPECT_EQ(ink(img, (3 + c) * 2 + 1, (3 + r) * 2 + 1), on) << r << "," << c;
    }
  // The panel around it is dark and translucent.
  EXPECT_EQ(img.rgba[3], 150);
  EXPECT_EQ(img.rgba[0], 16);
}

TEST(TextImage, LowerCaseAsCapitalsAndUnknownAsQuestionMark) {
  EXPECT_EQ(glyph('a'), glyph('A'));
  EXPECT_EQ(glyph('#'), glyph('?'));
  EXPECT_EQ(text_image("step in", 1).rgba, text_image("STEP IN", 1).rgba);
}

TEST(TextImage, ShortLinesAreCentred) {
  const TextImage img = text_image("HHH\nI", 1);
  // The I's stem (its middle column) is the image's middle column.
  const int middle = img.width / 2;
  EXPECT_TRUE(ink(img, middle, 3 + 10 + 3));
  EXPECT_FALSE(ink(img, middle - 2, 3 + 10 + 3));
}

TEST(TextImage, DrawsIntoAnRgbImageClipped) {
  std::vector<std::uint8_t> rgb(40 * 10 * 3, 100);
  const std::uint8_t yellow[3] = {250, 240, 0};
  draw_text(rgb, 40, 10, 2, 1, "T", 1, yellow);
  auto at = [&](int x, int y, int c) {
    return rgb[static_cast<std::size_t>((y * 40 + x) * 3 + c)];
  };
  // T's bar is the first row: columns 2..6 of row 1; its stem column 4 below.
  for (int x = 2; x < 7; ++x) EXPECT_EQ(at(x, 1, 0), 250) << x;
  EXPECT_EQ(at(4, 5, 1), 240);
  EXPECT_EQ(at(5, 5, 0), 0);    // the stem's shadow, one pixel right and down
  EXPECT_EQ(at(3, 5, 0), 100);  // beside the stem: untouched
  EXPECT_EQ(at(20, 5, 0), 100);
  // Off the edges: clipped, nothing written out of bounds.
  draw_text(rgb, 40, 10, 35, 8, "WWW", 2, yellow);
  EXPECT_EQ(rgb.size(), 40u * 10u * 3u);
}

}  // namespace
}  // namespace mimic::app
