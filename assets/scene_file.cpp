#include "assets/scene_file.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "assets/draco_file.hpp"
#include "assets/file_bytes.hpp"
#include "assets/gltf_file.hpp"
#include "assets/image_file.hpp"
#include "assets/mesh.hpp"

namespace lucent::assets {

using nlohmann::json;
using render::Scene;

namespace {

// Thrown inside the parser only; parseScene turns it into an Error value.
struct SceneError {
  std::string where;  // JSON path, e.g. "lights[2].attenuation"
  std::string what;
  ErrorKind kind = ErrorKind::input;
};

std::string typeName(const json& j) {
  switch (j.type()) {
    case json::value_t::null: return "null";
    case json::value_t::boolean: return "a boolean";
    case json::value_t::string: return "a string";
    case json::value_t::array: return "an array";
    case json::value_t::object: return "an object";
    case json::value_t::discarded: return "nothing";
    default: return "a number";
  }
}

std::string child(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}
std::string element(const std::string& path, size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw SceneError{where, what};
}

// An object whose keys are checked against the ones the reader asks for.
class Obj {
 public:
  Obj(const json& j, std::string path) : j_(j), path_(std::move(path)) {
    if (!j.is_object()) fail(path_, "expected an object, got " + typeName(j));
  }
  // Call after reading: any key nobody asked for is an error.
  void finish() const {
    for (auto it = j_.begin(); it != j_.end(); ++it)
      if (!seen_.count(it.key())) fail(child(path_, it.key()), "unknown key");
  }
  bool has(const std::string& key) {
    seen_.insert(key);
    return j_.contains(key);
  }
  const json& get(const std::string& key) {
    seen_.insert(key);
    auto it = j_.find(key);
    if (it == j_.end()) fail(child(path_, key), "is required");
    return *it;
  }
  std::string at(const std::string& key) const { return child(path_, key); }
  const std::string& path() const { return path_; }

 private:
  const json& j_;
  std::string path_;
  std::set<std::string> seen_;
};

double number(const json& j, const std::string& where) {
  if (!j.is_number()) fail(where, "expected a number, got " + typeName(j));
  const double v = j.get<double>();
  if (!std::isfinite(v)) fail(where, "expected a finite number");
  return v;
}

glm::dvec3 vec3(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3) fail(where, "expected 3 numbers");
  glm::dvec3 v;
  for (int i = 0; i < 3; ++i) {
    if (!j[i].is_number()) fail(where, "expected 3 numbers");
    v[i] = number(j[i], element(where, i));
  }
  return v;
}

// A position or extent: within +-kMaxCoordinate (GLES2's highp range).
glm::dvec3 coords3(const json& j, const std::string& where) {
  const glm::dvec3 v = vec3(j, where);
  for (int i = 0; i < 3; ++i)
    if (std::abs(v[i]) > render::kMaxCoordinate)
      fail(element(where, i), "beyond +-2^62, the range GLES2 guarantees a highp float");
  return v;
}

glm::dvec2 vec2(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 2) fail(where, "expected 2 numbers");
  glm::dvec2 v;
  for (int i = 0; i < 2; ++i) {
    if (!j[i].is_number()) fail(where, "expected 2 numbers");
    v[i] = number(j[i], element(where, i));
  }
  return v;
}

std::string string(const json& j, const std::string& where) {
  if (!j.is_string()) fail(where, "expected a string, got " + typeName(j));
  return j.get<std::string>();
}

bool boolean(const json& j, const std::string& where) {
  if (!j.is_boolean()) fail(where, "expected true or false, got " + typeName(j));
  return j.get<bool>();
}

glm::dvec3 nonNegative3(const json& j, const std::string& where) {
  glm::dvec3 v = vec3(j, where);
  for (int i = 0; i < 3; ++i)
    if (v[i] < 0) fail(where, "expected numbers >= 0");
  return v;
}

glm::dvec3 unitRange3(const json& j, const std::string& where) {
  glm::dvec3 v = vec3(j, where);
  for (int i = 0; i < 3; ++i)
    if (v[i] < 0 || v[i] > 1) fail(where, "expected numbers in [0, 1]");
  return v;
}

