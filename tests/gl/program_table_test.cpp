// The program table (gl/program_table.cpp) against the shaders it
// names: every variant links on this device, and every uniform the linked
// program has is in a group its row names (so the renderer looks it up), or
// is one of the per-light samplers the row sets at link.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "platform/gl.hpp"
#include "lighting/light_shapes_math.hpp"
#include "gl/program_table.hpp"
#include "gl/shader.hpp"
#include "support/gl_fixture.hpp"

namespace {

using namespace lucent;
using namespace lucent::render;
using lucent::test::GlTest;

class ProgramTable : public GlTest {};

std::vector<std::string> activeUniforms(GLuint program) {
  GLint n = 0, longest = 0;
  glGetProgramiv(program, GL_ACTIVE_UNIFORMS, &n);
  glGetProgramiv(program, GL_ACTIVE_UNIFORM_MAX_LENGTH, &longest);
  std::vector<std::string> out;
  std::vector<char> name(std::size_t(longest) + 1);
  for (GLint i = 0; i < n; ++i) {
    GLint size = 0;
    GLenum type = 0;
    glGetActiveUniform(program, GLuint(i), GLsizei(name.size()), nullptr, &size, &type, name.data());
    out.emplace_back(name.data());
  }
  return out;
}

TEST_F(ProgramTable, EveryVariantLinksAndItsRowNamesItsUniforms) {
  const bool highp = display().caps().fragment_highp;
  int checked = 0;
  for (int k = 0; k < kProgramKinds; ++k) {
    const ProgramKind kind = ProgramKind(k);
    const ProgramRow& row = programRow(kind);
    ASSERT_EQ(row.kind, kind) << "row " << k << " is out of order";
    // The variants the renderer makes: multi's base pass has no lights;
    // lights, and spots among them where the kind takes spots.
    std::vector<ProgramKey> keys = {{kind, kind == ProgramKind::multi ? 0 : 1}};
    if (row.light_samplers) keys.push_back({kind, 3, 1}), keys.push_back({kind, 2, 0, true});
    else if (kind == ProgramKind::reference || kind == ProgramKind::vertex) keys.push_back({kind, 4});
    for (const ProgramKey& key : keys) {
      const std::string what = std::string(programKindName(kind)) + " with " + std::to_string(key.lights) +
                               " lights, " + std::to_string(key.spots) + " spots";
      auto prog = buildProgram({row.vertex, row.fragment, programDefines(key, highp, cookieEdge(64))});
      ASSERT_TRUE(prog.ok()) << what << ": " << prog.error().message;
      for (const std::string& name : activeUniforms(prog->id())) {
        const bool sampler = name.rfind("u_map", 0) == 0 || name.rfind("u_cookie", 0) == 0;
        if (sampler && uniformGroup(name) == 0) {
          EXPECT_TRUE(row.light_samplers) << what << ": " << name << " is set by no one";
          continue;
        }
        EXPECT_NE(uniformGroup(name) & row.uniforms, 0u) << what << ": its row does not name " << name << "'s group";
      }
      ++checked;
    }
  }
  EXPECT_GE(checked, kProgramKinds);
}

TEST_F(ProgramTable, FetchesPerFragmentCountTheShadersTextureCalls) {
  // What each kind's fragment shader reads per fragment (see the shaders):
  // reference.frag filters its albedo in highp (4 taps), a planned pass
  // reads its albedo, a map per light and a cookie per spot.
  EXPECT_EQ(fetchesPerFragment({ProgramKind::count}, true), 0);
  EXPECT_EQ(fetchesPerFragment({ProgramKind::reference, 8}, true), 4);
  EXPECT_EQ(fetchesPerFragment({ProgramKind::reference, 8}, false), 1);
  EXPECT_EQ(fetchesPerFragment({ProgramKind::reference_mediump, 8}, true), 1);
  EXPECT_EQ(fetchesPerFragment({ProgramKind::merge_albedo, 2}, true), 4);
  EXPECT_EQ(fetchesPerFragment({ProgramKind::multi, 5, 2}, true), 8);
  EXPECT_EQ(fetchesPerFragment({ProgramKind::volume, 3}, false), 4);
  EXPECT_EQ(fetchesPerFragment({ProgramKind::merged_draw}, true), 2);
  EXPECT_EQ(fetchesPerFragment({ProgramKind::merged_baked}, true), 1);
  EXPECT_EQ(fetchesPerFragment({ProgramKind::resolve}, true), 2);
  EXPECT_EQ(fetchesPerFragment({ProgramKind::lightmap}, true), 1);
  // The defines: HIGHP where the device has it (not for the mediump
  // reference), the counts, then the kind's own.
  EXPECT_EQ(programDefines({ProgramKind::reference_mediump, 2}, true, 0), "#define LIGHT_COUNT 2\n#define MEDIUMP 1\n");
  EXPECT_EQ(programDefines({ProgramKind::volume, 2, 1, true}, true, 0),
            "#define HIGHP 1\n#define LIGHT_COUNT 2\n#define SPOT_COUNT 1\n#define LAMBERT_VERTEX 1\n#define VOLUME 1\n");
}

}  // namespace
