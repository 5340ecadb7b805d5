#pragma once
// Draco (.drc) meshes through libdraco's decoder. Point clouds, meshes with
// no faces and attributes of the wrong type or size are refused, as are
// absurd counts (DecodeLimits) before anything is allocated for them.
#include <cstddef>
#include <string>

#include "assets/file_bytes.hpp"
#include "assets/mesh.hpp"
#include "platform/result.hpp"

namespace lucent::assets {

struct DecodeLimits {
  std::size_t max_file_bytes = std::size_t(1) << 30;  // 1 GiB
  std::size_t max_vertices = std::size_t(1) << 24;
  std::size_t max_triangles = std::size_t(1) << 24;
};

// Which Draco attributes to read, by unique id (glTF's
// KHR_draco_mesh_compression names them so); -1: the first of its type;
// texcoord -2: none.
struct DracoAttributeIds {
  int position = -1, normal = -1, texcoord = -1;
};

// Decodes `size` bytes of Draco data; `what` names it in messages
// ("file.drc" or "file.glb: meshes[0].primitives[1]"). Errors are
// ErrorKind::input, "what: problem".
Result<TriangleMesh> decodeDraco(const void* data, std::size_t size, const std::string& what,
                                 const DecodeLimits& limits = {}, const DracoAttributeIds& ids = {});

// Reads and decodes a .drc file.
Result<TriangleMesh> loadDrc(const std::string& path, const DecodeLimits& limits = {});

}  // namespace lucent::assets
