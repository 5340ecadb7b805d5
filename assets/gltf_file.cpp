#include "assets/gltf_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <set>

#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "assets/image_file.hpp"
#include "assets/tinygltf.hpp"

namespace lucent::assets {

namespace {

namespace tg = tinygltf;

// Thrown inside the loader only; loadGltf turns it into an Error value.
struct GltfError {
  std::string what;
};
[[noreturn]] void fail(const std::string& what) { throw GltfError{what}; }

std::string firstLine(const std::string& s) {
  std::string line = s.substr(0, s.find('\n'));
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
  return line.empty() ? "malformed glTF" : line;
}

// Extensions lucent draws; any other that a file requires is refused.
const std::set<std::string> kSupported = {"KHR_draco_mesh_compression", "KHR_lights_punctual"};

struct ImageContext {
  std::string path;
  const tg::Model* model = nullptr;  // the one being loaded: its buffers are read before its images
};

// tinygltf hands every image's bytes (embedded or from its file) here; they
// are decoded by assets/image_file (PNG and JPEG, sizes checked first).
bool loadImage(tg::Image* image, const int index, std::string* err, std::string* /*warn*/, int, int,
               const unsigned char* bytes, int size, void* user) {
  const auto* ctx = static_cast<const ImageContext*>(user);
  // tinygltf 2.7 passes an image's bufferView as (data + byteOffset,
  // byteLength) without checking it against its buffer, so a view past the
  // buffer's end would be read past it (tests/data/fuzz/README.md).
  if (image->bufferView >= 0) {
    const auto& view = ctx->model->bufferViews.at(std::size_t(image->bufferView));
    const auto& buffer = ctx->model->buffers.at(std::size_t(view.buffer));
    const std::size_t have = buffer.data.size();
    if (view.byteOffset > have || view.byteLength > have - view.byteOffset || size < 0 ||
        std::size_t(size) != view.byteLength) {
      if (err)
        *err = ctx->path + ": images[" + std::to_string(index) + "]: bufferViews[" +
               std::to_string(image->bufferView) + "] (byteOffset " + std::to_string(view.byteOffset) +
               ", byteLength " + std::to_string(view.byteLength) + ") lies outside its buffer of " +
               std::to_string(have) + " bytes";
      return false;
    }
  }
  auto img = decodeImage(bytes, size > 0 ? std::size_t(size) : 0,
                         ctx->path + ": images[" + std::to_string(index) + "]");
  if (!img) {
    if (err) *err = img.error().message;
    return false;
  }
  image->width = img->width;
  image->height = img->height;
  image->component = 4;
  image->bits = 8;
  image->pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  image->image = std::move(img->rgba);
  return true;
}

// File access for the uris a glTF names. tinygltf's defaults expand paths
// with wordexp (shell expansion of a string from the file) and read any
// file whole, a FIFO (which would block) or a device included. These take
// a path as it is and read only regular files within the size limit.
struct FsContext {
  std::size_t max_bytes = 0;
};
bool fsFileExists(const std::string& path, void*) {
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec);
}
std::string fsExpand(const std::string& path, void*) { return path; }
bool fsRead(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    if (err) *err += path + ": not a regular file\n";
    return false;
  }
  auto bytes = readFileBytes(path, static_cast<const FsContext*>(user)->max_bytes);
  if (!bytes) {
    if (err) *err += bytes.error().message + "\n";
    return false;
  }
  out->assign(bytes->begin(), bytes->end());
  return true;
}
bool fsWrite(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err += "lucent writes no glTF files\n";
  return false;
}

class Loader {
 public:
  Loader(const tg::Model& model, std::string path, const DecodeLimits& limits)
      : m_(model), path_(std::move(path)), limits_(limits) {}

