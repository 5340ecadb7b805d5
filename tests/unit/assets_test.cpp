// The asset loaders on real files: Draco meshes against their OBJ ground
// truth, old Draco versions, point clouds refused, glTF (plain and Draco)
// with node transforms, textures and GLES2's NPOT rules, planar detection,
// and every bad input refused as one line (ErrorKind::input).
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "assets/draco_file.hpp"
#include "assets/gltf_file.hpp"
#include "assets/image_file.hpp"
#include "assets/mesh.hpp"
#include "assets/scene_file.hpp"
#include "support/run_command.hpp"

namespace {

using namespace lucent;
using assets::TriangleMesh;
using test::sourcePath;

std::string draco(const std::string& f) { return sourcePath("../shared/data/draco/" + f); }
// The repository's own, made by tools/make_draco_meshes.py with Debian's draco_encoder.
std::string ownDraco(const std::string& f) { return sourcePath("tests/data/draco/own/" + f); }
std::string gltfData(const std::string& f) { return sourcePath("tests/data/gltf/" + f); }
// Our own file always, and Draco's where ../shared is there.
std::vector<std::string> ownThenShared(const std::string& own, std::initializer_list<const char*> shared) {
  std::vector<std::string> files = {ownDraco(own)};
  if (test::haveSharedData())
    for (const char* f : shared) files.push_back(draco(f));
  return files;
}

// OBJ vertices and triangle count (faces fanned), the ground truth beside
// the Draco files.
struct Obj {
  std::vector<glm::dvec3> positions;
  std::vector<int> used;  // vertex indices the faces reference
  std::size_t triangles = 0;
};
Obj readObj(const std::string& path) {
  Obj o;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string tag;
    ls >> tag;
    if (tag == "v") {
      glm::dvec3 p;
      ls >> p.x >> p.y >> p.z;
      o.positions.push_back(p);
    } else if (tag == "f") {
      int corners = 0;
      std::string c;
      while (ls >> c) {
        ++corners;
        o.used.push_back(std::stoi(c) - 1);  // "v", "v/t" or "v/t/n": the first number
      }
      if (corners >= 3) o.triangles += std::size_t(corners - 2);
    }
  }
  return o;
}

// Largest distance (per component) from each point of `a` to the nearest of `b`.
double hausdorff(const std::vector<glm::dvec3>& a, const std::vector<glm::dvec3>& b) {
  double worst = 0;
  for (const glm::dvec3& p : a) {
    double best = 1e300;
    for (const glm::dvec3& q : b) {
      const glm::dvec3 d = glm::abs(p - q);
      best = std::min(best, std::max({d.x, d.y, d.z}));
    }
    worst = std::max(worst, best);
  }
  return worst;
}

double extent(const std::vector<glm::dvec3>& v) {
  glm::dvec3 lo(1e300), hi(-1e300);
  for (const glm::dvec3& p : v) lo = glm::min(lo, p), hi = glm::max(hi, p);
  const glm::dvec3 e = hi - lo;
  return std::max({e.x, e.y, e.z});
}

struct GroundTruth {
  const char* drc;
  const char* obj;
  bool own = false;  // tests/data/draco/own, else ../shared
};

class DracoMatchesObj : public ::testing::TestWithParam<GroundTruth> {};

TEST_P(DracoMatchesObj, WithinTheQuantizationStep) {
  if (!GetParam().own && !test::haveSharedData()) GTEST_SKIP() << test::kNoSharedData;

  const auto path = [&](const char* f) { return GetParam().own ? ownDraco(f) : draco(f); };
  auto m = assets::loadDrc(path(GetParam().drc));
  ASSERT_TRUE(m.ok()) << m.error().message;
  const Obj obj = readObj(path(GetParam().obj));
  ASSERT_FALSE(obj.positions.empty());
  EXPECT_EQ(m->indices.size() / 3, obj.triangles);
  EXPECT_EQ(m->normals.size(), m->positions.size());
  // Draco's encoder quantizes positions to 11 bits by default (draco_encoder
  // -qp 11): a step of extent / (2^11 - 1), half of it the worst rounding.
  // The files here use that or finer; both directions are checked.
  const double step = extent(obj.positions) / ((1 << 11) - 1);
  // Draco keeps only the vertices faces use (test_nm.obj has unused ones).
  std::vector<glm::dvec3> used;
  for (int i : obj.used) used.push_back(obj.positions.at(std::size_t(i)));
  const double ab = hausdorff(m->positions, used), ba = hausdorff(used, m->positions);
  std::printf("[ drc ] %s: %zu vertices, %zu triangles, deviation %.3g / %.3g (step %.3g)\n", GetParam().drc,
              m->positions.size(), m->indices.size() / 3, ab, ba, step);
  EXPECT_LE(ab, step);
  EXPECT_LE(ba, step);
}

