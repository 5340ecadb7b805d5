#include "assets/image_file.hpp"

#include <climits>
#include <cstring>

#include <stb_image.h>

#include "assets/file_bytes.hpp"

namespace lucent::assets {

Result<render::Image> decodeImage(const void* data, std::size_t size, const std::string& what) {
  if (size == 0) return inputError(what + ": empty image");
  if (size > std::size_t(INT_MAX)) return inputError(what + ": image file too large");
  const auto* bytes = static_cast<const stbi_uc*>(data);
  const int len = static_cast<int>(size);
  // Only PNG and JPEG: glTF allows just these two, and stb's other readers
  // are less hardened against hostile files.
  const bool png = size >= 8 && std::memcmp(bytes, "\x89PNG\r\n\x1a\n", 8) == 0;
  const bool jpeg = size >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF;
  if (!png && !jpeg) return inputError(what + ": not a PNG or JPEG image");
  int w = 0, h = 0, comp = 0;
  // The size is read before any pixel is decoded, so a header that claims
  // 2^31 pixels allocates nothing.
  if (!stbi_info_from_memory(bytes, len, &w, &h, &comp))
    return inputError(what + ": cannot read the image: " + (stbi_failure_reason() ? stbi_failure_reason() : "corrupt"));
  if (w <= 0 || h <= 0 || w > kMaxImageSide || h > kMaxImageSide)
    return inputError(what + ": " + std::to_string(w) + "x" + std::to_string(h) + " pixels, outside 1.." +
                      std::to_string(kMaxImageSide) + " per side");
  stbi_uc* pixels = stbi_load_from_memory(bytes, len, &w, &h, &comp, 4);
  if (!pixels)
    return inputError(what + ": cannot decode the image: " + (stbi_failure_reason() ? stbi_failure_reason() : "corrupt"));
  render::Image img(w, h);
  std::memcpy(img.rgba.data(), pixels, std::size_t(w) * std::size_t(h) * 4);
  stbi_image_free(pixels);
  return img;
}

Result<render::Image> readImage(const std::string& path) {
  auto bytes = readFileBytes(path, std::size_t(1) << 30);
  if (!bytes) return bytes.error();
  return decodeImage(bytes->data(), bytes->size(), path);
}

render::Image textureForWraps(const render::Image& img, render::Wrap wrap_s, render::Wrap wrap_t) {
  const auto pow2 = [](int n) { return n > 0 && (n & (n - 1)) == 0; };
  if ((wrap_s == render::Wrap::clamp && wrap_t == render::Wrap::clamp) || (pow2(img.width) && pow2(img.height)))
    return img;
  return render::toPowerOfTwo(img, kMaxImageSide);
}

}  // namespace lucent::assets