  GltfScene load(const glm::dmat4& root) {
    checkExtensions();
    if (!m_.skins.empty()) fail(path_ + ": skins (skinned meshes) are not supported");
    if (!m_.animations.empty()) warn("animations are ignored: the nodes are drawn at rest");
    if (!m_.cameras.empty()) warn("cameras are ignored: the scene file's camera is used");
    materials();
    std::vector<int> roots;
    if (!m_.scenes.empty()) {
      const int s = m_.defaultScene >= 0 ? m_.defaultScene : 0;
      if (s >= int(m_.scenes.size())) fail(path_ + ": scene " + std::to_string(s) + " does not exist");
      roots = m_.scenes[size_t(s)].nodes;
    } else {
      // No scene list: every node that is nobody's child.
      std::vector<char> child(m_.nodes.size(), 0);
      for (const tg::Node& n : m_.nodes)
        for (int c : n.children)
          if (c >= 0 && c < int(m_.nodes.size())) child[size_t(c)] = 1;
      for (size_t i = 0; i < m_.nodes.size(); ++i)
        if (!child[i]) roots.push_back(int(i));
    }
    visited_.assign(m_.nodes.size(), 0);
    for (int n : roots) node(n, root, 0);
    if (out_.primitives.empty()) fail(path_ + ": no triangles to draw");
    return std::move(out_);
  }

 private:
  void warn(const std::string& s) { out_.warnings.push_back(path_ + ": " + s); }

  void checkExtensions() {
    for (const std::string& e : m_.extensionsRequired)
      if (!kSupported.count(e)) fail(path_ + ": requires extension " + e + ", which lucent does not support");
    std::string ignored;
    for (const std::string& e : m_.extensionsUsed)
      if (!kSupported.count(e)) ignored += (ignored.empty() ? "" : ", ") + e;
    if (!ignored.empty()) warn("optional extensions ignored: " + ignored);
  }

  static render::Wrap wrapOf(int mode) {
    return mode == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE     ? render::Wrap::clamp
           : mode == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT ? render::Wrap::mirror
                                                           : render::Wrap::repeat;
  }

  void materials() {
    bool pbr_extras = false, alpha = false;
    for (size_t i = 0; i < m_.materials.size(); ++i) {
      const tg::Material& gm = m_.materials[i];
      const std::string where = path_ + ": materials[" + std::to_string(i) + "]";
      render::Material mat;
      mat.name = gm.name.empty() ? "material " + std::to_string(i) : gm.name;
      const std::vector<double>& f = gm.pbrMetallicRoughness.baseColorFactor;
      if (f.size() == 4) {
        for (int c = 0; c < 4; ++c)
          if (!(f[size_t(c)] >= 0 && f[size_t(c)] <= 1)) fail(where + ": baseColorFactor outside [0, 1]");
        mat.base_color = glm::dvec3(f[0], f[1], f[2]);
      } else if (!f.empty()) {
        fail(where + ": baseColorFactor needs 4 numbers");
      }
      const tg::TextureInfo& ti = gm.pbrMetallicRoughness.baseColorTexture;
      int texcoord = 0;
      if (ti.index >= 0) {
        if (ti.index >= int(m_.textures.size())) fail(where + ": baseColorTexture " + std::to_string(ti.index) + " does not exist");
        const tg::Texture& t = m_.textures[size_t(ti.index)];
        if (t.source < 0 || t.source >= int(m_.images.size())) fail(where + ": its texture has no image");
        const tg::Image& img = m_.images[size_t(t.source)];
        if (img.image.empty() || img.width <= 0 || img.height <= 0)
          fail(path_ + ": images[" + std::to_string(t.source) + "]" + (img.uri.empty() ? "" : " (" + img.uri + ")") +
               ": missing or unreadable");
        if (std::size_t(img.width) * std::size_t(img.height) * 4 != img.image.size())
          fail(path_ + ": images[" + std::to_string(t.source) + "]: not an RGBA8 image");
        if (t.sampler >= int(m_.samplers.size())) fail(where + ": its texture's sampler does not exist");
        if (t.sampler >= 0) {
          mat.wrap_s = wrapOf(m_.samplers[size_t(t.sampler)].wrapS);
          mat.wrap_t = wrapOf(m_.samplers[size_t(t.sampler)].wrapT);
        }
        render::Image rgba(img.width, img.height);
        rgba.rgba = img.image;
        // glTF's uv (0, 0) is the image's first (top) row, as lucent's.
        mat.texture = std::make_shared<render::Image>(textureForWraps(rgba, mat.wrap_s, mat.wrap_t));
        mat.texture_path = img.uri.empty() ? path_ + " image " + std::to_string(t.source) : img.uri;
        texcoord = ti.texCoord;
        if (texcoord < 0 || texcoord > 7) fail(where + ": texCoord " + std::to_string(texcoord) + " out of range");
      }
      pbr_extras = pbr_extras || gm.normalTexture.index >= 0 || gm.occlusionTexture.index >= 0 ||
                   gm.emissiveTexture.index >= 0 || gm.pbrMetallicRoughness.metallicRoughnessTexture.index >= 0 ||
                   (gm.emissiveFactor.size() == 3 && (gm.emissiveFactor[0] > 0 || gm.emissiveFactor[1] > 0 || gm.emissiveFactor[2] > 0));
      alpha = alpha || (!gm.alphaMode.empty() && gm.alphaMode != "OPAQUE");
      out_.materials.push_back(std::move(mat));
      texcoord_.push_back(texcoord);
    }
    if (pbr_extras) warn("normal, occlusion, emissive and metallic-roughness terms are ignored (lucent lights diffuse only)");
    if (alpha) warn("alphaMode BLEND and MASK are drawn opaque");
  }

