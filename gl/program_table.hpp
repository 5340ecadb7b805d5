#pragma once
// Program variants as data (docs/architecture.md, "Programs"): a ProgramKey
// names a variant, and one row per kind (program_table.cpp) gives its
// shader sources, defines, texture fetches per fragment and the uniforms it
// has. No GL here: the renderer builds from it, and tests hold the shaders
// to it.
#include <compare>
#include <span>
#include <string>

namespace lucent::render {

enum class ProgramKind {
  unlit, count, lightmap, albedo_scaled, resolve,                  // fixed programs
  reference, reference_mediump, spot_pass, vertex,                 // per-pixel and per-vertex lights
  multi, radial, volume,                                           // planned passes: maps, tables, volumes
  merge_irradiance, merge_albedo, merged_draw, merged_baked,       // merges and their draws
  pixel_window,                                                    // near lights' near fields, per pixel
  batch,                                                           // map lights' footprint quads, batched
};
inline constexpr int kProgramKinds = int(ProgramKind::batch) + 1;

struct ProgramKey {
  ProgramKind kind = ProgramKind::unlit;
  int lights = 0;               // LIGHT_COUNT
  int spots = 0;                // SPOT_COUNT (multi, radial, volume): the first `spots` lights are spots
  bool lambert_vertex = false;  // radial, volume: Lambert's term per vertex
  auto operator<=>(const ProgramKey&) const = default;
};

// Groups of uniforms, as SurfaceProgram holds their locations. A program
// looks up the groups its row names.
enum UniformGroup : unsigned {
  kViewUniforms = 1u << 0,      // u_view_proj
  kMaterialUniforms = 1u << 1,  // u_ambient, u_base_color, u_texture, u_texture_size, u_uv_scale, u_albedo_scale
  kLightUniforms = 1u << 2,     // u_light_position, _color, _atten, _dir
  kPassUniforms = 1u << 3,      // u_floor, u_scale, u_out_scale
  kMapUniforms = 1u << 4,       // u_texgen_s, u_texgen_t, u_map, u_color
  kMultiUniforms = 1u << 5,     // u_texgen, u_colors
  kMergedUniforms = 1u << 6,    // u_light, u_headroom, u_ab_map, u_inv_size
  kMergeUniforms = 1u << 7,     // u_border, u_edge_u, u_edge_v
  kShapeUniforms = 1u << 8,     // u_projector, u_light_rel
};
// A program's uniform locations (-1: it has no such uniform, or its row
// names no group of it). GL-free: a GLint is an int.
struct ProgramUniforms {
  int view_proj = -1, ambient = -1, base_color = -1, texture = -1, texture_size = -1;
  int light_position = -1, light_color = -1, light_atten = -1, light_dir = -1;
  int floor = -1, scale = -1;                           // LIGHT_PASS
  int texgen_s = -1, texgen_t = -1, map = -1, color = -1;  // light maps
  int albedo_scale = -1;
  int texgen = -1, colors = -1, uv_scale = -1;          // multi, merge
  int light_texture = -1, headroom = -1, ab_map = -1;   // merged draw
  int border = -1, edge_u = -1, edge_v = -1, out_scale = -1;  // merge
  int projector = -1, light_rel = -1;                   // spots' cookies; radial and volume
  int inv_size = -1;                                    // resolve
};
// Every uniform name, its group and where ProgramUniforms keeps it: the one
// list the renderer looks locations up from and the tests check shaders by.
struct UniformSlot {
  const char* name;
  unsigned group;
  int ProgramUniforms::*location;
};
std::span<const UniformSlot> uniformSlots();
// The group of a uniform by name ("u_texgen[0]" as "u_texgen"); 0 for the
// per-light samplers u_map<k> and u_cookie<k>, and for names not above.
unsigned uniformGroup(const std::string& name);

struct ProgramRow {
  ProgramKind kind;
  const char* vertex;    // embedded file names
  const char* fragment;
  const char* defines;   // the kind's own, after LIGHT_COUNT and SPOT_COUNT
  bool highp;            // HIGHP 1 where the device has fragment highp
  // texture2D calls per fragment: `fetches`, or `highp_fetches` with HIGHP
  // (reference.frag filters its albedo in the shader), plus one per light
  // and spot where `per_light`.
  int fetches, highp_fetches;
  bool per_light;
  // u_map<k> on unit 1 + k and u_cookie<k> after them, set once at link.
  bool light_samplers;
  unsigned uniforms;     // UniformGroup bits
};
const ProgramRow& programRow(ProgramKind kind);
const char* programKindName(ProgramKind kind);

// The defines of a variant, inserted after its #version line. cookie_edge:
// the cookies' cookieEdge (lighting/light_math.hpp), written for spots; 0
// where none is known.
std::string programDefines(const ProgramKey& key, bool device_highp, double cookie_edge);
int fetchesPerFragment(const ProgramKey& key, bool device_highp);

}  // namespace lucent::render
