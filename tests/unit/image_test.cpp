#include <gtest/gtest.h>

#include "assets/png.hpp"
#include "lighting/image_metrics.hpp"
#include "model/image.hpp"
#include "support/run_command.hpp"

namespace {

using namespace lucent;

TEST(Image, PowerOfTwo) {
  EXPECT_TRUE(render::isPowerOfTwo(64));
  EXPECT_FALSE(render::isPowerOfTwo(48));
  EXPECT_EQ(render::nextPowerOfTwo(48), 64);
  EXPECT_EQ(render::nextPowerOfTwo(64), 64);
  render::Image img(3, 5);
  const render::Image p = render::toPowerOfTwo(img, 1024);
  EXPECT_EQ(p.width, 4);
  EXPECT_EQ(p.height, 8);
  EXPECT_EQ(render::toPowerOfTwo(render::Image(100, 100), 64).width, 64);
}

TEST(Image, ResizeKeepsFlatColour) {
  render::Image img(3, 3);
  for (size_t i = 0; i < img.rgba.size(); ++i) img.rgba[i] = static_cast<std::uint8_t>(40 + i % 4);
  const render::Image r = render::resizeBilinear(img, 4, 4);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x)
      for (int c = 0; c < 4; ++c) EXPECT_EQ(r.at(x, y)[c], 40 + c);
}

TEST(Png, RoundTripKeepsTopRowFirst) {
  render::Image img(3, 2);
  img.at(0, 0)[0] = 255;  // top-left red
  img.at(2, 1)[2] = 255;  // bottom-right blue
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 3; ++x) img.at(x, y)[3] = 255;
  const std::string dir = test::tempDir();
  ASSERT_TRUE(assets::writePng(dir + "/a.png", img).ok());
  auto back = assets::readPng(dir + "/a.png");
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->rgba, img.rgba);
}

TEST(Png, BadFilesAreInputErrors) {
  const std::string dir = test::tempDir();
  test::writeFile(dir + "/junk.png", "this is not a png");
  auto r = assets::readPng(dir + "/junk.png");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().kind, ErrorKind::input);
  EXPECT_EQ(r.error().message.rfind(dir + "/junk.png: cannot read PNG: ", 0), 0u) << r.error().message;
  // Truncated: a real PNG cut in half.
  const std::string png = test::readFile(test::sourcePath("assets/textures/tiles.png"));
  test::writeFile(dir + "/cut.png", png.substr(0, png.size() / 2));
  auto c = assets::readPng(dir + "/cut.png");
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().kind, ErrorKind::input);
}

TEST(Png, FailedWriteLeavesNoFile) {
  render::Image img(2, 2);
  auto s = assets::writePng("/nonexistent-dir/out.png", img);
  ASSERT_FALSE(s.ok());
  EXPECT_FALSE(test::fileExists("/nonexistent-dir/out.png"));
}

}  // namespace

namespace {

// render --diff's heat map: black where equal, the documented stops at 1,
// 4, 16, 64 levels, near white at 255, grey where the scene covers
// nothing, and brighter the further off.
TEST(HeatMap, ColoursFollowTheDifference) {
  using lucent::render::Image;
  const int diffs[] = {0, 1, 4, 16, 64, 255, 3, 9};
  Image want(8, 1), got(8, 1);
  for (int x = 0; x < 8; ++x) {
    for (int c = 0; c < 3; ++c) want.at(x, 0)[c] = 0, got.at(x, 0)[c] = 0;
    got.at(x, 0)[1] = std::uint8_t(diffs[x]);  // the worst channel decides
  }
  const Image h = lucent::render::differenceHeatMap(got, want, {});
  ASSERT_EQ(h.width, 8);
  const auto rgb = [&](int x) { return std::vector<int>{h.at(x, 0)[0], h.at(x, 0)[1], h.at(x, 0)[2]}; };
  EXPECT_EQ(rgb(0), (std::vector<int>{0, 0, 0}));
  EXPECT_EQ(rgb(1), (std::vector<int>{20, 30, 140}));
  EXPECT_EQ(rgb(2), (std::vector<int>{150, 40, 160}));
  EXPECT_EQ(rgb(3), (std::vector<int>{230, 50, 40}));
  EXPECT_EQ(rgb(4), (std::vector<int>{255, 180, 0}));
  for (int v : rgb(5)) EXPECT_GE(v, 250);
  // Brighter (luma) the further off.
  const auto sum = [&](int x) { return 0.3 * rgb(x)[0] + 0.59 * rgb(x)[1] + 0.11 * rgb(x)[2]; };
  EXPECT_GT(sum(6), sum(1));  // 3 levels: past 1, short of 4
  EXPECT_LT(sum(6), sum(2));
  EXPECT_GT(sum(7), sum(2));  // 9: between 4 and 16
  EXPECT_LT(sum(7), sum(3));
  for (int x = 1; x < 5; ++x) EXPECT_LT(sum(x), sum(x + 1)) << x;
  std::vector<std::uint8_t> covered(8, 1);
  covered[5] = 0;
  EXPECT_EQ(lucent::render::differenceHeatMap(got, want, covered).at(5, 0)[0], 40);
  EXPECT_TRUE(lucent::render::differenceHeatMap(got, Image(4, 1), {}).empty());
}

}  // namespace