  glm::dmat4 localMatrix(const tg::Node& n, const std::string& where) {
    const auto finite = [&](const std::vector<double>& v) {
      for (double x : v)
        if (!std::isfinite(x)) fail(where + ": a transform holds a non-finite number");
    };
    finite(n.matrix), finite(n.translation), finite(n.rotation), finite(n.scale);
    if (!n.matrix.empty()) {
      if (n.matrix.size() != 16) fail(where + ": matrix needs 16 numbers");
      return glm::make_mat4(n.matrix.data());  // column-major, as glTF stores it
    }
    glm::dmat4 m(1.0);
    if (!n.translation.empty()) {
      if (n.translation.size() != 3) fail(where + ": translation needs 3 numbers");
      m = glm::translate(m, glm::dvec3(n.translation[0], n.translation[1], n.translation[2]));
    }
    if (!n.rotation.empty()) {
      if (n.rotation.size() != 4) fail(where + ": rotation needs 4 numbers");
      glm::dquat q(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);  // glTF: x, y, z, w
      if (!(glm::length(q) > 0)) fail(where + ": rotation is not a unit quaternion");
      m = m * glm::mat4_cast(glm::normalize(q));
    }
    if (!n.scale.empty()) {
      if (n.scale.size() != 3) fail(where + ": scale needs 3 numbers");
      m = glm::scale(m, glm::dvec3(n.scale[0], n.scale[1], n.scale[2]));
    }
    return m;
  }

  void node(int index, const glm::dmat4& parent, int depth) {
    if (index < 0 || index >= int(m_.nodes.size())) fail(path_ + ": node " + std::to_string(index) + " does not exist");
    if (visited_[size_t(index)]) fail(path_ + ": nodes[" + std::to_string(index) + "] appears twice in the hierarchy");
    if (depth > 256) fail(path_ + ": the node hierarchy is deeper than 256");
    visited_[size_t(index)] = 1;
    const tg::Node& n = m_.nodes[size_t(index)];
    const std::string where = path_ + ": nodes[" + std::to_string(index) + "]";
    const glm::dmat4 world = parent * localMatrix(n, where);
    if (n.mesh >= 0) {
      if (n.mesh >= int(m_.meshes.size())) fail(where + ": mesh " + std::to_string(n.mesh) + " does not exist");
      if (!n.weights.empty()) fail(where + ": morph target weights are not supported");
      mesh(n.mesh, world);
    }
    if (auto it = n.extensions.find("KHR_lights_punctual"); it != n.extensions.end()) light(it->second, world, where);
    for (int c : n.children) node(c, world, depth + 1);
  }

