#include "assets/draco_file.hpp"

#include <cstring>
#include <new>

#include <draco/compression/decode.h>
#include <draco/core/decoder_buffer.h>
#include <draco/core/varint_decoding.h>
#include <draco/metadata/geometry_metadata.h>
#include <draco/metadata/metadata_decoder.h>

namespace lucent::assets {

namespace {

// libdraco 1.5.5 sizes an edgebreaker mesh's corner table from the header's
// face count before reading any symbol, checking the counts only against
// each other: a 22-byte file asked for 3 GB (tests/data/fuzz/README.md). So
// the counts are read here first and held to the limits, and to what the
// bytes could hold (kMaxPerByte faces or vertices a byte, far past the
// densest real file, 0.6). Anything unusual is left for libdraco to refuse.
constexpr std::uint64_t kMaxPerByte = 256;

Status checkEdgebreakerCounts(const char* data, std::size_t size, const std::string& what,
                              const DecodeLimits& limits) {
  if (size < 12 || std::memcmp(data, "DRACO", 5) != 0) return {};
  const std::uint16_t version = std::uint16_t((std::uint8_t(data[5]) << 8) | std::uint8_t(data[6]));
  if (data[7] != 1 /* mesh */ || data[8] != 1 /* edgebreaker */) return {};
  draco::DecoderBuffer b;
  b.Init(data, size);
  b.set_bitstream_version(version);
  b.StartDecodingFrom(9);
  std::uint16_t flags = 0;
  if (!b.Decode(&flags)) return {};
  if ((flags & 0x8000) && version >= 0x0103) {
    draco::GeometryMetadata metadata;
    if (!draco::MetadataDecoder().DecodeGeometryMetadata(&b, &metadata)) return {};
  }
  std::uint8_t traversal = 0;
  if (!b.Decode(&traversal)) return {};
  auto count = [&](std::uint32_t& v) {
    return version < 0x0200 ? b.Decode(&v) : draco::DecodeVarint(&v, &b);
  };
  std::uint32_t new_vertices = 0, vertices = 0, faces = 0;
  if (version < 0x0202 && !count(new_vertices)) return {};
  if (!count(vertices) || !count(faces)) return {};
  const std::uint64_t dense = kMaxPerByte * size;
  if (faces > limits.max_triangles || faces > dense || std::uint64_t(vertices) + new_vertices > limits.max_vertices ||
      std::uint64_t(vertices) + new_vertices > dense)
    return inputError(what + ": the Draco header claims " + std::to_string(faces) + " triangles and " +
                      std::to_string(std::uint64_t(vertices) + new_vertices) + " vertices in " + std::to_string(size) +
                      " bytes, more than this reader's limits");
  return {};
}

}  // namespace

Result<TriangleMesh> decodeDraco(const void* data, std::size_t size, const std::string& what,
                                 const DecodeLimits& limits, const DracoAttributeIds& ids) {
  if (size > limits.max_file_bytes) return inputError(what + ": Draco data larger than the limit");
  draco::DecoderBuffer buffer;
  buffer.Init(static_cast<const char*>(data), size);
  auto type = draco::Decoder::GetEncodedGeometryType(&buffer);
  if (!type.ok()) return inputError(what + ": not Draco data (" + type.status().error_msg_string() + ")");
  if (type.value() == draco::POINT_CLOUD)
    return inputError(what + ": a Draco point cloud, not a mesh (lucent draws triangles)");
  if (type.value() != draco::TRIANGULAR_MESH) return inputError(what + ": not a Draco mesh");
  if (Status st = checkEdgebreakerCounts(static_cast<const char*>(data), size, what, limits); !st) return st.error();
  draco::Decoder decoder;
  std::unique_ptr<draco::Mesh> owned;
  try {
    auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
    if (!decoded.ok())
      return inputError(what + ": cannot decode Draco mesh: " + decoded.status().error_msg_string());
    owned = std::move(decoded).value();
  } catch (const std::bad_alloc&) {
    return inputError(what + ": the Draco data asks for more memory than there is");
  }
  const draco::Mesh& dm = *owned;
  const std::size_t points = dm.num_points(), faces = dm.num_faces();
  if (faces == 0) return inputError(what + ": the Draco mesh has no faces");
  if (points > limits.max_vertices || faces > limits.max_triangles)
    return inputError(what + ": " + std::to_string(points) + " vertices and " + std::to_string(faces) +
                      " triangles, more than this reader's limits");

  auto attribute = [&](draco::GeometryAttribute::Type type, int unique_id) -> const draco::PointAttribute* {
    return unique_id >= 0 ? dm.GetAttributeByUniqueId(std::uint32_t(unique_id)) : dm.GetNamedAttribute(type);
  };
  const draco::PointAttribute* pos = attribute(draco::GeometryAttribute::POSITION, ids.position);
  if (!pos) return inputError(what + ": the Draco mesh has no position attribute");
  const draco::PointAttribute* nrm = attribute(draco::GeometryAttribute::NORMAL, ids.normal);
  const draco::PointAttribute* tex = ids.texcoord == -2 ? nullptr : attribute(draco::GeometryAttribute::TEX_COORD, ids.texcoord);
  // Each attribute as floats of the expected size (ConvertValue also takes
  // integer types, normalized or not, as the file declares them).
  auto check = [&](const draco::PointAttribute* a, int components, const char* name) -> Status {
    if (!a) return {};
    if (a->num_components() != components)
      return inputError(what + ": the " + name + " attribute has " + std::to_string(int(a->num_components())) +
                        " components, expected " + std::to_string(components));
    if (a->data_type() == draco::DT_INVALID || a->data_type() == draco::DT_BOOL || a->data_type() >= draco::DT_TYPES_COUNT)
      return inputError(what + ": the " + std::string(name) + " attribute is not numeric");
    if (a->size() == 0) return inputError(what + ": the " + std::string(name) + " attribute holds no values");
    return {};
  };
  if (Status s = check(pos, 3, "position"); !s) return s.error();
  if (Status s = check(nrm, 3, "normal"); !s) return s.error();
  if (Status s = check(tex, 2, "texture coordinate"); !s) return s.error();

  TriangleMesh mesh;
  mesh.positions.resize(points);
  if (nrm) mesh.normals.resize(points);
  if (tex) mesh.uvs.resize(points);
  for (std::size_t i = 0; i < points; ++i) {
    const draco::PointIndex p(static_cast<std::uint32_t>(i));
    float v[3] = {0, 0, 0};
    if (!pos->ConvertValue<float>(pos->mapped_index(p), 3, v))
      return inputError(what + ": cannot read position " + std::to_string(i));
    mesh.positions[i] = glm::dvec3(v[0], v[1], v[2]);
    if (nrm) {
      if (!nrm->ConvertValue<float>(nrm->mapped_index(p), 3, v)) return inputError(what + ": cannot read normal " + std::to_string(i));
      const glm::dvec3 n(v[0], v[1], v[2]);
      mesh.normals[i] = glm::length(n) > 0 ? glm::normalize(n) : glm::dvec3(0, 0, 1);
    }
    if (tex) {
      if (!tex->ConvertValue<float>(tex->mapped_index(p), 2, v)) return inputError(what + ": cannot read texture coordinate " + std::to_string(i));
      mesh.uvs[i] = glm::dvec2(v[0], v[1]);
    }
  }
  mesh.indices.reserve(faces * 3);
  for (std::size_t f = 0; f < faces; ++f) {
    const draco::Mesh::Face& face = dm.face(draco::FaceIndex(static_cast<std::uint32_t>(f)));
    for (int k = 0; k < 3; ++k) mesh.indices.push_back(face[k].value());
  }
  if (Status s = validateMesh(mesh, what); !s) return s.error();
  if (!nrm) computeNormals(mesh);
  return mesh;
}

Result<TriangleMesh> loadDrc(const std::string& path, const DecodeLimits& limits) {
  auto bytes = readFileBytes(path, limits.max_file_bytes);
  if (!bytes) return bytes.error();
  return decodeDraco(bytes->data(), bytes->size(), path, limits);
}

}  // namespace lucent::assets
