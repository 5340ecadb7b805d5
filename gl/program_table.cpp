#include "gl/program_table.hpp"

#include <cstdio>
#include <cstring>

namespace lucent::render {

namespace {

constexpr unsigned kSurface = kViewUniforms | kMaterialUniforms;
constexpr unsigned kPlanned = kSurface | kMultiUniforms | kShapeUniforms;
constexpr unsigned kMerge = kSurface | kLightUniforms | kPassUniforms | kMergeUniforms | kMergedUniforms;

// kind, vertex, fragment, defines, highp, fetches, highp_fetches, per_light, light_samplers, uniforms
constexpr ProgramRow kRows[kProgramKinds] = {
    {ProgramKind::unlit, "surface.vert.glsl", "unlit.frag.glsl", "", true, 1, 1, false, false, kSurface},
    {ProgramKind::count, "surface.vert.glsl", "count.frag.glsl", "", true, 0, 0, false, false, kViewUniforms},
    {ProgramKind::lightmap, "lightmap.vert.glsl", "lightmap.frag.glsl", "", true, 1, 1, false, false,
     kViewUniforms | kMapUniforms | kPassUniforms},
    {ProgramKind::albedo_scaled, "surface.vert.glsl", "unlit.frag.glsl", "#define ALBEDO_SCALE 1\n", true, 1, 1, false,
     false, kSurface},
    {ProgramKind::resolve, "surface.vert.glsl", "resolve.frag.glsl", "", true, 2, 2, false, false,
     kSurface | kMergedUniforms},
    {ProgramKind::reference, "surface.vert.glsl", "reference.frag.glsl", "", true, 1, 4, false, false,
     kSurface | kLightUniforms | kPassUniforms},
    {ProgramKind::reference_mediump, "surface.vert.glsl", "reference.frag.glsl", "#define MEDIUMP 1\n", false, 1, 1,
     false, false, kSurface | kLightUniforms | kPassUniforms},
    {ProgramKind::spot_pass, "surface.vert.glsl", "reference.frag.glsl", "#define LIGHT_PASS 1\n", true, 1, 4, false,
     false, kSurface | kLightUniforms | kPassUniforms},
    {ProgramKind::vertex, "vertex.vert.glsl", "vertex.frag.glsl", "", true, 1, 1, false, false,
     kSurface | kLightUniforms},
    {ProgramKind::multi, "multi.vert.glsl", "multi.frag.glsl", "", true, 1, 1, true, true, kPlanned},
    {ProgramKind::radial, "radial.vert.glsl", "radial.frag.glsl", "", true, 1, 1, true, true, kPlanned},
    {ProgramKind::volume, "radial.vert.glsl", "radial.frag.glsl", "#define VOLUME 1\n", true, 1, 1, true, true,
     kPlanned},
    {ProgramKind::merge_irradiance, "surface.vert.glsl", "reference.frag.glsl",
     "#define TEXTURE_SPACE 1\n#define LIGHT_PASS 1\n#define WINDOW 1\n", true, 1, 4, false, false, kMerge},
    {ProgramKind::merge_albedo, "surface.vert.glsl", "reference.frag.glsl",
     "#define TEXTURE_SPACE 1\n#define MERGE_ALBEDO 1\n#define WINDOW 1\n", true, 1, 4, false, false, kMerge},
    {ProgramKind::merged_draw, "surface.vert.glsl", "merged.frag.glsl", "#define MERGED_DRAW 1\n", true, 2, 2, false,
     false, kSurface | kMergedUniforms},
    {ProgramKind::merged_baked, "surface.vert.glsl", "merged.frag.glsl", "#define MERGED_DRAW 1\n#define BAKED 1\n",
     true, 1, 1, false, false, kSurface | kMergedUniforms},
    {ProgramKind::pixel_window, "surface.vert.glsl", "reference.frag.glsl", "#define WINDOW 1\n", true, 1, 4, false,
     false, kSurface | kLightUniforms | kPassUniforms},
    {ProgramKind::batch, "batch.vert.glsl", "batch.frag.glsl", "", true, 1, 1, false, false,
     kViewUniforms | kMapUniforms},
};

constexpr const char* kKindNames[kProgramKinds] = {
    "unlit", "count", "lightmap", "albedo_scaled", "resolve", "reference", "reference_mediump", "spot_pass", "vertex",
    "multi", "radial", "volume", "merge_irradiance", "merge_albedo", "merged_draw", "merged_baked",
    "pixel_window", "batch"};

using U = ProgramUniforms;
constexpr UniformSlot kUniforms[] = {
    {"u_view_proj", kViewUniforms, &U::view_proj},
    {"u_ambient", kMaterialUniforms, &U::ambient},
    {"u_base_color", kMaterialUniforms, &U::base_color},
    {"u_texture", kMaterialUniforms, &U::texture},
    {"u_texture_size", kMaterialUniforms, &U::texture_size},
    {"u_uv_scale", kMaterialUniforms, &U::uv_scale},
    {"u_albedo_scale", kMaterialUniforms, &U::albedo_scale},
    {"u_light_position", kLightUniforms, &U::light_position},
    {"u_light_color", kLightUniforms, &U::light_color},
    {"u_light_atten", kLightUniforms, &U::light_atten},
    {"u_light_dir", kLightUniforms, &U::light_dir},
    {"u_floor", kPassUniforms, &U::floor},
    {"u_scale", kPassUniforms, &U::scale},
    {"u_out_scale", kPassUniforms, &U::out_scale},
    {"u_texgen_s", kMapUniforms, &U::texgen_s},
    {"u_texgen_t", kMapUniforms, &U::texgen_t},
    {"u_map", kMapUniforms, &U::map},
    {"u_color", kMapUniforms, &U::color},
    {"u_texgen", kMultiUniforms, &U::texgen},
    {"u_colors", kMultiUniforms, &U::colors},
    {"u_light", kMergedUniforms, &U::light_texture},
    {"u_headroom", kMergedUniforms, &U::headroom},
    {"u_ab_map", kMergedUniforms, &U::ab_map},
    {"u_inv_size", kMergedUniforms, &U::inv_size},
    {"u_border", kMergeUniforms, &U::border},
    {"u_edge_u", kMergeUniforms, &U::edge_u},
    {"u_edge_v", kMergeUniforms, &U::edge_v},
    {"u_projector", kShapeUniforms, &U::projector},
    {"u_light_rel", kShapeUniforms, &U::light_rel},
};

}  // namespace

std::span<const UniformSlot> uniformSlots() { return kUniforms; }

unsigned uniformGroup(const std::string& name) {
  const std::string base = name.substr(0, name.find('['));
  for (const UniformSlot& u : kUniforms)
    if (base == u.name) return u.group;
  return 0;
}

const ProgramRow& programRow(ProgramKind kind) { return kRows[int(kind)]; }
const char* programKindName(ProgramKind kind) { return kKindNames[int(kind)]; }

std::string programDefines(const ProgramKey& key, bool device_highp, double cookie_edge) {
  const ProgramRow& row = programRow(key.kind);
  std::string defines;
  if (device_highp && row.highp) defines += "#define HIGHP 1\n";
  defines += "#define LIGHT_COUNT " + std::to_string(key.lights) + "\n";
  if (row.light_samplers) {
    defines += "#define SPOT_COUNT " + std::to_string(key.spots) + "\n";
    if (key.spots > 0 && cookie_edge > 0) {
      char edge[64];
      std::snprintf(edge, sizeof edge, "#define COOKIE_EDGE %.9f\n", cookie_edge);
      defines += edge;
    }
    if (key.lambert_vertex) defines += "#define LAMBERT_VERTEX 1\n";
  }
  return defines + row.defines;
}

int fetchesPerFragment(const ProgramKey& key, bool device_highp) {
  const ProgramRow& row = programRow(key.kind);
  const int fixed = device_highp && row.highp ? row.highp_fetches : row.fetches;
  return fixed + (row.per_light ? key.lights + key.spots : 0);
}

}  // namespace lucent::render
