#include "firmware/simulate/preview.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>

namespace mimic::simulate {
namespace {

using capture::kDepthHeight;
using capture::kDepthWidth;
using Rgb = std::array<std::uint8_t, 3>;

constexpr std::array<Rgb, 6> kPersonColours = {{{80, 230, 90},
                                                {255, 150, 40},
                                                {70, 140, 255},
                                                {230, 80, 230},
                                                {240, 230, 60},
                                                {60, 220, 220}}};

Rgb person_colour(int person) {
  return kPersonColours[static_cast<std::size_t>(person) % kPersonColours.size()];
}

void put(PreviewImage& image, int u, int v, const Rgb& c) {
  if (u < 0 || v < 0 || u >= image.width || v >= image.height) return;
  const auto i = 3 * (static_cast<std::size_t>(v) * static_cast<std::size_t>(image.width) +
                      static_cast<std::size_t>(u));
  image.rgb[i] = c[0];
  image.rgb[i + 1] = c[1];
  image.rgb[i + 2] = c[2];
}

void line(PreviewImage& image, Eigen::Vector2d a, Eigen::Vector2d b, const Rgb& c) {
  const double steps = std::ceil(std::max(std::abs(b.x() - a.x()), std::abs(b.y() - a.y())));
  if (!(steps < 4000)) return;  // far outside: not worth drawing
  for (int k = 0; k <= static_cast<int>(steps); ++k) {
    const Eigen::Vector2d p = a + (b - a) * (steps > 0 ? k / steps : 0.0);
    put(image, static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y())), c);
  }
}

// A colour per bone, spread around the hue circle, the two sides apart.
Rgb bone_colour(int bone) {
  const double h = std::fmod(bone * 0.381966, 1.0) * 6.0;
  const double x = 1 - std::abs(std::fmod(h, 2.0) - 1);
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(h)) {
    case 0:
      r = 1, g = x;
      break;
    case 1:
      r = x, g = 1;
      break;
    case 2:
      g = 1, b = x;
      break;
    case 3:
      g = x, b = 1;
      break;
    case 4:
      r = x, b = 1;
      break;
    default:
      r = 1, b = x;
      break;
  }
  const auto c = [](double v) { return static_cast<std::uint8_t>(std::lround(55 + 200 * v)); };
  return {c(r), c(g), c(b)};
}

}  // namespace

PreviewImage depth_preview(const capture::Intrinsics& K, const SimulatedFrame& frame,
                           const FrameLabels* labels) {
  PreviewImage image{
      kDepthWidth, kDepthHeight,
      std::vector<std::uint8_t>(3 * static_cast<std::size_t>(capture::kDepthPixels))};
  for (std::size_t i = 0; i < frame.raw.size(); ++i) {
    const double mm = capture::disparity_to_mm(frame.raw[i]);
    Rgb c{40, 0, 40};
    if (mm > 0) {
      const double g = std::clamp(255 - (mm - 500) * 200 / 4000, 40.0, 255.0);
      c = {static_cast<std::uint8_t>(g), static_cast<std::uint8_t>(g),
           static_cast<std::uint8_t>(g)};
      if (labels && labels->person[i] != kNoPerson) {
        const Rgb tint = person_colour(labels->person[i]);
        for (std::size_t k = 0; k < 3; ++k)
          c[k] = static_cast<std::uint8_t>(std::lround(g * tint[k] / 255.0));
      }
    }
    image.rgb[3 * i] = c[0];
    image.rgb[3 * i + 1] = c[1];
    image.rgb[3 * i + 2] = c[2];
  }
  for (const PersonTruth& p : frame.people) {
    std::array<Eigen::Vector2d, kJointCount> uv;
    for (int j = 0; j < kJointCount; ++j)
      uv[static_cast<std::size_t>(j)] = capture::project(K, p.joints.row(j).transpose());
    for (std::size_t j = 1; j < uv.size(); ++j)
      line(image, uv[kJointParent[j]], uv[j], person_colour(p.person));
    for (std::size_t j = 0; j < uv.size(); ++j) {
      const Rgb c = p.visible[j] ? Rgb{255, 255, 255} : Rgb{255, 30, 30};
      const int u = static_cast<int>(std::lround(uv[j].x())),
                v = static_cast<int>(std::lround(uv[j].y()));
      for (int dv = -2; dv <= 2; ++dv)
        for (int du = -2; du <= 2; ++du) put(image, u + du, v + dv, c);
    }
  }
  return image;
}

PreviewImage label_preview(const KinectSimulator& sim, const FrameLabels& labels) {
  PreviewImage image{
      kDepthWidth, kDepthHeight,
      std::vector<std::uint8_t>(3 * static_cast<std::size_t>(capture::kDepthPixels))};
  for (std::size_t i = 0; i < labels.person.size(); ++i) {
    if (labels.person[i] == kNoPerson || labels.vertex.empty() || labels.vertex[i] < 0) continue;
    const BodyRig& rig = sim.rig(labels.person[i]);
    const int bone = rig.bone[static_cast<std::size_t>(labels.vertex[i])][0];
    const Rgb c = bone_colour(bone);
    image.rgb[3 * i] = c[0];
    image.rgb[3 * i + 1] = c[1];
    image.rgb[3 * i + 2] = c[2];
  }
  return image;
}

PreviewImage contact_sheet(std::span<const PreviewImage> frames) {
  if (frames.empty()) return {};
  const int w = frames[0].width / 2, h = frames[0].height / 2;
  const int columns = std::min<int>(4, static_cast<int>(frames.size()));
  const int rows = (static_cast<int>(frames.size()) + columns - 1) / columns;
  PreviewImage sheet{
      columns * w, rows * h,
      std::vector<std::uint8_t>(3 * static_cast<std::size_t>(columns * w * rows * h))};
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const PreviewImage& src = frames[f];
    const int ox = static_cast<int>(f) % columns * w, oy = static_cast<int>(f) / columns * h;
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) {
        const auto s = 3 * (static_cast<std::size_t>(2 * v) * static_cast<std::size_t>(src.width) +
                            static_cast<std::size_t>(2 * u));
        put(sheet, ox + u, oy + v, {src.rgb[s], src.rgb[s + 1], src.rgb[s + 2]});
      }
  }
  return sheet;
}

}  // namespace mimic::simulate