render::Camera parseCamera(const json& j) {
  Obj o(j, "camera");
  render::Camera c;
  if (o.has("position")) c.position = coords3(o.get("position"), o.at("position"));
  if (o.has("target")) c.target = coords3(o.get("target"), o.at("target"));
  if (o.has("up")) c.up = vec3(o.get("up"), o.at("up"));
  if (o.has("fov_y_deg")) c.fov_y_deg = number(o.get("fov_y_deg"), o.at("fov_y_deg"));
  if (o.has("near")) c.near = number(o.get("near"), o.at("near"));
  if (o.has("far")) c.far = number(o.get("far"), o.at("far"));
  o.finish();
  if (!(c.fov_y_deg > 0 && c.fov_y_deg < 180)) fail(o.at("fov_y_deg"), "expected degrees in (0, 180)");
  if (!(c.near > 0)) fail(o.at("near"), "expected a distance > 0");
  if (!(c.far > c.near)) fail(o.at("far"), "expected a distance greater than near");
  const glm::dvec3 view = c.target - c.position;
  if (glm::length(view) < 1e-9) fail(o.at("target"), "equals the camera position");
  if (glm::length(c.up) < 1e-9) fail(o.at("up"), "expected a non-zero vector");
  if (glm::length(glm::cross(glm::normalize(view), glm::normalize(c.up))) < 1e-6)
    fail(o.at("up"), "is parallel to the view direction");
  return c;
}

render::Orbit parseOrbit(const json& j, const std::string& path) {
  Obj o(j, path);
  render::Orbit orbit;
  orbit.enabled = true;
  orbit.center = coords3(o.get("center"), o.at("center"));
  orbit.radius = number(o.get("radius"), o.at("radius"));
  if (!(orbit.radius >= 0 && orbit.radius <= render::kMaxCoordinate))
    fail(o.at("radius"), "expected a distance in [0, 2^62]");
  if (o.has("axis")) orbit.axis = vec3(o.get("axis"), o.at("axis"));
  if (glm::length(orbit.axis) < 1e-9) fail(o.at("axis"), "expected a non-zero vector");
  orbit.period_frames = number(o.get("period_frames"), o.at("period_frames"));
  if (!(orbit.period_frames > 0)) fail(o.at("period_frames"), "expected a number of frames > 0");
  o.finish();
  return orbit;
}

render::Light parseLight(const json& j, const std::string& path) {
  Obj o(j, path);
  render::Light l;
  const std::string type = string(o.get("type"), o.at("type"));
  if (type == "point") {
    l.type = render::LightType::point;
  } else if (type == "spot") {
    l.type = render::LightType::spot;
  } else {
    fail(o.at("type"), "expected \"point\" or \"spot\", got \"" + type + "\"");
  }
  const bool hasPos = o.has("position"), hasOrbit = o.has("orbit");
  if (hasPos && hasOrbit) fail(o.at("orbit"), "give either position or orbit, not both");
  if (!hasPos && !hasOrbit) fail(o.at("position"), "is required (or an orbit)");
  if (hasPos) l.position = coords3(o.get("position"), o.at("position"));
  if (hasOrbit) l.orbit = parseOrbit(o.get("orbit"), o.at("orbit"));
  if (o.has("color")) l.color = nonNegative3(o.get("color"), o.at("color"));
  if (o.has("attenuation")) {
    l.attenuation = nonNegative3(o.get("attenuation"), o.at("attenuation"));
    if (l.attenuation == glm::dvec3(0))
      fail(o.at("attenuation"), "kc, kl and kq are all 0 (infinite light)");
  }
  if (o.has("static")) l.is_static = boolean(o.get("static"), o.at("static"));
  if (l.type == render::LightType::spot) {
    const glm::dvec3 d = vec3(o.get("direction"), o.at("direction"));
    if (glm::length(d) < 1e-9) fail(o.at("direction"), "expected a non-zero vector");
    l.direction = glm::normalize(d);
    l.cutoff_deg = number(o.get("cutoff_deg"), o.at("cutoff_deg"));
    if (!(l.cutoff_deg > 0 && l.cutoff_deg <= 90))
      fail(o.at("cutoff_deg"), "expected degrees in (0, 90]");
    if (o.has("exponent")) {
      l.exponent = number(o.get("exponent"), o.at("exponent"));
      if (l.exponent < 0 || l.exponent > 128) fail(o.at("exponent"), "expected a number in [0, 128]");
    }
  } else {
    for (const char* key : {"direction", "cutoff_deg", "exponent"})
      if (o.has(key)) fail(o.at(key), "applies to spot lights only");
  }
  o.finish();
  return l;
}

