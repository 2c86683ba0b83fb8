#include "firmware/tools/support_canvas.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <png.h>
#include <unistd.h>

#include "firmware/core/atomic_file.hpp"
#include "firmware/core/error.hpp"

namespace mimic::tools {

namespace {

// 5 by 8 glyphs of printable ASCII (0x20..0x7e): 5 columns each, bit 0 the top row; row 7 holds
// descenders. After the classic 5x7 LCD character set.
constexpr std::array<std::array<std::uint8_t, 5>, 95> kFont = {{
    {0x00, 0x00, 0x00, 0x00, 0x00}, {0x00, 0x00, 0x5f, 0x00, 0x00}, {0x00, 0x07, 0x00, 0x07, 0x00},
    {0x14, 0x7f, 0x14, 0x7f, 0x14}, {0x24, 0x2a, 0x7f, 0x2a, 0x12}, {0x23, 0x13, 0x08, 0x64, 0x62},
    {0x36, 0x49, 0x55, 0x22, 0x50}, {0x00, 0x05, 0x03, 0x00, 0x00}, {0x00, 0x1c, 0x22, 0x41, 0x00},
    {0x00, 0x41, 0x22, 0x1c, 0x00}, {0x14, 0x08, 0x3e, 0x08, 0x14}, {0x08, 0x08, 0x3e, 0x08, 0x08},
    {0x00, 0xa0, 0x60, 0x00, 0x00}, {0x08, 0x08, 0x08, 0x08, 0x08}, {0x00, 0x60, 0x60, 0x00, 0x00},
    {0x20, 0x10, 0x08, 0x04, 0x02}, {0x3e, 0x51, 0x49, 0x45, 0x3e}, {0x00, 0x42, 0x7f, 0x40, 0x00},
    {0x42, 0x61, 0x51, 0x49, 0x46}, {0x21, 0x41, 0x45, 0x4b, 0x31}, {0x18, 0x14, 0x12, 0x7f, 0x10},
    {0x27, 0x45, 0x45, 0x45, 0x39}, {0x3c, 0x4a, 0x49, 0x49, 0x30}, {0x01, 0x71, 0x09, 0x05, 0x03},
    {0x36, 0x49, 0x49, 0x49, 0x36}, {0x06, 0x49, 0x49, 0x29, 0x1e}, {0x00, 0x36, 0x36, 0x00, 0x00},
    {0x00, 0x56, 0x36, 0x00, 0x00}, {0x08, 0x14, 0x22, 0x41, 0x00}, {0x14, 0x14, 0x14, 0x14, 0x14},
    {0x00, 0x41, 0x22, 0x14, 0x08}, {0x02, 0x01, 0x51, 0x09, 0x06}, {0x32, 0x49, 0x79, 0x41, 0x3e},
    {0x7e, 0x11, 0x11, 0x11, 0x7e}, {0x7f, 0x49, 0x49, 0x49, 0x36}, {0x3e, 0x41, 0x41, 0x41, 0x22},
    {0x7f, 0x41, 0x41, 0x22, 0x1c}, {0x7f, 0x49, 0x49, 0x49, 0x41}, {0x7f, 0x09, 0x09, 0x09, 0x01},
    {0x3e, 0x41, 0x49, 0x49, 0x7a}, {0x7f, 0x08, 0x08, 0x08, 0x7f}, {0x00, 0x41, 0x7f, 0x41, 0x00},
    {0x20, 0x40, 0x41, 0x3f, 0x01}, {0x7f, 0x08, 0x14, 0x22, 0x41}, {0x7f, 0x40, 0x40, 0x40, 0x40},
    {0x7f, 0x02, 0x0c, 0x02, 0x7f}, {0x7f, 0x04, 0x08, 0x10, 0x7f}, {0x3e, 0x41, 0x41, 0x41, 0x3e},
    {0x7f, 0x09, 0x09, 0x09, 0x06}, {0x3e, 0x41, 0x51, 0x21, 0x5e}, {0x7f, 0x09, 0x19, 0x29, 0x46},
    {0x46, 0x49, 0x49, 0x49, 0x31}, {0x01, 0x01, 0x7f, 0x01, 0x01}, {0x3f, 0x40, 0x40, 0x40, 0x3f},
    {0x1f, 0x20, 0x40, 0x20, 0x1f}, {0x3f, 0x40, 0x38, 0x40, 0x3f}, {0x63, 0x14, 0x08, 0x14, 0x63},
    {0x07, 0x08, 0x70, 0x08, 0x07}, {0x61, 0x51, 0x49, 0x45, 0x43}, {0x00, 0x7f, 0x41, 0x41, 0x00},
    {0x02, 0x04, 0x08, 0x10, 0x20}, {0x00, 0x41, 0x41, 0x7f, 0x00}, {0x04, 0x02, 0x01, 0x02, 0x04},
    {0x80, 0x80, 0x80, 0x80, 0x80}, {0x00, 0x01, 0x02, 0x04, 0x00}, {0x20, 0x54, 0x54, 0x54, 0x78},
    {0x7f, 0x48, 0x44, 0x44, 0x38}, {0x38, 0x44, 0x44, 0x44, 0x20}, {0x38, 0x44, 0x44, 0x48, 0x7f},
    {0x38, 0x54, 0x54, 0x54, 0x18}, {0x08, 0x7e, 0x09, 0x01, 0x02}, {0x18, 0xa4, 0xa4, 0xa4, 0x7c},
    {0x7f, 0x08, 0x04, 0x04, 0x78}, {0x00, 0x44, 0x7d, 0x40, 0x00}, {0x40, 0x80, 0x84, 0x7d, 0x00},
    {0x00, 0x7f, 0x10, 0x28, 0x44}, {0x00, 0x41, 0x7f, 0x40, 0x00}, {0x7c, 0x04, 0x18, 0x04, 0x78},
    {0x7c, 0x08, 0x04, 0x04, 0x78}, {0x38, 0x44, 0x44, 0x44, 0x38}, {0xfc, 0x24, 0x24, 0x24, 0x18},
    {0x18, 0x24, 0x24, 0x18, 0xfc}, {0x7c, 0x08, 0x04, 0x04, 0x08}, {0x48, 0x54, 0x54, 0x54, 0x20},
    {0x04, 0x3f, 0x44, 0x40, 0x20}, {0x3c, 0x40, 0x40, 0x20, 0x7c}, {0x1c, 0x20, 0x40, 0x20, 0x1c},
    {0x3c, 0x40, 0x30, 0x40, 0x3c}, {0x44, 0x28, 0x10, 0x28, 0x44}, {0x1c, 0xa0, 0xa0, 0xa0, 0x7c},
    {0x44, 0x64, 0x54, 0x4c, 0x44}, {0x00, 0x08, 0x36, 0x41, 0x00}, {0x00, 0x00, 0x7f, 0x00, 0x00},
    {0x00, 0x41, 0x36, 0x08, 0x00}, {0x02, 0x01, 0x02, 0x04, 0x02},
}};
constexpr int kGlyphAdvance = 6;  // 5 columns + 1 of spacing
constexpr int kGlyphRows = 9;     // 8 rows + 1 of line spacing

void blend(Canvas& c, int x, int y, const Eigen::Vector3f& colour, float alpha) {
  if (x < 0 || y < 0 || x >= c.width || y >= c.height) return;
  float* px = &c.rgb[(static_cast<std::size_t>(y) * static_cast<std::size_t>(c.width) +
                      static_cast<std::size_t>(x)) *
                     3];
  for (int k = 0; k < 3; ++k) px[k] = px[k] * (1 - alpha) + colour[k] * alpha;
}

std::uint8_t to_srgb8(float linear) {
  linear = std::clamp(linear, 0.0f, 1.0f);
  const float s =
      linear <= 0.0031308f ? 12.92f * linear : 1.055f * std::pow(linear, 1 / 2.4f) - 0.055f;
  return static_cast<std::uint8_t>(std::lround(s * 255));
}

}  // namespace

Canvas make_canvas(int width, int height, const Eigen::Vector3f& background) {
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384)
    throw Error(
        fmt::format("canvas size {} by {} is out of range (expected 1..16384)", width, height));
  Canvas c;
  c.width = width;
  c.height = height;
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  c.rgb.resize(n * 3);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) c.rgb[i * 3 + static_cast<std::size_t>(k)] = background[k];
  c.depth.assign(n, -std::numeric_limits<float>::infinity());
  return c;
}

