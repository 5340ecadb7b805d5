#include "assets/png.hpp"

#include <png.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace lucent::assets {

namespace {

std::string tempPathFor(const std::string& path) {
  return path + ".tmp." + std::to_string(::getpid());
}

Status renameInto(const std::string& tmp, const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    std::filesystem::remove(tmp, ec);
    return usageError(path + ": is a directory");
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    return usageError(path + ": cannot write: " + ec.message());
  }
  return {};
}

}  // namespace

Status checkOutputPath(const std::string& path) {
  if (path.empty()) return usageError("an output path is empty");
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return usageError(path + ": is a directory");
  const std::string tmp = tempPathFor(path);
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) return usageError(path + ": cannot write: " + std::strerror(errno));
  std::fclose(f);
  std::filesystem::remove(tmp, ec);
  return {};
}

Result<render::Image> readPng(const std::string& path) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str())) {
    std::string why = png.message[0] ? png.message : "not a PNG file";
    if (std::FILE* f = std::fopen(path.c_str(), "rb")) {
      std::fclose(f);
    } else {
      why = std::strerror(errno);
    }
    png_image_free(&png);
    return inputError(path + ": cannot read PNG: " + why);
  }
  if (png.width == 0 || png.height == 0 || png.width > 16384 || png.height > 16384) {
    png_image_free(&png);
    return inputError(path + ": PNG size " + std::to_string(png.width) + "x" +
                      std::to_string(png.height) + " is outside 1..16384");
  }
  png.format = PNG_FORMAT_RGBA;
  render::Image img(static_cast<int>(png.width), static_cast<int>(png.height));
  if (!png_image_finish_read(&png, nullptr, img.rgba.data(), 0, nullptr)) {
    std::string why = png.message;
    png_image_free(&png);
    return inputError(path + ": corrupt PNG: " + why);
  }
  return img;
}

Status writePng(const std::string& path, const render::Image& image) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGBA;
  const std::string tmp = tempPathFor(path);
  if (!png_image_write_to_file(&png, tmp.c_str(), 0, image.rgba.data(), 0, nullptr)) {
    std::string why = png.message[0] ? png.message : std::strerror(errno);
    png_image_free(&png);
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    return usageError(path + ": cannot write PNG: " + why);
  }
  return renameInto(tmp, path);
}

Status writeFileAtomic(const std::string& path, const std::string& text) {
  const std::string tmp = tempPathFor(path);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return usageError(path + ": cannot write: " + std::strerror(errno));
    out << text;
    out.flush();
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      return usageError(path + ": cannot write: " + std::strerror(errno));
    }
  }
  return renameInto(tmp, path);
}

}  // namespace lucent::assets