render::Material parseMaterial(const json& j, const std::string& path, const std::string& name,
                               const std::filesystem::path& base) {
  Obj o(j, path);
  render::Material m;
  m.name = name;
  if (o.has("base_color")) m.base_color = unitRange3(o.get("base_color"), o.at("base_color"));
  if (o.has("texture")) {
    m.texture_path = string(o.get("texture"), o.at("texture"));
    if (m.texture_path.empty()) fail(o.at("texture"), "expected a file name");
    const std::string file = (base / m.texture_path).string();
    auto img = readImage(file);
    if (!img) fail(o.at("texture"), img.error().message);
    // GLES2 REPEAT needs power-of-two sizes; resample once here so the GPU and
    // the CPU evaluator see the same texels.
    m.texture = std::make_shared<render::Image>(textureForWraps(img.value(), m.wrap_s, m.wrap_t));
  }
  o.finish();
  return m;
}

Transform parseTransform(const json& j, const std::string& path) {
  Obj o(j, path);
  Transform t;
  if (o.has("translate")) t.translate = coords3(o.get("translate"), o.at("translate"));
  if (o.has("rotate_deg")) t.rotate_deg = vec3(o.get("rotate_deg"), o.at("rotate_deg"));
  if (o.has("scale")) {
    const json& sj = o.get("scale");
    t.scale = sj.is_number() ? glm::dvec3(number(sj, o.at("scale"))) : vec3(sj, o.at("scale"));
    if (t.scale.x == 0 || t.scale.y == 0 || t.scale.z == 0) fail(o.at("scale"), "expected non-zero scales");
  }
  o.finish();
  return t;
}

// A mesh, placed in the world, as surfaces: planar pieces and the curved rest.
void addMeshSurfaces(Scene& scene, const TriangleMesh& world, int material, const std::string& source,
                     const std::string& where) {
  auto pieces = splitPlanar(world, material, source);
  if (pieces.empty()) fail(where, "the mesh has no triangles with area");
  for (render::Surface& s : pieces) scene.surfaces.push_back(std::move(s));
}

void parseSurface(const json& j, const std::string& path, const std::map<std::string, int>& materials,
                  const std::filesystem::path& base, Scene& scene) {
  Obj o(j, path);
  render::Surface s;
  const bool quad = o.has("quad"), mesh = o.has("mesh"), gltf = o.has("gltf");
  if (int(quad) + int(mesh) + int(gltf) != 1)
    fail(path, "expected exactly one of \"quad\", \"mesh\" or \"gltf\"");
  if (o.has("material")) {
    if (gltf) fail(o.at("material"), "a glTF file brings its own materials");
    const std::string name = string(o.get("material"), o.at("material"));
    auto it = materials.find(name);
    if (it == materials.end()) fail(o.at("material"), "no material named \"" + name + "\"");
    s.material = it->second;
  }
  if (o.has("uv_scale")) {
    if (!quad) fail(o.at("uv_scale"), "applies to quads only (a mesh has its own texture coordinates)");
    s.uv_scale = vec2(o.get("uv_scale"), o.at("uv_scale"));
  }
  Transform transform;
  if (o.has("transform")) {
    if (quad) fail(o.at("transform"), "applies to meshes and glTF files only");
    transform = parseTransform(o.get("transform"), o.at("transform"));
  }
  if (mesh || gltf) {
    const char* key = mesh ? "mesh" : "gltf";
    const std::string name = string(o.get(key), o.at(key));
    if (name.empty()) fail(o.at(key), "expected a file name");
    o.finish();
    const std::string file = (base / name).string();
    if (mesh) {
      auto m = loadDrc(file);
      if (!m) fail(o.at(key), m.error().message);
      transformMesh(m.value(), transformMatrix(transform));
      if (Status st = validateMesh(m.value(), file + " (transformed)"); !st) fail(o.at(key), st.error().message);
      addMeshSurfaces(scene, m.value(), s.material, std::filesystem::path(name).filename().string(), o.at(key));
      return;
    }
    auto g = loadGltf(file, transformMatrix(transform));
    if (!g) fail(o.at(key), g.error().message);
    const int first_material = int(scene.materials.size());
    for (render::Material& m : g->materials) {
      m.name = name + ": " + m.name;
      scene.materials.push_back(std::move(m));
    }
    for (const render::Light& l : g->lights) scene.lights.push_back(l);
    for (const GltfPrimitive& p : g->primitives)
      addMeshSurfaces(scene, p.mesh, p.material >= 0 ? first_material + p.material : 0, p.source, o.at(key));
    for (const std::string& w : g->warnings) scene.warnings.push_back(w);
    return;
  }
  {
    Obj q(o.get("quad"), o.at("quad"));
    s.quad.origin = coords3(q.get("origin"), q.at("origin"));
    s.quad.u = coords3(q.get("u"), q.at("u"));
    s.quad.v = coords3(q.get("v"), q.at("v"));
    q.finish();
    const double lu = glm::length(s.quad.u), lv = glm::length(s.quad.v);
    const double area = glm::length(glm::cross(s.quad.u, s.quad.v));
    if (!(lu > 0 && lv > 0) || area <= 1e-9 * lu * lv || !std::isfinite(area))
      fail(o.at("quad"), "degenerate quad (u and v must be non-zero and not parallel)");
  }
  o.finish();
  scene.surfaces.push_back(std::move(s));
}