INSTANTIATE_TEST_SUITE_P(
    SharedData, DracoMatchesObj,
    ::testing::Values(GroundTruth{"test_nm.obj.edgebreaker.cl10.2.2.drc", "test_nm.obj"},
                      GroundTruth{"test_nm.obj.sequential.cl3.2.2.drc", "test_nm.obj"},
                      GroundTruth{"test_nm.obj.edgebreaker.0.9.1.drc", "test_nm.obj"},
                      GroundTruth{"test_nm.obj.sequential.0.9.1.drc", "test_nm.obj"},
                      GroundTruth{"test_nm.obj.edgebreaker.1.1.0.drc", "test_nm.obj"},
                      GroundTruth{"test_nm.obj.sequential.1.1.0.drc", "test_nm.obj"},
                      GroundTruth{"test_nm_quant.0.9.0.drc", "test_nm.obj"},
                      GroundTruth{"cube_att.drc", "cube_att.obj"},
                      GroundTruth{"cube_att.obj.edgebreaker.cl10.2.2.drc", "cube_att.obj"},
                      GroundTruth{"cube_att.obj.edgebreaker.cl4.2.2.drc", "cube_att.obj"},
                      GroundTruth{"cube_att.obj.sequential.cl3.2.2.drc", "cube_att.obj"},
                      GroundTruth{"octagon_preserved.drc", "octagon_preserved.obj"}),
    [](const auto& info) { return test::testName(info.param.drc); });

// Encoded here by Debian's draco_encoder from OBJs written beside them: edgebreaker at
// the highest level, sequential with finer positions, a torus and a flat fan.
INSTANTIATE_TEST_SUITE_P(
    OwnData, DracoMatchesObj,
    ::testing::Values(GroundTruth{"sphere.edgebreaker.cl10.drc", "sphere.obj", true},
                      GroundTruth{"sphere.sequential.cl0.qp14.drc", "sphere.obj", true},
                      GroundTruth{"torus.cl7.drc", "torus.obj", true},
                      GroundTruth{"hexagon.cl7.drc", "hexagon.obj", true}),
    [](const auto& info) { return test::testName(info.param.drc); });

TEST(Draco, MeshesWithoutGroundTruthDecode) {
  if (!test::haveSharedData()) GTEST_SKIP() << test::kNoSharedData;

  for (const char* f : {"bunny_gltf.drc", "car.drc"}) {
    auto m = assets::loadDrc(draco(f));
    ASSERT_TRUE(m.ok()) << m.error().message;
    EXPECT_GT(m->indices.size(), 300u) << f;
    EXPECT_EQ(m->normals.size(), m->positions.size()) << f;
  }
}

TEST(Draco, PointCloudsAreRefused) {
  for (const std::string& path :
       ownThenShared("sphere_points.drc", {"cube_pc.drc", "pc_color.drc", "point_cloud_no_qp.drc"})) {
    const std::string f = path.substr(path.rfind('/') + 1);
    auto m = assets::loadDrc(path);
    ASSERT_FALSE(m.ok()) << f;
    EXPECT_EQ(m.error().kind, ErrorKind::input);
    EXPECT_NE(m.error().message.find("point cloud"), std::string::npos) << m.error().message;
    EXPECT_NE(m.error().message.find(f), std::string::npos) << m.error().message;
  }
}

