#include "tools/corpus/scene_corpus.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

// The distributions below are the ones docs/corpus.md states; change them
// together (a changed distribution renames every seed's scene).
namespace lucent::corpus {

namespace {

using json = nlohmann::json;

constexpr double kPi = 3.14159265358979323846;

// splitmix64: a fixed, portable stream (std::uniform_*_distribution is
// implementation-defined, so it could not name a scene for ever).
class Rng {
 public:
  // The start is the seed scrambled (a bijection), so neighbouring seeds'
  // streams are not shifts of one another.
  explicit Rng(std::uint64_t seed) : state_(mix(seed ^ 0x632BE59BD9B4E019ull)) {}
  std::uint64_t next() { return mix(state_ += 0x9E3779B97F4A7C15ull); }
  static std::uint64_t mix(std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double unit() { return double(next() >> 11) * (1.0 / 9007199254740992.0); }  // [0, 1)
  double uniform(double a, double b) { return a + (b - a) * unit(); }
  double logUniform(double a, double b) { return a * std::exp(std::log(b / a) * unit()); }
  bool chance(double p) { return unit() < p; }
  int below(int n) { return std::min(n - 1, int(unit() * n)); }

 private:
  std::uint64_t state_;
};

struct V3 {
  double x = 0, y = 0, z = 0;
};
V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 operator*(double k, V3 a) { return {k * a.x, k * a.y, k * a.z}; }
double dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
double length(V3 a) { return std::sqrt(dot(a, a)); }
V3 normalize(V3 a) { return (1.0 / length(a)) * a; }

V3 randomDirection(Rng& r) {
  for (;;) {
    V3 d{r.uniform(-1, 1), r.uniform(-1, 1), r.uniform(-1, 1)};
    const double l = length(d);
    if (l > 0.05 && l <= 1) return (1.0 / l) * d;
  }
}

// Seven significant digits: the JSON text is the scene, and short numbers
// keep it readable. World offsets to 1e4 keep millimetres.
double round7(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.7g", v);
  return std::strtod(buf, nullptr);
}
json num(double v) { return round7(v); }
json vec(V3 v) { return json::array({round7(v.x), round7(v.y), round7(v.z)}); }

// A quad as the generator keeps it: lit side cross(u, v).
struct Q {
  V3 origin, u, v;
  int material = 0;
  double uv_scale = 0;  // 0: none written
};
V3 normalOf(const Q& q) { return normalize(cross(q.u, q.v)); }
V3 pointOf(const Q& q, double a, double b) { return q.origin + a * q.u + b * q.v; }

// An axis-aligned box's six faces, lit outside (or inside when `inward`),
// rotated by `yaw` about the vertical through its centre.
std::vector<Q> boxFaces(V3 centre, V3 half, double yaw, bool inward, int material) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  const V3 ex{c * half.x, 0, -s * half.x}, ey{0, half.y, 0}, ez{s * half.z, 0, c * half.z};
  std::vector<Q> out;
  // Each face: origin at a corner, u and v spanning it, cross(u, v) outward.
  const std::array<std::array<V3, 3>, 6> faces = {{
      {centre - ex - ey - ez, 2 * ez, 2 * ex},  // bottom (outward: -y)
      {centre - ex + ey - ez, 2 * ex, 2 * ez},  // top (+y)
      {centre - ex - ey - ez, 2 * ex, 2 * ey},  // back (-z)
      {centre - ex - ey + ez, 2 * ey, 2 * ex},  // front (+z)
      {centre - ex - ey - ez, 2 * ey, 2 * ez},  // left (-x)
      {centre + ex - ey - ez, 2 * ez, 2 * ey},  // right (+x)
  }};
  for (const auto& f : faces) {
    Q q{f[0], f[1], f[2], material};
    // Make cross(u, v) point away from the centre (or towards it).
    const V3 mid = pointOf(q, 0.5, 0.5);
    const bool out_facing = dot(cross(q.u, q.v), mid - centre) > 0;
    if (out_facing == inward) q = {q.origin, q.v, q.u, material};
    out.push_back(q);
  }
  return out;
}

// A rectangle centred at c with unit normal n, sides w and h, turned by
// `spin` in its plane; skewed (a parallelogram) by `skew` radians.
Q panel(V3 c, V3 n, double w, double h, double spin, double skew, int material) {
  V3 t = std::abs(n.y) < 0.9 ? cross(V3{0, 1, 0}, n) : cross(V3{1, 0, 0}, n);
  t = normalize(t);
  const V3 b = cross(n, t);
  const V3 a1 = std::cos(spin) * t + std::sin(spin) * b;
  const V3 a2 = cross(n, a1);
  const V3 u = w * a1;
  const V3 v = h * (std::cos(skew) * a2 + std::sin(skew) * a1);
  // cross(u, v) = w h cos(skew) cross(a1, a2) = along n.
  return {c - 0.5 * u - 0.5 * v, u, v, material};
}

struct Mesh {
  const char* key;   // "gltf" or "mesh"
  const char* path;  // relative to the root
  double size;       // its largest extent, roughly, in its own units
};
// The repository's meshes and the Draco test files of ../shared/data.
constexpr std::array<Mesh, 5> kMeshes = {{
    {"gltf", "assets/meshes/room.glb", 10},
    {"gltf", "../shared/data/draco/Duck.glb", 2},
    {"gltf", "../shared/data/draco/Box_Draco.glb", 1},
    {"mesh", "../shared/data/draco/bunny_gltf.drc", 0.2},
    {"gltf", "tests/data/gltf/quad_indexed.gltf", 2},
}};

struct Generated {
  json scene;
  std::string description;
};

class Generator {
 public:
  Generator(std::uint64_t seed, const CorpusDesc& desc) : r_(seed), desc_(desc) {}

