#pragma once
// Scene files, version 1 (docs/scene-format.md). The parser is strict: unknown
// keys, wrong types or lengths, non-finite numbers and physically meaningless
// values are errors of the form "FILE: JSON.PATH: problem" (exit 3).
#include <string>

#include "platform/result.hpp"
#include "model/scene.hpp"

namespace lucent::assets {

// Reads and validates `path`; textures are loaded relative to its folder.
Result<render::Scene> loadScene(const std::string& path);

// Parses `text` as if it were the file `path` (relative paths resolve
// against `path`'s folder).
Result<render::Scene> parseScene(const std::string& text, const std::string& path);

}  // namespace lucent::assets