Scene parseRoot(const json& j, const std::filesystem::path& base) {
  Obj o(j, "");
  Scene scene;
  const json& version = o.get("version");
  if (!version.is_number_integer() || version.get<long long>() != 1)
    fail("version", "expected 1 (the only scene version this build reads)");
  if (o.has("camera")) scene.camera = parseCamera(o.get("camera"));
  if (o.has("ambient")) scene.ambient = nonNegative3(o.get("ambient"), "ambient");

  render::Material white;
  white.name = "(default)";
  scene.materials.push_back(white);
  std::map<std::string, int> names;
  if (o.has("materials")) {
    const json& mats = o.get("materials");
    if (!mats.is_object()) fail("materials", "expected an object, got " + typeName(mats));
    for (auto it = mats.begin(); it != mats.end(); ++it) {
      names[it.key()] = static_cast<int>(scene.materials.size());
      scene.materials.push_back(parseMaterial(it.value(), child("materials", it.key()), it.key(), base));
    }
  }
  if (o.has("lights")) {
    const json& lights = o.get("lights");
    if (!lights.is_array()) fail("lights", "expected an array, got " + typeName(lights));
    for (size_t i = 0; i < lights.size(); ++i)
      scene.lights.push_back(parseLight(lights[i], element("lights", i)));
  }
  if (o.has("surfaces")) {
    const json& surfaces = o.get("surfaces");
    if (!surfaces.is_array()) fail("surfaces", "expected an array, got " + typeName(surfaces));
    for (size_t i = 0; i < surfaces.size(); ++i)
      parseSurface(surfaces[i], element("surfaces", i), names, base, scene);
  }
  o.finish();
  return scene;
}

// "line L, column C" of a byte offset, for JSON syntax errors.
std::string lineColumn(const std::string& text, size_t byte) {
  size_t line = 1, col = 1;
  for (size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(col);
}

}  // namespace

Result<Scene> parseScene(const std::string& text, const std::string& path) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    std::string what = e.what();
    // nlohmann's text is "[json.exception.parse_error.101] parse error at line..: why".
    const size_t colon = what.rfind(": ");
    const std::string why = colon == std::string::npos ? what : what.substr(colon + 2);
    return inputError(path + ": " + lineColumn(text, e.byte > 0 ? e.byte - 1 : 0) +
                      ": malformed JSON: " + why);
  } catch (const json::exception& e) {
    // Out-of-range numbers (1e999) are refused by the JSON reader itself.
    std::string what = e.what();
    const size_t bracket = what.find("] ");
    return inputError(path + ": " + (bracket == std::string::npos ? what : what.substr(bracket + 2)));
  }
  try {
    Scene scene = parseRoot(j, std::filesystem::path(path).parent_path());
    scene.path = path;
    return scene;
  } catch (const SceneError& e) {
    return Error{e.kind, path + ": " + (e.where.empty() ? std::string("(top level)") : e.where) +
                             ": " + e.what};
  }
}

Result<Scene> loadScene(const std::string& path) {
  auto text = readFileBytes(path, std::size_t(1) << 30);
  if (!text) return text.error();
  return parseScene(text.value(), path);
}

}  // namespace lucent::assets
