#pragma once
// glTF 2.0 (.gltf with .bin and images, or .glb) through tinygltf, with
// KHR_draco_mesh_compression primitives decoded by libdraco (Debian's
// tinygltf is built without Draco) and KHR_lights_punctual lights.
#include <string>
#include <vector>

#include "assets/draco_file.hpp"
#include "assets/mesh.hpp"
#include "platform/result.hpp"
#include "model/scene.hpp"

namespace lucent::assets {

struct GltfPrimitive {
  TriangleMesh mesh;  // world space (node transforms applied)
  int material = -1;  // index into GltfScene::materials, -1: the default
  std::string source; // "file.glb mesh 0 primitive 1"
};

struct GltfScene {
  std::vector<GltfPrimitive> primitives;
  std::vector<render::Material> materials;
  std::vector<render::Light> lights;
  std::vector<std::string> warnings;  // optional features skipped, one line each
};

// Loads the default scene (or scene 0, or every root node when there is
// no scene list), placing everything by `root` then the node transforms.
Result<GltfScene> loadGltf(const std::string& path, const glm::dmat4& root = glm::dmat4(1.0),
                           const DecodeLimits& limits = {});

// The same from the file's bytes (`path` names it in messages; external
// buffers and images resolve against its folder). The fuzz target's entry.
Result<GltfScene> parseGltf(std::string bytes, const std::string& path, const glm::dmat4& root = glm::dmat4(1.0),
                            const DecodeLimits& limits = {});

}  // namespace lucent::assets
