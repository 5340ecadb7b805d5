#include "assets/file_bytes.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace lucent::assets {

Result<std::string> readFileBytes(const std::string& path, std::size_t max_bytes) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return inputError(path + ": is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) return inputError(path + ": cannot open: " + std::strerror(errno));
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) return inputError(path + ": cannot read");
  if (std::size_t(size) > max_bytes)
    return inputError(path + ": " + std::to_string(size) + " bytes, more than the " + std::to_string(max_bytes) +
                      " this reader accepts");
  std::string bytes(std::size_t(size), '\0');
  in.seekg(0);
  if (size > 0 && !in.read(bytes.data(), size)) return inputError(path + ": cannot read");
  return bytes;
}

}  // namespace lucent::assets
