#pragma once
// Whole input files, read once for every loader (scene files, .drc, glTF
// and its buffers, images), with the same one-line errors.
#include <cstddef>
#include <string>

#include "platform/result.hpp"

namespace lucent::assets {

// The whole file, refusing a directory, an unreadable file or one larger
// than max_bytes (ErrorKind::input, "path: problem").
Result<std::string> readFileBytes(const std::string& path, std::size_t max_bytes);

}  // namespace lucent::assets
