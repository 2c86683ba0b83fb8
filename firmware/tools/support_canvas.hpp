#pragma once
// A small CPU canvas for host-side drawings that need no GPU (the mapping sheet, `mimic sheet`):
// z-buffered triangles with per-vertex colours, thick lines, discs, and text in a built-in 5 by 8
// bitmap font (printable ASCII). Coordinates are pixels, x right, y down, origin top-left.
#include <cstdint>
#include <filesystem>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace mimic::tools {

struct Canvas {
  int width = 0;
  int height = 0;
  std::vector<float> rgb;    // height by width by 3, linear 0..1, top row first
  std::vector<float> depth;  // height by width, larger = nearer; -inf where nothing was drawn
};

Canvas make_canvas(int width, int height, const Eigen::Vector3f& background);

// The mapping sheet's colours (linear RGB): handle i of a character gets
// kHandlePalette[i % size] (its region on the mesh, shaded; its lines and labels, flat), a fixed
// anchor kAnchorColour. Here so that tests can look for them in the PNG.
inline const Eigen::Vector3f kHandlePalette[] = {
    {0.80f, 0.10f, 0.08f}, {0.05f, 0.35f, 0.85f}, {0.05f, 0.55f, 0.10f}, {0.85f, 0.45f, 0.00f},
    {0.45f, 0.08f, 0.65f}, {0.00f, 0.55f, 0.55f}, {0.75f, 0.08f, 0.45f}, {0.50f, 0.45f, 0.00f},
    {0.25f, 0.25f, 0.80f}, {0.60f, 0.25f, 0.10f}};
inline const Eigen::Vector3f kAnchorColour{0.30f, 0.30f, 0.33f};

// p: the corners (x, y pixels; z depth, larger = nearer); colour: per corner, interpolated.
void draw_triangle(Canvas& canvas, const Eigen::Vector3f p[3], const Eigen::Vector3f colour[3]);

// Lines, discs and text ignore and leave the depth buffer (they are overlays).
void draw_line(Canvas& canvas, const Eigen::Vector2f& a, const Eigen::Vector2f& b,
               const Eigen::Vector3f& colour, float width);
void draw_disc(Canvas& canvas, const Eigen::Vector2f& centre, float radius,
               const Eigen::Vector3f& colour);
void fill_rect(Canvas& canvas, const Eigen::Vector2f& top_left, const Eigen::Vector2f& size,
               const Eigen::Vector3f& colour, float alpha = 1.0f);

// Text at `top_left`, each font pixel drawn as scale by scale pixels (characters outside
// printable ASCII show as '?'). text_width/text_height give the box it covers.
void draw_text(Canvas& canvas, const Eigen::Vector2f& top_left, std::string_view text,
               const Eigen::Vector3f& colour, int scale);
int text_width(std::string_view text, int scale);
int text_height(int scale);

// 8-bit sRGB PNG (libpng), written with write_file_atomic. Throws mimic::Error naming the path.
void write_png(const std::filesystem::path& path, const Canvas& canvas);

}  // namespace mimic::tools
