#pragma once
// How close two renders are, for golden-image tests under different Mesa builds and for the GPU
// blend against the CPU reconstruction: per-pixel differences and the structural similarity
// (SSIM, Wang et al. 2004) of the luminance over 8x8 windows.
#include <string>

#include "firmware/render/image.hpp"

namespace mimic::render {

struct ImageDifference {
  int max_channel = 0;         // largest |a - b| of any channel of any pixel, 0..255
  double mean_channel = 0.0;   // mean |a - b| over all channels
  double fraction_over = 0.0;  // pixels whose largest channel difference exceeds the threshold
  double ssim = 1.0;           // mean SSIM of the luminance, 8x8 windows with stride 4
  std::string str() const;
};

// Throws mimic::Error when the sizes differ. threshold: per-channel difference that counts a
// pixel as different.
ImageDifference compare_images(const Image& a, const Image& b, int threshold = 16);

struct ImageTolerance {
  double max_fraction_over = 0.005;  // at most 0.5 % of the pixels differ by more than threshold
  int threshold = 16;
  double min_ssim = 0.98;
};

bool within(const ImageDifference& d, const ImageTolerance& t);

}  // namespace mimic::render