TEST(Draco, NormalsAreComputedAreaWeightedWhenAbsent) {
  // Two triangles meeting at a vertex: one of area 2 facing +z, one of area
  // 1 facing +x; the shared vertex's normal leans 2:1 towards +z.
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0, 0, 0}, {0, 1, 0}, {0, 0, 2}};
  m.indices = {0, 1, 2, 3, 4, 5};
  m.positions[3] = m.positions[0];
  m.indices = {0, 1, 2, 0, 4, 5};
  assets::computeNormals(m);
  EXPECT_NEAR(m.normals[0].z / m.normals[0].x, 2.0, 1e-12);
  EXPECT_NEAR(glm::length(m.normals[0]), 1.0, 1e-12);
  EXPECT_EQ(m.normals[1], glm::dvec3(0, 0, 1));
}

// Every cut of the file's bytes, and 400 single-bit flips: refused with an
// input error naming it, or decoded into a valid mesh.
void expectCutsAndFlipsRefusedOrValid(const std::string& path) {
  SCOPED_TRACE(path);
  auto bytes = assets::readFileBytes(path, 1 << 20);
  ASSERT_TRUE(bytes.ok());
  const std::string& b = bytes.value();
  int refused = 0;
  for (std::size_t len = 0; len < b.size(); len += 7) {
    auto m = assets::decodeDraco(b.data(), len, "cut.drc");
    if (!m.ok()) {
      ++refused;
      EXPECT_EQ(m.error().kind, ErrorKind::input);
      EXPECT_EQ(m.error().message.rfind("cut.drc: ", 0), 0u) << m.error().message;
    }
  }
  EXPECT_GT(refused, 0);
  std::mt19937 rng(6);
  for (int i = 0; i < 400; ++i) {
    std::string f = b;
    f[rng() % f.size()] ^= char(1 << (rng() % 8));
    auto m = assets::decodeDraco(f.data(), f.size(), "flip.drc");
    // A flip may still decode; then it is a valid mesh (finite, indices in range).
    if (m.ok()) {
      EXPECT_TRUE(assets::validateMesh(m.value(), "flip.drc").ok());
    }
  }
}

TEST(Draco, TruncatedAndBitFlippedFilesNeverCrash) {
  // Ours has no texture coordinates: libdraco 1.5.5 takes a flipped count of their
  // orientations as given and decodes that many bits, seconds of a bounded loop
  // (tests/data/draco/README.md), which a flip in sphere.edgebreaker.cl10.drc hits.
  for (const std::string& path : ownThenShared("sphere_no_uv.cl10.drc", {"test_nm.obj.edgebreaker.cl10.2.2.drc"}))
    expectCutsAndFlipsRefusedOrValid(path);
}

TEST(Draco, RandomBytesHugeCountsAndNanAreRefused) {
  std::mt19937 rng(7);
  std::string noise(4096, '\0');
  for (char& c : noise) c = char(rng());
  auto r = assets::decodeDraco(noise.data(), noise.size(), "noise.drc");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message.rfind("noise.drc: ", 0), 0u);
  // A header that claims 2^31 faces and points (tests/data/draco/README.md).
  auto h = assets::loadDrc(sourcePath("tests/data/draco/huge_count.drc"));
  ASSERT_FALSE(h.ok());
  EXPECT_EQ(h.error().kind, ErrorKind::input);
  auto n = assets::loadDrc(sourcePath("tests/data/draco/nan.drc"));
  ASSERT_FALSE(n.ok());
  EXPECT_NE(n.error().message.find("not a finite number"), std::string::npos) << n.error().message;
  // Our own limits, smaller than the file's counts, refuse a real mesh too.
  assets::DecodeLimits tight;
  tight.max_vertices = 10;
  auto t = assets::loadDrc(ownDraco("sphere.edgebreaker.cl10.drc"), tight);
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.error().message.find("limits"), std::string::npos);
}

TEST(Draco, MissingFileAndDirectory) {
  auto m = assets::loadDrc("/nonexistent/x.drc");
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().message.rfind("/nonexistent/x.drc: cannot open", 0), 0u);
  auto d = assets::loadDrc(sourcePath("tests"));
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.error().message.find("is a directory"), std::string::npos);
}

// --- glTF ---------------------------------------------------------------

nlohmann::json expected() {
  std::ifstream in(gltfData("quad_expected.json"));
  return nlohmann::json::parse(in);
}

