#include <gtest/gtest.h>

#include "gl/shader.hpp"
#include "gl/shader_sources.hpp"
#include "support/gl_fixture.hpp"

namespace {

using namespace lucent::render;
using lucent::test::GlTest;

class ShaderTest : public GlTest {};

TEST_F(ShaderTest, EverySourceIsGlslEs100) {
  ASSERT_FALSE(embeddedShaders().empty());
  for (const auto& s : embeddedShaders()) {
    if (std::string(s.name).find(".inc.glsl") != std::string::npos) continue;  // snippets
    EXPECT_EQ(std::string(s.source).rfind("#version 100\n", 0), 0u) << s.name;
  }
}

TEST_F(ShaderTest, DefinesGoAfterTheVersionLine) {
  EXPECT_EQ(withDefines("#version 100\nvoid main(){}\n", "#define A 1\n"),
            "#version 100\n#define A 1\nvoid main(){}\n");
}

TEST_F(ShaderTest, IncludesPasteEmbeddedSnippets) {
  const std::string out = withIncludes("a\n#include \"lighting.inc.glsl\"\nb\n");
  EXPECT_NE(out.find("vec3 sumLights(vec3 p, vec3 n)"), std::string::npos);
  EXPECT_EQ(out.rfind("a\n", 0), 0u);
  EXPECT_EQ(withIncludes("#include \"missing.glsl\"\n"), "#include \"missing.glsl\"\n");
}

TEST_F(ShaderTest, BuildsEachVariant) {
  for (int n : {0, 1, 5}) {
    auto p = buildProgram({"surface.vert.glsl", "reference.frag.glsl",
                           "#define HIGHP 1\n#define LIGHT_COUNT " + std::to_string(n) + "\n"});
    EXPECT_TRUE(p.ok()) << p.error().message;
  }
  // Without HIGHP the reference still compiles, in mediump.
  EXPECT_TRUE(buildProgram({"surface.vert.glsl", "reference.frag.glsl", "#define LIGHT_COUNT 2\n"}).ok());
}

TEST_F(ShaderTest, CompileFailureReportsFileVariantAndLog) {
  auto p = buildProgram({"surface.vert.glsl", "reference.frag.glsl", "#define LIGHT_COUNT banana\n"});
  ASSERT_FALSE(p.ok());
  const std::string& m = p.error().message;
  EXPECT_EQ(p.error().kind, lucent::ErrorKind::platform);
  EXPECT_NE(m.find("reference.frag.glsl"), std::string::npos) << m;
  EXPECT_NE(m.find("#define LIGHT_COUNT banana"), std::string::npos) << m;
  EXPECT_NE(m.find("failed to compile: "), std::string::npos) << m;
  EXPECT_GT(m.size(), m.find("failed to compile: ") + 20) << "no compiler log in: " << m;
}

TEST_F(ShaderTest, MissingFileIsAnError) {
  auto p = buildProgram({"nope.vert.glsl", "reference.frag.glsl", ""});
  ASSERT_FALSE(p.ok());
  EXPECT_NE(p.error().message.find("nope.vert.glsl"), std::string::npos);
}

}  // namespace

namespace {

// Uniform storage is counted per stage and held to the device's limits, so
// a variant llvmpipe links but a 16-vector Mali-400 would refuse fails here
// too (tools/test.sh's GLES2-minimum rerun runs every program so).
TEST_F(ShaderTest, UniformVectorsAreCountedPerStageAndHeldToTheLimit) {
  const ProgramDesc three{"surface.vert.glsl", "reference.frag.glsl", "#define HIGHP 1\n#define LIGHT_COUNT 3\n"};
  auto p = buildProgram(three);
  ASSERT_TRUE(p.ok()) << p.error().message;
  // 3 lights x 4 vec4 + ambient, base colour, texture size; the sampler
  // is a texture unit, not storage.
  EXPECT_EQ(uniformRows(p->id(), withIncludes(withDefines(findShaderSource("reference.frag.glsl"), three.defines))),
            15);
  // The vertex stage: u_view_proj (mat4) and the merge-only uniforms are inactive there.
  EXPECT_EQ(uniformRows(p->id(), withIncludes(withDefines(findShaderSource("surface.vert.glsl"), three.defines))), 4);
  ProgramDesc tight = three;
  tight.max_fragment_vectors = 14;
  auto refused = buildProgram(tight);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("needs 15 fragment uniform vectors; this device has 14"), std::string::npos)
      << refused.error().message;
  tight.max_fragment_vectors = 16;
  tight.max_vertex_vectors = 128;
  EXPECT_TRUE(buildProgram(tight).ok());
}

}  // namespace
