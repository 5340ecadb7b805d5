// BoxSums (lighting/box_sums.hpp): the tiler's sums over boxes, read from
// tables, against the boxes met one by one.
#include <algorithm>
#include <random>

#include <gtest/gtest.h>

#include "lighting/box_sums.hpp"

namespace {

using namespace lucent::render;

struct Brute {
  std::int64_t weight = 0, pixels = 0;
};

Brute bruteForce(const std::vector<PixelBox>& boxes, const std::vector<int>& weights, const PixelBox& r) {
  Brute b;
  for (size_t i = 0; i < boxes.size(); ++i) {
    const PixelBox x = intersect(boxes[i], r);
    if (boxes[i].empty() || x.empty()) continue;
    b.weight += weights[i];
    b.pixels += std::int64_t(x.area());
  }
  return b;
}

TEST(BoxSums, EveryCutAlignedRectangleMatchesTheBoxesMetOneByOne) {
  std::mt19937 rng(7);
  for (int round = 0; round < 20; ++round) {
    const int x0 = int(rng() % 50), y0 = int(rng() % 50);
    const int x1 = x0 + 1 + int(rng() % 300), y1 = y0 + 1 + int(rng() % 200);
    std::vector<int> cx{x0, x1}, cy{y0, y1};
    for (int k = 0; k < 6; ++k) cx.push_back(x0 + int(rng() % std::uint32_t(x1 - x0)));
    for (int k = 0; k < 5; ++k) cy.push_back(y0 + int(rng() % std::uint32_t(y1 - y0)));
    for (std::vector<int>* c : {&cx, &cy}) {
      std::sort(c->begin(), c->end());
      c->erase(std::unique(c->begin(), c->end()), c->end());
    }
    std::vector<PixelBox> boxes;
    std::vector<int> weights;
    for (int i = 0; i < 200; ++i) {
      // Boxes of every size within the bounds, some on their edges, some empty.
      int a = x0 + int(rng() % std::uint32_t(x1 - x0 + 1)), b = x0 + int(rng() % std::uint32_t(x1 - x0 + 1));
      int c = y0 + int(rng() % std::uint32_t(y1 - y0 + 1)), d = y0 + int(rng() % std::uint32_t(y1 - y0 + 1));
      if (i % 7 == 0) a = x0, b = x1;
      boxes.push_back({std::min(a, b), std::min(c, d), std::max(a, b), std::max(c, d)});
      weights.push_back(1 + int(rng() % 2));
    }
    BoxSums sums;
    sums.reset(cx, cy);
    for (size_t i = 0; i < boxes.size(); ++i) sums.add(boxes[i], weights[i]);
    sums.finish();
    ASSERT_EQ(sums.cutsX(), int(cx.size()));
    for (int j0 = 0; j0 < sums.cutsX(); ++j0)
      for (int j1 = j0 + 1; j1 < sums.cutsX(); ++j1)
        for (int l0 = 0; l0 < sums.cutsY(); ++l0)
          for (int l1 = l0 + 1; l1 < sums.cutsY(); ++l1) {
            const PixelBox r{cx[size_t(j0)], cy[size_t(l0)], cx[size_t(j1)], cy[size_t(l1)]};
            const Brute want = bruteForce(boxes, weights, r);
            const BoxSums::Cell cell{j0, j1, l0, l1};
            ASSERT_EQ(sums.weightMeeting(cell), want.weight) << "round " << round << " [" << r.x0 << ", " << r.x1 << ") x [" << r.y0 << ", " << r.y1 << ")";
            ASSERT_EQ(sums.pixelsCovered(cell), want.pixels) << "round " << round;
          }
  }
}

TEST(BoxSums, PixelsFindTheirCellAndCutsTheirIndex) {
  BoxSums sums;
  sums.reset({10, 20, 35, 50}, {0, 8});
  EXPECT_EQ(sums.cutAtOrBelowX(10), 0);
  EXPECT_EQ(sums.cutAtOrBelowX(19), 0);
  EXPECT_EQ(sums.cutAtOrBelowX(20), 1);  // a cut: its own index
  EXPECT_EQ(sums.cutAtOrBelowX(49), 2);
  EXPECT_EQ(sums.cutAtOrBelowX(50), 3);
  EXPECT_EQ(sums.cutAtOrBelowY(7), 0);
  // Nothing added: nothing meets, nothing covered.
  sums.finish();
  EXPECT_EQ(sums.weightMeeting({0, 3, 0, 1}), 0);
  EXPECT_EQ(sums.pixelsCovered({0, 3, 0, 1}), 0);
}

}  // namespace