TEST(Gltf, NodeHierarchyPlacesAnIndexedQuad) {
  auto g = assets::loadGltf(gltfData("quad_indexed.gltf"));
  ASSERT_TRUE(g.ok()) << g.error().message;
  ASSERT_EQ(g->primitives.size(), 1u);
  const TriangleMesh& m = g->primitives[0].mesh;
  const nlohmann::json e = expected();
  ASSERT_EQ(m.positions.size(), e["positions"].size());
  for (std::size_t i = 0; i < m.positions.size(); ++i)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(m.positions[i][c], e["positions"][i][c].get<double>(), 1e-5);
  EXPECT_EQ(m.indices, e["indices"].get<std::vector<std::uint32_t>>());
  for (const glm::dvec3& n : m.normals)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(n[c], e["normal"][c].get<double>(), 1e-6);
}

TEST(Gltf, NonIndexedQuadWithAMatrixGetsComputedNormals) {
  auto g = assets::loadGltf(gltfData("quad_nonindexed.gltf"));
  ASSERT_TRUE(g.ok()) << g.error().message;
  const TriangleMesh& m = g->primitives[0].mesh;
  const nlohmann::json e = expected()["nonindexed"];
  ASSERT_EQ(m.positions.size(), e["positions"].size());
  for (std::size_t i = 0; i < m.positions.size(); ++i)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(m.positions[i][c], e["positions"][i][c].get<double>(), 1e-5);
  for (const glm::dvec3& n : m.normals)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(n[c], e["normal"][c].get<double>(), 1e-6);
}

TEST(Gltf, DracoAndPlainBoxesMatchWithinQuantization) {
  if (!test::haveSharedData()) GTEST_SKIP() << test::kNoSharedData;

  auto plain = assets::loadGltf(draco("Box.glb"));
  auto packed = assets::loadGltf(draco("Box_Draco.glb"));
  ASSERT_TRUE(plain.ok()) << plain.error().message;
  ASSERT_TRUE(packed.ok()) << packed.error().message;
  ASSERT_EQ(plain->primitives.size(), packed->primitives.size());
  const TriangleMesh& a = plain->primitives[0].mesh;
  const TriangleMesh& b = packed->primitives[0].mesh;
  EXPECT_EQ(a.indices.size(), b.indices.size());
  // Box_Draco.glb quantizes positions to 14 bits (its encoder's setting for
  // the sample models); a step of the unit box's extent / (2^14 - 1).
  const double step = extent(a.positions) / ((1 << 14) - 1);
  EXPECT_LE(hausdorff(a.positions, b.positions), step);
  EXPECT_LE(hausdorff(b.positions, a.positions), step);
  ASSERT_EQ(plain->materials.size(), packed->materials.size());
  EXPECT_EQ(plain->materials[0].base_color, packed->materials[0].base_color);
}

TEST(Gltf, DuckLoadsWithItsTextureAndCoordinates) {
  if (!test::haveSharedData()) GTEST_SKIP() << test::kNoSharedData;

  auto g = assets::loadGltf(draco("Duck.glb"));
  ASSERT_TRUE(g.ok()) << g.error().message;
  ASSERT_EQ(g->materials.size(), 1u);
  ASSERT_NE(g->materials[0].texture, nullptr);
  EXPECT_EQ(g->materials[0].texture->width & (g->materials[0].texture->width - 1), 0);  // REPEAT: power of two
  std::size_t triangles = 0;
  for (const auto& p : g->primitives) {
    triangles += p.mesh.indices.size() / 3;
    EXPECT_EQ(p.mesh.uvs.size(), p.mesh.positions.size());
  }
  EXPECT_EQ(triangles, 4212u);
}