void draw_triangle(Canvas& c, const Eigen::Vector3f p[3], const Eigen::Vector3f colour[3]) {
  const float area =
      (p[1].x() - p[0].x()) * (p[2].y() - p[0].y()) - (p[2].x() - p[0].x()) * (p[1].y() - p[0].y());
  if (std::abs(area) < 1e-12f) return;
  const int x0 =
      std::max(0, static_cast<int>(std::floor(std::min({p[0].x(), p[1].x(), p[2].x()}))));
  const int x1 =
      std::min(c.width - 1, static_cast<int>(std::ceil(std::max({p[0].x(), p[1].x(), p[2].x()}))));
  const int y0 =
      std::max(0, static_cast<int>(std::floor(std::min({p[0].y(), p[1].y(), p[2].y()}))));
  const int y1 =
      std::min(c.height - 1, static_cast<int>(std::ceil(std::max({p[0].y(), p[1].y(), p[2].y()}))));
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const float px = static_cast<float>(x) + 0.5f, py = static_cast<float>(y) + 0.5f;
      float w[3];
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3f& a = p[(k + 1) % 3];
        const Eigen::Vector3f& b = p[(k + 2) % 3];
        w[k] = ((b.x() - a.x()) * (py - a.y()) - (px - a.x()) * (b.y() - a.y())) / area;
      }
      if (w[0] < 0 || w[1] < 0 || w[2] < 0) continue;
      const float z = w[0] * p[0].z() + w[1] * p[1].z() + w[2] * p[2].z();
      float& d = c.depth[static_cast<std::size_t>(y) * static_cast<std::size_t>(c.width) +
                         static_cast<std::size_t>(x)];
      if (z <= d) continue;
      d = z;
      blend(c, x, y, w[0] * colour[0] + w[1] * colour[1] + w[2] * colour[2], 1.0f);
    }
  }
}