  void light(const tg::Value& ext, const glm::dmat4& world, const std::string& where) {
    if (!ext.IsObject() || !ext.Has("light") || !ext.Get("light").IsNumber())
      fail(where + ": KHR_lights_punctual needs a light index");
    const int li = ext.Get("light").GetNumberAsInt();
    if (li < 0 || li >= int(m_.lights.size())) fail(where + ": light " + std::to_string(li) + " does not exist");
    const tg::Light& gl = m_.lights[size_t(li)];
    const std::string lw = path_ + ": lights[" + std::to_string(li) + "]";
    render::Light l;
    if (gl.type == "point") {
      l.type = render::LightType::point;
    } else if (gl.type == "spot") {
      l.type = render::LightType::spot;
    } else if (gl.type == "directional") {
      warn("lights[" + std::to_string(li) + "]: directional lights are skipped (lucent has point and spot lights)");
      return;
    } else {
      fail(lw + ": unknown light type \"" + gl.type + "\"");
    }
    glm::dvec3 color(1);
    if (!gl.color.empty()) {
      if (gl.color.size() != 3) fail(lw + ": color needs 3 numbers");
      color = glm::dvec3(gl.color[0], gl.color[1], gl.color[2]);
    }
    if (!(gl.intensity >= 0) || !std::isfinite(gl.intensity)) fail(lw + ": intensity must be a finite number >= 0");
    for (int c = 0; c < 3; ++c)
      if (!(color[c] >= 0) || !std::isfinite(color[c])) fail(lw + ": color must be finite numbers >= 0");
    // Candela over distance squared: lucent's c / (kc + kl d + kq d^2) with
    // c = color x intensity and attenuation [0, 0, 1].
    l.color = color * gl.intensity;
    l.attenuation = glm::dvec3(0, 0, 1);
    if (gl.range > 0) ranged_ = true;
    l.position = glm::dvec3(world * glm::dvec4(0, 0, 0, 1));
    l.is_static = true;  // nothing in a glTF scene moves its lights
    if (l.type == render::LightType::spot) {
      const glm::dvec3 d = glm::dvec3(world * glm::dvec4(0, 0, -1, 0));  // glTF spots shine along local -z
      if (!(glm::length(d) > 0)) fail(where + ": the spot light's node collapses its direction");
      l.direction = glm::normalize(d);
      const double outer = gl.spot.outerConeAngle, inner = gl.spot.innerConeAngle;
      if (!(outer > 0 && outer <= M_PI / 2 + 1e-9) || !(inner >= 0 && inner < outer))
        fail(lw + ": spot cone angles need 0 <= innerConeAngle < outerConeAngle <= pi/2");
      // cutoff at the outer cone; the exponent puts half intensity midway
      // between the cones (glTF blends smoothly from inner to outer).
      l.cutoff_deg = std::min(glm::degrees(outer), 90.0);
      const double mid = std::cos(0.5 * (inner + outer));
      l.exponent = mid < 1 ? std::clamp(std::log(0.5) / std::log(mid), 0.0, 128.0) : 0.0;
    }
    if (ranged_ && !range_warned_) {
      range_warned_ = true;
      warn("light range is not applied: lucent's lights fall off as inverse squares without a window");
    }
    out_.lights.push_back(l);
  }

  // The bytes [offset, offset + length) of a buffer view, checked.
  std::pair<const unsigned char*, std::size_t> viewBytes(int view, const std::string& where) {
    if (view < 0 || view >= int(m_.bufferViews.size())) fail(where + ": bufferView " + std::to_string(view) + " does not exist");
    const tg::BufferView& bv = m_.bufferViews[size_t(view)];
    if (bv.buffer < 0 || bv.buffer >= int(m_.buffers.size()))
      fail(where + ": bufferViews[" + std::to_string(view) + "] names buffer " + std::to_string(bv.buffer) + ", which does not exist");
    const std::size_t size = m_.buffers[size_t(bv.buffer)].data.size();
    if (bv.byteOffset > size || bv.byteLength > size - bv.byteOffset)
      fail(where + ": bufferViews[" + std::to_string(view) + "] runs past the end of buffer " + std::to_string(bv.buffer) +
           " (" + std::to_string(bv.byteOffset) + " + " + std::to_string(bv.byteLength) + " > " + std::to_string(size) + ")");
    return {m_.buffers[size_t(bv.buffer)].data.data() + bv.byteOffset, bv.byteLength};
  }