TEST(Gltf, NpotTexturesFollowGles2Rules) {
  // REPEAT: resampled to powers of two; CLAMP_TO_EDGE on both axes: kept.
  auto rep = assets::loadGltf(gltfData("npot_repeat.gltf"));
  ASSERT_TRUE(rep.ok()) << rep.error().message;
  const render::Material& r = rep->materials.at(0);
  ASSERT_NE(r.texture, nullptr);
  EXPECT_EQ(r.texture->width, 4);
  EXPECT_EQ(r.texture->height, 8);
  EXPECT_EQ(r.wrap_s, render::Wrap::repeat);
  auto clamp = assets::loadGltf(gltfData("npot_clamp.gltf"));
  ASSERT_TRUE(clamp.ok()) << clamp.error().message;
  const render::Material& c = clamp->materials.at(0);
  ASSERT_NE(c.texture, nullptr);
  EXPECT_EQ(c.texture->width, 3);
  EXPECT_EQ(c.texture->height, 5);
  EXPECT_EQ(c.wrap_s, render::Wrap::clamp);
  EXPECT_EQ(c.wrap_t, render::Wrap::clamp);
  // Texel (x, y) = ([0, 127, 255][x], [0, 63, 126, 189, 255][y], ...): the
  // first row is the image's top (glTF's uv (0, 0)).
  EXPECT_EQ(c.texture->at(1, 3)[0], 127);
  EXPECT_EQ(c.texture->at(1, 3)[1], 189);
}

TEST(Gltf, JpegTexturesDecode) {
  auto g = assets::loadGltf(gltfData("jpeg.gltf"));
  ASSERT_TRUE(g.ok()) << g.error().message;
  ASSERT_NE(g->materials.at(0).texture, nullptr);
  EXPECT_EQ(g->materials[0].texture->width, 8);
  auto img = assets::readImage(gltfData("tiny.jpg"));
  ASSERT_TRUE(img.ok()) << img.error().message;
  // Red ramps along x (JPEG is lossy: the ends, not the exact values).
  EXPECT_LT(img->at(0, 0)[0], img->at(7, 0)[0]);
}

TEST(Gltf, OptionalExtensionsAndLinesWarnOnce) {
  auto g = assets::loadGltf(gltfData("optional_ext.gltf"));
  ASSERT_TRUE(g.ok()) << g.error().message;
  ASSERT_EQ(g->warnings.size(), 1u);
  EXPECT_NE(g->warnings[0].find("KHR_materials_made_up"), std::string::npos);
  // A file with only lines has nothing to draw: refused, after the warning.
  auto l = assets::loadGltf(gltfData("lines.gltf"));
  ASSERT_FALSE(l.ok());
  EXPECT_NE(l.error().message.find("no triangles"), std::string::npos) << l.error().message;
}

struct BadGltf {
  const char* file;
  const char* says;  // part of the message
};

class GltfRefuses : public ::testing::TestWithParam<BadGltf> {};

TEST_P(GltfRefuses, WithOneLineNamingTheFile) {
  const std::string path = gltfData(GetParam().file);
  auto g = assets::loadGltf(path);
  ASSERT_FALSE(g.ok());
  const std::string& msg = g.error().message;
  EXPECT_EQ(g.error().kind, ErrorKind::input);
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  EXPECT_EQ(msg.rfind(path, 0), 0u) << msg;
  EXPECT_NE(msg.find(GetParam().says), std::string::npos) << msg;
}

INSTANTIATE_TEST_SUITE_P(
    TestData, GltfRefuses,
    ::testing::Values(BadGltf{"bad_accessor_range.gltf", "run past the end"},
                      BadGltf{"bad_view_past_buffer.gltf", "past the end of buffer"},
                      BadGltf{"missing_bin.gltf", "missing.bin"},
                      BadGltf{"missing_image.gltf", "missing.png"},
                      BadGltf{"bad_index.gltf", "past the 4 vertices"},
                      BadGltf{"nan_position.gltf", "not a finite number"},
                      BadGltf{"skinned.gltf", "skin"},
                      BadGltf{"morph.gltf", "morph target"},
                      BadGltf{"required_ext.gltf", "requires extension KHR_materials_made_up"},
                      BadGltf{"random.glb", ""},
                      BadGltf{"truncated.glb", ""},
                      BadGltf{"bad_draco.glb", "Draco"}),
    [](const auto& info) { return test::testName(info.param.file); });

// --- planar detection and the scene file -----------------------------------

