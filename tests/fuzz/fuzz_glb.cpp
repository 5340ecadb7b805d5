// libFuzzer target: the glTF loader on .glb bytes or .gltf JSON text
// (tinygltf, KHR_draco_mesh_compression through libdraco, images through
// stb_image). The file is taken to be tests/data/gltf/fuzz.glb, so external
// uris in the seeds (npot.png, tiny.jpg) resolve; nothing is written.
#include <cstddef>
#include <cstdint>
#include <string>

#include "assets/gltf_file.hpp"
#include "fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto scene = lucent::assets::parseGltf(std::string(reinterpret_cast<const char*>(data), size),
                                         LUCENT_SOURCE_DIR "/tests/data/gltf/fuzz.glb");
  lucent::fuzz::report("fuzz_glb", scene ? nullptr : &scene.error().message);
  if (!scene) {
    if (scene.error().message.empty()) lucent::fuzz::broken("an error without a message");
    return 0;
  }
  if (scene->primitives.empty()) lucent::fuzz::broken("a glTF scene with no primitives");
  double sum = 0;
  for (const lucent::assets::GltfPrimitive& p : scene->primitives) {
    if (p.material < -1 || p.material >= int(scene->materials.size())) lucent::fuzz::broken("a primitive's material does not exist");
    sum += lucent::fuzz::checkMesh(p.mesh);
  }
  for (const lucent::render::Material& m : scene->materials)
    if (m.texture) sum += double(m.texture->rgba.size());
  sum += double(scene->lights.size() + scene->warnings.size());
  lucent::fuzz::keep(sum);
  return 0;
}