  // An accessor as `components` doubles per element (normalized integers
  // scaled to [0, 1] or [-1, 1]), every byte it reads checked.
  std::vector<double> accessor(int index, int type, int components, bool integer_ok, const std::string& where) {
    if (index < 0 || index >= int(m_.accessors.size())) fail(where + ": accessor " + std::to_string(index) + " does not exist");
    const tg::Accessor& a = m_.accessors[size_t(index)];
    const std::string aw = path_ + ": accessors[" + std::to_string(index) + "]";
    if (a.type != type) fail(aw + ": expected " + (components == 1 ? std::string("SCALAR") : "VEC" + std::to_string(components)));
    if (a.sparse.isSparse) fail(aw + ": sparse accessors are not supported");
    if (a.count > limits_.max_vertices * 3) fail(aw + ": count " + std::to_string(a.count) + " is past this reader's limits");
    int bytes = 0;
    switch (a.componentType) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT: bytes = 4; break;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: case TINYGLTF_COMPONENT_TYPE_BYTE: bytes = 1; break;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: case TINYGLTF_COMPONENT_TYPE_SHORT: bytes = 2; break;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: bytes = 4; break;
      default: fail(aw + ": unsupported componentType " + std::to_string(a.componentType));
    }
    if (a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT && !integer_ok) fail(aw + ": expected floats");
    std::vector<double> out(a.count * std::size_t(components), 0.0);
    if (a.bufferView < 0) return out;  // all zeros (glTF's rule without sparse)
    const auto [data, length] = viewBytes(a.bufferView, aw);
    const std::size_t elem = std::size_t(bytes) * std::size_t(components);
    const std::size_t stride = m_.bufferViews[size_t(a.bufferView)].byteStride ? m_.bufferViews[size_t(a.bufferView)].byteStride : elem;
    if (stride < elem) fail(aw + ": byteStride is smaller than an element");
    if (a.count > 0 && (a.byteOffset > length || (a.count - 1) > (length - a.byteOffset) / stride ||
                        a.byteOffset + (a.count - 1) * stride + elem > length))
      fail(aw + ": " + std::to_string(a.count) + " elements run past the end of bufferViews[" +
           std::to_string(a.bufferView) + "] (" + std::to_string(length) + " bytes)");
    for (std::size_t i = 0; i < a.count; ++i) {
      const unsigned char* p = data + a.byteOffset + i * stride;
      for (int c = 0; c < components; ++c) {
        const unsigned char* q = p + std::size_t(c) * std::size_t(bytes);
        double v = 0;
        switch (a.componentType) {
          case TINYGLTF_COMPONENT_TYPE_FLOAT: { float f; std::memcpy(&f, q, 4); v = f; break; }
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: v = *q; if (a.normalized) v /= 255.0; break;
          case TINYGLTF_COMPONENT_TYPE_BYTE: v = double(std::int8_t(*q)); if (a.normalized) v = std::max(v / 127.0, -1.0); break;
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { std::uint16_t s; std::memcpy(&s, q, 2); v = s; if (a.normalized) v /= 65535.0; break; }
          case TINYGLTF_COMPONENT_TYPE_SHORT: { std::int16_t s; std::memcpy(&s, q, 2); v = s; if (a.normalized) v = std::max(v / 32767.0, -1.0); break; }
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { std::uint32_t u; std::memcpy(&u, q, 4); v = u; break; }
        }
        out[i * std::size_t(components) + std::size_t(c)] = v;
      }
    }
    return out;
  }

  void mesh(int index, const glm::dmat4& world) {
    const tg::Mesh& gm = m_.meshes[size_t(index)];
    if (!gm.weights.empty()) fail(path_ + ": meshes[" + std::to_string(index) + "]: morph targets are not supported");
    for (size_t p = 0; p < gm.primitives.size(); ++p) {
      const tg::Primitive& prim = gm.primitives[p];
      const std::string where = path_ + ": meshes[" + std::to_string(index) + "].primitives[" + std::to_string(p) + "]";
      if (!prim.targets.empty()) fail(where + ": morph targets are not supported");
      if (prim.attributes.count("JOINTS_0") || prim.attributes.count("WEIGHTS_0"))
        fail(where + ": skinning attributes (JOINTS_0, WEIGHTS_0) are not supported");
      if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
          prim.mode != TINYGLTF_MODE_TRIANGLE_FAN && prim.mode != -1) {
        warn("meshes[" + std::to_string(index) + "].primitives[" + std::to_string(p) + "]: mode " +
             std::to_string(prim.mode) + " (points or lines) is skipped; lucent draws triangles");
        continue;
      }
      if (prim.material >= int(out_.materials.size())) fail(where + ": material " + std::to_string(prim.material) + " does not exist");
      const int texcoord = prim.material >= 0 ? texcoord_[size_t(prim.material)] : 0;
      const bool textured = prim.material >= 0 && out_.materials[size_t(prim.material)].texture;
      const std::string uv_name = "TEXCOORD_" + std::to_string(texcoord);
      TriangleMesh tm;
      if (auto it = prim.extensions.find("KHR_draco_mesh_compression"); it != prim.extensions.end()) {
        tm = draco(it->second, prim, uv_name, textured, where);
      } else {
        auto pos_it = prim.attributes.find("POSITION");
        if (pos_it == prim.attributes.end()) fail(where + ": no POSITION attribute");
        const std::vector<double> pos = accessor(pos_it->second, TINYGLTF_TYPE_VEC3, 3, false, where);
        const std::size_t nV = pos.size() / 3;
        for (std::size_t i = 0; i < nV; ++i) tm.positions.emplace_back(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]);
        if (auto it = prim.attributes.find("NORMAL"); it != prim.attributes.end()) {
          const std::vector<double> n = accessor(it->second, TINYGLTF_TYPE_VEC3, 3, false, where);
          if (n.size() != pos.size()) fail(where + ": NORMAL and POSITION counts differ");
          for (std::size_t i = 0; i < nV; ++i) {
            const glm::dvec3 v(n[3 * i], n[3 * i + 1], n[3 * i + 2]);
            tm.normals.push_back(glm::length(v) > 0 ? glm::normalize(v) : glm::dvec3(0, 0, 1));
          }
        }
        if (auto it = prim.attributes.find(uv_name); it != prim.attributes.end()) {
          const std::vector<double> uv = accessor(it->second, TINYGLTF_TYPE_VEC2, 2, true, where);
          if (uv.size() / 2 != nV) fail(where + ": " + uv_name + " and POSITION counts differ");
          for (std::size_t i = 0; i < nV; ++i) tm.uvs.emplace_back(uv[2 * i], uv[2 * i + 1]);
        } else if (textured) {
          fail(where + ": its material's texture reads " + uv_name + ", which the primitive does not have");
        }
        std::vector<std::uint32_t> idx;
        if (prim.indices >= 0) {
          // glTF allows unsigned integers only (signed ones were cast from
          // negative doubles to uint32: undefined; found by fuzz_glb).
          if (prim.indices >= int(m_.accessors.size()))
            fail(where + ": accessor " + std::to_string(prim.indices) + " does not exist");
          const tg::Accessor& ia = m_.accessors[size_t(prim.indices)];
          if ((ia.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
               ia.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
               ia.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) ||
              ia.normalized)
            fail(path_ + ": accessors[" + std::to_string(prim.indices) +
                 "]: indices must be UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
          const std::vector<double> in = accessor(prim.indices, TINYGLTF_TYPE_SCALAR, 1, true, where);
          for (double v : in) idx.push_back(std::uint32_t(v));
        } else {
          for (std::size_t i = 0; i < nV; ++i) idx.push_back(std::uint32_t(i));
        }
        tm.indices = triangles(idx, prim.mode);
      }
      if (Status s = validateMesh(tm, where); !s) fail(s.error().message);
      if (tm.normals.empty()) computeNormals(tm);
      transformMesh(tm, world);
      if (Status s = validateMesh(tm, where + " (placed by its nodes)"); !s) fail(s.error().message);
      GltfPrimitive out;
      out.mesh = std::move(tm);
      out.material = prim.material;
      out.source = std::filesystem::path(path_).filename().string() + " mesh " + std::to_string(index) +
                   " primitive " + std::to_string(p);
      out_.primitives.push_back(std::move(out));
    }
  }

  static std::vector<std::uint32_t> triangles(const std::vector<std::uint32_t>& idx, int mode) {
    if (mode == TINYGLTF_MODE_TRIANGLES || mode == -1) {
      std::vector<std::uint32_t> out(idx.begin(), idx.begin() + std::ptrdiff_t(idx.size() / 3 * 3));
      return out;
    }
    std::vector<std::uint32_t> out;
    for (std::size_t i = 2; i < idx.size(); ++i) {
      if (mode == TINYGLTF_MODE_TRIANGLE_FAN) {
        out.insert(out.end(), {idx[0], idx[i - 1], idx[i]});
      } else if (i % 2 == 0) {
        out.insert(out.end(), {idx[i - 2], idx[i - 1], idx[i]});
      } else {
        out.insert(out.end(), {idx[i - 1], idx[i - 2], idx[i]});  // strips alternate winding
      }
    }
    return out;
  }

  TriangleMesh draco(const tg::Value& ext, const tg::Primitive& prim, const std::string& uv_name, bool textured,
                     const std::string& where) {
    if (!ext.IsObject() || !ext.Has("bufferView") || !ext.Get("bufferView").IsNumber() || !ext.Has("attributes") ||
        !ext.Get("attributes").IsObject())
      fail(where + ": KHR_draco_mesh_compression needs a bufferView and attributes");
    if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1)
      fail(where + ": KHR_draco_mesh_compression holds triangles only (mode 4)");
    const auto [data, length] = viewBytes(ext.Get("bufferView").GetNumberAsInt(), where);
    const tg::Value& attrs = ext.Get("attributes");
    auto id = [&](const std::string& name) {
      if (!attrs.Has(name)) return -2;
      if (!attrs.Get(name).IsNumber() || attrs.Get(name).GetNumberAsInt() < 0) fail(where + ": Draco attribute id of " + name + " is not a number >= 0");
      return attrs.Get(name).GetNumberAsInt();
    };
    DracoAttributeIds ids;
    ids.position = id("POSITION");
    if (ids.position < 0) fail(where + ": the Draco primitive has no POSITION");
    ids.normal = id("NORMAL");
    ids.texcoord = id(uv_name);
    if (textured && ids.texcoord < 0) fail(where + ": its material's texture reads " + uv_name + ", which the primitive does not have");
    auto tm = decodeDraco(data, length, where, limits_, ids);
    if (!tm) fail(tm.error().message);
    if (ids.normal == -2) tm->normals.clear(), computeNormals(*tm);
    // The accessors promise a vertex count; a mismatch is a broken file.
    if (auto it = prim.attributes.find("POSITION"); it != prim.attributes.end() && it->second >= 0 &&
                                                     it->second < int(m_.accessors.size()) &&
                                                     m_.accessors[size_t(it->second)].count != tm->positions.size())
      fail(where + ": the Draco data holds " + std::to_string(tm->positions.size()) + " vertices, its POSITION accessor " +
           std::to_string(m_.accessors[size_t(it->second)].count));
    return std::move(tm.value());
  }

  const tg::Model& m_;
  std::string path_;
  DecodeLimits limits_;
  GltfScene out_;
  std::vector<int> texcoord_;  // per material: the TEXCOORD set its texture reads
  std::vector<char> visited_;
  bool ranged_ = false, range_warned_ = false;
};