TEST(Planar, ABoxIsSixFacesAndABunnyIsCurved) {
  if (!test::haveSharedData()) GTEST_SKIP() << test::kNoSharedData;

  auto box = assets::loadGltf(draco("Box.glb"));
  ASSERT_TRUE(box.ok());
  assets::SplitStats st;
  auto faces = assets::splitPlanar(box->primitives[0].mesh, 0, "box", &st);
  ASSERT_EQ(faces.size(), 6u);
  EXPECT_EQ(st.planar, 6);
  EXPECT_EQ(st.curved, 0);
  for (const render::Surface& s : faces) {
    ASSERT_TRUE(s.planar);
    ASSERT_EQ(s.mesh->vertices.size(), 6u);
    // The bounding rectangle is the face itself (unit box): area 1, and
    // its normal is the triangles' normal.
    EXPECT_NEAR(glm::length(glm::cross(s.quad.u, s.quad.v)), 1.0, 1e-6);
    EXPECT_NEAR(glm::dot(render::quadNormal(s.quad), glm::dvec3(s.mesh->vertices[0].normal)), 1.0, 1e-6);
    for (const render::MeshVertex& v : s.mesh->vertices) {
      const glm::dvec2 ab = render::paramsOf(s.quad, render::quadParams(s.quad), glm::dvec3(v.position));
      EXPECT_GE(ab.x, -1e-6);
      EXPECT_LE(ab.x, 1 + 1e-6);
      EXPECT_GE(ab.y, -1e-6);
      EXPECT_LE(ab.y, 1 + 1e-6);
    }
  }
  auto bunny = assets::loadDrc(draco("bunny_gltf.drc"));
  ASSERT_TRUE(bunny.ok());
  auto pieces = assets::splitPlanar(bunny.value(), 0, "bunny", &st);
  EXPECT_EQ(st.curved, 1);
  EXPECT_FALSE(pieces.back().planar);
}

TEST(Planar, CoplanarButDisconnectedFacesStayApartAndSlivasAreDropped) {
  // Two unit squares in z = 0, a gap between them, and a zero-area triangle.
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {3, 0, 0}, {4, 0, 0}, {4, 1, 0}, {3, 1, 0},
                 {5, 0, 0}, {6, 0, 0}, {7, 0, 0}};
  m.indices = {0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7, 8, 9, 10};
  assets::computeNormals(m);
  assets::SplitStats st;
  auto s = assets::splitPlanar(m, 0, "two", &st);
  EXPECT_EQ(s.size(), 2u);
  EXPECT_EQ(st.dropped_triangles, 1);
}

TEST(Planar, SlightlyBentFacesWithinTheToleranceJoin) {
  // A square folded along its diagonal: by 0.05 degrees (its corner 6e-4
  // off the plane, within 1e-3 of the size) it is one piece; by 3 degrees
  // (past the angle) and by 0.5 degrees (6e-3 off the plane) two.
  for (const double deg : {0.05, 0.5, 3.0}) {
    TriangleMesh m;
    const double z = std::tan(glm::radians(deg)) * std::sqrt(0.5);
    m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, z}};
    m.indices = {0, 1, 2, 0, 2, 3};
    assets::computeNormals(m);
    assets::SplitStats st;
    assets::splitPlanar(m, 0, "fold", &st);
    EXPECT_EQ(st.planar, deg < 0.1 ? 1 : 2) << deg;
  }
}

TEST(SceneMesh, TransformOrderIsScaleRotateXYZThenTranslate) {
  assets::Transform t;
  t.translate = {10, 0, 0};
  t.rotate_deg = {90, 90, 0};
  t.scale = {2, 2, 2};
  // (1, 0, 0) scaled (2, 0, 0); about x: unchanged; about y by 90: (0, 0, -2); + translate.
  const glm::dvec3 p = glm::dvec3(assets::transformMatrix(t) * glm::dvec4(1, 0, 0, 1));
  EXPECT_NEAR(p.x, 10, 1e-12);
  EXPECT_NEAR(p.y, 0, 1e-12);
  EXPECT_NEAR(p.z, -2, 1e-12);
  // (0, 1, 0): scaled (0, 2, 0); about x by 90: (0, 0, 2); about y by 90: (2, 0, 0).
  const glm::dvec3 q = glm::dvec3(assets::transformMatrix(t) * glm::dvec4(0, 1, 0, 1));
  EXPECT_NEAR(q.x, 12, 1e-12);
  EXPECT_NEAR(q.z, 0, 1e-12);
}

