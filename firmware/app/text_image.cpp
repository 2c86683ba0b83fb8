#include "firmware/app/text_image.hpp"

#include <algorithm>
#include <array>
#include <string>

namespace mimic::app {
namespace {

struct Glyph {
  char c;
  std::array<std::uint8_t, 7> rows;
};

// A classic 5x7 matrix font; each row's bit 4 is its leftmost pixel.
constexpr Glyph kFont[] = {
    {' ', {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00}},
    {'A', {0x0E, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}},
    {'B', {0x1E, 0x11, 0x11, 0x1E, 0x11, 0x11, 0x1E}},
    {'C', {0x0E, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0E}},
    {'D', {0x1E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x1E}},
    {'E', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x1F}},
    {'F', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x10}},
    {'G', {0x0E, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0F}},
    {'H', {0x11, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}},
    {'I', {0x0E, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'J', {0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0C}},
    {'K', {0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11}},
    {'L', {0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1F}},
    {'M', {0x11, 0x1B, 0x15, 0x15, 0x11, 0x11, 0x11}},
    {'N', {0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11}},
    {'O', {0x0E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}},
    {'P', {0x1E, 0x11, 0x11, 0x1E, 0x10, 0x10, 0x10}},
    {'Q', {0x0E, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0D}},
    {'R', {0x1E, 0x11, 0x11, 0x1E, 0x14, 0x12, 0x11}},
    {'S', {0x0F, 0x10, 0x10, 0x0E, 0x01, 0x01, 0x1E}},
    {'T', {0x1F, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}},
    {'U', {0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}},
    {'V', {0x11, 0x11, 0x11, 0x11, 0x11, 0x0A, 0x04}},
    {'W', {0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0A}},
    {'X', {0x11, 0x11, 0x0A, 0x04, 0x0A, 0x11, 0x11}},
    {'Y', {0x11, 0x11, 0x11, 0x0A, 0x04, 0x04, 0x04}},
    {'Z', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1F}},
    {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}},
    {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}},
    {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
    {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}},
    {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
    {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}},
    {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
    {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}},
    {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
    {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C}},
    {',', {0x00, 0x00, 0x00, 0x00, 0x0C, 0x04, 0x08}},
    {':', {0x00, 0x0C, 0x0C, 0x00, 0x0C, 0x0C, 0x00}},
    {'-', {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00}},
    {'+', {0x00, 0x04, 0x04, 0x1F, 0x04, 0x04, 0x00}},
    {'/', {0x01, 0x02, 0x02, 0x04, 0x08, 0x08, 0x10}},
    {'(', {0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02}},
    {')', {0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08}},
    {'!', {0x04, 0x04, 0x04, 0x04, 0x04, 0x00, 0x04}},
    {'?', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x00, 0x04}},
};

constexpr int kGlyphW = 5, kGlyphH = 7;
constexpr int kAdvance = kGlyphW + 1;  // one column between letters
constexpr int kLineAdvance = kGlyphH + 3;
constexpr int kPad = 3;  // font pixels of panel around the text

std::vector<std::string_view> lines_of(std::string_view text) {
  std::vector<std::string_view> lines;
  for (std::size_t start = 0;;) {
    const std::size_t end = text.find('\n', start);
    lines.push_back(text.substr(start, end == std::string_view::npos ? end : end - start));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return lines;
}

}  // namespace

const std::uint8_t* glyph(char c) {
  if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  for (const Glyph& g : kFont)
    if (g.c == c) return g.rows.data();
  return glyph('?');
}

TextImage text_image(std::string_view text, int scale) {
  scale = std::max(1, scale);
  const std::vector<std::string_view> lines = lines_of(text);
  std::size_t longest = 0;
  for (auto l : lines) longest = std::max(longest, l.size());
  const int cols = std::max(1, static_cast<int>(longest) * kAdvance - 1) + 2 * kPad;
  const int rows = static_cast<int>(lines.size()) * kLineAdvance - 3 + 2 * kPad;
  TextImage img;
  img.width = cols * scale;
  img.height = rows * scale;
  img.rgba.assign(static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height) * 4,
                  0);
  // The panel: dark and translucent.
  for (std::size_t i = 0; i < img.rgba.size(); i += 4) {
    img.rgba[i] = img.rgba[i + 1] = img.rgba[i + 2] = 16;
    img.rgba[i + 3] = 150;
  }
  auto fill = [&](int fx, int fy, std::uint8_t value, std::uint8_t alpha) {
    for (int y = fy * scale; y < (fy + 1) * scale; ++y)
      for (int x = fx * scale; x < (fx + 1) * scale; ++x) {
        if (x < 0 || y < 0 || x >= img.width || y >= img.height) continue;
        const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) +
                               static_cast<std::size_t>(x)) *
                              4;
        img.rgba[i] = img.rgba[i + 1] = img.rgba[i + 2] = value;
        img.rgba[i + 3] = alpha;
      }
  };
  // Shadow first (one font pixel down and right), then the letters over it.
  for (int pass = 0; pass < 2; ++pass)
    for (std::size_t li = 0; li < lines.size(); ++li) {
      const int width = static_cast<int>(lines[li].size()) * kAdvance - 1;
      const int x0 = kPad + (cols - 2 * kPad - width) / 2 + (pass == 0 ? 1 : 0);
      const int y0 = kPad + static_cast<int>(li) * kLineAdvance + (pass == 0 ? 1 : 0);
      for (std::size_t ci = 0; ci < lines[li].size(); ++ci) {
        const std::uint8_t* g = glyph(lines[li][ci]);
        for (int r = 0; r < kGlyphH; ++r)
          for (int c = 0; c < kGlyphW; ++c)
            if (g[r] & (0x10 >> c))
              fill(x0 + static_cast<int>(ci) * kAdvance + c, y0 + r, pass == 0 ? 0 : 255,
                   pass == 0 ? 200 : 255);
      }
    }
  return img;
}

void draw_text(std::span<std::uint8_t> image, int width, int height, int x, int y,
               std::string_view text, int scale, const std::uint8_t (&rgb)[3]) {
  scale = std::max(1, scale);
  if (image.size() < static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3) return;
  auto put = [&](int px, int py, const std::uint8_t* c) {
    for (int yy = py; yy < py + scale; ++yy)
      for (int xx = px; xx < px + scale; ++xx) {
        if (xx < 0 || yy < 0 || xx >= width || yy >= height) continue;
        const std::size_t i = (static_cast<std::size_t>(yy) * static_cast<std::size_t>(width) +
                               static_cast<std::size_t>(xx)) *
                              3;
        image[i] = c[0];
        image[i + 1] = c[1];
        image[i + 2] = c[2];
      }
  };
  const std::uint8_t shadow[3] = {0, 0, 0};
  for (int pass = 0; pass < 2; ++pass)
    for (std::size_t ci = 0; ci < text.size(); ++ci) {
      const std::uint8_t* g = glyph(text[ci]);
      for (int r = 0; r < kGlyphH; ++r)
        for (int c = 0; c < kGlyphW; ++c)
          if (g[r] & (0x10 >> c))
            put(x + (static_cast<int>(ci) * kAdvance + c + (pass == 0 ? 1 : 0)) * scale,
                y + (r + (pass == 0 ? 1 : 0)) * scale, pass == 0 ? shadow : rgb);
    }
}

}  // namespace mimic::app