  Generated run() {
    materials();
    const int kind = pickKind();
    json surfaces = json::array();
    switch (kind) {
      case 0: roomInside(); break;
      case 1: roomOutside(); break;
      case 2: floorPanels(); break;
      case 3: boxes(); break;
      default: meshScene(surfaces); break;
    }
    // World offset: everything moves, the lighting does not.
    if (r_.chance(0.3)) offset_ = r_.logUniform(10, 1e4) * randomDirection(r_);
    const int n = lightCount();
    json lights = json::array();
    int spots = 0, orbits = 0;
    for (int i = 0; i < n; ++i) {
      json l = light(n);
      spots += l["type"] == "spot";
      orbits += l.contains("orbit");
      lights.push_back(std::move(l));
    }
    for (const Q& q : quads_) {
      json s = {{"quad", {{"origin", vec(q.origin + offset_)}, {"u", vec(q.u)}, {"v", vec(q.v)}}},
                {"material", material_names_[q.material]}};
      if (q.uv_scale > 0) s["uv_scale"] = json::array({num(q.uv_scale), num(q.uv_scale)});
      surfaces.push_back(std::move(s));
    }
    for (json& s : surfaces)
      if (s.contains("transform")) s["transform"]["translate"] = vec(mesh_translate_ + offset_);
    json scene = {{"version", 1},
                  {"camera", camera()},
                  {"ambient", vec(ambient())},
                  {"materials", materials_},
                  {"lights", std::move(lights)},
                  {"surfaces", std::move(surfaces)}};
    static const char* kKinds[] = {"room inside", "room outside", "floor and panels", "boxes", "mesh"};
    char line[256];
    std::snprintf(line, sizeof line, "%s%s, %zu quads, %d lights (%d spots, %d orbiting), offset %.3g",
                  kKinds[kind], mesh_name_.empty() ? "" : (" " + mesh_name_).c_str(), quads_.size(), n, spots,
                  orbits, length(offset_));
    return {std::move(scene), line};
  }

 private:
  int pickKind() {
    const double x = r_.unit();
    return x < 0.3 ? 0 : x < 0.45 ? 1 : x < 0.7 ? 2 : x < 0.85 ? 3 : 4;
  }

  void materials() {
    const int n = 1 + r_.below(4);
    for (int i = 0; i < n; ++i) {
      const std::string name = "m" + std::to_string(i);
      json m = {{"base_color", vec({r_.uniform(0.3, 1), r_.uniform(0.3, 1), r_.uniform(0.3, 1)})}};
      const bool textured = r_.chance(0.3);
      if (textured) m["texture"] = desc_.root + "/assets/textures/tiles.png";
      textured_.push_back(textured);
      materials_[name] = std::move(m);
      material_names_.push_back(name);
    }
  }
  int material() { return r_.below(int(material_names_.size())); }
  void add(Q q) {
    if (textured_[q.material] && r_.chance(0.7))
      q.uv_scale = r_.chance(0.5) ? double(1 + r_.below(8)) : r_.logUniform(0.5, 8);
    quads_.push_back(q);
  }

