// A window's gathered input (platform/display.hpp, InputQueue): in order,
// emptied when taken, and bounded when nobody takes it (a kiosk).
#include <gtest/gtest.h>

#include "platform/display.hpp"

namespace {

using lucent::InputEvent;
using lucent::InputQueue;

InputEvent motionAt(int x) {
  InputEvent e;
  e.kind = InputEvent::Kind::motion;
  e.x = x;
  return e;
}

TEST(InputQueue, TakesEventsOldestFirstAndEmpties) {
  InputQueue q;
  for (int i = 0; i < 3; ++i) q.push(motionAt(i));
  const std::vector<InputEvent> got = q.take();
  ASSERT_EQ(got.size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(got[std::size_t(i)].x, i);
  EXPECT_EQ(q.size(), 0u);
  EXPECT_TRUE(q.take().empty());
}

TEST(InputQueue, NeverTakenItKeepsTheNewestAndStaysBounded) {
  InputQueue q;
  const int pushed = 10 * int(InputQueue::kMax) + 7;
  for (int i = 0; i < pushed; ++i) {
    q.push(motionAt(i));
    ASSERT_LE(q.size(), InputQueue::kMax);
  }
  const std::vector<InputEvent> got = q.take();
  ASSERT_FALSE(got.empty());
  // The last one pushed is there, in order after the rest.
  EXPECT_EQ(got.back().x, pushed - 1);
  for (std::size_t i = 1; i < got.size(); ++i) EXPECT_EQ(got[i].x, got[i - 1].x + 1);
  EXPECT_GE(got.size(), InputQueue::kMax / 2);
}

}  // namespace