// tinygltf (2.7, built without Draco) refuses a primitive whose indices
// accessor has no bufferView, which is how KHR_draco_mesh_compression
// primitives are written (their faces are in the Draco data). Its own Draco
// path trusts the file's indices unchecked, so lucent decodes Draco itself
// and hands tinygltf the JSON with those primitives' "indices" removed.
// Returns false (text unchanged) when the JSON does not parse: tinygltf then
// reports the syntax error.
bool stripDracoIndices(std::string& json_text) {
  nlohmann::json j = nlohmann::json::parse(json_text, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("meshes") || !j["meshes"].is_array()) return false;
  bool changed = false;
  for (auto& mesh : j["meshes"]) {
    if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
    for (auto& prim : mesh["primitives"]) {
      if (!prim.is_object() || !prim.contains("extensions") || !prim["extensions"].is_object() ||
          !prim["extensions"].contains("KHR_draco_mesh_compression") || !prim.contains("indices"))
        continue;
      prim.erase("indices");
      changed = true;
    }
  }
  if (changed) json_text = j.dump();
  return changed;
}

// The same for a .glb: its JSON chunk rewritten, the rest kept. A container
// that does not parse is left for tinygltf to refuse.
void stripDracoIndicesGlb(std::string& glb) {
  auto u32 = [&](std::size_t at) {
    std::uint32_t v;
    std::memcpy(&v, glb.data() + at, 4);
    return v;
  };
  if (glb.size() < 20 || u32(8) != glb.size()) return;
  const std::uint32_t json_len = u32(12);
  if (u32(16) != 0x4E4F534Au || json_len > glb.size() - 20) return;  // "JSON"
  std::string text = glb.substr(20, json_len);
  if (!stripDracoIndices(text)) return;
  while (text.size() % 4) text += ' ';
  std::string rest = glb.substr(20 + json_len);
  std::string out = glb.substr(0, 12);
  const std::uint32_t len = std::uint32_t(text.size()), total = std::uint32_t(20 + text.size() + rest.size());
  out.append(reinterpret_cast<const char*>(&len), 4);
  out.append("JSON", 4);
  out += text;
  out += rest;
  std::memcpy(out.data() + 8, &total, 4);
  glb = std::move(out);
}

}  // namespace

