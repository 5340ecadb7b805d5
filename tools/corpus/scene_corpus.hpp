#pragma once
// The random scene corpus (docs/corpus.md): a seed names a scene file, for
// ever. The generator writes scene-format JSON (docs/corpus.md lists its
// distributions), so a scene that fails a test can be written out and
// rendered with `lucent render` as it is. Pure C++: no GL, no files read.
#include <cstdint>
#include <string>

namespace lucent::corpus {

enum class Tier {
  lights,  // 1 to 64 lights
  many,    // 256 to 20 000 small lights
};

struct CorpusDesc {
  Tier tier = Tier::lights;
  // Meshes and textures are named relative to this folder (the repository
  // root; "../shared/data" beside it holds the Draco test files). The
  // generated text holds the paths as root + "/" + relative path.
  std::string root = ".";
};

// The scene of `seed` as scene-format JSON text, version 1. The same seed
// and tier give the same text on every machine: the generator draws from
// its own generator (splitmix64) and rounds every number it writes.
std::string generateScene(std::uint64_t seed, const CorpusDesc& desc = {});

// One line saying what the scene is ("room inside, 12 lights, ..."), for
// failure messages.
std::string describeScene(std::uint64_t seed, const CorpusDesc& desc = {});

}  // namespace lucent::corpus
