#pragma once
// An 8-bit RGBA image, top row first (the PNG order). Plain CPU data.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace lucent::render {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgba(static_cast<std::size_t>(w) * h * 4, 0) {}
  bool empty() const { return width <= 0 || height <= 0; }
  std::uint8_t* at(int x, int y) { return &rgba[(static_cast<std::size_t>(y) * width + x) * 4]; }
  const std::uint8_t* at(int x, int y) const {
    return &rgba[(static_cast<std::size_t>(y) * width + x) * 4];
  }
};

bool isPowerOfTwo(int v);
int nextPowerOfTwo(int v);

// Bilinear resample (texel centres aligned, edges clamped).
Image resizeBilinear(const Image& src, int width, int height);

// GLES2 needs power-of-two textures for REPEAT and mipmaps: returns `src`
// resampled to the next power of two per axis, at most `max_size`.
Image toPowerOfTwo(const Image& src, int max_size);

}  // namespace lucent::render
