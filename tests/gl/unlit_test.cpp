// `unlit` is albedo only: exactly base_color for untextured surfaces.
#include <gtest/gtest.h>

#include "assets/scene_file.hpp"
#include "lighting/image_metrics.hpp"
#include "render/renderer.hpp"
#include "support/gl_fixture.hpp"
#include "support/scenes.hpp"
#include "support/pixel_compare.hpp"
#include "support/run_command.hpp"

namespace {

using namespace lucent;
using namespace lucent::render;
using lucent::test::GlTest;

class Unlit : public GlTest {
 protected:
  test::PixelDiff run(const char* file, int w, int h) {
    auto scene = assets::loadScene(test::sourcePath(file));
    EXPECT_TRUE(scene.ok()) << scene.error().message;
    auto r = Renderer::create(display(), *scene, test::sized(w, h));
    EXPECT_TRUE(r.ok()) << r.error().message;
    EXPECT_TRUE((*r)->render(Method::unlit, 0).ok());
    return test::compareWithEvaluator(*scene, (*r)->readback(), 0, 1, test::Expect::albedo);
  }
};

TEST_F(Unlit, UntexturedIsExactlyTheBaseColour) {
  const test::PixelDiff d = run("tests/scenes/floor.json", 320, 200);
  EXPECT_GT(d.compared, 20000u);
  EXPECT_EQ(d.max, 0) << d.worst;
  EXPECT_EQ(d.background_wrong, 0u);
}

TEST_F(Unlit, TexturedMatchesBilinearSampling) {
  // unlit keeps the hardware's one GL_LINEAR fetch (it is the speed floor),
  // whose filter weights have driver precision. Measured: llvmpipe's 256-bit
  // x86 path is within 1 level (13% of pixels off by one), its 128-bit
  // aarch64 path within 2. The reference filters in shader precision instead.
  const test::PixelDiff d = run("tests/scenes/walls.json", 320, 200);
  EXPECT_GT(d.compared, 15000u);
  EXPECT_LE(d.max, 2) << d.worst;
  EXPECT_LE(d.p999, 2);
  std::printf("unlit textured vs CPU: %zu pixels, max %d, p99.9 %d, %zu off by one\n", d.compared,
              d.max, d.p999, d.over(0));
}

TEST_F(Unlit, VertexBuffersHoldTheSceneAndVertexTessellatesOnlyOnceDrawn) {
  // bufferBytes (the stats' buffer_bytes): the floor quad's two triangles
  // and its quad for merges, 6 vertices each of 10 floats; vertex's N x N
  // quads only after a vertex frame (a copy the other methods never read).
  auto scene = assets::loadScene(test::sourcePath("tests/scenes/floor.json"));
  ASSERT_TRUE(scene.ok()) << scene.error().message;
  ASSERT_EQ(scene->surfaces.size(), 1u);
  ASSERT_FALSE(scene->surfaces[0].mesh);
  RendererDesc d = test::sized(64, 48);
  d.tessellate = 4;
  auto r = Renderer::create(display(), *scene, d);
  ASSERT_TRUE(r.ok()) << r.error().message;
  const std::size_t vertex_bytes = 10 * sizeof(float);
  ASSERT_TRUE((*r)->render(Method::unlit, 0).ok());
  EXPECT_EQ((*r)->bufferBytes(), 2 * 6 * vertex_bytes);
  ASSERT_TRUE((*r)->render(Method::vertex, 0).ok());
  EXPECT_EQ((*r)->bufferBytes(), 2 * 6 * vertex_bytes + 4 * 4 * 6 * vertex_bytes);
  // The frame that tessellates draws from the new buffer, as the next does
  // (the upload binds it without pointing the attributes into it).
  const Image first = (*r)->readback();
  ASSERT_TRUE((*r)->render(Method::vertex, 0).ok());
  EXPECT_EQ(compareImages(first, (*r)->readback(), {}).max, 0);
}

}  // namespace