void draw_line(Canvas& c, const Eigen::Vector2f& a, const Eigen::Vector2f& b,
               const Eigen::Vector3f& colour, float width) {
  const Eigen::Vector2f lo = a.cwiseMin(b).array() - width;
  const Eigen::Vector2f hi = a.cwiseMax(b).array() + width;
  const Eigen::Vector2f ab = b - a;
  const float len2 = std::max(ab.squaredNorm(), 1e-12f);
  const float half = 0.5f * width;
  for (int y = std::max(0, static_cast<int>(lo.y()));
       y <= std::min(c.height - 1, static_cast<int>(hi.y())); ++y) {
    for (int x = std::max(0, static_cast<int>(lo.x()));
         x <= std::min(c.width - 1, static_cast<int>(hi.x())); ++x) {
      const Eigen::Vector2f q(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f);
      const float t = std::clamp((q - a).dot(ab) / len2, 0.0f, 1.0f);
      const float dist = (a + t * ab - q).norm();
      const float alpha = std::clamp(half + 0.5f - dist, 0.0f, 1.0f);  // 1 px soft edge
      if (alpha > 0) blend(c, x, y, colour, alpha);
    }
  }
}

void draw_disc(Canvas& c, const Eigen::Vector2f& centre, float radius,
               const Eigen::Vector3f& colour) {
  for (int y = static_cast<int>(centre.y() - radius - 1);
       y <= static_cast<int>(centre.y() + radius + 1); ++y)
    for (int x = static_cast<int>(centre.x() - radius - 1);
         x <= static_cast<int>(centre.x() + radius + 1); ++x) {
      const float d =
          (Eigen::Vector2f(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f) - centre)
              .norm();
      const float alpha = std::clamp(radius + 0.5f - d, 0.0f, 1.0f);
      if (alpha > 0) blend(c, x, y, colour, alpha);
    }
}

void fill_rect(Canvas& c, const Eigen::Vector2f& top_left, const Eigen::Vector2f& size,
               const Eigen::Vector3f& colour, float alpha) {
  for (int y = static_cast<int>(top_left.y()); y < static_cast<int>(top_left.y() + size.y()); ++y)
    for (int x = static_cast<int>(top_left.x()); x < static_cast<int>(top_left.x() + size.x()); ++x)
      blend(c, x, y, colour, alpha);
}

void draw_text(Canvas& c, const Eigen::Vector2f& top_left, std::string_view text,
               const Eigen::Vector3f& colour, int scale) {
  int cx = static_cast<int>(top_left.x());
  const int cy = static_cast<int>(top_left.y());
  for (char ch : text) {
    const int g = (ch >= 0x20 && ch <= 0x7e) ? ch - 0x20 : '?' - 0x20;
    for (int col = 0; col < 5; ++col)
      for (int row = 0; row < 8; ++row)
        if (kFont[static_cast<std::size_t>(g)][static_cast<std::size_t>(col)] & (1u << row))
          for (int sy = 0; sy < scale; ++sy)
            for (int sx = 0; sx < scale; ++sx)
              blend(c, cx + col * scale + sx, cy + row * scale + sy, colour, 1.0f);
    cx += kGlyphAdvance * scale;
  }
}

int text_width(std::string_view text, int scale) {
  return static_cast<int>(text.size()) * kGlyphAdvance * scale;
}
int text_height(int scale) {
  return kGlyphRows * scale;
}

void write_png(const std::filesystem::path& path, const Canvas& canvas) {
  std::vector<std::uint8_t> rows(canvas.rgb.size());
  std::transform(canvas.rgb.begin(), canvas.rgb.end(), rows.begin(), to_srgb8);
  write_file_atomic(path, [&](int fd) {
    FILE* file = fdopen(dup(fd), "wb");
    if (!file) throw error_at(path.string(), "cannot open the temporary file for the PNG");
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!png || !info || setjmp(png_jmpbuf(png))) {
      png_destroy_write_struct(&png, &info);
      std::fclose(file);
      throw error_at(path.string(), "libpng could not write the image");
    }
    png_init_io(png, file);
    png_set_IHDR(png, info, static_cast<png_uint_32>(canvas.width),
                 static_cast<png_uint_32>(canvas.height), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (int y = 0; y < canvas.height; ++y)
      png_write_row(png, rows.data() + static_cast<std::size_t>(y) *
                                           static_cast<std::size_t>(canvas.width) * 3);
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    if (std::fflush(file) != 0 || std::fclose(file) != 0)
      throw error_at(path.string(), "cannot write the PNG");
  });
}

}  // namespace mimic::tools
