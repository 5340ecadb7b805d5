#pragma once
// PNG and JPEG textures through stb_image (Debian libstb-dev), from a file
// or from memory (glb-embedded images). Sizes are checked before decoding.
#include <cstddef>
#include <string>

#include "platform/result.hpp"
#include "model/image.hpp"
#include "model/scene.hpp"

namespace lucent::assets {

inline constexpr int kMaxImageSide = 16384;

// RGBA8, top row first; `what` names the image in messages.
Result<render::Image> decodeImage(const void* data, std::size_t size, const std::string& what);
Result<render::Image> readImage(const std::string& path);

// A material texture as GLES2 can sample it: resampled to powers of two
// unless both wraps are clamp (GLES2 core allows NPOT only so, and no mipmaps).
render::Image textureForWraps(const render::Image& img, render::Wrap wrap_s, render::Wrap wrap_t);

}  // namespace lucent::assets