TEST(SceneMesh, MeshAndGltfEntriesExpandIntoSurfaces) {
  if (!test::haveSharedData()) GTEST_SKIP() << test::kNoSharedData;

  const std::string dir = sourcePath("tests/scenes");
  const std::string text = R"({"version": 1, "materials": {"m": {"base_color": [0.5, 0.5, 0.5]}},
    "surfaces": [{"mesh": "../../../shared/data/draco/bunny_gltf.drc", "material": "m",
                  "transform": {"translate": [0, 1, 0], "scale": 2}},
                 {"gltf": "../../../shared/data/draco/Box_Draco.glb"},
                 {"gltf": "../../assets/meshes/room.glb"}]})";
  auto s = assets::parseScene(text, dir + "/x.json");
  ASSERT_TRUE(s.ok()) << s.error().message;
  int curved = 0, planar = 0;
  for (const render::Surface& f : s->surfaces) (f.planar ? planar : curved) += 1;
  EXPECT_EQ(curved, 2);  // the bunny, the room's sphere
  EXPECT_EQ(planar, 6 + 9);  // the box, the room's floor, 3 walls and 5 pedestal faces
  EXPECT_EQ(s->lights.size(), 3u);  // the room's KHR_lights_punctual
  EXPECT_EQ(s->surfaces[0].material, 1);
}

// A light's range is not applied (lucent's falloffs have no window): the
// file loads with its lights and says so once, not once a light.
TEST(SceneMesh, GltfLightRangeLoadsWithOneWarning) {
  auto g = assets::loadGltf(sourcePath("tests/data/gltf/light_range.gltf"));
  ASSERT_TRUE(g.ok()) << g.error().message;
  EXPECT_EQ(g->lights.size(), 2u);
  ASSERT_EQ(g->warnings.size(), 1u);
  EXPECT_NE(g->warnings[0].find("light range is not applied"), std::string::npos) << g->warnings[0];
  // The sample room sets no range: it loads without a word.
  auto room = assets::loadGltf(sourcePath("assets/meshes/room.glb"));
  ASSERT_TRUE(room.ok()) << room.error().message;
  EXPECT_TRUE(room->warnings.empty()) << room->warnings[0];
}

TEST(SceneMesh, GltfLightsMapIntensityAndCones) {
  auto g = assets::loadGltf(sourcePath("assets/meshes/room.glb"));
  ASSERT_TRUE(g.ok()) << g.error().message;
  ASSERT_EQ(g->lights.size(), 3u);
  // Lights come in node order; the warm one is the one of intensity 8.
  const render::Light& warm = g->lights[0].color.r > 7 ? g->lights[0] : g->lights[1];
  EXPECT_EQ(warm.type, render::LightType::point);
  EXPECT_NEAR(warm.color.r, 8.0, 1e-9);  // color [1, 0.85, 0.7] x intensity 8
  EXPECT_NEAR(warm.color.g, 6.8, 1e-9);
  EXPECT_EQ(warm.attenuation, glm::dvec3(0, 0, 1));  // inverse square, as glTF's candela
  EXPECT_NEAR(warm.position.x, -2.5, 1e-9);
  const render::Light& cool = &warm == &g->lights[0] ? g->lights[1] : g->lights[0];
  EXPECT_NEAR(cool.position.y, 2.5, 1e-9);  // under the group's translation
  const render::Light& spot = g->lights[2];
  ASSERT_EQ(spot.type, render::LightType::spot);
  EXPECT_NEAR(spot.cutoff_deg, glm::degrees(0.45), 1e-9);
  EXPECT_NEAR(spot.direction.y, -0.6247, 1e-3);
  EXPECT_NEAR(std::pow(std::cos(0.5 * (0.25 + 0.45)), spot.exponent), 0.5, 1e-9);
  EXPECT_TRUE(spot.is_static);
}

