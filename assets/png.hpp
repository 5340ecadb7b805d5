#pragma once
// PNG through libpng's simplified API. Writes are atomic: a temporary file
// beside the target is renamed over it, so a failure never leaves half a PNG.
#include <string>

#include "platform/result.hpp"
#include "model/image.hpp"

namespace lucent::assets {

// RGBA8, top row first. Read errors are ErrorKind::input naming the file;
// write errors are ErrorKind::usage (an output path the user gave is bad).
Result<render::Image> readPng(const std::string& path);
Status writePng(const std::string& path, const render::Image& image);

// Writes `text` to `path` atomically (temporary file + rename).
Status writeFileAtomic(const std::string& path, const std::string& text);

// Whether an output can be written there (its temporary file can be made and
// it is not a directory), checked before the work that produces it; a usage
// error naming the path otherwise. Writes nothing that stays.
Status checkOutputPath(const std::string& path);

}  // namespace lucent::assets