Result<GltfScene> loadGltf(const std::string& path, const glm::dmat4& root, const DecodeLimits& limits) {
  auto bytes = readFileBytes(path, limits.max_file_bytes);
  if (!bytes) return bytes.error();
  return parseGltf(std::move(bytes.value()), path, root, limits);
}

Result<GltfScene> parseGltf(std::string data, const std::string& path, const glm::dmat4& root,
                            const DecodeLimits& limits) {
  if (data.size() > limits.max_file_bytes) return inputError(path + ": larger than this reader's limit");
  std::string* bytes = &data;
  tg::Model model;
  tg::TinyGLTF loader;
  ImageContext ctx{path, &model};
  loader.SetImageLoader(&loadImage, &ctx);
  FsContext fs_ctx{limits.max_file_bytes};
  loader.SetFsCallbacks(tg::FsCallbacks{&fsFileExists, &fsExpand, &fsRead, &fsWrite, &fs_ctx});
  std::string err, warn;
  const std::string base = std::filesystem::path(path).parent_path().string();
  const bool glb = bytes->size() >= 4 && std::memcmp(bytes->data(), "glTF", 4) == 0;
  if (glb) {
    stripDracoIndicesGlb(*bytes);
  } else {
    stripDracoIndices(*bytes);
  }
  bool ok = false;
  try {
    ok = glb ? loader.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(bytes->data()),
                                           static_cast<unsigned int>(bytes->size()), base)
             : loader.LoadASCIIFromString(&model, &err, &warn, bytes->data(), static_cast<unsigned int>(bytes->size()), base);
  } catch (const std::exception& e) {
    return inputError(path + ": malformed glTF: " + e.what());
  }
  if (!ok) {
    // Our image loader's message already names the file.
    const std::string line = firstLine(err.empty() ? warn : err);
    return inputError(line.rfind(path, 0) == 0 ? line : path + ": " + line);
  }
  try {
    Loader l(model, path, limits);
    return l.load(root);
  } catch (const GltfError& e) {
    return inputError(e.what);
  }
}

}  // namespace lucent::assets