  // A room W x D x H seen from inside: floor, walls facing in, maybe a
  // ceiling; one or two walls may be missing.
  void roomInside() {
    const double w = r_.logUniform(2, 30), d = r_.logUniform(2, 30), h = r_.uniform(1.5, 6);
    size_ = std::max({w, d, h});
    const V3 centre{0, h / 2, 0};
    auto faces = boxFaces(centre, {w / 2, h / 2, d / 2}, 0, true, material());
    const int missing = r_.chance(0.3) ? 1 + r_.below(2) : 0;
    const bool ceiling = r_.chance(0.5);
    for (int f = 0; f < 6; ++f) {
      if (f == 1 && !ceiling) continue;
      if (f >= 6 - missing) continue;
      faces[f].material = material();
      add(faces[f]);
    }
    for (int i = r_.below(4); i > 0; --i) add(randomPanel(centre, 0.4 * std::min({w, d, h})));
    // Inside, 10% from the walls, looking at a random point of the room.
    eye_ = {r_.uniform(-0.4, 0.4) * w, r_.uniform(0.1, 0.9) * h, r_.uniform(-0.4, 0.4) * d};
    look_ = {r_.uniform(-0.5, 0.5) * w, r_.uniform(0, 1) * h, r_.uniform(-0.5, 0.5) * d};
  }

  // A closed box on a ground plane, seen from outside.
  void roomOutside() {
    const double w = r_.logUniform(2, 20), d = r_.logUniform(2, 20), h = r_.uniform(1.5, 6);
    size_ = std::max({w, d, h});
    const double g = size_ * r_.uniform(2, 4);
    add({{-g / 2, 0, g / 2}, {g, 0, 0}, {0, 0, -g}, material()});
    auto faces = boxFaces({0, h / 2 + 0.001, 0}, {w / 2, h / 2, d / 2}, r_.uniform(0, kPi), false, material());
    for (int f = 1; f < 6; ++f) add(faces[f]);
    outsideCamera(g);
  }

  // A ground square and panels at any orientation above it.
  void floorPanels() {
    const double g = r_.logUniform(2, 100);
    size_ = g;
    add({{-g / 2, 0, g / 2}, {g, 0, 0}, {0, 0, -g}, material()});
    for (int i = r_.below(7); i > 0; --i) add(randomPanel({0, g / 6, 0}, g / 3));
    outsideCamera(g);
  }

  // A ground square and one to five boxes, some turned.
  void boxes() {
    const double g = r_.logUniform(4, 60);
    size_ = g;
    add({{-g / 2, 0, g / 2}, {g, 0, 0}, {0, 0, -g}, material()});
    for (int i = 1 + r_.below(5); i > 0; --i) {
      const V3 half{r_.logUniform(0.02, 0.2) * g, r_.logUniform(0.02, 0.2) * g, r_.logUniform(0.02, 0.2) * g};
      const V3 c{r_.uniform(-0.35, 0.35) * g, half.y + 0.001 * g, r_.uniform(-0.35, 0.35) * g};
      const double yaw = r_.chance(0.5) ? 0 : r_.uniform(0, kPi);
      const int m = material();
      for (const Q& q : boxFaces(c, half, yaw, false, m))
        if (q.origin.y + q.u.y + q.v.y > 0.0011 * g || dot(normalOf(q), {0, 1, 0}) > -0.5) add(q);
    }
    outsideCamera(g);
  }

