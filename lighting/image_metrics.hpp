#pragma once
// Error between two images in 8-bit levels over covered pixels
// (docs/architecture.md, "Measuring"): max, 99.9th percentile, RMSE and
// PSNR. Pure CPU.
#include <cstdint>
#include <vector>

#include "model/image.hpp"

namespace lucent::render {

struct ImageError {
  std::uint64_t pixels = 0;  // covered pixels compared
  int max = 0;               // worst channel difference
  int p999 = 0;              // 99.9th percentile of per-pixel worst channel
  double rmse = 0;           // over channels of covered pixels
  double psnr = 0;           // dB; +inf when identical
  int worst_x = -1, worst_y = -1;
};

// `covered` has one byte per pixel (nonzero = covered), or is empty for all.
ImageError compareImages(const Image& got, const Image& want, const std::vector<std::uint8_t>& covered);

// A heat map of got against want, for eyes (render --diff): each pixel's
// worst channel difference d: black at 0, then dark blue (1 level), violet
// (4), red (16), orange (64) and white (256), on a log scale so that 1, 3,
// 10 and 50 levels read apart. Pixels `covered` leaves out are dark grey.
// Same size as both; empty if their sizes differ.
Image differenceHeatMap(const Image& got, const Image& want, const std::vector<std::uint8_t>& covered);

}  // namespace lucent::render
