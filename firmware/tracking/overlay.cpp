#include "firmware/tracking/overlay.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

namespace mimic::tracking {
namespace {

using Index = std::size_t;
using Colour = std::array<std::uint8_t, 3>;

constexpr Colour kUserTint = {40, 110, 255};
constexpr Colour kOtherTint = {240, 130, 30};
constexpr Colour kTracked = {40, 255, 60};
constexpr Colour kInferred = {255, 225, 0};
constexpr Colour kTruth = {255, 40, 210};

void put(OverlayImage& img, int x, int y, const Colour& c) {
  if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
  const Index i = 3 * static_cast<Index>(y * img.width + x);
  img.rgb[i] = c[0];
  img.rgb[i + 1] = c[1];
  img.rgb[i + 2] = c[2];
}

void disc(OverlayImage& img, double cx, double cy, int radius, const Colour& c) {
  const int x0 = static_cast<int>(std::lround(cx)), y0 = static_cast<int>(std::lround(cy));
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx)
      if (dx * dx + dy * dy <= radius * radius + radius) put(img, x0 + dx, y0 + dy, c);
}

void line(OverlayImage& img, Eigen::Vector2d a, Eigen::Vector2d b, int half_width,
          const Colour& c) {
  const double length = (b - a).norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(length)));
  if (!(length < 1e5)) return;  // a point far outside the image: nothing sensible to draw
  for (int s = 0; s <= steps; ++s) {
    const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(s) / steps);
    disc(img, p.x(), p.y(), half_width, c);
  }
}

void draw_skeleton(OverlayImage& img, const Skeleton& s, const capture::Intrinsics& K, double scale,
                   bool truth) {
  std::array<Eigen::Vector2d, kJointCount> px;
  std::array<bool, kJointCount> drawn{};
  for (Index j = 0; j < static_cast<Index>(kJointCount); ++j) {
    const Eigen::Vector3d p = s.position.row(static_cast<Eigen::Index>(j)).transpose();
    drawn[j] = p.z() > 1 && (truth || s.state[j] != JointState::NotTracked);
    if (drawn[j]) px[j] = capture::project(K, p) * scale;
  }
  const int half = std::max(1, static_cast<int>(std::lround(1.5 * scale)));
  for (Index j = 1; j < static_cast<Index>(kJointCount); ++j) {
    const Index p = kJointParent[j];
    if (!drawn[j] || !drawn[p]) continue;
    const bool tracked = s.state[j] == JointState::Tracked && s.state[p] == JointState::Tracked;
    line(img, px[p], px[j], truth ? std::max(0, half - 1) : half,
         truth     ? kTruth
         : tracked ? kTracked
                   : kInferred);
  }
  const int r = std::max(2, static_cast<int>(std::lround(4 * scale)));
  for (Index j = 0; j < static_cast<Index>(kJointCount); ++j) {
    if (!drawn[j]) continue;
    disc(img, px[j].x(), px[j].y(), truth ? std::max(1, r - 2) : r,
         truth                               ? kTruth
         : s.state[j] == JointState::Tracked ? kTracked
                                             : kInferred);
  }
}

}  // namespace

void draw_overlay(const capture::DepthFrame& frame, const TrackResult& result,
                  const Skeleton* truth, OverlayImage& out, double scale,
                  const capture::Intrinsics& K) {
  scale = std::clamp(scale, 0.05, 4.0);
  const int w = std::max(1, static_cast<int>(std::lround(capture::kDepthWidth * scale)));
  const int h = std::max(1, static_cast<int>(std::lround(capture::kDepthHeight * scale)));
  out.width = w;
  out.height = h;
  out.rgb.resize(3 * static_cast<Index>(w) * static_cast<Index>(h));
  const bool has_depth = frame.mm.size() == static_cast<Index>(capture::kDepthPixels);
  const bool has_labels = result.labels.size() == static_cast<Index>(capture::kDepthPixels);
  for (int y = 0; y < h; ++y) {
    const int v = std::min(capture::kDepthHeight - 1, static_cast<int>(y / scale));
    for (int x = 0; x < w; ++x) {
      const int u = std::min(capture::kDepthWidth - 1, static_cast<int>(x / scale));
      const Index i = static_cast<Index>(v * capture::kDepthWidth + u);
      const double z = has_depth ? frame.mm[i] : 0;
      Colour c = {0, 0, 0};
      if (z > 0) {
        const double t = std::clamp((z - 500.0) / 4000.0, 0.0, 1.0);
        const auto g = static_cast<std::uint8_t>(std::lround(235 - 185 * t));
        c = {g, g, g};
      }
      const std::uint8_t label = has_labels ? result.labels[i] : 0;
      if (label != 0) {
        const Colour& tint = label == 1 ? kUserTint : kOtherTint;
        for (Index k = 0; k < 3; ++k) c[k] = static_cast<std::uint8_t>((c[k] + 2 * tint[k]) / 3);
      }
      put(out, x, y, c);
    }
  }
  if (truth) draw_skeleton(out, *truth, K, scale, true);
  if (result.skeleton.tracked) draw_skeleton(out, result.skeleton, K, scale, false);
}

void contact_sheet(std::span<const OverlayImage> tiles, int columns, int gap, OverlayImage& out) {
  if (tiles.empty() || columns < 1) {
    out = OverlayImage{};
    return;
  }
  const int tw = tiles[0].width, th = tiles[0].height;
  const int count = static_cast<int>(tiles.size());
  const int cols = std::min(columns, count), rows = (count + cols - 1) / cols;
  out.width = cols * tw + (cols + 1) * gap;
  out.height = rows * th + (rows + 1) * gap;
  out.rgb.assign(3 * static_cast<Index>(out.width) * static_cast<Index>(out.height), 24);
  for (int k = 0; k < count; ++k) {
    const OverlayImage& t = tiles[static_cast<Index>(k)];
    if (t.width != tw || t.height != th) continue;
    const int x0 = gap + (k % cols) * (tw + gap), y0 = gap + (k / cols) * (th + gap);
    for (int y = 0; y < th; ++y)
      std::copy_n(t.rgb.begin() + 3 * static_cast<std::ptrdiff_t>(y * tw), 3 * tw,
                  out.rgb.begin() + 3 * static_cast<std::ptrdiff_t>((y0 + y) * out.width + x0));
  }
}

}  // namespace mimic::tracking