  // A ground square and one of the meshes, scaled to a few units.
  void meshScene(json& surfaces) {
    const Mesh& m = kMeshes[r_.below(int(kMeshes.size()))];
    const double g = r_.logUniform(4, 40);
    size_ = g;
    add({{-g / 2, 0, g / 2}, {g, 0, 0}, {0, 0, -g}, material()});
    const double scale = r_.uniform(0.15, 0.5) * g / m.size;
    mesh_translate_ = {r_.uniform(-0.2, 0.2) * g, 0.05 * g, r_.uniform(-0.2, 0.2) * g};
    json s = {{m.key, desc_.root + "/" + m.path},
              {"transform",
               {{"translate", vec(mesh_translate_)},
                {"rotate_deg", vec({r_.chance(0.5) ? 0 : r_.uniform(-180, 180), r_.uniform(-180, 180), 0})},
                {"scale", num(scale)}}}};
    if (std::string(m.key) == "mesh") s["material"] = material_names_[material()];
    surfaces.push_back(std::move(s));
    mesh_name_ = std::string(m.path).substr(std::string(m.path).rfind('/') + 1);
    // The mesh's surfaces are not known here: lights are placed over the ground.
    outsideCamera(g);
  }

  Q randomPanel(V3 centre, double extent) {
    const V3 c = centre + V3{r_.uniform(-1, 1) * extent, r_.uniform(-0.5, 1) * extent, r_.uniform(-1, 1) * extent};
    const double w = r_.logUniform(0.05, 1) * 2 * extent, h = r_.logUniform(0.05, 1) * 2 * extent;
    const double skew = r_.chance(0.2) ? r_.uniform(-0.8, 0.8) : 0;
    return panel(c, randomDirection(r_), w, h, r_.uniform(0, 2 * kPi), skew, material());
  }

  void outsideCamera(double g) {
    const double dist = r_.uniform(0.6, 1.6) * g;
    const double elev = r_.uniform(0.15, 1.3), az = r_.uniform(0, 2 * kPi);
    eye_ = {dist * std::cos(elev) * std::cos(az), dist * std::sin(elev) + 0.1 * g, dist * std::cos(elev) * std::sin(az)};
    look_ = {r_.uniform(-0.2, 0.2) * g, r_.uniform(0, 0.1) * g, r_.uniform(-0.2, 0.2) * g};
  }

  json camera() {
    const V3 view = look_ - eye_;
    const V3 up = std::abs(normalize(view).y) > 0.95 ? V3{0, 0, -1} : V3{0, 1, 0};
    const double reach = length(view) + 2 * size_;
    return {{"position", vec(eye_ + offset_)},
            {"target", vec(look_ + offset_)},
            {"up", vec(up)},
            {"fov_y_deg", num(r_.uniform(35, 90))},
            {"near", num(std::max(1e-3, 0.002 * reach))},
            {"far", num(2 * reach)}};
  }

  V3 ambient() {
    if (r_.chance(0.2)) return {0, 0, 0};
    const double a = r_.uniform(0, 0.15);
    return {a, a * r_.uniform(0.8, 1.2), a * r_.uniform(0.8, 1.2)};
  }

  int lightCount() {
    if (desc_.tier == Tier::many) return int(r_.logUniform(256, 20001));
    return std::min(64, int(r_.logUniform(1, 65)));
  }

  // The attenuation's direction on the simplex of (kc, kl, kq): corners,
  // edges and the inside, each of them often.
  std::array<double, 3> simplexPoint() {
    std::array<double, 3> w{};
    const double x = r_.unit();
    if (x < 0.25) {
      w[r_.below(3)] = 1;  // a corner
    } else if (x < 0.45) {
      const int zero = r_.below(3);  // an edge
      const double t = r_.unit();
      w[(zero + 1) % 3] = t;
      w[(zero + 2) % 3] = 1 - t;
    } else {
      double s = 0;  // uniform inside: normalised exponentials
      for (double& c : w) s += (c = -std::log(1 - r_.unit()));
      for (double& c : w) c /= s;
    }
    return w;
  }

