#include "firmware/render/image_compare.hpp"

#include <algorithm>
#include <cstdlib>
#include <vector>

#include <fmt/format.h>

#include "firmware/core/error.hpp"

namespace mimic::render {
namespace {

std::vector<double> luminance(const Image& image) {
  std::vector<double> y(static_cast<std::size_t>(image.width) *
                        static_cast<std::size_t>(image.height));
  for (std::size_t i = 0; i < y.size(); ++i)
    y[i] = 0.299 * image.rgb[i * 3] + 0.587 * image.rgb[i * 3 + 1] + 0.114 * image.rgb[i * 3 + 2];
  return y;
}

double ssim(const Image& a, const Image& b) {
  constexpr int kWindow = 8, kStride = 4;
  constexpr double c1 = (0.01 * 255) * (0.01 * 255), c2 = (0.03 * 255) * (0.03 * 255);
  if (a.width < kWindow || a.height < kWindow) return 1.0;
  const std::vector<double> ya = luminance(a), yb = luminance(b);
  const auto w = static_cast<std::size_t>(a.width);
  double total = 0.0;
  int windows = 0;
  for (int y0 = 0; y0 + kWindow <= a.height; y0 += kStride) {
    for (int x0 = 0; x0 + kWindow <= a.width; x0 += kStride) {
      double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
      for (int y = y0; y < y0 + kWindow; ++y)
        for (int x = x0; x < x0 + kWindow; ++x) {
          const std::size_t i = static_cast<std::size_t>(y) * w + static_cast<std::size_t>(x);
          sa += ya[i];
          sb += yb[i];
          saa += ya[i] * ya[i];
          sbb += yb[i] * yb[i];
          sab += ya[i] * yb[i];
        }
      const double n = kWindow * kWindow;
      const double ma = sa / n, mb = sb / n;
      const double va = saa / n - ma * ma, vb = sbb / n - mb * mb, cov = sab / n - ma * mb;
      total += ((2 * ma * mb + c1) * (2 * cov + c2)) / ((ma * ma + mb * mb + c1) * (va + vb + c2));
      ++windows;
    }
  }
  return total / windows;
}

}  // namespace

std::string ImageDifference::str() const {
  return fmt::format(
      "max channel difference {}, mean {:.3f}, {:.3f} % of pixels over threshold, "
      "SSIM {:.4f}",
      max_channel, mean_channel, 100.0 * fraction_over, ssim);
}

ImageDifference compare_images(const Image& a, const Image& b, int threshold) {
  if (a.width != b.width || a.height != b.height || a.rgb.size() != b.rgb.size())
    throw Error(fmt::format("images differ in size: {}x{} and {}x{}", a.width, a.height, b.width,
                            b.height));
  ImageDifference d;
  if (a.rgb.empty()) return d;
  std::size_t over = 0;
  double sum = 0.0;
  for (std::size_t p = 0; p < a.rgb.size(); p += 3) {
    int largest = 0;
    for (std::size_t c = 0; c < 3; ++c) {
      const int diff = std::abs(int{a.rgb[p + c]} - int{b.rgb[p + c]});
      largest = std::max(largest, diff);
      sum += diff;
    }
    d.max_channel = std::max(d.max_channel, largest);
    if (largest > threshold) ++over;
  }
  d.mean_channel = sum / static_cast<double>(a.rgb.size());
  d.fraction_over = static_cast<double>(over) / static_cast<double>(a.rgb.size() / 3);
  d.ssim = ssim(a, b);
  return d;
}

bool within(const ImageDifference& d, const ImageTolerance& t) {
  return d.fraction_over <= t.max_fraction_over && d.ssim >= t.min_ssim;
}

}  // namespace mimic::render