TEST(SceneMesh, BadMeshEntriesAreOneLine) {
  const std::string dir = sourcePath("tests/scenes") + "/x.json";
  auto expectError = [&](const std::string& surface, const std::string& says) {
    auto s = assets::parseScene(R"({"version": 1, "surfaces": [)" + surface + "]}", dir);
    ASSERT_FALSE(s.ok()) << surface;
    EXPECT_EQ(s.error().kind, ErrorKind::input);
    EXPECT_EQ(s.error().message.find('\n'), std::string::npos);
    EXPECT_NE(s.error().message.find(says), std::string::npos) << s.error().message;
  };
  expectError(R"({"mesh": "../data/draco/own/sphere_points.drc"})", "surfaces[0].mesh: ");
  expectError(R"({"mesh": "../data/draco/own/sphere_points.drc"})", "point cloud");
  expectError(R"({"mesh": "nothing.drc"})", "nothing.drc: cannot open");
  expectError(R"({"gltf": "../data/gltf/missing_bin.gltf"})", "missing.bin");
  expectError(R"({"mesh": "../data/draco/own/torus.cl7.drc", "uv_scale": [1, 1]})", "quads only");
  expectError(R"({"gltf": "../../assets/meshes/room.glb", "material": "x"})", "own materials");
  expectError(R"({"mesh": "../data/draco/own/torus.cl7.drc", "transform": {"scale": 0}})", "non-zero");
  expectError(R"({"mesh": "../data/draco/own/torus.cl7.drc", "transform": {"spin": 1}})", "unknown key");
}

}  // namespace

namespace {

// What the fuzzers found (tests/data/fuzz/README.md), refused cleanly now;
// tools/fuzz.sh replays the same files under ASan and UBSan.
TEST(FuzzFindings, EdgebreakerHeadersWithHugeCountsAreRefusedBeforeDecoding) {
  for (const char* f : {"drc-edgebreaker-huge-face-count-v1.2.drc", "drc-edgebreaker-huge-face-count-v2.0.drc",
                        "drc-edgebreaker-huge-face-count-v2.2.drc", "drc-edgebreaker-67m-faces-slow.drc"}) {
    auto m = assets::loadDrc(sourcePath(std::string("tests/data/fuzz/") + f));
    ASSERT_FALSE(m.ok()) << f;
    EXPECT_EQ(m.error().kind, ErrorKind::input);
    EXPECT_NE(m.error().message.find("more than this reader's limits"), std::string::npos) << m.error().message;
  }
}

TEST(FuzzFindings, SignedIndicesAreRefused) {
  const std::string path = sourcePath("tests/data/fuzz/glb-signed-short-indices.glb");
  auto g = assets::loadGltf(path);
  ASSERT_FALSE(g.ok());
  EXPECT_NE(g.error().message.find("indices must be UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT"), std::string::npos)
      << g.error().message;
}

TEST(FuzzFindings, AnImageViewPastItsBufferIsRefused) {
  const std::string path = sourcePath("tests/data/fuzz/glb-image-view-past-its-buffer.glb");
  auto g = assets::loadGltf(path);
  ASSERT_FALSE(g.ok());
  EXPECT_EQ(g.error().kind, ErrorKind::input);
  EXPECT_EQ(g.error().message,
            path + ": images[0]: bufferViews[0] (byteOffset 0, byteLength 4096) lies outside its buffer of 48 bytes");
}

}  // namespace

namespace {

// A uri is a path taken as it is (no shell expansion) to a regular file:
// a FIFO would block the reader, "$(...)" must not run anything.
TEST(GltfUris, NamesAreNotExpandedAndOnlyRegularFilesAreRead) {
  const std::string dir = test::tempDir();
  auto gltfNaming = [&](const std::string& uri) {
    return R"({"asset": {"version": "2.0"}, "buffers": [{"uri": ")" + uri + R"(", "byteLength": 12}]})";
  };
  const std::string marker = dir + "/ran";
  test::writeFile(dir + "/shell.gltf", gltfNaming("$(touch " + marker + ").bin"));
  auto a = assets::loadGltf(dir + "/shell.gltf");
  EXPECT_FALSE(a.ok());
  EXPECT_FALSE(test::fileExists(marker));
  test::writeFile(dir + "/dev.gltf", gltfNaming("/dev/zero"));
  auto b = assets::loadGltf(dir + "/dev.gltf");
  ASSERT_FALSE(b.ok());
  EXPECT_EQ(b.error().kind, ErrorKind::input);
}

}  // namespace