  json light(int n) {
    // Over one of the quads: anywhere, near an edge, or near a corner.
    const Q& host = quads_[r_.below(int(quads_.size()))];
    auto edgeish = [&] { return r_.chance(0.5) ? r_.uniform(-0.05, 0.05) : r_.uniform(0.95, 1.05); };
    double a = r_.unit(), b = r_.unit();
    const double where = r_.unit();
    if (where < 0.15) {
      a = edgeish(), b = edgeish();
    } else if (where < 0.4) {
      (r_.chance(0.5) ? a : b) = edgeish();
    }
    // Height above it: mostly within the scene's size, sometimes up to 50,
    // sometimes behind the surface or in its plane.
    double h;
    const double kind = r_.unit();
    if (tierMany()) {
      h = r_.logUniform(0.005, std::min(2.0, size_ / 4));
    } else if (kind < 0.06) {
      h = -r_.logUniform(0.005, 5);
    } else if (kind < 0.09) {
      h = 0;
    } else if (kind < 0.3) {
      h = r_.logUniform(0.005, 50);
    } else {
      h = r_.logUniform(0.005, std::min(50.0, size_));
    }
    const V3 pos = pointOf(host, a, b) + h * normalOf(host);
    // Brightness at the light's foot, b = max(colour) / att(h): mostly
    // ordinary, over the whole 1e-3 .. 1e4 range a third of the time;
    // scenes of many lights dim them often.
    double bright = r_.chance(0.35) ? r_.logUniform(1e-3, 1e4) : r_.logUniform(0.05, 5);
    if (tierMany()) bright = r_.logUniform(0.01, 0.5);
    else if (n > 4 && r_.chance(0.5)) bright /= std::sqrt(double(n));
    // Attenuation: its direction on the simplex, at a length scale around h.
    const auto w = simplexPoint();
    const double ell = std::max(std::abs(h), 0.005) * r_.logUniform(0.1, 10);
    std::array<double, 3> k = {w[0], w[1] / ell, w[2] / (ell * ell)};
    const double hh = std::max(std::abs(h), 1e-3);
    const double att = k[0] + k[1] * hh + k[2] * hh * hh;
    const double norm = r_.logUniform(0.1, 10) / att;  // att(h) of 0.1 to 10
    for (double& c : k) c *= norm;
    const double c = bright * att * norm;
    V3 hue{1, 1, 1};
    if (r_.chance(0.5)) {
      hue = {r_.uniform(0.2, 1), r_.uniform(0.2, 1), r_.uniform(0.2, 1)};
      hue = (1 / std::max({hue.x, hue.y, hue.z})) * hue;
    }
    json l = {{"color", vec(c * hue)}, {"attenuation", vec({k[0], k[1], k[2]})}};
    const bool spot = r_.chance(0.3);
    l["type"] = spot ? "spot" : "point";
    if (spot) {
      V3 dir = r_.chance(0.8) ? (-1.0 * normalOf(host)) + r_.uniform(0, 0.6) * randomDirection(r_) : randomDirection(r_);
      if (length(dir) < 1e-3) dir = -1.0 * normalOf(host);
      l["direction"] = vec(normalize(dir));
      static const double kCutoffs[] = {90, 1, 45, 80, 85};
      l["cutoff_deg"] = num(r_.chance(0.8) ? r_.uniform(1, 90) : kCutoffs[r_.below(5)]);
      const double e = r_.unit();
      l["exponent"] = num(e < 0.25 ? 0 : e < 0.3 ? 128 : r_.logUniform(0.1, 128));
    }
    if (r_.chance(0.25)) {
      // Orbiting about an axis through a centre near the placed position.
      const double radius = r_.logUniform(0.05, 0.5) * std::max(std::abs(h), 0.1 * size_);
      l["orbit"] = {{"center", vec(pos + offset_)},
                    {"radius", num(radius)},
                    {"axis", vec(r_.chance(0.5) ? V3{0, 1, 0} : randomDirection(r_))},
                    {"period_frames", num(r_.uniform(30, 600))}};
    } else {
      l["position"] = vec(pos + offset_);
      if (r_.chance(0.5)) l["static"] = true;
    }
    return l;
  }
  bool tierMany() const { return desc_.tier == Tier::many; }

  Rng r_;
  CorpusDesc desc_;
  json materials_ = json::object();
  std::vector<std::string> material_names_;
  std::vector<bool> textured_;
  std::vector<Q> quads_;
  double size_ = 10;
  V3 eye_{0, 5, 5}, look_{0, 0, 0}, offset_{0, 0, 0}, mesh_translate_{0, 0, 0};
  std::string mesh_name_;
};

}  // namespace

std::string generateScene(std::uint64_t seed, const CorpusDesc& desc) {
  return Generator(seed, desc).run().scene.dump(1);
}

std::string describeScene(std::uint64_t seed, const CorpusDesc& desc) {
  return Generator(seed, desc).run().description;
}

}  // namespace lucent::corpus
