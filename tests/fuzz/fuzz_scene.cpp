// libFuzzer target: the scene file parser, and through it the texture, .drc
// and glTF loaders the scene names. The file is taken to be
// assets/scenes/fuzz.json (it does not exist), so the seeds' relative paths
// (../textures/tiles.png, ../meshes/room.glb) resolve; nothing is written.
#include <cstddef>
#include <cstdint>
#include <string>

#include "assets/scene_file.hpp"
#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto scene = lucent::assets::parseScene(text, LUCENT_SOURCE_DIR "/assets/scenes/fuzz.json");
  lucent::fuzz::report("fuzz_scene", scene ? nullptr : &scene.error().message);
  if (!scene) {
    if (scene.error().message.empty()) lucent::fuzz::broken("an error without a message");
    return 0;
  }
  lucent::fuzz::keep(lucent::fuzz::checkScene(scene.value()));
  return 0;
}
